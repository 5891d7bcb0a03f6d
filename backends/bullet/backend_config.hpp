// The bullet backend's parameters: the schema the runtime validates a config block against (and that
// `haptel plugins --describe bullet` prints), and their parsed, checked form.
//
// "True" parameters: the simulated robot deliberately differs from the estimator's nominal model. Each
// *_true parameter left empty is derived from its nominal value as nominal · (1 + s_i · mismatch), with
// the fixed sign pattern s = (+, −, +, −, +, −) over the joints (so the error is not a uniform scale).
#pragma once

#include <Eigen/Core>
#include <array>
#include <span>
#include <string>

#include "haptel/abi.h"

namespace haptel::sdk {
class Params;
}

namespace haptel::bullet {

using JointArray = std::array<double, 6>;

struct BackendConfig {
  std::string scene_param;  // "scene" parameter as given ("" = use the trial's scene)
  std::string urdf_param;   // "urdf" parameter as given ("" = use the trial's robot.urdf)
  double period_s = 0.008;
  double physics_hz = 1000.0;
  int solver_iterations = 8;
  std::vector<double> q0;  // empty: the scene's robot.q0, else the built-in start pose

  // Servo.
  double servo_position_gain = 20.0;  // 1/s
  double max_joint_accel = 15.0;      // rad/s²
  double brake_decel = 40.0;          // rad/s², protective stop / stop()
  std::vector<double> effort_limits;  // N·m; empty = the URDF's

  // Motor and friction, nominal and true.
  JointArray k_tau_nominal{}, k_tau_true{};            // N·m/A
  JointArray friction_L_nominal{}, friction_L_true{};  // N·m (paper Eq. 12)
  JointArray friction_viscous_true{};                  // N·m·s/rad
  double mismatch = 0.03;

  // Measurement noise (standard deviations) and sensor.
  double q_noise = 0.0, qd_noise = 0.0, current_noise = 0.0;
  std::array<double, 6> sensor_bias{};
  double sensor_noise_force = 0.0, sensor_noise_torque = 0.0;
  double sensor_rate_hz = 1000.0;

  // Hand: true mass and centre of gravity (negative mass / empty cog: from the URDF + mismatch).
  double hand_mass_true = -1.0;
  std::vector<double> hand_cog_true;
  double hand_close_time_s = 0.8;
  double wrist_stiffness = 20.0, wrist_damping = 0.2;
  double finger_stiffness = 0.6, finger_damping = 0.004, finger_max_torque = 0.6;

  // Protective stop.
  bool protective_stop = true;
  double ee_force_limit = 150.0;
  JointArray torque_limits{42, 42, 42, 10, 10, 10};
  double pstop_filter_s = 0.004;

  // Wrist camera.
  bool camera = false;
  std::string camera_link = "tool0";
  Eigen::Vector3d camera_xyz{-0.07, -0.09, 0.03};
  Eigen::Vector3d camera_rpy{-0.635, -0.185, -1.5708};
  double camera_fov_deg = 70.0;
  int camera_width = 320, camera_height = 240;
  double camera_rate_hz = 10.0;
  std::string camera_video = "camera.avi";
};

std::span<const haptel_param_spec> backend_params();

// Reads and checks every parameter; throws sdk::ConfigError naming the key and what was expected.
BackendConfig parse_backend_config(const sdk::Params& p);

// nominal · (1 + s_i · mismatch) with s = (+, −, +, −, +, −).
JointArray apply_mismatch(const JointArray& nominal, double mismatch);

}  // namespace haptel::bullet
