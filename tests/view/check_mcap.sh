#!/usr/bin/env bash
# A short fast trial recorded with --mcap, read by a third-party reader (tests/js/mcap/check_mcap.mjs:
# Foxglove's @mcap/core) against its log.csv and the URDF: once at the log rate, once decimated.
#   check_mcap.sh HAPTEL_EXE SOURCE_DIR NODE
set -euo pipefail
haptel=$1 src=$2 node=${3:-node}
modules=$src/tests/js/mcap/node_modules
if [[ ! -d $modules/@mcap/core || ! -d $modules/fzstd ]]; then
  echo "check_mcap: $modules is missing @mcap/core or fzstd: run cmake/install-deps.sh (npm ci in tests/js/mcap)" >&2
  exit 1
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
check="$node $src/tests/js/mcap/check_mcap.mjs"
urdf=$src/assets/urdf/ur5.urdf

"$haptel" run "$src/assets/configs/default.yaml" --duration 3 --out "$dir/a" --mcap "$dir/a.mcap" -q
$check "$dir/a.mcap" "$dir/a/log.csv" "$urdf" "$haptel"

# Every 2nd cycle logged, the recording at 25 Hz of an 8 ms loop: every 6th cycle (a multiple of the
# log's 2), so one message per 3 log rows. run.mcap relative: inside the --out folder.
"$haptel" run "$src/assets/configs/default.yaml" --duration 3 --out "$dir/b" -q \
  --set run.log_every=2 --set run.mcap_rate_hz=25 --set run.mcap=b.mcap
$check "$dir/b/b.mcap" "$dir/b/log.csv" "$urdf" "$haptel" 3

# The wrist camera on: a /camera channel of foxglove.CompressedImage, valid against Foxglove's own schema.
"$haptel" run "$src/assets/configs/default.yaml" --duration 3 --out "$dir/c" --mcap "$dir/c.mcap" -q \
  --set backend.camera=true
$check "$dir/c.mcap" "$dir/c/log.csv" "$urdf" "$haptel"
