// The UR controller's mode codes (URCL include/ur_client_library/ur/datatypes.h, ur_rtde's
// rtde_control_interface.h; protocols.md §1.2) and how they map onto haptel's robot_mode / safety_mode.
#pragma once

#include <cstdint>

namespace haptel::ur_rtde {

namespace ur {
constexpr int32_t kRobotModeRunning = 7;  // robot_mode: powered, brakes released
constexpr int32_t kSafetyNormal = 1;      // safety_mode
constexpr int32_t kSafetyReduced = 2;     // a normal operating mode with the reduced limit set
constexpr int32_t kSafetyProtectiveStop = 3;
constexpr uint32_t kRuntimePlaying = 2;  // runtime_state: a program is running
}  // namespace ur

const char* robot_mode_name(int32_t ur_robot_mode);
const char* safety_mode_name(int32_t ur_safety_mode);
const char* runtime_state_name(uint32_t ur_runtime_state);

// haptel_safety_mode for a UR safety_mode: normal and reduced are NORMAL (reduced mode only lowers the
// limits); protective and the safeguard-style stops are PROTECTIVE_STOP; emergency stops EMERGENCY_STOP;
// everything else (recovery, violation, fault, unknown codes) FAULT.
int32_t haptel_safety_mode(int32_t ur_safety_mode);

}  // namespace haptel::ur_rtde
