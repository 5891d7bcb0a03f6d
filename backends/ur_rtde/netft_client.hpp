// The Net F/T RDT client: a UDP socket connect()ed to the box, a receive thread that starts the stream,
// checks every record's sequence and status and keeps the latest wrench (already in SI units and turned
// into the model's sensor frame S), and stops the stream on shutdown. read_state() only takes the latest.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "net.hpp"
#include "netft_protocol.hpp"

namespace haptel::ur_rtde {

struct NetftConfig {
  std::string host;
  uint16_t port = 49152;
  netft::Calibration calibration;
  // R_S_A, row-major: the sensor's own axes A expressed in the model's S (w_S = R_S_A · w_A). Identity when
  // the sensor is mounted as the model assumes.
  std::array<double, 9> R_S_A{1, 0, 0, 0, 1, 0, 0, 0, 1};
  double retry_start_s = 0.1;    // before the first record: re-send the start command this often
  double restart_after_s = 1.0;  // once streaming: silence this long re-sends it (box rebooted, stream taken)
  // A link error (network / RDT bits) that lasts this long is a fault; shorter ones skip their records.
  double link_error_hold_s = 0.05;
  bool reset_latch = true;  // reset a latched threshold monitor (RDT command 0x0041), at most once a second
};

struct NetftSample {
  bool valid = false;
  std::array<double, 6> w_S{};  // fx fy fz (N), tx ty tz (N·m) in S
  int64_t rx_ns = 0;            // monotonic host clock when the datagram arrived
  uint32_t rdt_sequence = 0;
  uint32_t status = 0;
};

class NetftClient {
 public:
  // log(level, message) must be thread-safe: it is called from the receive thread.
  using Log = std::function<void(int, const std::string&)>;
  NetftClient(NetftConfig config, Log log);
  ~NetftClient();  // sends "stop streaming" and joins the thread
  NetftClient(const NetftClient&) = delete;
  NetftClient& operator=(const NetftClient&) = delete;

  // Opens the socket and starts the thread; throws net::NetError.
  void start();
  // Waits until the first record arrives; false on timeout.
  bool wait_first(double timeout_s);
  NetftSample latest() const;
  // Tares the sensor with the box's own bias command (RDT 0x0042) and waits until a record taken after it
  // arrives; false when none does within timeout_s.
  bool bias_box(double timeout_s);
  // The first status word that was a fault, or a link error that outlasted link_error_hold_s (latched);
  // 0 while healthy.
  uint32_t fault_status() const { return fault_status_.load(); }
  uint64_t lost_total() const { return lost_total_.load(); }
  // Records skipped for a passing link error; threshold-latch resets sent.
  uint64_t link_error_records() const { return link_error_records_.load(); }
  uint64_t latch_resets() const { return latch_resets_.load(); }

 private:
  void run();
  void send_command(uint16_t command);
  void handle_datagram(const uint8_t* data, std::size_t n, int64_t rx_ns);
  // Whether the record's reading can be used, acting on its status word (latching, resetting, counting).
  bool accept_status(uint32_t status, int64_t rx_ns);

  NetftConfig config_;
  Log log_;
  net::Fd fd_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  mutable std::mutex mutex_;
  NetftSample latest_;
  netft::SequenceTracker tracker_;  // receive thread only
  std::atomic<uint32_t> fault_status_{0};
  std::atomic<uint64_t> lost_total_{0};
  std::atomic<uint64_t> link_error_records_{0}, latch_resets_{0};
  int64_t link_error_since_ns_ = -1;  // receive thread only: the first record of the current link error
  int64_t last_latch_reset_ns_ = -1;
  bool warned_status_ = false, warned_size_ = false;
  uint64_t pending_lost_ = 0;
  int64_t last_loss_log_ns_ = 0;
};

}  // namespace haptel::ur_rtde
