#include "serial_port.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>
#include <utility>

namespace haptel::armband {

std::optional<unsigned> termios_speed(uint32_t baud) {
  static constexpr std::pair<uint32_t, speed_t> kSpeeds[] = {
      {1200, B1200},       {2400, B2400},       {4800, B4800},     {9600, B9600},       {19200, B19200},
      {38400, B38400},     {57600, B57600},     {115200, B115200}, {230400, B230400},   {460800, B460800},
      {500000, B500000},   {576000, B576000},   {921600, B921600}, {1000000, B1000000}, {1500000, B1500000},
      {2000000, B2000000}, {3000000, B3000000},
  };
  for (const auto& [rate, speed] : kSpeeds)
    if (rate == baud) return speed;
  return std::nullopt;
}

namespace {
std::string errno_text(const char* what, int err) {
  return std::string(what) + ": " + std::error_code(err, std::generic_category()).message();
}
}  // namespace

OpenResult open_serial(const std::string& path, uint32_t baud) {
  OpenResult r;
  const auto speed = termios_speed(baud);
  if (!speed) {
    r.error = "unsupported baud rate " + std::to_string(baud);
    return r;
  }
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    r.error = errno_text("open", errno);
    return r;
  }
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) {
    r.error = errno_text("tcgetattr (is it a serial device?)", errno);
    ::close(fd);
    return r;
  }
  ::cfmakeraw(&tio);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (::cfsetispeed(&tio, *speed) != 0 || ::cfsetospeed(&tio, *speed) != 0 || ::tcsetattr(fd, TCSANOW, &tio) != 0) {
    r.error = errno_text("tcsetattr", errno);
    ::close(fd);
    return r;
  }
  // Stale input only: the armband sends nothing we use. Output is left alone, it may be another writer's.
  ::tcflush(fd, TCIFLUSH);
  r.fd = fd;
  return r;
}

}  // namespace haptel::armband
