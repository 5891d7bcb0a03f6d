// Safety monitor: UR protective-stop limits mirrored with soft limits below them; non-finite -> stop.
#include <gtest/gtest.h>

#include <string>

#include "stage_test_util.hpp"
#include "stages/pipeline.hpp"
#include "stages/safety_monitor.hpp"

using namespace stage_test;
using namespace haptel::stages;

namespace {
SafetyConfig defaults() { return SafetyConfig{}; }
}  // namespace

TEST(SafetyMonitor, DefaultsAreTheURLimitsAndSoftLimitsBelowThem) {
  const SafetyConfig c = defaults();
  EXPECT_EQ(c.protective.ee_force_N, 150.0);
  EXPECT_EQ(c.protective.joint_torque_Nm, v6(42, 42, 42, 10, 10, 10));
  EXPECT_LT(c.soft.ee_force_N, c.protective.ee_force_N);
  EXPECT_TRUE((c.soft.joint_torque_Nm.array() < c.protective.joint_torque_Nm.array()).all());
}

TEST(SafetyMonitor, NormalWithinLimits) {
  SafetyInput in;
  in.f_ee_E = {100, 30, 0};  // 104 N
  in.tau_ext = v6(-33, 30, 20, 7.9, -7.9, 0);
  const auto v = check_safety(in, defaults());
  EXPECT_EQ(v.code, kSafetyNormal);
  EXPECT_FALSE(v.stop);
}

TEST(SafetyMonitor, EndEffectorForceAboveTheSoftLimitStops) {
  SafetyInput in;
  in.f_ee_E = {0, 0, -121};
  const auto v = check_safety(in, defaults());
  EXPECT_EQ(v.code, kSafetyEeForce);
  EXPECT_TRUE(v.stop);
  EXPECT_NE(std::string(v.detail).find("121.0 N"), std::string::npos) << v.detail;
}

TEST(SafetyMonitor, JointTorqueAboveItsSoftLimitStopsNamingTheJoint) {
  SafetyInput in;
  in.tau_ext = v6(0, 35, 0, 0, 0, 0);
  auto v = check_safety(in, defaults());
  EXPECT_EQ(v.code, kSafetyJointTorque);
  EXPECT_NE(std::string(v.detail).find("joint 2"), std::string::npos) << v.detail;
  in.tau_ext = v6(0, 0, 0, 0, -8.5, 0);  // wrist: 8 N·m soft, either sign
  v = check_safety(in, defaults());
  EXPECT_EQ(v.code, kSafetyJointTorque);
  EXPECT_NE(std::string(v.detail).find("joint 5"), std::string::npos) << v.detail;
}

TEST(SafetyMonitor, ASoftLimitAboveTheURLimitIsNeverTrusted) {
  SafetyConfig c;
  c.soft.ee_force_N = 200;
  c.soft.joint_torque_Nm = v6(60, 60, 60, 20, 20, 20);
  SafetyInput in;
  in.f_ee_E = {151, 0, 0};
  EXPECT_EQ(check_safety(in, c).code, kSafetyEeForce);
  in.f_ee_E.setZero();
  in.tau_ext = v6(0, 0, 0, 10.5, 0, 0);
  EXPECT_EQ(check_safety(in, c).code, kSafetyJointTorque);
}

TEST(SafetyMonitor, NonFiniteAnythingStops) {
  for (int which = 0; which < 4; ++which) {
    SafetyInput in;
    if (which == 0) in.state_finite = false;
    if (which == 1) in.estimate_finite = false;
    if (which == 2) in.command_finite = false;
    if (which == 3) in.tau_ext[3] = NAN;
    const auto v = check_safety(in, defaults());
    EXPECT_EQ(v.code, kSafetyNonFinite) << which;
    EXPECT_TRUE(v.stop);
  }
}

TEST(SafetyMonitor, BackendProtectiveStopIsReported) {
  SafetyInput in;
  in.backend_safety_mode = HAPTEL_SAFETY_PROTECTIVE_STOP;
  const auto v = check_safety(in, defaults());
  EXPECT_EQ(v.code, kSafetyBackendStop);
  EXPECT_TRUE(v.stop);
}
