#!/usr/bin/env bash
# Formats every C/C++ source git tracks with the tree's .clang-format (clang-format 14, Debian 12).
#   bash cmake/format.sh           format in place
#   bash cmake/format.sh --check   change nothing; list the files that are not formatted, exit 1 if any
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h' '*.c')
if [ "${1:-}" = "--check" ]; then
  if ! out="$(clang-format --dry-run -Werror "${files[@]}" 2>&1)"; then
    grep -o '^[^:]*:[0-9]*:[0-9]*: error' <<<"$out" | cut -d: -f1 | sort -u | sed 's/^/not formatted: /'
    exit 1
  fi
  exit 0
fi
clang-format -i "${files[@]}"
