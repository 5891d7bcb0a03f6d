// A UR controller: the RTDE server speaking the real wire protocol (version negotiation v1/v2, controller
// version, output/input recipes in any field order with NOT_FOUND and IN_USE, START/PAUSE/restart on one
// connection, data packages at the controller's rate, text messages), the primary (30001) and secondary
// (30002) interfaces that accept URScript programs, check them as the controller's compiler would (framing,
// blocks, known URScript functions) and run them with a small URScript interpreter (urscript.hpp: the
// registers, speedj, stopj, sync, rtde_set_watchdog, textmsg, halt, loops and conditions; anything else is
// a runtime error). What the controller says about a program goes out on the primary interface as robot
// messages (primary_messages.hpp): a runtime exception for a program it rejects or that fails, key
// messages when one starts and stops, its textmsg output.
// The dashboard server (29999) answers the commands a driver uses.
// Joints follow speedj like the controller does: accelerate at `a` (leading axis) to the target speed;
// a Plant, when given, is the arm that then moves (`haptel emulate`: the Bullet simulation).
// Ports are ephemeral on 127.0.0.1 unless the options name them.
//
// Written independently of the backend's codec (own byte helpers), so a framing bug cannot hide in
// code both sides share.
#pragma once

#include <array>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace haptel::ur_rtde::emulator {

// The arm behind the controller: given the joint velocities the controller commands this tick, it moves
// one controller step and reports what the robot measures.
struct PlantSample {
  std::array<double, 6> q{}, qd{}, current_A{};
  bool protective_stop = false;
};
using Plant = std::function<void(const std::array<double, 6>& qd_command, PlantSample& out)>;

struct RtdeEmulatorOptions {
  std::string bind_host = "127.0.0.1";
  uint16_t rtde_port = 0, primary_port = 0, secondary_port = 0, dashboard_port = 0;  // 0: ephemeral
  Plant plant;                                                                       // empty: speedj integrated
  uint32_t major = 3, minor = 15, bugfix = 7, build = 106331;  // a CB3 UR5 (125 Hz, registers 0..47)
  bool accept_v2 = true;                                       // false: refuses version 2, accepts 1
  uint8_t output_recipe_id = 1;
  uint8_t first_input_recipe_id = 3;               // not 1, so a client that assumes ids is caught
  std::vector<std::string> in_use;                 // input names another client owns: answered IN_USE
  std::map<std::string, std::string> answer_type;  // field -> the type answered for it instead of its own
  std::array<double, 6> q0{0.1, -1.5, 1.4, -1.2, -1.57, 0.3};
  std::array<double, 6> current_A{0.25, -1.5, 0.75, 0.125, -0.0625, 0.03125};
  double boot_time_s = 4321.0;  // the first package's timestamp
  int32_t robot_mode = 7;       // running
  int32_t safety_mode = 1;      // normal
  bool remote_control = true;   // e-Series: the pendant's Remote Control mode (the dashboard server says)
  // URScript functions this controller's software does not have (an older PolyScope): a program calling
  // one is refused with the compiler's compile_error_name_not_found.
  std::vector<std::string> missing_functions;
};

struct ReceivedProgram {
  std::string text;
  std::string lint_error;     // "" when the program passed the URScript checks
  std::string kind;           // "haptel", "stop" or "other"
  std::string name;           // after "def"
  std::string runtime_error;  // the runtime exception sent for it, "" if none
};

struct RtdeSnapshot {
  std::vector<std::string> requests;            // every non-data package the client sent, e.g. "V2", "v", "O", "I", "S"
  std::vector<std::vector<uint8_t>> raw_setup;  // the bytes of each of those packages, header included
  int protocol = 0;
  double requested_frequency = -1;  // -1: v1 (none sent)
  std::vector<std::string> output_names, input_names;
  uint64_t data_packages_sent = 0, input_packages = 0;
  std::vector<std::string> protocol_errors;  // anything the client did against the protocol
  std::vector<ReceivedProgram> programs;
  std::vector<std::string> dashboard_commands;  // each line a dashboard client sent
  bool client_connected = false, streaming = false;

  double time_s = 0;  // controller clock
  std::array<double, 6> q{}, qd{}, target_qd{};
  int32_t robot_mode = 0, safety_mode = 0;
  uint32_t runtime_state = 0;
  std::array<int32_t, 48> in_int{};
  std::array<double, 48> in_double{};
  std::array<int32_t, 48> out_int{};
  bool program_running = false;
  std::string program_kind;  // of the last program started
  std::string
      program_end;  // why the last one ended: "stop command", "command timeout", "rtde watchdog", "replaced", "done"
  std::vector<std::string> program_ends;  // every ended program, "<kind>: <why>", in order
};

class RtdeEmulator {
 public:
  explicit RtdeEmulator(RtdeEmulatorOptions o = {});
  ~RtdeEmulator();
  RtdeEmulator(const RtdeEmulator&) = delete;
  RtdeEmulator& operator=(const RtdeEmulator&) = delete;

  uint16_t rtde_port() const { return rtde_port_; }
  uint16_t script_port() const { return script_port_; }  // the secondary interface
  uint16_t primary_port() const { return primary_port_; }
  uint16_t dashboard_port() const { return dashboard_port_; }
  double step_s() const { return step_s_; }
  // A controller's step: 8 ms on a CB3 (major version 3), 2 ms on an e-Series (5).
  static double step_s_for(int major) { return major >= 5 ? 0.002 : 0.008; }

  RtdeSnapshot snapshot() const;
  // Waits until pred(snapshot) holds (checked after every controller tick); false after timeout_s.
  bool wait_for(const std::function<bool(const RtdeSnapshot&)>& pred, double timeout_s) const;

  // Publishes exactly these joint values and stops integrating (for exact decoding tests).
  void freeze_joints(const std::array<double, 6>& q, const std::array<double, 6>& qd,
                     const std::array<double, 6>& current_A);
  void inject_protective_stop();
  void set_robot_mode(int32_t mode);
  void drop_connection();          // closes the RTDE socket as a controller that went away would
  void pause_stream(bool paused);  // keeps the connection but sends no data packages
  void send_text(uint8_t level, const std::string& message, const std::string& source);

 private:
  struct Impl;
  void run();

  uint16_t rtde_port_ = 0, script_port_ = 0, primary_port_ = 0, dashboard_port_ = 0;
  double step_s_ = 0.008;
  Impl* impl_;
  mutable std::mutex mutex_;
  mutable std::condition_variable ticked_;
  std::thread thread_;
};

}  // namespace haptel::ur_rtde::emulator
