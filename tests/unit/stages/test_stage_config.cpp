// The pipeline's schema (stage_schema.cpp) and its reader (stage_config.cpp): the defaults are the
// paper's values, every key is documented, and bad values are refused naming the key.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "stage_test_util.hpp"
#include "stages/pipeline.hpp"
#include "stages/stage_config.hpp"

using namespace stage_test;
using namespace haptel::stages;
using haptel::config::ConfigError;

TEST(StageConfig, EveryKeyIsUniqueDocumentedAndInAKnownSection) {
  std::set<std::string> keys;
  const std::set<std::string> sections = {"robot", "control", "estimation", "haptic_map", "safety"};
  for (const auto& e : stage_schema()) {
    const std::string key = e.key;
    EXPECT_TRUE(keys.insert(key).second) << "duplicate " << key;
    EXPECT_TRUE(sections.count(key.substr(0, key.find('.')))) << key;
    ASSERT_NE(e.default_value, nullptr) << key;
    ASSERT_NE(e.doc, nullptr) << key;
    EXPECT_GT(std::string(e.doc).size(), 10u) << key;
    ASSERT_NE(e.unit, nullptr) << key;
  }
}

TEST(StageConfig, DefaultsAreThePapersValues) {
  const PipelineConfig c = read_pipeline_config(default_stage_values());
  EXPECT_EQ(c.motion_scaling, 1.0);
  EXPECT_EQ(c.estimation.k_tau, v6(13.2, 13.2, 13.2, 9.3, 9.3, 9.3));
  EXPECT_EQ(c.estimation.friction_L, v6(7.8, 11.0, 8.0, 2.0, 2.0, 2.0));
  EXPECT_EQ(c.estimation.friction_slope, 50.0);
  EXPECT_EQ(c.estimation.hand_mass, 0.5);
  EXPECT_EQ(c.hand_cog_E, Vector3d(0, 0, 0.06));
  EXPECT_EQ(c.estimation.arm_wrench_map, ArmWrenchMap::Consistent);
  EXPECT_EQ(c.estimator, EstimatorKind::Static);
  EXPECT_TRUE(c.bias_on_start);
  EXPECT_NEAR(1.0 / c.observer.gain, 0.020, 1e-12);
  EXPECT_EQ(c.haptic.threshold_N, 5.0);
  EXPECT_EQ(c.haptic.scale, 15.0);
  EXPECT_EQ(c.haptic.forearm_axes, kPaperMotorAxes);
  EXPECT_EQ(c.hold, HapticHold::PeakHold);
  EXPECT_EQ(c.haptic.direction, HapticDirection::Force);  // the paper's Eq. 14
  EXPECT_NEAR(c.joint_velocity_limit, kPi, 1e-15);
  EXPECT_EQ(c.ee_speed_limit, 1.0);
  EXPECT_EQ(c.safety.protective.ee_force_N, 150.0);
  EXPECT_EQ(c.safety.protective.joint_torque_Nm, v6(42, 42, 42, 10, 10, 10));
}

TEST(StageConfig, TheSecondOrderObserverIsSelectableWithItsOwnSettings) {
  auto v = default_stage_values();
  v.set("estimation.estimator", "momentum_observer2");
  v.set("estimation.observer2_bandwidth", "250,250,250,150,150,120");
  v.set("estimation.observer2_damping", "0.8");
  v.set("estimation.observer2_pulse_accel", "0");
  const PipelineConfig c = read_pipeline_config(v);
  EXPECT_EQ(c.estimator, EstimatorKind::MomentumObserver2);
  EXPECT_EQ(c.observer2.bandwidth, v6(250, 250, 250, 150, 150, 120));
  EXPECT_EQ(c.observer2.damping, 0.8);
  EXPECT_EQ(c.observer2.pulse_accel, 0.0);
  // The defaults: 120 rad/s on every joint, critically damped.
  const PipelineConfig d = read_pipeline_config(default_stage_values());
  EXPECT_EQ(d.observer2.bandwidth, Vector6::Constant(120.0));
  EXPECT_EQ(d.observer2.damping, 1.0);
}

TEST(StageConfig, ModelSpecFollowsTheRobotSection) {
  auto v = default_stage_values();
  v.set("robot.hand_mass", "0.7");
  v.set("robot.hand_cog", "0.01,0,0.08");
  const auto spec = model_spec_from_config(v, "/x/ur5.urdf");
  EXPECT_EQ(spec.urdf_path, "/x/ur5.urdf");
  EXPECT_EQ(spec.hand_mass_kg, 0.7);
  EXPECT_EQ(spec.hand_cog_E, Vector3d(0.01, 0, 0.08));
  EXPECT_EQ(spec.sensor_link, "ft_sensor");
  EXPECT_EQ(spec.tip_link, "hand");
}

TEST(StageConfig, BadValuesNameTheKeyAndWhatWasExpected) {
  struct Case {
    const char* key;
    const char* value;
    const char* expect;
  };
  const Case cases[] = {
      {"estimation.k_tau", "13.2,13.2", "estimation.k_tau: expected 6 numbers, got 2"},
      {"estimation.estimator", "kalman", "expected static, momentum_observer or momentum_observer2"},
      {"estimation.arm_wrench_map", "pinv", "expected consistent, paper_literal, contact_link or contact_point"},
      {"estimation.contact_direction", "mean", "estimation.contact_direction: expected best_point or evidence_mean"},
      {"estimation.contact_evidence_temperature", "0", "expected a positive number"},
      {"haptic_map.hold", "max", "expected peak_hold or latest"},
      {"haptic_map.direction", "normal", "haptic_map.direction: expected force or surface_normal"},
      {"haptic_map.forearm_motors", "+x,+y", "haptic_map.forearm_motors: expected four signed axes"},
      {"control.ik_kp", "-1", "control.ik_kp: expected a positive number"},
      {"control.workspace_min", "0,0,2", "expected each coordinate below"},
      {"safety.soft_ee_force_limit", "160", "expected at most safety.ee_force_limit"},
      {"safety.soft_joint_torque_limit", "34,34,34,8,8,11", "expected each at most"},
      {"robot.hand_cog", "0,0", "robot.hand_cog: expected 3 numbers"},
  };
  for (const auto& c : cases) {
    auto v = default_stage_values();
    v.set(c.key, c.value);
    try {
      read_pipeline_config(v);
      ADD_FAILURE() << c.key << "=" << c.value << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << e.what();
    }
  }
}
