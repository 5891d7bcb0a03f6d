// Safety monitor: mirrors the UR controller's protective stop (paper Sec. IV-D: end-effector force
// > 150 N, external torque > 42 N·m on joints 1-3 or > 10 N·m on joints 4-6) with configurable soft
// limits below those, so haptel stops the robot before the controller would (a protective stop ends the
// trial as a failure). Also stops on any non-finite state, estimate or command, and when the backend
// itself reports a protective or emergency stop. The first failing check sets the code and a one-line
// detail for the summary.
//
// What it compares:
//  - end-effector force: |f_w + f_k|, the hand and arm contact forces mapped to E — what the UR's own
//    TCP force estimate (total external joint torque mapped to the TCP) would see;
//  - external joint torque: |τ_e,i + τ_k,i| per joint, the total the UR's joint torque check sees.
#pragma once

#include <cstddef>

#include "haptel/backend_abi.h"
#include "stages/stage_types.hpp"

namespace haptel::stages {

// Safety codes, logged in the `safety` column and reported in summary.json.
enum SafetyCode : int {
  kSafetyNormal = 0,
  kSafetyEeForce = 1,      // end-effector force above the limit
  kSafetyJointTorque = 2,  // estimated external joint torque above the limit
  kSafetyNonFinite = 3,    // a NaN/inf in the state or command
  kSafetyBackendStop = 4,  // the robot itself reports a protective/emergency stop
  kSafetyWorkspace = 5,    // desired pose outside the workspace box (command clipped, not a stop)
};

struct SafetyLimits {
  double ee_force_N = 150.0;
  Vector6 joint_torque_Nm = (Vector6() << 42.0, 42.0, 42.0, 10.0, 10.0, 10.0).finished();
};

struct SafetyConfig {
  SafetyLimits protective;  // the UR's limits (documentation; never above them)
  SafetyLimits soft = {120.0, (Vector6() << 34.0, 34.0, 34.0, 8.0, 8.0, 8.0).finished()};  // haptel stops here
};

struct SafetyInput {
  bool state_finite = true;                            // q, q̇, currents, wrench
  bool estimate_finite = true;                         // w_w, τ_e, τ_k, w_k
  bool command_finite = true;                          // q̇ command, g_r
  int32_t backend_safety_mode = HAPTEL_SAFETY_NORMAL;  // haptel_safety_mode from the robot state
  Vector3d f_ee_E = Vector3d::Zero();                  // N, f_w + f_k in E
  Vector6 tau_ext = Vector6::Zero();                   // N·m, τ_e + τ_k
};

struct SafetyVerdict {
  int code = 0;  // stages::SafetyCode (0 normal)
  bool stop = false;
  char detail[96] = {};
};

SafetyVerdict check_safety(const SafetyInput& in, const SafetyConfig& config);

}  // namespace haptel::stages
