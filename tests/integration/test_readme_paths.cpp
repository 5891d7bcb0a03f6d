// The documentation's map of the tree stays true: every repository path the Markdown files name exists
// in the source tree. Files move; a README that still points at the old place sends a reader nowhere,
// and nothing else notices.
//
// What counts as a repository path: a relative link's target (against the file's folder, as a Markdown
// viewer resolves it); in inline code, each word with a '/' whose first component is at the top of the
// source tree (not a generated folder: those listed in .gitignore) or in the Markdown file's own folder;
// in the prose, each such word whose first component is at the top of the tree. So
// `assets/urdf/ur5.urdf`, `haptel run assets/configs/leap.yaml` and (core/src/stages) are checked;
// `out/quickstart/`, `DIR/log.csv`, `sdk/plugin.hpp` (relative to a folder named earlier in the prose),
// `../x` (relative to what the code is in) and I/O are not. Fenced code blocks are examples, not
// references, and are skipped. A word with a placeholder (`*`, `<dir>`, `{}`, `...`) is checked up to it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "file_text.hpp"

namespace fs = std::filesystem;

namespace {

enum class Where { code, link, prose };

struct Reference {
  int line;          // 1-based
  std::string text;  // the path as written
  Where where;       // a word of inline code, a link target (relative to the file), a word of the prose
};

const char* where_name(Where w) { return w == Where::code ? "inline code" : w == Where::link ? "link" : "prose"; }

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

std::vector<std::string> words(const std::string& code) {
  std::vector<std::string> out;
  std::string w;
  for (char c : code + ' ') {
    if (!is_space(c)) {
      w += c;
    } else if (!w.empty()) {
      out.push_back(w);
      w.clear();
    }
  }
  return out;
}

// A word as a path: quotes, brackets and trailing punctuation off, `--opt=PATH` to PATH, a `:line` suffix
// dropped. "" when it has no '/' (a file name alone says nothing about where) or is a URL.
std::string path_in_word(std::string w) {
  if (const auto eq = w.rfind('='); eq != std::string::npos) w = w.substr(eq + 1);
  while (!w.empty() && std::string("\"'([").find(w.front()) != std::string::npos) w.erase(0, 1);
  while (!w.empty() && std::string("\"'),;:.]").find(w.back()) != std::string::npos) w.pop_back();
  static const std::regex line_suffix(R"(:[0-9]+(:[0-9]+)?$)");
  w = std::regex_replace(w, line_suffix, "");
  if (w.find('/') == std::string::npos || w.find("://") != std::string::npos) return "";
  return w;
}

// A link target as a path, "" for a URL, an in-page anchor or an e-mail address.
std::string path_in_link(std::string target) {
  if (const auto sp = target.find_first_of(" \t"); sp != std::string::npos) target = target.substr(0, sp);  // title
  if (!target.empty() && target.front() == '<' && target.back() == '>') target = target.substr(1, target.size() - 2);
  if (target.empty() || target.front() == '#') return "";
  static const std::regex scheme(R"(^[A-Za-z][A-Za-z0-9+.-]*:)");
  if (std::regex_search(target, scheme)) return "";
  if (const auto cut = target.find_first_of("#?"); cut != std::string::npos) target = target.substr(0, cut);
  return target;
}

// Every path-like reference in a Markdown text: the words of inline code spans and of the prose that
// look like paths, the targets of inline, reference-style and HTML links and images; nothing from fenced
// code blocks.
std::vector<Reference> references(const std::string& markdown) {
  std::vector<Reference> out;
  std::istringstream in(markdown);
  std::string line;
  std::string fence;  // the open fence's marker ("```" or "~~~"), "" outside a fenced block
  static const std::regex fence_line(R"(^\s*(`{3,}|~{3,}))");  // also indented, in a list item
  static const std::regex inline_link(R"(\]\(([^()\s]*(?:\([^()\s]*\)[^()\s]*)*(?:\s+"[^"]*")?)\))");
  static const std::regex reference_definition(R"(^\s{0,3}\[[^\]]+\]:\s*(\S+))");
  static const std::regex html_link(R"re((?:href|src)\s*=\s*"([^"]*)")re");
  for (int n = 1; std::getline(in, line); ++n) {
    std::smatch m;
    if (std::regex_search(line, m, fence_line)) {
      const std::string marker = m[1].str();
      if (fence.empty()) {
        fence = marker.substr(0, 3);
        continue;
      }
      if (marker.compare(0, 3, fence) == 0) {
        fence.clear();
        continue;
      }
    }
    if (!fence.empty()) continue;
    // Code spans: a run of N backticks up to the next run of exactly N. Links are looked for outside them.
    std::string prose;
    for (std::size_t i = 0; i < line.size();) {
      if (line[i] != '`') {
        prose += line[i++];
        continue;
      }
      std::size_t ticks = 0;
      while (i + ticks < line.size() && line[i + ticks] == '`') ++ticks;
      const std::string run(ticks, '`');
      std::size_t close = line.find(run, i + ticks);
      while (close != std::string::npos && close + ticks < line.size() && line[close + ticks] == '`')
        close = line.find(run, close + ticks + 1);
      if (close == std::string::npos) {  // an unmatched run is literal text
        prose += run;
        i += ticks;
        continue;
      }
      for (const auto& w : words(line.substr(i + ticks, close - i - ticks)))
        if (std::string p = path_in_word(w); !p.empty()) out.push_back({n, p, Where::code});
      prose += ' ';
      i = close + ticks;
    }
    for (const auto* re : {&inline_link, &html_link}) {
      for (auto it = std::sregex_iterator(prose.begin(), prose.end(), *re); it != std::sregex_iterator(); ++it)
        if (std::string p = path_in_link((*it)[1].str()); !p.empty()) out.push_back({n, p, Where::link});
      prose = std::regex_replace(prose, *re, " ");
    }
    if (std::regex_search(prose, m, reference_definition)) {
      if (std::string p = path_in_link(m[1].str()); !p.empty()) out.push_back({n, p, Where::link});
      continue;
    }
    for (const auto& w : words(prose))
      if (std::string p = path_in_word(w); !p.empty()) out.push_back({n, p, Where::prose});
  }
  return out;
}

// The leading components of `p` before the first placeholder (`*`, `?`, `<dir>`, `{}`, `[...]`, `...`).
fs::path up_to_placeholder(const fs::path& p) {
  fs::path out;
  for (const auto& part : p) {
    const std::string s = part.string();
    if (s.find_first_of("*?<>{}[]") != std::string::npos || s == "..." || s.find("\u2026") != std::string::npos) break;
    out /= part;
  }
  return out;
}

// The folders generated in the source tree (anchored .gitignore entries, e.g. /build/): not the repository.
std::set<std::string> generated_folders(const fs::path& root) {
  std::set<std::string> out = {".git"};
  std::ifstream in(root / ".gitignore");
  for (std::string l; std::getline(in, l);) {
    if (l.size() < 2 || l.front() != '/') continue;
    l.erase(0, 1);
    while (!l.empty() && l.back() == '/') l.pop_back();
    if (!l.empty() && l.find_first_of("/*?[") == std::string::npos) out.insert(l);
  }
  return out;
}

// "FILE:LINE: `path` ..." for every reference in `markdown` (the text of root/`doc`) that names a
// repository path that does not exist.
std::vector<std::string> missing_paths(const std::string& markdown, const fs::path& root, const fs::path& doc) {
  const std::set<std::string> generated = generated_folders(root);
  const fs::path dir = (root / doc).parent_path();
  std::vector<std::string> problems;
  std::error_code ec;
  for (const Reference& r : references(markdown)) {
    const fs::path written = up_to_placeholder(r.text);
    if (written.empty()) continue;
    std::vector<fs::path> candidates;
    if (r.where == Where::link) {
      candidates.push_back(r.text.front() == '/' ? root / written.relative_path() : dir / written);
    } else {
      if (written.is_absolute()) continue;  // a machine's path, not the repository's
      // `./x` and `../x` in code are relative to whatever the code is in (an #include in the firmware, a
      // folder beside the repository): only links are read relative to the Markdown file.
      const fs::path first = *written.begin();
      if (first == "." || first == "..") continue;
      if (generated.count(first.string()) == 0 && fs::exists(root / first, ec)) candidates.push_back(root / written);
      if (r.where == Where::code && dir != root && fs::exists(dir / first, ec)) candidates.push_back(dir / written);
    }
    if (candidates.empty()) continue;  // not a path in the repository
    if (std::none_of(candidates.begin(), candidates.end(), [&](const fs::path& c) { return fs::exists(c, ec); }))
      problems.push_back(doc.string() + ":" + std::to_string(r.line) + ": `" + r.text + "` does not exist (" +
                         where_name(r.where) + ")");
  }
  return problems;
}

// Every Markdown file of the project, relative to root: not in generated folders, hidden folders or
// vendored third-party code (which documents its own tree).
std::vector<fs::path> markdown_files(const fs::path& root) {
  const std::set<std::string> generated = generated_folders(root);
  const std::set<std::string> vendored = {"third_party", "third-party", "thirdparty", "vendor",
                                          "vendored",    "external",    "_deps",      "node_modules"};
  std::vector<fs::path> out;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory()) {
      const bool top = it.depth() == 0;
      if ((top && generated.count(name) != 0) || name.front() == '.' || vendored.count(name) != 0)
        it.disable_recursion_pending();
      continue;
    }
    if (it->path().extension() == ".md") out.push_back(fs::relative(it->path(), root));
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> texts(const std::vector<Reference>& refs) {
  std::vector<std::string> out;
  for (const auto& r : refs) out.push_back(std::to_string(r.line) + " " + where_name(r.where) + " " + r.text);
  return out;
}

TEST(ReadmePaths, ExtractorFindsCodeWordsAndRelativeLinksAndSkipsFencesAndUrls) {
  const std::string sample =
      "See `core/include/haptel/abi.h` and `haptel run assets/configs/leap.yaml --fast`, not `log.csv`.\n"
      "A [link](backends/bullet/README.md#speed \"title\") and [a site](https://example.org/a/b), [top](#x).\n"
      "```sh\n"
      "bash cmake/quickstart.sh run\n"
      "```\n"
      "``code with ` inside/here`` and `--out=out/x,` then `tests/loop/test_loop.cpp:42`.\n"
      "[ref]: ../other/file.md\n"
      "<img src=\"assets/fig.png\"> and `a/b` before a stray ` backtick\n"
      "Prose names tests/loop, I/O and (core/src/stages).\n";
  const std::vector<std::string> expected = {"1 inline code core/include/haptel/abi.h",
                                             "1 inline code assets/configs/leap.yaml",
                                             "2 link backends/bullet/README.md",
                                             "6 inline code inside/here",
                                             "6 inline code out/x",
                                             "6 inline code tests/loop/test_loop.cpp",
                                             "7 link ../other/file.md",
                                             "8 inline code a/b",
                                             "8 link assets/fig.png",
                                             "9 prose tests/loop",
                                             "9 prose I/O",
                                             "9 prose core/src/stages"};
  EXPECT_THAT(texts(references(sample)), ::testing::ElementsAreArray(expected));
}

TEST(ReadmePaths, ABogusPathIsReportedAndRealOnesAreNot) {
  const fs::path root = HAPTEL_SOURCE_DIR;
  const std::string sample =
      "The ABI is `core/include/haptel/abi.h`; the tests are in `tests/`, CI is `.ci/run`.\n"
      "Outputs go to `out/quickstart/log.csv` and `DIR/summary.json`; the SDK is `sdk/plugin.hpp`.\n"
      "The scenes: `assets/scenes/*.yaml`, `assets/scenes/<name>.yaml`.\n"
      "Moved away: `core/src/no_such_folder/reader.cpp`, and [a link](backends/no_such_backend/README.md).\n"
      "A command naming a missing config: `haptel run assets/configs/no_such_trial.yaml`.\n"
      "A placeholder after a bad folder still fails: `assets/no_such_folder/*.yaml`.\n"
      "In prose, core/src/stages is there, core/src/no_such_stage.cpp is not, and I/O is no path.\n";
  EXPECT_THAT(missing_paths(sample, root, "README.md"),
              ::testing::ElementsAre("README.md:4: `core/src/no_such_folder/reader.cpp` does not exist (inline code)",
                                     "README.md:4: `backends/no_such_backend/README.md` does not exist (link)",
                                     "README.md:5: `assets/configs/no_such_trial.yaml` does not exist (inline code)",
                                     "README.md:6: `assets/no_such_folder/*.yaml` does not exist (inline code)",
                                     "README.md:7: `core/src/no_such_stage.cpp` does not exist (prose)"));
  // In a sub-folder's README, links are relative to it, and so is inline code naming its own entries.
  EXPECT_THAT(missing_paths("[bullet](../bullet/README.md), [up](../../README.md), [gone](../gone.md)\n", root,
                            "backends/ur_rtde/README.md"),
              ::testing::ElementsAre("backends/ur_rtde/README.md:1: `../gone.md` does not exist (link)"));
  EXPECT_THAT(
      missing_paths("`firmware/README.md` and `firmware/nothing.c`\n", root, "plugins/haptic_armband_serial/README.md"),
      ::testing::ElementsAre("plugins/haptic_armband_serial/README.md:1: `firmware/nothing.c` does not exist "
                             "(inline code)"));
}

TEST(ReadmePaths, EveryPathTheDocumentationNamesExists) {
  const fs::path root = HAPTEL_SOURCE_DIR;
  const std::vector<fs::path> docs = markdown_files(root);
  ASSERT_THAT(docs, ::testing::Contains(fs::path("README.md")));
  std::vector<std::string> problems;
  std::size_t checked = 0;
  for (const auto& doc : docs) {
    const std::string text = haptel_test::file_text(root / doc);
    checked += references(text).size();
    for (auto& p : missing_paths(text, root, doc)) problems.push_back(std::move(p));
  }
  EXPECT_GT(checked, 50u) << "the extractor found almost nothing: is it still reading the files?";
  EXPECT_THAT(problems, ::testing::IsEmpty());
}

}  // namespace
