// The paper's control and estimation chain for one control cycle, as the runtime's loop calls it.
// It runs unchanged on the real and the simulated backend: it sees only the robot state, the operator's
// hand sample and the model, and returns plain values; the caller logs them. Ground truth never enters.
//
// Per cycle: estimation (Eq. 3, 7-8, 10-13 or the momentum observer) -> haptic map (Eq. 14) ->
// clutch (Eq. 4) -> pose map (Eq. 5) -> DLS IK step (Eq. 2) -> limits -> grasp map (Eq. 1, 6) -> safety.
// cycle() never allocates.
#pragma once

#include <array>
#include <limits>
#include <memory>

#include "haptel/backend_abi.h"
#include "haptel/input_abi.h"
#include "model/robot_model.hpp"
#include "stages/estimator_static.hpp"
#include "stages/pipeline_config.hpp"
#include "stages/safety_monitor.hpp"

namespace haptel::stages {

struct HapticChannels {
  // Motor values of Eq. 14, integers 0..255 (the armband's byte), and whether the channel is active.
  std::array<double, 4> forearm{};    // from w_w (hand/wrist)
  std::array<double, 4> upper_arm{};  // from w_k (arm)
  bool forearm_active = false;
  bool upper_arm_active = false;
};

struct CycleResult {
  haptel_robot_command command{};
  HapticChannels haptics;
  // The contact estimates; all NaN when the state could not be read (state_finite false).
  ContactEstimate estimate;
  Vector6 residual = Vector6::Constant(std::numeric_limits<double>::quiet_NaN());  // observer's r, N·m
  Isometry3d T_B_D = Isometry3d::Identity();  // desired end-effector pose (the measured one when holding)
  Isometry3d T_B_E = Isometry3d::Identity();  // measured end-effector pose
  Vector6 qd_command = Vector6::Zero();       // rad/s, the joint velocities commanded (zero unless moving)
  bool clutch_engaged = false;
  bool state_finite = true;  // false: nothing was estimated, the robot is stopped
  int safety_code = kSafetyNormal;
  bool stop = false;            // the safety monitor demands a stop: the runtime stops the robot and ends
  char safety_detail[96] = {};  // why, for the summary
};

// The wrist sensor's bias the estimator subtracts (Eq. 8), in S, and how many readings it is the mean of.
struct WristBias {
  Vector6 w_S = Vector6::Zero();
  int samples = 0;
};

class Pipeline {
 public:
  // Throws std::invalid_argument when `model` was built with another hand or gravity than `config`, or
  // lacks what the configured estimator needs.
  Pipeline(const PipelineConfig& config, const model::RobotModel& model);
  ~Pipeline();
  // Called once with the first state after activation (sensor bias, observer initial momentum).
  void start(const haptel_robot_state& s);
  // One control cycle of period dt_s.
  CycleResult cycle(const haptel_robot_state& s, const haptel_hand_sample& hand, double dt_s);
  // Takes the wrist sensor's bias again from the next cycle (the hand must be unloaded then).
  void request_bias();
  WristBias wrist_bias() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace haptel::stages
