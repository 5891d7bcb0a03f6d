#include "backend_config.hpp"

#include <cmath>

#include "haptel/sdk/plugin.hpp"

namespace haptel::bullet {

namespace {

using sdk::ConfigError;

constexpr haptel_param_spec kParams[] = {
    // World and time.
    {"scene", HAPTEL_PARAM_STRING, "", "", "scene YAML file; overrides the trial's `scene:` (\"\" = use it)"},
    {"urdf", HAPTEL_PARAM_STRING, "", "", "robot URDF; overrides the trial's robot.urdf (\"\" = use it)"},
    {"period_s", HAPTEL_PARAM_NUMBER, "s", "0.008", "control period: 0.008 (UR5 CB3, 125 Hz) or 0.002 (e-Series)"},
    {"physics_hz", HAPTEL_PARAM_NUMBER, "Hz", "1000", "physics rate; period_s must be a whole number of physics steps"},
    {"solver_iterations", HAPTEL_PARAM_INT, "", "8", "Bullet sequential-impulse iterations per physics step"},
    {"q0", HAPTEL_PARAM_NUMBER_LIST, "rad", "",
     "start joint positions (\"\" = the scene's robot.q0, else palm down 0.42 m above the table)"},
    // Servo.
    {"servo_position_gain", HAPTEL_PARAM_NUMBER, "1/s", "20", "position-error feedback of the velocity servo"},
    {"max_joint_accel", HAPTEL_PARAM_NUMBER, "rad/s^2", "15", "the servo's velocity set-point ramp"},
    {"brake_decel", HAPTEL_PARAM_NUMBER, "rad/s^2", "40", "deceleration of a stop or protective stop"},
    {"effort_limits", HAPTEL_PARAM_NUMBER_LIST, "N·m", "", "servo torque limits (\"\" = the URDF's effort limits)"},
    // Motor model, nominal and true.
    {"k_tau_nominal", HAPTEL_PARAM_NUMBER_LIST, "N·m/A", "13.2,13.2,13.2,9.3,9.3,9.3",
     "estimator's torque constants (joint torque per motor current)"},
    {"k_tau_true", HAPTEL_PARAM_NUMBER_LIST, "N·m/A", "", "simulated torque constants (\"\" = nominal with mismatch)"},
    {"friction_L_nominal", HAPTEL_PARAM_NUMBER_LIST, "N·m", "7.8,11.0,8.0,2.0,2.0,2.0",
     "estimator's friction amplitudes L (paper Eq. 12)"},
    {"friction_L_true", HAPTEL_PARAM_NUMBER_LIST, "N·m", "",
     "simulated friction amplitudes (\"\" = nominal with mismatch)"},
    {"friction_viscous_true", HAPTEL_PARAM_NUMBER_LIST, "N·m·s/rad", "0.8,0.8,0.6,0.15,0.15,0.15",
     "simulated viscous friction (absent from Eq. 12)"},
    {"mismatch", HAPTEL_PARAM_NUMBER, "", "0.03",
     "relative error of derived true values (K_tau, L, hand mass), signs +,-,+,-,+,-"},
    // Noise and sensor.
    {"q_noise", HAPTEL_PARAM_NUMBER, "rad", "2e-5", "standard deviation of the reported joint positions"},
    {"qd_noise", HAPTEL_PARAM_NUMBER, "rad/s", "0.002", "standard deviation of the reported joint velocities"},
    {"current_noise", HAPTEL_PARAM_NUMBER, "A", "0.02", "standard deviation of the reported motor currents"},
    {"sensor_bias", HAPTEL_PARAM_NUMBER_LIST, "N,N·m", "0.4,-0.3,0.6,0.02,-0.015,0.01",
     "constant offset of the wrist sensor, in S"},
    {"sensor_noise_force", HAPTEL_PARAM_NUMBER, "N", "0.05", "standard deviation of each force channel"},
    {"sensor_noise_torque", HAPTEL_PARAM_NUMBER, "N·m", "0.002", "standard deviation of each torque channel"},
    {"sensor_rate_hz", HAPTEL_PARAM_NUMBER, "Hz", "1000", "wrist sensor sample rate (at most physics_hz)"},
    // Hand.
    {"hand_mass_true", HAPTEL_PARAM_NUMBER, "kg", "-1",
     "simulated hand mass (< 0: the URDF hand's mass with mismatch)"},
    {"hand_cog_true", HAPTEL_PARAM_NUMBER_LIST, "m", "", "simulated hand CoG in E (\"\" = the URDF's + (2, -2, 4) mm)"},
    {"hand_close_time_s", HAPTEL_PARAM_NUMBER, "s", "0.8", "time the synergy motor takes from open to closed"},
    {"wrist_stiffness", HAPTEL_PARAM_NUMBER, "N·m/rad", "20", "passive wrist compliance about each axis (0 = rigid)"},
    {"wrist_damping", HAPTEL_PARAM_NUMBER, "N·m·s/rad", "0.2", "passive wrist damping"},
    {"finger_stiffness", HAPTEL_PARAM_NUMBER, "N·m/rad", "0.6",
     "finger synergy spring at the proximal joints (distal: half)"},
    {"finger_damping", HAPTEL_PARAM_NUMBER, "N·m·s/rad", "0.004", "finger joint damping"},
    {"finger_max_torque", HAPTEL_PARAM_NUMBER, "N·m", "0.6", "synergy tendon torque limit per finger joint"},
    // Protective stop (paper Sec. IV-D).
    {"protective_stop", HAPTEL_PARAM_BOOL, "", "true", "brake to a stop when a true contact exceeds the limits"},
    {"ee_force_limit", HAPTEL_PARAM_NUMBER, "N", "150", "true end-effector contact force limit"},
    {"torque_limits", HAPTEL_PARAM_NUMBER_LIST, "N·m", "42,42,42,10,10,10", "true external joint torque limits"},
    {"pstop_filter_s", HAPTEL_PARAM_NUMBER, "s", "0.004",
     "time constant of the filter on the true forces the limits see"},
    // Wrist camera.
    {"camera", HAPTEL_PARAM_BOOL, "", "false", "render the wrist camera (on/off)"},
    {"camera_link", HAPTEL_PARAM_STRING, "", "tool0", "robot link the camera is fixed to"},
    {"camera_xyz", HAPTEL_PARAM_NUMBER_LIST, "m", "-0.07,-0.09,0.03",
     "camera position in the link frame (default: behind the back of the hand, beside the flange)"},
    {"camera_rpy", HAPTEL_PARAM_NUMBER_LIST, "rad", "-0.635,-0.185,-1.5708",
     "camera orientation in the link frame, URDF rpy (optical axis = camera z, image y down; default: along the "
     "fingers, 37 deg towards the palm side)"},
    {"camera_fov_deg", HAPTEL_PARAM_NUMBER, "deg", "70", "vertical field of view"},
    {"camera_width", HAPTEL_PARAM_INT, "px", "320", "image width"},
    {"camera_height", HAPTEL_PARAM_INT, "px", "240", "image height"},
    {"camera_rate_hz", HAPTEL_PARAM_NUMBER, "Hz", "10", "frames per simulated second"},
    {"camera_video", HAPTEL_PARAM_STRING, "", "camera.avi",
     "video file in the trial's output folder (.avi: MJPG, .mp4: mp4v)"},
};

JointArray joint_list(const sdk::Params& p, const char* key) {
  const auto v = p.numbers(key);
  if (v.size() != 6)
    throw ConfigError(std::string(key) + ": expected 6 values (one per joint), got " + std::to_string(v.size()));
  JointArray out{};
  for (std::size_t i = 0; i < 6; ++i) out[i] = v[i];
  return out;
}

// A list that may be empty ("" = derived); otherwise exactly n values.
std::vector<double> optional_list(const sdk::Params& p, const char* key, std::size_t n) {
  if (p.string(key).empty()) return {};
  auto v = p.numbers(key);
  if (v.size() != n)
    throw ConfigError(std::string(key) + ": expected " + std::to_string(n) + " values, got " +
                      std::to_string(v.size()));
  return v;
}

void require(bool ok, const std::string& message) {
  if (!ok) throw ConfigError(message);
}

}  // namespace

std::span<const haptel_param_spec> backend_params() { return kParams; }

JointArray apply_mismatch(const JointArray& nominal, double mismatch) {
  JointArray out{};
  for (std::size_t i = 0; i < 6; ++i) out[i] = nominal[i] * (1.0 + (i % 2 == 0 ? 1.0 : -1.0) * mismatch);
  return out;
}

BackendConfig parse_backend_config(const sdk::Params& p) {
  BackendConfig c;
  c.scene_param = p.string("scene");
  c.urdf_param = p.string("urdf");
  c.period_s = p.number("period_s");
  c.physics_hz = p.number("physics_hz");
  require(c.physics_hz >= 100.0 && c.physics_hz <= 20000.0, "physics_hz: expected 100 to 20000 Hz");
  const double dt_ns = 1e9 / c.physics_hz;
  require(std::abs(dt_ns - std::round(dt_ns)) < 1e-6,
          "physics_hz: 1e9 / physics_hz must be a whole number of ns (e.g. 500, 1000, 2000)");
  require(c.period_s > 0.0, "period_s: must be positive");
  const double steps = c.period_s * c.physics_hz;
  require(std::abs(steps - std::round(steps)) < 1e-6 && std::round(steps) >= 1.0,
          "period_s: must be a whole number (>= 1) of physics steps of 1/physics_hz, got " + std::to_string(steps));
  c.solver_iterations = static_cast<int>(p.integer("solver_iterations"));
  require(c.solver_iterations >= 1 && c.solver_iterations <= 200, "solver_iterations: expected 1 to 200");
  c.q0 = optional_list(p, "q0", 6);

  c.servo_position_gain = p.number("servo_position_gain");
  require(c.servo_position_gain >= 0.0 && c.servo_position_gain * (1.0 / c.physics_hz) < 1.0,
          "servo_position_gain: expected 0 <= gain < physics_hz");
  c.max_joint_accel = p.number("max_joint_accel");
  require(c.max_joint_accel > 0.0, "max_joint_accel: must be positive");
  c.brake_decel = p.number("brake_decel");
  require(c.brake_decel > 0.0, "brake_decel: must be positive");
  c.effort_limits = optional_list(p, "effort_limits", 6);
  for (double e : c.effort_limits) require(e > 0.0, "effort_limits: every limit must be positive");

  c.mismatch = p.number("mismatch");
  require(std::abs(c.mismatch) < 0.5, "mismatch: expected a relative error below 0.5");
  c.k_tau_nominal = joint_list(p, "k_tau_nominal");
  c.friction_L_nominal = joint_list(p, "friction_L_nominal");
  c.k_tau_true =
      p.string("k_tau_true").empty() ? apply_mismatch(c.k_tau_nominal, c.mismatch) : joint_list(p, "k_tau_true");
  c.friction_L_true = p.string("friction_L_true").empty() ? apply_mismatch(c.friction_L_nominal, c.mismatch)
                                                          : joint_list(p, "friction_L_true");
  c.friction_viscous_true = joint_list(p, "friction_viscous_true");
  for (std::size_t i = 0; i < 6; ++i) {
    require(c.k_tau_true[i] > 0.0 && c.k_tau_nominal[i] > 0.0, "k_tau: torque constants must be positive");
    require(c.friction_L_true[i] >= 0.0 && c.friction_viscous_true[i] >= 0.0,
            "friction: amplitudes must not be negative");
  }

  c.q_noise = p.number("q_noise");
  c.qd_noise = p.number("qd_noise");
  c.current_noise = p.number("current_noise");
  require(c.q_noise >= 0 && c.qd_noise >= 0 && c.current_noise >= 0, "noise: standard deviations must not be negative");
  const auto bias = p.numbers("sensor_bias");
  require(bias.size() == 6, "sensor_bias: expected 6 values fx,fy,fz,tx,ty,tz");
  for (std::size_t i = 0; i < 6; ++i) c.sensor_bias[i] = bias[i];
  c.sensor_noise_force = p.number("sensor_noise_force");
  c.sensor_noise_torque = p.number("sensor_noise_torque");
  require(c.sensor_noise_force >= 0 && c.sensor_noise_torque >= 0,
          "sensor_noise: standard deviations must not be negative");
  c.sensor_rate_hz = p.number("sensor_rate_hz");
  require(c.sensor_rate_hz > 0.0 && c.sensor_rate_hz <= c.physics_hz,
          "sensor_rate_hz: expected 0 < rate <= physics_hz");

  c.hand_mass_true = p.number("hand_mass_true");
  c.hand_cog_true = optional_list(p, "hand_cog_true", 3);
  c.hand_close_time_s = p.number("hand_close_time_s");
  require(c.hand_close_time_s > 0.0, "hand_close_time_s: must be positive");
  c.wrist_stiffness = p.number("wrist_stiffness");
  c.wrist_damping = p.number("wrist_damping");
  c.finger_stiffness = p.number("finger_stiffness");
  c.finger_damping = p.number("finger_damping");
  c.finger_max_torque = p.number("finger_max_torque");
  require(c.wrist_stiffness >= 0 && c.wrist_damping >= 0, "wrist_stiffness/wrist_damping: must not be negative");
  require(c.finger_stiffness > 0 && c.finger_damping >= 0 && c.finger_max_torque > 0,
          "finger_*: stiffness and torque limit must be positive");

  c.protective_stop = p.boolean("protective_stop");
  c.ee_force_limit = p.number("ee_force_limit");
  c.torque_limits = joint_list(p, "torque_limits");
  c.pstop_filter_s = p.number("pstop_filter_s");
  require(c.ee_force_limit > 0, "ee_force_limit: must be positive");
  require(c.pstop_filter_s >= 0, "pstop_filter_s: must not be negative");

  c.camera = p.boolean("camera");
  c.camera_link = p.string("camera_link");
  const auto cxyz = p.numbers("camera_xyz");
  const auto crpy = p.numbers("camera_rpy");
  require(cxyz.size() == 3, "camera_xyz: expected 3 values");
  require(crpy.size() == 3, "camera_rpy: expected 3 values");
  c.camera_xyz = {cxyz[0], cxyz[1], cxyz[2]};
  c.camera_rpy = {crpy[0], crpy[1], crpy[2]};
  c.camera_fov_deg = p.number("camera_fov_deg");
  require(c.camera_fov_deg > 5 && c.camera_fov_deg < 170, "camera_fov_deg: expected 5 to 170 degrees");
  c.camera_width = static_cast<int>(p.integer("camera_width"));
  c.camera_height = static_cast<int>(p.integer("camera_height"));
  require(c.camera_width >= 16 && c.camera_width <= 4096 && c.camera_height >= 16 && c.camera_height <= 4096,
          "camera_width/camera_height: expected 16 to 4096 px");
  c.camera_rate_hz = p.number("camera_rate_hz");
  require(c.camera_rate_hz > 0 && c.camera_rate_hz <= 1000, "camera_rate_hz: expected 0 to 1000 Hz");
  c.camera_video = p.string("camera_video");
  return c;
}

}  // namespace haptel::bullet
