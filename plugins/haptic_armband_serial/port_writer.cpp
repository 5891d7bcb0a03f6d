#include "port_writer.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <ctime>
#include <system_error>

#include "serial_port.hpp"

namespace haptel::armband {

using Clock = std::chrono::steady_clock;

namespace {

std::string seconds_text(std::chrono::nanoseconds d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f s", std::chrono::duration<double>(d).count());
  return buf;
}

timespec to_timespec(std::chrono::nanoseconds d) {
  if (d < std::chrono::nanoseconds::zero()) d = std::chrono::nanoseconds::zero();
  const auto s = std::chrono::duration_cast<std::chrono::seconds>(d);
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(s.count());
  ts.tv_nsec = static_cast<long>((d - s).count());
  return ts;
}

}  // namespace

uint32_t PortWriter::pack(const MotorBytes& m) noexcept {
  return uint32_t{m[0]} | uint32_t{m[1]} << 8 | uint32_t{m[2]} << 16 | uint32_t{m[3]} << 24;
}

MotorBytes PortWriter::unpack(uint32_t v) noexcept {
  return {static_cast<uint8_t>(v), static_cast<uint8_t>(v >> 8), static_cast<uint8_t>(v >> 16),
          static_cast<uint8_t>(v >> 24)};
}

PortWriter::PortWriter(PortConfig config, const sdk::Host& host) : config_(std::move(config)), host_(host) {}

PortWriter::~PortWriter() {
  request_close();
  join();
  if (wake_fd_ >= 0) ::close(wake_fd_);
}

void PortWriter::start() {
  if (thread_.joinable()) return;
  if (wake_fd_ < 0) {
    wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    if (wake_fd_ < 0) throw std::system_error(errno, std::generic_category(), "eventfd");
  }
  mailbox_.store(0, std::memory_order_release);  // a restart after close: accept frames again
  thread_ = std::thread([this] { run(); });
}

void PortWriter::wake() noexcept {
  if (wake_fd_ < 0) return;
  const uint64_t one = 1;
  // Non-blocking eventfd: the only possible failure is counter overflow, which still leaves it readable.
  [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
}

bool PortWriter::post(const MotorBytes& motors) noexcept {
  const uint64_t next = kPending | pack(motors);
  uint64_t cur = mailbox_.load(std::memory_order_relaxed);
  do {
    if (cur & kClosed) return false;
  } while (!mailbox_.compare_exchange_weak(cur, next, std::memory_order_acq_rel, std::memory_order_relaxed));
  // A frame still pending means its wake-up has not been consumed yet (the thread reads the eventfd
  // before it takes the mailbox), so only the first of a burst needs the syscall.
  if (!(cur & kPending)) wake();
  return true;
}

void PortWriter::request_close() noexcept {
  const uint64_t prev = mailbox_.exchange(kClosed | kPending, std::memory_order_acq_rel);
  // Already closed and taken by the thread: keep it taken, so a second stop() is a no-op.
  if (prev & kClosed && !(prev & kPending)) mailbox_.store(kClosed, std::memory_order_release);
  wake();
}

void PortWriter::join() noexcept {
  if (thread_.joinable()) thread_.join();
}

void PortWriter::run() noexcept {
  const Clock::time_point never = Clock::time_point::max();
  int fd = -1;
  PacketBytes packet{};
  std::size_t packet_len = 0, packet_off = 0;  // a packet is in flight while packet_len > 0
  MotorBytes packet_motors{};
  MotorBytes latest{};
  bool have_frame = false, need_send = false;
  bool last_completed_zero = false;  // the last packet fully handed to the kernel was all-zero
  Clock::time_point last_start = Clock::time_point::min();
  Clock::time_point next_open = Clock::now();
  std::chrono::nanoseconds backoff = config_.reconnect_min;
  bool outage_reported = false;  // one message per outage, not one per retry
  uint64_t failed_attempts = 0;
  bool closing = false;
  Clock::time_point close_deadline = never;

  auto lose_port = [&](const std::string& why) {
    if (!outage_reported)
      host_.warn(config_.site + ": lost " + config_.path + " (" + why + "); retrying with backoff up to " +
                 seconds_text(config_.reconnect_max) + ", the run goes on");
    outage_reported = true;
    ::close(fd);
    fd = -1;
    packet_len = packet_off = 0;  // the half-sent packet is dropped; the latest frame is resent on reopen
    need_send = have_frame;
    backoff = config_.reconnect_min;
    next_open = Clock::now() + backoff;
  };

  for (;;) {
    Clock::time_point now = Clock::now();

    // 1. Take the newest frame, if any.
    const uint64_t word = mailbox_.fetch_and(~kPending, std::memory_order_acq_rel);
    if (word & kPending) {
      latest = unpack(static_cast<uint32_t>(word));
      have_frame = need_send = true;
    }
    if ((word & kClosed) && !closing) {
      closing = true;
      close_deadline = now + config_.stop_flush_timeout;
      if (fd < 0) next_open = now;  // one last immediate attempt to deliver the zero packet
    }
    if (closing) {
      const bool delivered = fd >= 0 && packet_len == 0 && !need_send && last_completed_zero;
      if (delivered || now >= close_deadline) break;
    }

    // 2. (Re)open the port when it is due.
    if (fd < 0 && now >= next_open) {
      OpenResult r = open_serial(config_.path, config_.baud);
      if (r.fd >= 0) {
        fd = r.fd;
        if (outage_reported) {
          host_.info(config_.site + ": " + config_.path + " is back after " + std::to_string(failed_attempts) +
                     " failed attempt(s)");
          reconnects_.fetch_add(1, std::memory_order_relaxed);
        }
        outage_reported = false;
        failed_attempts = 0;
        backoff = config_.reconnect_min;
        need_send = have_frame;  // the armband may have timed out meanwhile: refresh it at once
      } else {
        ++failed_attempts;
        if (!outage_reported)
          host_.warn(config_.site + ": cannot open " + config_.path + " (" + r.error +
                     "); retrying with backoff up to " + seconds_text(config_.reconnect_max) + ", the run goes on");
        outage_reported = true;
        next_open = now + backoff;
        backoff = std::min(backoff * 2, config_.reconnect_max);
      }
    }

    // 3. Start a packet when one is due and the spacing rule allows it.
    if (fd >= 0 && packet_len == 0 && need_send && now >= last_start + config_.min_spacing) {
      packet_motors = latest;
      packet_len = encode_packet(config_.format, seq_, packet_motors, packet);
      packet_off = 0;
      ++seq_;
      need_send = false;
      last_start = now;
    }

    // 4. Push the packet in flight as far as the kernel takes it.
    while (fd >= 0 && packet_off < packet_len) {
      const ssize_t n = ::write(fd, packet.data() + packet_off, packet_len - packet_off);
      if (n > 0) {
        packet_off += static_cast<std::size_t>(n);
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;  // far end not reading: POLLOUT
      lose_port(n < 0 ? std::error_code(errno, std::generic_category()).message() : "write returned 0");
    }
    if (packet_len > 0 && packet_off == packet_len) {
      packet_len = packet_off = 0;
      last_completed_zero = packet_motors == MotorBytes{};
      packets_written_.fetch_add(1, std::memory_order_relaxed);
      continue;  // re-check the exit condition and the mailbox before sleeping
    }

    // 5. Sleep until something can happen: a new frame, the port becoming writable or hanging up,
    //    the next reopen attempt, the spacing rule, or the close deadline.
    Clock::time_point wake_at = closing ? close_deadline : never;
    if (fd < 0) wake_at = std::min(wake_at, next_open);
    if (fd >= 0 && packet_len == 0 && need_send) wake_at = std::min(wake_at, last_start + config_.min_spacing);
    pollfd fds[2] = {{wake_fd_, POLLIN, 0}, {fd, static_cast<short>(packet_len > 0 ? POLLOUT : 0), 0}};
    const nfds_t nfds = fd >= 0 ? 2 : 1;
    timespec ts{};
    const timespec* timeout = nullptr;
    if (wake_at != never) {
      ts = to_timespec(wake_at - Clock::now());
      timeout = &ts;
    }
    const int ready = ::ppoll(fds, nfds, timeout, nullptr);
    if (ready < 0) continue;  // EINTR
    if (fds[0].revents & POLLIN) {
      uint64_t count = 0;
      [[maybe_unused]] const ssize_t n = ::read(wake_fd_, &count, sizeof count);
    }
    if (fd >= 0 && (fds[1].revents & (POLLHUP | POLLERR | POLLNVAL)))
      lose_port((fds[1].revents & POLLHUP) ? "hang-up" : "device error");
  }

  const bool delivered = fd >= 0 && packet_len == 0 && !need_send && last_completed_zero;
  if (fd >= 0) {
    // A zero packet that could not be delivered in time is discarded rather than letting close() wait
    // for a stalled line (Linux waits up to the port's closing_wait, 30 s by default).
    if (!delivered) ::tcflush(fd, TCOFLUSH);
    ::close(fd);
  }
  if (closing && !delivered)
    host_.warn(config_.site + ": could not deliver the all-zero packet to " + config_.path + " within " +
               seconds_text(config_.stop_flush_timeout) + " (" +
               (fd >= 0 ? "far end not reading" : "port unavailable") +
               "); the armband firmware switches its motors off after " + std::to_string(HAPTEL_ARMBAND_TIMEOUT_MS) +
               " ms without packets");
}

}  // namespace haptel::armband
