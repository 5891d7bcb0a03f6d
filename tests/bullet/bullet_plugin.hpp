// The real libbullet_backend.so through the plug-in harness (tests/support/plugin_harness.hpp), with what
// its tests share: the shipped UR5 model and an Options block for the host and the parameters.
#pragma once

#include <map>
#include <string>

#include "plugin_harness.hpp"

namespace haptel::bullet::testing {

// Opened once for the test program, closed at exit.
inline const haptel_test::BackendLibrary& bullet_library() {
  static const haptel_test::BackendLibrary lib(HAPTEL_BULLET_PLUGIN);
  return lib;
}
inline const haptel_descriptor& bullet_descriptor() { return bullet_library().descriptor(); }

inline std::string asset(const std::string& rel) { return std::string(HAPTEL_ASSET_DIR) + "/" + rel; }

struct Options {
  std::map<std::string, std::string> params;
  std::string scene;  // host scene_path
  std::string urdf = asset("urdf/ur5.urdf");
  std::string out_dir;
  uint64_t seed = 1;
  bool keep_log = true;  // false: the host log only counts messages (it must not allocate in alloc tests)
};

// Stopped, then destroyed, with the object.
class BulletPlugin : public haptel_test::BackendInstance {
 public:
  explicit BulletPlugin(const Options& o) : BackendInstance(bullet_library(), nullptr, CreateLater{}) {
    host().set_urdf_path(o.urdf);
    host().set_scene_path(o.scene);
    host().set_out_dir(o.out_dir);
    host().set_seed(o.seed);
    host().set_keep_log(o.keep_log);
    create(o.params);
  }
  ~BulletPlugin() {
    if (ok()) stop();
  }
  BulletPlugin(const BulletPlugin&) = delete;
  BulletPlugin& operator=(const BulletPlugin&) = delete;

  // create + configure + activate; fails the test on any error.
  void start() {
    ASSERT_EQ(create_status(), HAPTEL_OK) << create_error();
    ASSERT_EQ(configure(), HAPTEL_OK) << error();
    ASSERT_EQ(activate(), HAPTEL_OK) << error();
  }
  // One read_state, failing the test unless it succeeds.
  haptel_robot_state read() { return read_ok(); }
  // Steps `seconds` of simulated time, returning the last state.
  haptel_robot_state run(double seconds) {
    haptel_robot_state s{};
    const int n = static_cast<int>(seconds / (static_cast<double>(info().period_ns) * 1e-9) + 0.5);
    for (int i = 0; i < n; ++i) s = read();
    return s;
  }
  std::vector<std::string> warnings() const { return host().warnings(); }
};

}  // namespace haptel::bullet::testing
