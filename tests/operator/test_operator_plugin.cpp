// The synthetic operator as a plug-in: it links the SDK alone (nothing that could reach the ground
// truth, the log or the estimator), and what it does is the same with the ground truth switched off.
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "file_text.hpp"
#include "log_table.hpp"
#include "run_command.hpp"

namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("haptel_operator_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

}  // namespace

TEST(OperatorPlugin, LinksNothingButTheCAndCxxRuntimes) {
  const auto r = haptel_test::run_command(std::string("objdump -p ") + HAPTEL_OPERATOR_SO + " | grep NEEDED");
  ASSERT_EQ(r.code, 0) << r.out;
  // The C and C++ runtimes, and a sanitizer build's own runtimes.
  const std::set<std::string> allowed = {"libstdc++.so.6", "libm.so.6",     "libgcc_s.so.1", "libc.so.6",
                                         "libasan.so.8",   "libubsan.so.1", "libtsan.so.2"};
  std::istringstream lines(r.out);
  std::string word, lib;
  int n = 0;
  while (lines >> word >> lib) {
    ++n;
    EXPECT_TRUE(allowed.count(lib)) << "the operator plug-in links " << lib;
  }
  EXPECT_GE(n, 1);
}

TEST(OperatorPlugin, DocumentsEveryParameterWithItsSource) {
  const auto r = haptel_test::run_command(std::string(HAPTEL_EXE) + " plugins --describe synthetic_operator 2>&1");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* key : {"subject_seed", "route_B", "discrimination", "confusion", "camera_fov_deg", "vision_noise_m"})
    EXPECT_NE(r.out.find(key), std::string::npos) << key;
  EXPECT_NE(r.out.find("92 %"), std::string::npos);
}

TEST(OperatorPlugin, BehavesTheSameWithTheGroundTruthOff) {
  const fs::path on = fresh_dir("truth_on"), off = fresh_dir("truth_off");
  const std::string base = std::string(HAPTEL_EXE) + " run " + HAPTEL_SOURCE_DIR +
                           "/assets/configs/study_trial.yaml --fast --duration 12 --set input.subject_seed=4";
  ASSERT_EQ(haptel_test::run_command(base + " --out " + on.string() + " 2>&1").code, 0);
  ASSERT_EQ(haptel_test::run_command(base + " --set truth.enabled=false --out " + off.string() + " 2>&1").code, 0);
  const std::string decisions = haptel_test::file_text(on / "operator.csv");
  EXPECT_GT(std::count(decisions.begin(), decisions.end(), '\n'), 3) << decisions;
  EXPECT_EQ(decisions, haptel_test::file_text(off / "operator.csv"));
  const auto a = haptel_test::read_log(on / "log.csv");
  const auto b = haptel_test::read_log(off / "log.csv");
  ASSERT_EQ(a.rows.size(), b.rows.size());
  ASSERT_GT(a.rows.size(), 100u);
  for (const std::string col : {"q1", "q3", "q6", "D_x", "D_y", "D_z", "g_h", "clutch", "fa_m1", "ua_m3", "cmd_qd2"}) {
    for (std::size_t i = 0; i < a.rows.size(); ++i)
      ASSERT_TRUE(a.at(i, col) == b.at(i, col) || (std::isnan(a.at(i, col)) && std::isnan(b.at(i, col))))
          << col << " row " << i << ": " << a.at(i, col) << " vs " << b.at(i, col);
  }
  fs::remove_all(on);
  fs::remove_all(off);
}
