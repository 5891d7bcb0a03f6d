// An RTDE client over one TCP connection to the controller's port 30004: the handshake (protocol version,
// controller version, output and input recipes, start), then a read that blocks until the robot's next
// data package and a write of one input package per command. The recipes are fixed (see output_names()):
// what the backend needs, plus the three output registers the control script reports through.
#pragma once

#include <cstdint>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "net.hpp"
#include "rtde_protocol.hpp"

namespace haptel::ur_rtde {

// A parameter the controller cannot satisfy (e.g. a frequency above its maximum).
struct RtdeConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct RtdeClientConfig {
  std::string host;
  uint16_t port = 30004;
  int protocol = 2;         // the highest version to ask for; falls back to 1 when refused
  double frequency_hz = 0;  // 0: the controller's maximum (125 Hz CB3, 500 Hz e-Series)
  int register_base = -1;   // -1: 24 when the controller has registers 24..47, else 0
  double connect_timeout_s = 2.0;
  double reply_timeout_s = 1.0;  // per handshake reply
  double send_timeout_s = 0.05;  // per input package
};

// One output data package, decoded. Units as the controller sends them: s, rad, rad/s, A.
struct RtdeState {
  double timestamp_s = 0;  // controller time since it booted
  double q[6]{}, qd[6]{}, current_A[6]{};
  int32_t robot_mode = 0, safety_mode = 0;
  uint32_t runtime_state = 0;
  int32_t program_state = 0, applied_seq = 0, program_session = 0;  // output_int_register base+0..2
  int64_t rx_ns = 0;  // host monotonic clock when the package was taken from the socket
};

// One input data package: the control script's registers.
struct RtdeInputs {
  int32_t seq = 0, mode = 0, session = 0;
  double qd[6]{};
};

class RtdeClient {
 public:
  using Log = std::function<void(int, const std::string&)>;
  enum class Result { kOk, kTimeout, kClosed, kError };

  RtdeClient(RtdeClientConfig config, Log log);
  ~RtdeClient();

  // Connects and runs the handshake through START. Throws net::NetError (socket), rtde::ProtocolError (an
  // unexpected reply) or RtdeConfigError (a setting or a recipe field the controller refuses: NOT_FOUND,
  // IN_USE, another type).
  void connect();
  bool connected() const { return fd_.valid() && !broken_; }

  // Blocks until a data package arrives (the newest, when several are queued: older ones count as
  // skipped) or timeout_ns passes. Text messages met on the way go to the log. Allocation-free unless a
  // text message arrives. kClosed / kError leave the reason in error().
  Result read(RtdeState& out, int64_t timeout_ns);
  // Sends one input package: 0 or an errno value (the reason also in error()). Thread-safe with stop paths.
  int send(const RtdeInputs& in);
  // Best effort: PAUSE, then close.
  void close();

  const char* error() const { return error_; }
  uint64_t skipped() const { return skipped_; }
  const rtde::ControllerVersion& controller() const { return version_; }
  int protocol() const { return protocol_; }
  double frequency_hz() const { return frequency_hz_; }
  int register_base() const { return register_base_; }
  uint8_t output_recipe_id() const { return output_id_; }
  uint8_t input_recipe_id() const { return input_id_; }
  static std::vector<std::string> output_names(int register_base);
  static std::vector<std::string> input_names(int register_base);
  static std::vector<std::string> output_types();
  static std::vector<std::string> input_types();
  static constexpr std::size_t kInputPackageSize = 3 + 1 + 3 * 4 + 6 * 8;  // header, recipe id, fields

 private:
  std::vector<uint8_t> request(const std::vector<uint8_t>& package, uint8_t reply_type);
  void send_setup(const std::vector<uint8_t>& package);
  // Reads from the socket without blocking: 0 when it is empty, 1 when the buffer filled first (parse,
  // then call again), -1 when the peer closed or an error occurred (reason in error_).
  int drain();
  bool decode(const rtde::FrameBuffer::Frame& f, RtdeState& out);
  void log_text(std::span<const uint8_t> payload);
  void set_error(const char* fmt, ...) __attribute__((format(printf, 2, 3)));

  RtdeClientConfig config_;
  Log log_;
  net::Fd fd_;
  bool broken_ = false;
  rtde::FrameBuffer rx_;
  std::mutex send_mutex_;
  rtde::ControllerVersion version_;
  int protocol_ = 0;
  double frequency_hz_ = 0;
  int register_base_ = 0;
  rtde::Recipe outputs_;
  uint8_t output_id_ = 0, input_id_ = 0;
  uint64_t skipped_ = 0;
  char error_[192] = "";
};

}  // namespace haptel::ur_rtde
