// The real `haptel inspect` binary, run as a user would: exit codes, JSON on stdout, reasons on stderr.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "run_command.hpp"

namespace {

using CliRun = haptel_test::CommandRun;

// Runs `haptel <args>` with stderr folded into the output when `with_stderr`.
CliRun haptel(const std::string& args, bool with_stderr = false) {
  return haptel_test::run_command(std::string("'") + HAPTEL_BINARY + "' " + args +
                                  (with_stderr ? " 2>&1" : " 2>/dev/null"));
}

const std::string kUrdf = std::string("'") + HAPTEL_UR5_URDF + "'";

}  // namespace

TEST(InspectCli, JsonForTheArmAlone) {
  const CliRun r = haptel("inspect " + kUrdf + " --tip tool0 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["tip"], "tool0");
  EXPECT_NEAR(j["position"][0].get<double>(), 0.42500 + 0.39225, 1e-12);  // |a2 + a3| at q = 0
}

TEST(InspectCli, QIsUsed) {
  const CliRun zero = haptel("inspect " + kUrdf + " --json");
  const CliRun bent = haptel("inspect " + kUrdf + " --q 0,-1.5707963267948966,0,0,0,0 --json");
  ASSERT_EQ(zero.code, 0);
  ASSERT_EQ(bent.code, 0);
  // Shoulder lifted by 90 deg: the straight arm points up (tip above 0.8 m), and joint 2 no longer carries
  // the whole arm's weight on a 0.8 m lever.
  const auto j = nlohmann::json::parse(bent.out);
  EXPECT_GT(j["position"][2].get<double>(), 0.8);
  const double g2_zero = nlohmann::json::parse(zero.out)["gravity"][1].get<double>();
  EXPECT_LT(std::abs(j["gravity"][1].get<double>()), 0.2 * std::abs(g2_zero));
}

TEST(InspectCli, BadUsageExitsWithTwo) {
  CliRun r = haptel("inspect " + kUrdf + " --q 1,2", true);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("needs 6 joint values"), std::string::npos) << r.out;
  r = haptel("inspect " + kUrdf + " --q 1,2,x,4,5,6", true);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("'x'"), std::string::npos) << r.out;
  r = haptel("inspect " + kUrdf + " --tip nowhere", true);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("'nowhere'"), std::string::npos) << r.out;
  r = haptel("inspect /nonexistent/robot.urdf", true);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("/nonexistent/robot.urdf"), std::string::npos) << r.out;
}
