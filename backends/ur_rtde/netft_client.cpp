#include "netft_client.hpp"

#include <sys/socket.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <thread>

#include "haptel/abi.h"

namespace haptel::ur_rtde {

namespace {
int64_t to_ns(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }
}  // namespace

NetftClient::NetftClient(NetftConfig config, Log log) : config_(std::move(config)), log_(std::move(log)) {}

NetftClient::~NetftClient() {
  if (running_.exchange(false) && thread_.joinable()) thread_.join();
  if (fd_.valid()) send_command(netft::kStopStreaming);
}

void NetftClient::start() {
  fd_ = net::udp_connect(config_.host, config_.port);
  running_ = true;
  thread_ = std::thread([this] { run(); });
}

bool NetftClient::wait_first(double timeout_s) {
  const int64_t deadline = net::monotonic_ns() + to_ns(timeout_s);
  while (net::monotonic_ns() < deadline) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (latest_.valid) return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::lock_guard<std::mutex> lock(mutex_);
  return latest_.valid;
}

NetftSample NetftClient::latest() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return latest_;
}

bool NetftClient::bias_box(double timeout_s) {
  send_command(netft::kSetBias);
  // A record that left the box after the command: one more than a network round trip later.
  const int64_t sent = net::monotonic_ns() + 2'000'000;
  const int64_t deadline = net::monotonic_ns() + to_ns(timeout_s);
  while (net::monotonic_ns() < deadline) {
    if (latest().rx_ns > sent) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

void NetftClient::send_command(uint16_t command) {
  const auto req = netft::request(command, 0);
  // UDP: a lost request is retried by run(); an error here (e.g. ECONNREFUSED from an earlier ICMP) is not
  // fatal, the silence check notices a dead box.
  (void)::send(fd_.get(), req.data(), req.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
}

void NetftClient::run() {
  uint8_t buf[1536];
  send_command(netft::kStartRealtime);
  int64_t last_command_ns = net::monotonic_ns();
  int64_t last_rx_ns = 0;
  bool streaming = false;
  while (running_.load()) {
    const int w = net::wait_readable(fd_.get(), 20'000'000);
    const int64_t now = net::monotonic_ns();
    if (w > 0) {
      const ssize_t n = ::recv(fd_.get(), buf, sizeof buf, MSG_DONTWAIT);
      if (n > 0) {
        handle_datagram(buf, static_cast<std::size_t>(n), now);
        last_rx_ns = now;
        streaming = true;
      }
      // n < 0: ECONNREFUSED (nothing listens at the box's port yet) or EAGAIN; the retry below handles both.
    }
    const double wait_s = streaming ? config_.restart_after_s : config_.retry_start_s;
    if (now - std::max(last_rx_ns, last_command_ns) > to_ns(wait_s)) {
      if (streaming)
        log_(HAPTEL_LOG_WARN, "Net F/T " + config_.host + ": no record for " + std::to_string(config_.restart_after_s) +
                                  " s, sending the start command again");
      send_command(netft::kStartRealtime);
      last_command_ns = now;
      streaming = false;
      tracker_.reset();  // rdt_sequence counts per request: a new request starts a new count
    }
  }
}

bool NetftClient::accept_status(uint32_t status, int64_t rx_ns) {
  using netft::StatusClass;
  const StatusClass c = netft::classify_status(status);
  if (c != StatusClass::kLinkError && link_error_since_ns_ >= 0) {
    log_(HAPTEL_LOG_WARN, "Net F/T: a link error passed after " +
                              std::to_string(static_cast<double>(rx_ns - link_error_since_ns_) * 1e-9) + " s; " +
                              std::to_string(link_error_records_.load()) + " records skipped in total");
    link_error_since_ns_ = -1;
  }
  switch (c) {
    case StatusClass::kHealthy:
      return true;
    case StatusClass::kMonitorLatched:
      if (!warned_status_)
        log_(HAPTEL_LOG_WARN,
             "Net F/T status " + netft::describe_status(status) + " (a threshold configured in the box fired)");
      warned_status_ = true;
      if (config_.reset_latch && (last_latch_reset_ns_ < 0 || rx_ns - last_latch_reset_ns_ >= 1'000'000'000)) {
        send_command(netft::kResetThreshold);
        last_latch_reset_ns_ = rx_ns;
        ++latch_resets_;
        log_(HAPTEL_LOG_INFO, "Net F/T: threshold latch reset (RDT command 0x0041)");
      }
      return true;  // the monitor says nothing against the reading
    case StatusClass::kLinkError:
      ++link_error_records_;
      if (link_error_since_ns_ < 0) link_error_since_ns_ = rx_ns;
      if (rx_ns - link_error_since_ns_ < to_ns(config_.link_error_hold_s)) return false;
      break;  // it persists: a fault
    case StatusClass::kFault:
      break;
  }
  uint32_t expected = 0;
  if (fault_status_.compare_exchange_strong(expected, status))
    log_(HAPTEL_LOG_ERROR,
         "Net F/T status " + netft::describe_status(status) +
             (c == StatusClass::kLinkError ? " for " + std::to_string(config_.link_error_hold_s) + " s" : ""));
  return true;  // kept as the latest, so what the box said is what is reported
}

void NetftClient::handle_datagram(const uint8_t* data, std::size_t n, int64_t rx_ns) {
  if (n == 0 || n % netft::kRecordSize != 0) {
    if (!warned_size_)
      log_(HAPTEL_LOG_WARN, "Net F/T: dropped a " + std::to_string(n) + "-byte datagram (records are 36 bytes)");
    warned_size_ = true;
    return;
  }
  for (std::size_t off = 0; off < n; off += netft::kRecordSize) {
    const netft::Record r = netft::parse_record(data + off);
    uint32_t lost = 0;
    const auto verdict = tracker_.update(r.rdt_sequence, &lost);
    if (verdict == netft::SequenceTracker::Verdict::kStale) continue;  // duplicate or out of order
    if (verdict == netft::SequenceTracker::Verdict::kGap) {
      lost_total_ += lost;
      pending_lost_ += lost;
    }
    if (pending_lost_ > 0 && rx_ns - last_loss_log_ns_ >= 1'000'000'000) {
      log_(HAPTEL_LOG_WARN, "Net F/T: " + std::to_string(pending_lost_) + " records lost (rdt_sequence gap before " +
                                std::to_string(r.rdt_sequence) + "), " + std::to_string(lost_total_.load()) +
                                " in total");
      pending_lost_ = 0;
      last_loss_log_ns_ = rx_ns;
    }
    if (!accept_status(r.status, rx_ns)) continue;
    const auto w_A = netft::wrench_SI(r, config_.calibration);
    NetftSample s;
    s.valid = true;
    const auto& R = config_.R_S_A;
    for (int row = 0; row < 3; ++row) {
      for (int part = 0; part < 2; ++part) {  // force, then torque: both turn with the same rotation
        double v = 0;
        for (int col = 0; col < 3; ++col)
          v += R[static_cast<std::size_t>(3 * row + col)] * w_A[static_cast<std::size_t>(3 * part + col)];
        s.w_S[static_cast<std::size_t>(3 * part + row)] = v;
      }
    }
    s.rx_ns = rx_ns;
    s.rdt_sequence = r.rdt_sequence;
    s.status = r.status;
    std::lock_guard<std::mutex> lock(mutex_);
    latest_ = s;
  }
}

}  // namespace haptel::ur_rtde
