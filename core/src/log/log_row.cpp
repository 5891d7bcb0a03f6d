#include "log/log_row.hpp"

namespace haptel::log {

std::vector<std::string> column_names() {
  static const char* wrench[] = {"_fx", "_fy", "_fz", "_tx", "_ty", "_tz"};
  static const char* pose[] = {"_x", "_y", "_z", "_qx", "_qy", "_qz", "_qw"};
  std::vector<std::string> names;
  for (const auto& g : kColumnGroups) {
    for (int i = 0; i < g.width; ++i) {
      switch (g.naming) {
        case Naming::Scalar:
          names.emplace_back(g.prefix);
          break;
        case Naming::Numbered:
          names.push_back(std::string(g.prefix) + std::to_string(i + 1));
          break;
        case Naming::Wrench:
          names.push_back(std::string(g.prefix) + wrench[i]);
          break;
        case Naming::Pose:
          names.push_back(std::string(g.prefix) + pose[i]);
          break;
      }
    }
  }
  return names;
}

}  // namespace haptel::log
