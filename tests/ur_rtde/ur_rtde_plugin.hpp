// The real libur_rtde_backend.so through the plug-in harness (tests/support/plugin_harness.hpp), on a host
// paced to the wall clock as a real robot always is.
#pragma once

#include <map>
#include <string>

#include "plugin_harness.hpp"

namespace haptel::ur_rtde::testing {

// Opened once for the test program, closed at exit.
inline const haptel_test::BackendLibrary& ur_rtde_library() {
  static const haptel_test::BackendLibrary lib(HAPTEL_UR_RTDE_PLUGIN);
  return lib;
}
inline const haptel_descriptor& ur_rtde_descriptor() { return ur_rtde_library().descriptor(); }

// Destroyed without stop(): destroy() itself must leave the robot at rest.
class UrRtdePlugin : public haptel_test::BackendInstance {
 public:
  explicit UrRtdePlugin(const std::map<std::string, std::string>& params)
      : BackendInstance(ur_rtde_library(), nullptr, CreateLater{}) {
    host().set_realtime(true);
    create(params);
  }
  bool logged(const std::string& fragment) const { return host().contains(fragment); }
};

}  // namespace haptel::ur_rtde::testing
