#include "armband_display.hpp"

#include <cstdio>

namespace haptel::virtual_armband {

std::string render_site_line(std::string_view site, const std::array<uint8_t, 4>& motors, bool color) {
  char name[16];
  std::snprintf(name, sizeof name, "%-10.10s", std::string(site).c_str());
  std::string out = name;
  for (std::size_t i = 0; i < motors.size(); ++i) {
    // Round to the nearest bar cell, but show any non-zero value as at least one cell: a weak vibration
    // is still a vibration.
    int filled = (motors[i] * kBarWidth + 127) / 255;
    if (motors[i] > 0 && filled == 0) filled = 1;
    char label[8];
    std::snprintf(label, sizeof label, "%s%zu[", i == 0 ? "" : " ", i + 1);
    out += label;
    if (color && filled > 0) out += "\033[1;33m";
    out.append(static_cast<std::size_t>(filled), '#');
    if (color && filled > 0) out += "\033[0m";
    out.append(static_cast<std::size_t>(kBarWidth - filled), '.');
    char value[8];
    std::snprintf(value, sizeof value, "]%3u", static_cast<unsigned>(motors[i]));
    out += value;
  }
  return out;
}

std::string render_refresh(const std::string* lines, int n_lines, bool first) {
  std::string out;
  if (!first && n_lines > 0) out += "\033[" + std::to_string(n_lines) + "F";  // to column 1, n lines up
  for (int i = 0; i < n_lines; ++i) {
    out += '\r';                   // column 1 even if the terminal's output processing (ONLCR) is off
    if (!first) out += "\033[2K";  // clear the old line
    out += lines[i];
    out += '\n';
  }
  return out;
}

}  // namespace haptel::virtual_armband
