#include "log/machine.hpp"

#include <sys/utsname.h>

#include <fstream>
#include <thread>

namespace haptel::log {

namespace {

// The text goes into JSON strings and text reports: printable characters only, no quotes or backslashes.
std::string printable(const std::string& s) {
  std::string out;
  for (const char c : s)
    if (static_cast<unsigned char>(c) >= 0x20 && c != '"' && c != '\\') out += c;
  return out;
}

Machine read_machine() {
  Machine m;
  m.cpu = "unknown";
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);) {
    if (line.rfind("model name", 0) != 0) continue;
    const auto colon = line.find(':');
    if (colon != std::string::npos && colon + 2 <= line.size()) m.cpu = printable(line.substr(colon + 2));
    break;
  }
  m.logical_cores = std::thread::hardware_concurrency();
  utsname u{};
  m.os = ::uname(&u) == 0 ? printable(std::string(u.sysname) + " " + u.release) : "unknown";
  return m;
}

}  // namespace

const Machine& this_machine() {
  static const Machine m = read_machine();
  return m;
}

std::string machine_text(const Machine& m) {
  return m.cpu + ", " + std::to_string(m.logical_cores) + " logical cores, " + m.os;
}

}  // namespace haptel::log
