// A real pseudo-terminal pair standing in for an armband's serial link: the plug-in opens the slave by
// path, exactly as it opens /dev/rfcommN; the test reads what reached the "armband" from the master.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace haptel::test {

using Bytes = std::vector<uint8_t>;

class PtyPair {
 public:
  PtyPair() {
    int slave = -1;
    char name[256] = {0};
    if (::openpty(&master_, &slave, name, nullptr, nullptr) != 0) throw std::runtime_error("openpty failed");
    slave_path_ = name;
    // The test keeps one slave descriptor open so the master does not see a hang-up before the plug-in
    // opens the port (and so the pty survives the plug-in closing it).
    slave_hold_ = slave;
    ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
  }
  ~PtyPair() { close_all(); }
  PtyPair(const PtyPair&) = delete;
  PtyPair& operator=(const PtyPair&) = delete;

  const std::string& slave_path() const { return slave_path_; }
  int master() const { return master_; }

  // The far end disappears: every descriptor of the pair is closed, so the plug-in's slave hangs up.
  void close_all() {
    if (slave_hold_ >= 0) ::close(slave_hold_);
    if (master_ >= 0) ::close(master_);
    slave_hold_ = master_ = -1;
  }

  // Reads until `n` bytes arrived or the liveness guard expires (then returns what came: the caller's
  // comparison fails and shows it). The guard only keeps a broken plug-in from hanging the test.
  Bytes read_exact(std::size_t n, std::chrono::milliseconds guard = std::chrono::seconds(5)) const {
    Bytes out;
    const auto deadline = std::chrono::steady_clock::now() + guard;
    while (out.size() < n && std::chrono::steady_clock::now() < deadline) {
      pollfd p{master_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      uint8_t buf[4096];
      const ssize_t got = ::read(master_, buf, std::min(sizeof buf, n - out.size()));
      if (got > 0)
        out.insert(out.end(), buf, buf + got);
      else
        std::this_thread::sleep_for(std::chrono::milliseconds(1));  // EIO while no slave is open
    }
    return out;
  }

  // Everything queued right now, without waiting.
  Bytes read_available() const {
    Bytes out;
    uint8_t buf[4096];
    for (;;) {
      const ssize_t got = ::read(master_, buf, sizeof buf);
      if (got <= 0) break;
      out.insert(out.end(), buf, buf + got);
    }
    return out;
  }

 private:
  int master_ = -1;
  int slave_hold_ = -1;
  std::string slave_path_;
};

}  // namespace haptel::test
