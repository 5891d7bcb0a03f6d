// The trial loop's output, byte for byte: three shipped trials re-run with their seeds must write the
// same log.csv, haptics.csv and operator.csv as recorded in golden_logs.txt. A restructuring of the loop
// or the stages that changes one number, one column or the order of one operation fails here.
//
// When a change is meant to alter the logs (a new column, a corrected equation), re-record with
//   haptel run <config> <args> --out D && sha256sum D/*.csv
// and say in the commit why the numbers moved.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "run_command.hpp"

namespace fs = std::filesystem;

namespace {

struct Golden {
  std::string args;                           // after `haptel run`
  std::map<std::string, std::string> sha256;  // file name -> digest
};

// golden_logs.txt: "trial NAME ARGS..." lines, each followed by "  FILE DIGEST" lines.
std::map<std::string, Golden> read_goldens(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot open");
  std::map<std::string, Golden> out;
  std::string line, current;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string first;
    words >> first;
    if (first == "trial") {
      words >> current;
      std::getline(words, out[current].args);
    } else {
      std::string digest;
      words >> digest;
      out.at(current).sha256[first] = digest;
    }
  }
  return out;
}

std::string sha256_of(const fs::path& file) {
  const auto r = haptel_test::run_command("sha256sum '" + file.string() + "'");
  return r.code == 0 ? r.out.substr(0, 64) : "(" + file.string() + " missing)";
}

class GoldenLog : public testing::TestWithParam<std::string> {};

TEST_P(GoldenLog, TrialWritesTheRecordedBytes) {
  const auto goldens = read_goldens(fs::path(HAPTEL_SOURCE_DIR) / "tests/integration/golden_logs.txt");
  const Golden& golden = goldens.at(GetParam());
  const fs::path out = fs::temp_directory_path() / ("haptel_golden_" + std::to_string(::getpid()) + "_" + GetParam());
  fs::remove_all(out);
  const auto run =
      haptel_test::run_command("cd '" + std::string(HAPTEL_SOURCE_DIR) + "' && HAPTEL_PLUGIN_PATH= " + HAPTEL_EXE +
                               " run" + golden.args + " -q --out '" + out.string() + "' 2>&1");
  ASSERT_EQ(run.code, 0) << run.out;
  ASSERT_FALSE(golden.sha256.empty());
  bool all_equal = true;
  for (const auto& [file, digest] : golden.sha256) {
    const std::string got = sha256_of(out / file);
    all_equal = all_equal && got == digest;
    EXPECT_EQ(got, digest) << GetParam() << ": " << file << " differs from the recorded run ("
                           << (fs::exists(out / file) ? std::to_string(fs::file_size(out / file)) + " bytes"
                                                      : "missing")
                           << "); the run said:\n"
                           << run.out;
  }
  if (all_equal) fs::remove_all(out);  // else kept, for a look at what differs
}

INSTANTIATE_TEST_SUITE_P(ShippedTrials, GoldenLog, testing::Values("default", "study", "fake"));

}  // namespace
