#include "control_script.hpp"

#include <cstdio>

namespace haptel::ur_rtde {

namespace {
// URScript numbers: fixed notation with a decimal point, so every constant is a float literal.
std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.6f", v);
  return b;
}
std::string reg(int base, int offset) { return std::to_string(base + offset); }
}  // namespace

std::string control_script(const ControlScriptConfig& c) {
  const int b = c.register_base;
  const std::string in_seq = "read_input_integer_register(" + reg(b, 0) + ")";
  const std::string in_mode = "read_input_integer_register(" + reg(b, 1) + ")";
  const std::string in_session = "read_input_integer_register(" + reg(b, 2) + ")";
  std::string qd = "[";
  for (int i = 0; i < 6; ++i) qd += std::string(i ? ", " : "") + "read_input_float_register(" + reg(b, i) + ")";
  qd += "]";
  const std::string zero = "[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]";
  const std::string out_state = "write_output_integer_register(" + reg(b, 0) + ", ";
  const std::string out_seq = "write_output_integer_register(" + reg(b, 1) + ", ";
  const std::string out_session = "write_output_integer_register(" + reg(b, 2) + ", ";

  // Indentation: two spaces per block; def and end in column 0 (URScript manual, "Connecting to URControl").
  std::string s;
  auto line = [&s](int depth, const std::string& text) {
    s += std::string(2 * static_cast<std::size_t>(depth), ' ') + text + "\n";
  };
  line(0, std::string("def ") + kControlProgramName + "():");
  line(1, "# haptel ur_rtde backend: joint velocity streaming through RTDE registers " + reg(b, 0) + "..");
  line(1, "session = " + std::to_string(c.session));
  line(1, "accel = " + num(c.accel_rad_s2));
  line(1, "stop_accel = " + num(c.stop_accel_rad_s2));
  line(1, "step = " + num(c.step_s));
  line(1, "command_timeout = " + num(c.command_timeout_s));
  line(1, out_session + "session)");
  line(1, out_seq + "-1)");
  line(1, out_state + std::to_string(kProgramWaiting) + ")");
  line(1, "# at rest until this session's first command");
  line(1, "while " + in_session + " != session or " + in_mode + " == " + std::to_string(kModeIdle) + ":");
  line(2, "speedj(" + zero + ", stop_accel, step)");
  line(1, "end");
  line(1, "rtde_set_watchdog(\"input_int_register_" + reg(b, 0) + "\", " + num(c.rtde_watchdog_hz) + ", \"stop\")");
  line(1, out_state + std::to_string(kProgramRunning) + ")");
  line(1, "last_seq = " + in_seq);
  line(1, "stale = 0.0");
  line(1, "while True:");
  line(2, "seq = " + in_seq);
  line(2, "mode = " + in_mode);
  line(2, "if seq != last_seq:");
  line(3, "last_seq = seq");
  line(3, "stale = 0.0");
  line(2, "else:");
  line(3, "stale = stale + step");
  line(2, "end");
  line(2, "if mode == " + std::to_string(kModeStop) + " or " + in_session + " != session:");
  line(3, out_state + std::to_string(kProgramStopped) + ")");
  line(3, "stopj(stop_accel)");
  line(3, "halt");
  line(2, "elif stale > command_timeout:");
  line(3, out_state + std::to_string(kProgramCommandTimeout) + ")");
  line(3, "textmsg(\"haptel: no command from the host, stopping\")");
  line(3, "stopj(stop_accel)");
  line(3, "halt");
  line(2, "elif mode == " + std::to_string(kModeVelocity) + ":");
  line(3, "speedj(" + qd + ", accel, step)");
  line(2, "else:");
  line(3, "speedj(" + zero + ", accel, step)");
  line(2, "end");
  line(2, out_seq + "last_seq)");
  line(1, "end");
  line(0, "end");
  return s;
}

std::string stop_script(double stop_accel_rad_s2) {
  return "def haptel_stop():\n  stopj(" + num(stop_accel_rad_s2) + ")\nend\n";
}

}  // namespace haptel::ur_rtde
