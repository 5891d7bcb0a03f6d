// End to end through the real `haptel run` with the Bullet backend. A scripted 30 N push
// on link 3 (the forearm) of the robot holding still gives true contact forces of 30 N on that link and an
// estimated τ_k that turns on the upper-arm channel only — with the default momentum observer and with
// the paper's static estimator. Only the observer is also silent before and after the push: the static
// estimator reads the simulated current noise and the 3 % K_τ mismatch at rest as ~1 N·m of τ_k, over
// the 5 N threshold at the end effector (its false alarms in `haptel bench contacts`).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "log_table.hpp"
#include "run_command.hpp"

namespace fs = std::filesystem;

namespace {

using haptel_test::read_log;

class BulletPushTrial : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("haptel_push_" + std::to_string(::getpid()) + "_" + GetParam());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // The validation scene's table and pose (upper arm up, forearm level), one 30 N push down on the
    // forearm from 1 s to 3 s, nothing else.
    std::ofstream(dir_ / "push.yaml")
        << "name: push_link3\n"
           "table:\n  size: [1.02, 0.75, 0.04]\n  pose: {xyz: [0.40, 0.0, -0.02]}\n"
           "robot:\n  q0: [0, -1.5708, 1.5708, 0, 1.5708, -1.5708]\n"
           "target: \"\"\n"
           "forces:\n  - {link: forearm_link, point: [-0.20, 0.0, 0.02], force: [0, 0, -30], "
           "start: 1.0, end: 3.0}\n";
    // An operator who never engages the clutch: the robot holds still.
    std::ofstream(dir_ / "still.csv") << "t_s,x_m,y_m,z_m,qx,qy,qz,qw,g_h_rad,tracking,clutch\n"
                                         "0.0,0,0,0.2,-0.707106781,0,0,0.707106781,0.1,1,0\n"
                                         "5.0,0,0,0.2,-0.707106781,0,0,0.707106781,0.1,1,0\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_P(BulletPushTrial, ThirtyNewtonsOnLinkThreeTurnOnTheUpperArmChannelOnly) {
  const haptel_test::CommandRun r = haptel_test::run_command(
      "HAPTEL_PLUGIN_PATH= " + std::string(HAPTEL_EXE) + " run " + HAPTEL_SOURCE_DIR +
      "/assets/configs/default.yaml --fast -q" + " --duration 4 --out " + (dir_ / "out").string() +
      " --set scene=" + (dir_ / "push.yaml").string() + " --set input.file=" + (dir_ / "still.csv").string() +
      " --set estimation.estimator=" + GetParam() + " 2>&1");
  ASSERT_EQ(r.code, 0) << r.out;
  const haptel_test::LogTable log = read_log(dir_ / "out" / "log.csv");
  ASSERT_EQ(log.rows.size(), 500u);
  int pushed = 0, upper_on = 0, forearm_on = 0, quiet_upper_on = 0;
  for (std::size_t k = 0; k < log.rows.size(); ++k) {
    const double t = log.at(k, "t");
    forearm_on += log.at(k, "fa_on") > 0;
    if (t > 1.2 && t < 2.95) {  // the push, once the estimate has settled
      ++pushed;
      EXPECT_NEAR(log.at(k, "gt_f"), 30.0, 1e-6) << "t = " << t;
      EXPECT_EQ(log.at(k, "gt_arm"), 1.0) << "t = " << t;
      EXPECT_EQ(log.at(k, "gt_hand"), 0.0) << "t = " << t;
      EXPECT_EQ(log.at(k, "gt_link"), 3.0) << "t = " << t << ": the forearm is the model's link 3";
      upper_on += log.at(k, "ua_on") > 0;
    } else if (t < 0.95 || t > 3.4) {
      quiet_upper_on += log.at(k, "ua_on") > 0;
    }
  }
  ASSERT_GT(pushed, 200);
  EXPECT_EQ(upper_on, pushed) << "the upper-arm channel on throughout the push";
  EXPECT_EQ(forearm_on, 0) << "the forearm (hand) channel never";
  if (std::string(GetParam()) == "momentum_observer") {
    EXPECT_EQ(quiet_upper_on, 0) << "and the upper-arm channel off before and after it";
  }
}

// Determinism through the whole runtime (the ground truth on its worker thread, the log
// writer on its own): the default trial, same seed → the same log.csv byte for byte; another seed (the
// simulated sensor and current noise) → another log.
TEST(BulletTrial, TwoRunsWithOneSeedWriteTheSameLogAndAnotherSeedDoesNot) {
  const fs::path dir = fs::temp_directory_path() / ("haptel_determinism_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  auto run = [&](const std::string& name, int seed) {
    const haptel_test::CommandRun r =
        haptel_test::run_command("HAPTEL_PLUGIN_PATH= " + std::string(HAPTEL_EXE) + " run " + HAPTEL_SOURCE_DIR +
                                 "/assets/configs/default.yaml --fast -q" + " --duration 3 --out " +
                                 (dir / name).string() + " --set run.seed=" + std::to_string(seed) + " 2>&1");
    EXPECT_EQ(r.code, 0) << r.out;
    std::ifstream in(dir / name / "log.csv", std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    return bytes.str();
  };
  const std::string a = run("a", 7), b = run("b", 7), c = run("c", 8);
  EXPECT_GT(a.size(), 100000u) << "375 rows of the whole trial";
  EXPECT_TRUE(a == b) << "same config and seed: byte-identical logs";
  EXPECT_FALSE(a == c) << "another seed: other noise";
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Estimators, BulletPushTrial, ::testing::Values("momentum_observer", "static"),
                         [](const ::testing::TestParamInfo<const char*>& p) { return std::string(p.param); });

}  // namespace
