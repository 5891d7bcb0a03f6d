// A small URScript interpreter: the subset a driver's control program needs, run as the controller runs a
// program, one controller step at a time. Statements: assignment (also `global`/`local`), a call,
// `while`/`if`/`elif`/`else` blocks closed by `end`, `halt`. Expressions: numbers, True/False, strings,
// lists, names, calls, unary - and not, * / %, + -, comparisons, and/or. Built-ins run: the RTDE
// registers (read_input_integer/float_register, write_output_integer/float_register), speedj, stopj,
// sync, sleep, textmsg, rtde_set_watchdog, get_steptime, abs, norm. speedj(qd, a, t) returns after t,
// sync() after one step, stopj(a) once the arm is at rest. Anything else the program reaches is a runtime
// error, as the controller would raise one, naming what the emulator does not simulate.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace haptel::ur_rtde::emulator {

// A line of URScript without its '#' comment (a '#' inside a string literal is no comment).
std::string strip_comment(const std::string& line);

// The text a controller's runtime message carries for a line it cannot parse (1-based line, as written).
inline std::string syntax_error_text(int64_t line, const std::string& raw) {
  return "syntax_error_on_line:" + std::to_string(line) + ":" + raw + ":";
}

// What a program acts on: the controller around it.
class UrScriptHost {
 public:
  virtual ~UrScriptHost() = default;
  virtual int32_t read_input_int(int n) = 0;
  virtual double read_input_float(int n) = 0;
  virtual void write_output_int(int n, int32_t v) = 0;
  virtual void write_output_float(int n, double v) = 0;
  virtual void speedj(const std::array<double, 6>& qd, double accel) = 0;
  virtual void stopj(double accel) = 0;
  virtual bool at_rest() const = 0;
  virtual void rtde_set_watchdog(const std::string& variable, double min_hz, const std::string& action) = 0;
  virtual void textmsg(const std::string& text) = 0;
};

// A program the interpreter refuses or fails on: where, and the text the controller's message carries.
struct UrScriptError {
  int32_t line = 0, column = 0;
  std::string text;
};

class UrScriptProgram {
 public:
  // nullptr and *error filled when the program does not parse.
  static std::unique_ptr<UrScriptProgram> parse(const std::string& text, UrScriptError* error);
  ~UrScriptProgram();

  enum class Status { kRunning, kEnded, kFailed };
  // Runs the program on for one controller step of dt seconds: until it waits (speedj's t, sync, sleep,
  // stopj until at rest) or ends. kFailed: error() says why.
  Status step(UrScriptHost& host, double dt);
  const UrScriptError& error() const;

  struct Impl;

 private:
  explicit UrScriptProgram(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace haptel::ur_rtde::emulator
