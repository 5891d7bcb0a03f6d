#include "net.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>

namespace haptel::ur_rtde::net {

void Fd::reset() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

namespace {
std::string where(const std::string& host, uint16_t port) { return host + ":" + std::to_string(port); }

timespec to_timespec(int64_t ns) {
  if (ns < 0) ns = 0;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1000000000LL);
  ts.tv_nsec = static_cast<long>(ns % 1000000000LL);
  return ts;
}

// poll() on one fd for `events`, retrying on EINTR until the deadline.
int wait_for(int fd, short events, int64_t timeout_ns) {
  const int64_t deadline = monotonic_ns() + timeout_ns;
  for (;;) {
    pollfd p{fd, events, 0};
    const timespec ts = to_timespec(deadline - monotonic_ns());
    const int r = ppoll(&p, 1, &ts, nullptr);
    if (r > 0) return 1;
    if (r == 0) return 0;
    if (errno != EINTR) return -errno;
  }
}

int64_t seconds_to_ns(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }
}  // namespace

sockaddr_in resolve(const std::string& host, uint16_t port) {
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  if (inet_pton(AF_INET, host.c_str(), &addr.sin_addr) == 1) return addr;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  addrinfo* res = nullptr;
  const int rc = getaddrinfo(host.c_str(), nullptr, &hints, &res);
  if (rc != 0 || res == nullptr) throw NetError("cannot resolve host '" + host + "': " + gai_strerror(rc));
  addr.sin_addr = reinterpret_cast<sockaddr_in*>(res->ai_addr)->sin_addr;
  freeaddrinfo(res);
  return addr;
}

Fd tcp_connect(const std::string& host, uint16_t port, double timeout_s) {
  const sockaddr_in addr = resolve(host, port);
  Fd fd(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
  if (!fd.valid()) throw NetError(std::string("socket: ") + std::strerror(errno));
  const int flags = fcntl(fd.get(), F_GETFL, 0);
  fcntl(fd.get(), F_SETFL, flags | O_NONBLOCK);
  int rc = ::connect(fd.get(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
  if (rc != 0 && errno != EINPROGRESS) throw NetError("connect to " + where(host, port) + ": " + std::strerror(errno));
  if (rc != 0) {
    const int w = wait_for(fd.get(), POLLOUT, seconds_to_ns(timeout_s));
    if (w == 0)
      throw NetError("connect to " + where(host, port) + ": no answer within " + std::to_string(timeout_s) + " s");
    int err = 0;
    socklen_t len = sizeof err;
    getsockopt(fd.get(), SOL_SOCKET, SO_ERROR, &err, &len);
    if (w < 0) err = -w;
    if (err != 0) throw NetError("connect to " + where(host, port) + ": " + std::strerror(err));
  }
  fcntl(fd.get(), F_SETFL, flags);  // back to blocking: reads and writes use poll() deadlines
  const int one = 1;
  setsockopt(fd.get(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return fd;
}

Fd udp_connect(const std::string& host, uint16_t port) {
  const sockaddr_in addr = resolve(host, port);
  Fd fd(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0));
  if (!fd.valid()) throw NetError(std::string("socket: ") + std::strerror(errno));
  if (::connect(fd.get(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0)
    throw NetError("UDP connect to " + where(host, port) + ": " + std::strerror(errno));
  return fd;
}

int send_all(int fd, const void* data, std::size_t n, int64_t timeout_ns) {
  const auto* p = static_cast<const uint8_t*>(data);
  const int64_t deadline = monotonic_ns() + timeout_ns;
  while (n > 0) {
    const ssize_t k = ::send(fd, p, n, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (k > 0) {
      p += k;
      n -= static_cast<std::size_t>(k);
      continue;
    }
    if (k < 0 && errno == EINTR) continue;
    if (k < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      const int w = wait_for(fd, POLLOUT, deadline - monotonic_ns());
      if (w == 0) return ETIMEDOUT;
      if (w < 0) return -w;
      continue;
    }
    return k < 0 ? errno : EPIPE;
  }
  return 0;
}

int wait_readable(int fd, int64_t timeout_ns) { return wait_for(fd, POLLIN, timeout_ns); }

std::string http_get(const std::string& host, uint16_t port, const std::string& path, double timeout_s) {
  Fd fd = tcp_connect(host, port, timeout_s);
  const std::string request = "GET " + path + " HTTP/1.0\r\nHost: " + host + "\r\nConnection: close\r\n\r\n";
  const int64_t timeout_ns = seconds_to_ns(timeout_s);
  if (const int e = send_all(fd.get(), request.data(), request.size(), timeout_ns); e != 0)
    throw NetError("HTTP GET " + path + " from " + where(host, port) + ": " + std::strerror(e));
  std::string reply;
  const int64_t deadline = monotonic_ns() + timeout_ns;
  char chunk[4096];
  for (;;) {
    const int w = wait_readable(fd.get(), deadline - monotonic_ns());
    if (w == 0)
      throw NetError("HTTP GET " + path + " from " + where(host, port) + ": no complete reply within " +
                     std::to_string(timeout_s) + " s");
    if (w < 0) throw NetError("HTTP GET " + path + " from " + where(host, port) + ": " + std::strerror(-w));
    const ssize_t k = ::recv(fd.get(), chunk, sizeof chunk, 0);
    if (k == 0) break;  // HTTP/1.0: the server closes after the body
    if (k < 0) {
      if (errno == EINTR) continue;
      throw NetError("HTTP GET " + path + " from " + where(host, port) + ": " + std::strerror(errno));
    }
    reply.append(chunk, static_cast<std::size_t>(k));
    if (reply.size() > (1u << 20)) throw NetError("HTTP GET " + path + ": reply larger than 1 MiB");
  }
  const std::size_t eol = reply.find("\r\n");
  const std::string status = reply.substr(0, eol);
  if (status.rfind("HTTP/1.", 0) != 0 || status.size() < 12 || status.compare(9, 3, "200") != 0)
    throw NetError("HTTP GET " + path + " from " + where(host, port) + ": '" + status + "'");
  const std::size_t body = reply.find("\r\n\r\n");
  if (body == std::string::npos) throw NetError("HTTP GET " + path + ": reply without a header end");
  return reply.substr(body + 4);
}

}  // namespace haptel::ur_rtde::net
