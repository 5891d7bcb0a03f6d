// Opening a serial device (RN-42 /dev/rfcommN, USB-serial /dev/ttyUSBN, or a pty in tests) as a raw,
// non-blocking 8N1 byte sink.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace haptel::armband {

// The termios speed constant for a baud rate, or nullopt when termios has none for it.
std::optional<unsigned> termios_speed(uint32_t baud);

struct OpenResult {
  int fd = -1;        // >= 0 on success
  std::string error;  // on failure: what failed and why, e.g. "open: No such file or directory"
};

// Opens `path` read/write, O_NONBLOCK | O_NOCTTY | O_CLOEXEC, and sets it raw 8N1 at `baud`, no flow
// control, CLOCAL (no modem lines), and discards stale input. Raw mode matters: with the
// default output processing the tty would turn a motor byte 0x0A into 0x0D 0x0A.
OpenResult open_serial(const std::string& path, uint32_t baud);

}  // namespace haptel::armband
