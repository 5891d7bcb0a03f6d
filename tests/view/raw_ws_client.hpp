// A WebSocket client on a plain TCP socket, written from RFC 6455 for the tests: it does the opening
// handshake itself (so a test sees the exact response headers), reads frames byte for byte, and can stop
// reading altogether (a stalled client).
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>

namespace haptel::view::test {

struct WsFrame {
  uint8_t opcode = 0;  // 0x1 text, 0x2 binary, 0x8 close
  std::string payload;
};

class RawWsClient {
 public:
  // Connects to 127.0.0.1:port; a receive buffer size > 0 shrinks the kernel's (a stalled client fills sooner).
  explicit RawWsClient(uint16_t port, int receive_buffer_bytes = 0) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd_ < 0) throw std::runtime_error("socket");
    if (receive_buffer_bytes > 0)
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer_bytes, sizeof receive_buffer_bytes);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) throw std::runtime_error("connect");
  }
  ~RawWsClient() {
    if (fd_ >= 0) ::close(fd_);
  }
  RawWsClient(const RawWsClient&) = delete;
  RawWsClient& operator=(const RawWsClient&) = delete;

  void send_raw(const std::string& bytes) {
    size_t off = 0;
    while (off < bytes.size()) {
      const ssize_t n = ::send(fd_, bytes.data() + off, bytes.size() - off, MSG_NOSIGNAL);
      if (n <= 0) throw std::runtime_error("send");
      off += static_cast<size_t>(n);
    }
  }

  // Sends the upgrade request; returns the whole response head (status line and headers).
  std::string handshake(const std::string& protocol_header = "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n",
                        const std::string& path = "/") {
    send_raw("GET " + path +
             " HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
             "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n" +
             protocol_header + "\r\n");
    return read_head();
  }

  // A plain HTTP GET; returns the whole response (head and body up to the peer's close).
  std::string http_get(const std::string& path) {
    send_raw("GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
    std::string all;
    char buf[4096];
    while (wait_readable(5000)) {
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) break;
      all.append(buf, static_cast<size_t>(n));
    }
    return all;
  }

  // A client frame is always masked (RFC 6455 5.3); the mask is fixed, which the protocol allows.
  void send_frame(uint8_t opcode, const std::string& payload) {
    std::string f;
    f.push_back(static_cast<char>(0x80 | opcode));
    const size_t n = payload.size();
    if (n < 126) {
      f.push_back(static_cast<char>(0x80 | n));
    } else {
      f.push_back(static_cast<char>(0x80 | 126));
      f.push_back(static_cast<char>((n >> 8) & 0xff));
      f.push_back(static_cast<char>(n & 0xff));
    }
    const uint8_t mask[4] = {0x12, 0x34, 0x56, 0x78};
    f.append(reinterpret_cast<const char*>(mask), 4);
    for (size_t i = 0; i < n; ++i) f.push_back(static_cast<char>(payload[i] ^ mask[i % 4]));
    send_raw(f);
  }
  void send_text(const std::string& text) { send_frame(0x1, text); }

  // The next frame, or nothing when none came within timeout_ms (the peer closed or went quiet).
  std::optional<WsFrame> read_frame(int timeout_ms = 5000) {
    std::string head;
    if (!read_exact(head, 2, timeout_ms)) return std::nullopt;
    WsFrame frame;
    frame.opcode = static_cast<uint8_t>(head[0]) & 0x0f;
    uint64_t n = static_cast<uint8_t>(head[1]) & 0x7f;
    if (static_cast<uint8_t>(head[1]) & 0x80) throw std::runtime_error("a server frame must not be masked");
    std::string ext;
    if (n == 126 || n == 127) {
      const size_t len = n == 126 ? 2 : 8;
      if (!read_exact(ext, len, timeout_ms)) return std::nullopt;
      n = 0;
      for (char c : ext) n = (n << 8) | static_cast<uint8_t>(c);
    }
    if (!read_exact(frame.payload, static_cast<size_t>(n), timeout_ms)) return std::nullopt;
    return frame;
  }

  // The next text frame, skipping binary ones.
  std::optional<std::string> read_text(int timeout_ms = 5000) {
    while (auto f = read_frame(timeout_ms))
      if (f->opcode == 0x1) return f->payload;
    return std::nullopt;
  }

  // The next binary frame, skipping text ones and, unless asked for, the protocol's Time frames.
  std::optional<std::string> read_binary(int timeout_ms = 5000, bool time_frames = false) {
    while (auto f = read_frame(timeout_ms))
      if (f->opcode == 0x2 && (time_frames || f->payload.empty() || f->payload[0] != '\x02')) return f->payload;
    return std::nullopt;
  }

 private:
  bool wait_readable(int timeout_ms) {
    pollfd p{fd_, POLLIN, 0};
    return ::poll(&p, 1, timeout_ms) > 0;
  }

  bool read_exact(std::string& out, size_t n, int timeout_ms) {
    while (out.size() < n) {
      if (!wait_readable(timeout_ms)) return false;
      char buf[65536];
      const size_t want = std::min(sizeof buf, n - out.size());
      const ssize_t got = ::recv(fd_, buf, want, 0);
      if (got <= 0) return false;
      out.append(buf, static_cast<size_t>(got));
    }
    return true;
  }

  std::string read_head() {
    std::string head;
    while (head.find("\r\n\r\n") == std::string::npos) {
      std::string one;
      if (!read_exact(one, 1, 5000)) break;
      head += one;
    }
    return head;
  }

  int fd_ = -1;
};

}  // namespace haptel::view::test
