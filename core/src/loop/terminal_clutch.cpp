#include "loop/terminal_clutch.hpp"

#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <mutex>

namespace haptel::loop {

namespace {

// One saved terminal state for the process, restored by the owner and by atexit() as a backstop.
struct SavedTerminal {
  std::mutex mutex;
  bool saved = false;
  termios original{};
};
SavedTerminal& saved_terminal() {
  static SavedTerminal s;
  return s;
}
void restore_terminal() {
  auto& s = saved_terminal();
  std::lock_guard<std::mutex> lock(s.mutex);
  if (s.saved) {
    tcsetattr(STDIN_FILENO, TCSANOW, &s.original);
    s.saved = false;
  }
}

int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

TerminalClutch::TerminalClutch(char key, Mode mode, double release_s)
    : key_(key), mode_(mode), release_ns_(static_cast<int64_t>(release_s * 1e9)) {
  if (!isatty(STDIN_FILENO)) return;
  auto& s = saved_terminal();
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    if (tcgetattr(STDIN_FILENO, &s.original) != 0) return;
    termios raw = s.original;
    raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));  // ISIG stays: Ctrl-C still stops the run
    raw.c_cc[VMIN] = 1;
    raw.c_cc[VTIME] = 0;
    if (tcsetattr(STDIN_FILENO, TCSANOW, &raw) != 0) return;
    s.saved = true;
  }
  static bool registered = false;
  if (!registered) {
    std::atexit(restore_terminal);
    registered = true;
  }
  if (pipe(wake_pipe_) != 0) {
    restore_terminal();
    return;
  }
  active_ = true;
  thread_ = std::thread([this] { reader(); });
}

TerminalClutch::~TerminalClutch() {
  if (active_) {
    quit_.store(true);
    const char c = 'q';
    [[maybe_unused]] const auto n = write(wake_pipe_[1], &c, 1);
    if (thread_.joinable()) thread_.join();
    close(wake_pipe_[0]);
    close(wake_pipe_[1]);
  }
  restore_terminal();
}

void TerminalClutch::on_byte(char c, int64_t t_ns) {
  if (c != key_) return;
  if (mode_ == Mode::Toggle) {
    toggled_.store(!toggled_.load());
  } else {
    last_press_ns_.store(t_ns);
  }
}

bool TerminalClutch::engaged_at(int64_t t_ns) const {
  if (mode_ == Mode::Toggle) return toggled_.load();
  return t_ns - last_press_ns_.load() <= release_ns_;
}

bool TerminalClutch::engaged() const { return active_ && engaged_at(steady_ns()); }

void TerminalClutch::reader() {
  pollfd fds[2] = {{STDIN_FILENO, POLLIN, 0}, {wake_pipe_[0], POLLIN, 0}};
  while (!quit_.load()) {
    if (poll(fds, 2, -1) <= 0) continue;
    if (fds[1].revents) break;
    if (fds[0].revents & POLLIN) {
      char buf[32];
      const ssize_t n = read(STDIN_FILENO, buf, sizeof(buf));
      if (n <= 0) break;
      const int64_t now = steady_ns();
      for (ssize_t i = 0; i < n; ++i) on_byte(buf[i], now);
    }
  }
}

}  // namespace haptel::loop
