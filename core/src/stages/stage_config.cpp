#include "stages/stage_config.hpp"

#include <cmath>
#include <stdexcept>

#include "stages/pipeline.hpp"

namespace haptel::stages {

namespace {

using config::ConfigError;

template <int N>
Eigen::Matrix<double, N, 1> fixed_list(const config::Values& v, const std::string& key) {
  const std::vector<double> xs = v.numbers(key);
  if (static_cast<int>(xs.size()) != N)
    throw ConfigError(key + ": expected " + std::to_string(N) + " numbers, got " + std::to_string(xs.size()) + " ('" +
                      v.string(key) + "')");
  Eigen::Matrix<double, N, 1> out;
  for (int i = 0; i < N; ++i) {
    if (!std::isfinite(xs[static_cast<std::size_t>(i)])) throw ConfigError(key + ": expected finite numbers");
    out[i] = xs[static_cast<std::size_t>(i)];
  }
  return out;
}

double positive(const config::Values& v, const std::string& key, bool allow_zero = false) {
  const double x = v.number(key);
  if (!std::isfinite(x) || x < 0.0 || (!allow_zero && x == 0.0))
    throw ConfigError(key + ": expected a " + (allow_zero ? "non-negative" : "positive") + " number, got '" +
                      v.string(key) + "'");
  return x;
}

template <int N>
Eigen::Matrix<double, N, 1> positive_list(const config::Values& v, const std::string& key, bool allow_zero = false) {
  const auto xs = fixed_list<N>(v, key);
  for (int i = 0; i < N; ++i) {
    if (xs[i] < 0.0 || (!allow_zero && xs[i] == 0.0))
      throw ConfigError(key + ": expected " + (allow_zero ? "non-negative" : "positive") + " numbers, got '" +
                        v.string(key) + "'");
  }
  return xs;
}

MotorAxes motor_axes(const config::Values& v, const std::string& key) {
  try {
    return parse_motor_axes(v.string(key));
  } catch (const std::invalid_argument& e) {
    throw ConfigError(key + ": " + e.what());
  }
}

}  // namespace

PipelineConfig read_pipeline_config(const config::Values& v) {
  PipelineConfig c;
  // control
  c.motion_scaling = positive(v, "control.motion_scaling");
  c.ik.lambda = positive(v, "control.ik_lambda", true);
  c.ik.kp = positive(v, "control.ik_kp");
  c.ik.weights = positive_list<6>(v, "control.ik_weights", true);
  c.joint_velocity_limit = positive(v, "control.joint_velocity_limit");
  c.ee_speed_limit = positive(v, "control.ee_speed_limit");
  c.workspace.min_B = fixed_list<3>(v, "control.workspace_min");
  c.workspace.max_B = fixed_list<3>(v, "control.workspace_max");
  if ((c.workspace.min_B.array() >= c.workspace.max_B.array()).any())
    throw ConfigError("control.workspace_min: expected each coordinate below control.workspace_max's, got '" +
                      v.string("control.workspace_min") + "' vs '" + v.string("control.workspace_max") + "'");
  // estimation
  const std::string& estimator = v.string("estimation.estimator");
  if (estimator == "static")
    c.estimator = EstimatorKind::Static;
  else if (estimator == "momentum_observer")
    c.estimator = EstimatorKind::MomentumObserver;
  else if (estimator == "momentum_observer2")
    c.estimator = EstimatorKind::MomentumObserver2;
  else
    throw ConfigError("estimation.estimator: expected static, momentum_observer or momentum_observer2, got '" +
                      estimator + "'");
  c.estimation.k_tau = positive_list<6>(v, "estimation.k_tau");
  c.estimation.friction_L = positive_list<6>(v, "estimation.friction_L", true);
  c.estimation.friction_slope = positive(v, "estimation.friction_slope");
  c.estimation.friction_viscous = positive_list<6>(v, "estimation.friction_viscous", true);
  c.estimation.hand_inertia = v.boolean("estimation.hand_inertia");
  const std::string& map = v.string("estimation.arm_wrench_map");
  if (map == "consistent")
    c.estimation.arm_wrench_map = ArmWrenchMap::Consistent;
  else if (map == "paper_literal")
    c.estimation.arm_wrench_map = ArmWrenchMap::PaperLiteral;
  else if (map == "contact_link")
    c.estimation.arm_wrench_map = ArmWrenchMap::ContactLink;
  else if (map == "contact_point")
    c.estimation.arm_wrench_map = ArmWrenchMap::ContactPoint;
  else
    throw ConfigError(
        "estimation.arm_wrench_map: expected consistent, paper_literal, contact_link or contact_point, got '" + map +
        "'");
  const std::string& contact_direction = v.string("estimation.contact_direction");
  if (contact_direction == "best_point")
    c.estimation.contact_direction = ContactDirection::BestPoint;
  else if (contact_direction == "evidence_mean")
    c.estimation.contact_direction = ContactDirection::EvidenceMean;
  else
    throw ConfigError("estimation.contact_direction: expected best_point or evidence_mean, got '" + contact_direction +
                      "'");
  c.locator.evidence_mean = c.estimation.contact_direction == ContactDirection::EvidenceMean;
  c.locator.evidence_temperature = positive(v, "estimation.contact_evidence_temperature");
  c.locator.spacing_m = positive(v, "estimation.contact_point_spacing");
  c.locator.tangential_sigma_N = positive(v, "estimation.contact_tangential_sigma");
  c.locator.force_sigma_N = positive(v, "estimation.contact_force_sigma");
  c.locator.torque_sigma_Nm = positive_list<6>(v, "estimation.contact_torque_noise");
  c.estimation.pinv_damping = positive(v, "estimation.arm_wrench_damping", true);
  c.estimation.isolation_threshold = positive_list<6>(v, "estimation.isolation_threshold");
  c.observer.gain = positive(v, "estimation.observer_gain");
  c.observer.pulse_accel = positive(v, "estimation.observer_pulse_accel", true);
  c.observer2.bandwidth = positive_list<6>(v, "estimation.observer2_bandwidth");
  c.observer2.damping = positive(v, "estimation.observer2_damping");
  c.observer2.pulse_accel = positive(v, "estimation.observer2_pulse_accel", true);
  c.bias_on_start = v.boolean("estimation.bias_on_start");
  c.bias_samples = static_cast<int>(v.integer("estimation.bias_samples"));
  // robot (the hand enters Eq. 7-8; r_H is set from hand_cog by the pipeline, which knows T_S_E)
  c.estimation.hand_mass = positive(v, "robot.hand_mass", true);
  c.hand_cog_E = fixed_list<3>(v, "robot.hand_cog");
  c.estimation.r_H_S = c.hand_cog_E;
  c.estimation.g_B = fixed_list<3>(v, "robot.gravity");
  // haptic map
  c.haptic.threshold_N = positive(v, "haptic_map.threshold", true);
  c.haptic.scale = positive(v, "haptic_map.scale", true);
  c.haptic.forearm_axes = motor_axes(v, "haptic_map.forearm_motors");
  c.haptic.upper_arm_axes = motor_axes(v, "haptic_map.upper_arm_motors");
  const std::string& direction = v.string("haptic_map.direction");
  if (direction == "force")
    c.haptic.direction = HapticDirection::Force;
  else if (direction == "surface_normal")
    c.haptic.direction = HapticDirection::SurfaceNormal;
  else
    throw ConfigError("haptic_map.direction: expected force or surface_normal, got '" + direction + "'");
  const std::string& hold = v.string("haptic_map.hold");
  if (hold == "peak_hold")
    c.hold = HapticHold::PeakHold;
  else if (hold == "latest")
    c.hold = HapticHold::Latest;
  else
    throw ConfigError("haptic_map.hold: expected peak_hold or latest, got '" + hold + "'");
  // safety
  c.safety.protective.ee_force_N = positive(v, "safety.ee_force_limit");
  c.safety.protective.joint_torque_Nm = positive_list<6>(v, "safety.joint_torque_limit");
  c.safety.soft.ee_force_N = positive(v, "safety.soft_ee_force_limit");
  c.safety.soft.joint_torque_Nm = positive_list<6>(v, "safety.soft_joint_torque_limit");
  if (c.safety.soft.ee_force_N > c.safety.protective.ee_force_N)
    throw ConfigError("safety.soft_ee_force_limit: expected at most safety.ee_force_limit (" +
                      v.string("safety.ee_force_limit") + "), got '" + v.string("safety.soft_ee_force_limit") + "'");
  if ((c.safety.soft.joint_torque_Nm.array() > c.safety.protective.joint_torque_Nm.array()).any())
    throw ConfigError("safety.soft_joint_torque_limit: expected each at most safety.joint_torque_limit's (" +
                      v.string("safety.joint_torque_limit") + "), got '" + v.string("safety.soft_joint_torque_limit") +
                      "'");
  return c;
}

model::ModelSpec model_spec_from_config(const config::Values& v, const std::string& urdf_path) {
  model::ModelSpec spec;
  spec.urdf_path = urdf_path;
  spec.base_link = v.string("robot.base_link");
  spec.flange_link = v.string("robot.flange_link");
  spec.sensor_link = v.string("robot.sensor_link");
  spec.tip_link = v.string("robot.tip_link");
  spec.hand_mass_kg = positive(v, "robot.hand_mass", true);
  spec.hand_cog_E = fixed_list<3>(v, "robot.hand_cog");
  spec.gravity_B = fixed_list<3>(v, "robot.gravity");
  return spec;
}

std::unique_ptr<Pipeline> make_pipeline(const config::Values& values, const model::RobotModel& model) {
  try {
    return std::make_unique<Pipeline>(read_pipeline_config(values), model);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
}

config::Values default_stage_values() {
  config::Values v;
  for (const auto& e : stage_schema()) v.set(e.key, e.default_value ? e.default_value : "");
  return v;
}

}  // namespace haptel::stages
