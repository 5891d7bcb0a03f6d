// The URScript program the backend runs on the controller to turn RTDE input registers into speedj
// (protocols.md §1.3, approach C: registers + an uploaded script, as ur_rtde does), and the one-line stop
// program of the safety path. See notes/ur-rtde-backend.md for why this and not External Control.
//
// Register contract (all offsets from `register_base`, 24 on PolyScope >= 3.9 / 5.3, else 0):
//   input_int_register    +0 command sequence (+1 per write_command; the watchdog's heartbeat)
//                         +1 command mode (ScriptMode)
//                         +2 session id: the program obeys only commands carrying its own session, so
//                            register values left over from an earlier run are never taken as commands
//   input_double_register +0..+5 joint velocities qd, rad/s
//   output_int_register   +0 program state (ProgramState)   +1 last applied sequence   +2 session id
#pragma once

#include <cstdint>
#include <string>

namespace haptel::ur_rtde {

// The name of the control program (its `def`): the controller's messages about it carry this name.
inline constexpr const char* kControlProgramName = "haptel_speedj";

enum ScriptMode : int32_t {
  kModeIdle = 0,      // written by activate(): no command yet, the program waits at rest
  kModeHold = 1,      // zero joint velocity
  kModeVelocity = 2,  // speedj(qd)
  kModeStop = 3,      // stopj, then the program ends
};

enum ProgramState : int32_t {
  kProgramWaiting = 1,         // started, at rest, waiting for this session's first command
  kProgramRunning = 2,         // following commands; both watchdogs armed
  kProgramStopped = 3,         // ended on a stop command
  kProgramCommandTimeout = 4,  // ended by its own watchdog: the sequence did not change for too long
};

struct ControlScriptConfig {
  int register_base = 24;
  int32_t session = 1;
  double accel_rad_s2 = 10.0;       // speedj acceleration (of the leading axis)
  double stop_accel_rad_s2 = 10.0;  // stopj deceleration
  double step_s = 0.008;            // speedj's t: one RTDE period, so the loop runs once per packet
  double command_timeout_s = 0.05;  // the program stops itself when the sequence is this old
  double rtde_watchdog_hz = 10.0;   // rtde_set_watchdog on the sequence register: the controller's own
                                    // backstop, stops the program if input packages stop arriving
};

std::string control_script(const ControlScriptConfig& c);
// A program that brings the arm to rest: sent on the script port, it replaces whatever program runs.
std::string stop_script(double stop_accel_rad_s2);

}  // namespace haptel::ur_rtde
