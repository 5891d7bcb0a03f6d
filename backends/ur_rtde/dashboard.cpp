#include "dashboard.hpp"

#include <sys/socket.h>

#include <cerrno>
#include <cstring>

#include "net.hpp"

namespace haptel::ur_rtde {

namespace {

std::string trimmed(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

// The next line from fd, reading into `buffer`; throws when none comes before the deadline.
std::string read_line(int fd, std::string& buffer, int64_t deadline_ns, const std::string& where) {
  for (;;) {
    if (const std::size_t nl = buffer.find('\n'); nl != std::string::npos) {
      std::string line = buffer.substr(0, nl);
      buffer.erase(0, nl + 1);
      return trimmed(line);
    }
    const int64_t left = deadline_ns - net::monotonic_ns();
    if (left <= 0 || net::wait_readable(fd, left) <= 0) throw net::NetError(where + ": no reply");
    char chunk[512];
    const ssize_t k = ::recv(fd, chunk, sizeof chunk, MSG_DONTWAIT);
    if (k == 0) throw net::NetError(where + ": the server closed the connection");
    if (k < 0 && errno != EAGAIN && errno != EINTR) throw net::NetError(where + ": " + std::strerror(errno));
    if (k > 0) buffer.append(chunk, static_cast<std::size_t>(k));
  }
}

}  // namespace

std::string dashboard_query(const std::string& host, uint16_t port, const std::string& command, double timeout_s) {
  const std::string where = "dashboard server " + host + ":" + std::to_string(port);
  const int64_t deadline = net::monotonic_ns() + static_cast<int64_t>(timeout_s * 1e9);
  net::Fd fd = net::tcp_connect(host, port, timeout_s);
  std::string buffer;
  (void)read_line(fd.get(), buffer, deadline, where);  // "Connected: Universal Robots Dashboard Server"
  const std::string line = command + "\n";
  if (const int e = net::send_all(fd.get(), line.data(), line.size(), deadline - net::monotonic_ns()); e != 0)
    throw net::NetError(where + ": " + std::strerror(e));
  return read_line(fd.get(), buffer, deadline, where);
}

RemoteControl parse_remote_control(const std::string& reply) {
  const std::string r = trimmed(reply);
  if (r == "true") return RemoteControl::kOn;
  if (r == "false") return RemoteControl::kOff;
  return RemoteControl::kUnknown;
}

}  // namespace haptel::ur_rtde
