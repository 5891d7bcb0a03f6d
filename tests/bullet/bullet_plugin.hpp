// Drives the real libbullet_backend.so the way the runtime does: dlopen, the entry point, the C vtable,
// every declared parameter passed with its default unless the test overrides it.
#pragma once

#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "backend_library.hpp"
#include "haptel/backend_abi.h"

namespace haptel::bullet::testing {

inline const haptel_descriptor& bullet_descriptor() { return haptel_test::backend_descriptor(HAPTEL_BULLET_PLUGIN); }

inline std::string asset(const std::string& rel) { return std::string(HAPTEL_ASSET_DIR) + "/" + rel; }

struct Options {
  std::map<std::string, std::string> params;
  std::string scene;  // host scene_path
  std::string urdf = asset("urdf/ur5.urdf");
  std::string out_dir;
  uint64_t seed = 1;
  bool keep_log = true;  // false: the host log only counts messages (it must not allocate in alloc tests)
};

class BulletPlugin {
 public:
  explicit BulletPlugin(const Options& o)
      : opts_(o), vt_(static_cast<const haptel_backend_vtable*>(bullet_descriptor().vtable)), params_(bullet_descriptor(), o.params) {
    host_.struct_size = sizeof host_;
    host_.ctx = this;
    host_.log = [](void* ctx, int32_t level, const char*, const char* msg) {
      auto* self = static_cast<BulletPlugin*>(ctx);
      ++self->messages_;
      if (!self->opts_.keep_log) return;
      self->log_.push_back(msg);
      if (level >= HAPTEL_LOG_WARN) self->warnings_.push_back(msg);
    };
    host_.now_ns = [](void*) -> int64_t { return 0; };
    host_.urdf_path = opts_.urdf.c_str();
    host_.scene_path = opts_.scene.c_str();
    host_.out_dir = opts_.out_dir.c_str();
    host_.seed = o.seed;
    host_.realtime = 0;
    char err[256] = "";
    create_status_ = vt_->create(&host_, params_.data(), params_.size(), &inst_, err, sizeof err);
    create_error_ = err;
  }
  ~BulletPlugin() {
    if (inst_) {
      vt_->stop(inst_);
      vt_->destroy(inst_);
    }
  }
  BulletPlugin(const BulletPlugin&) = delete;
  BulletPlugin& operator=(const BulletPlugin&) = delete;

  haptel_status create_status() const { return create_status_; }
  const std::string& create_error() const { return create_error_; }
  std::string error() const { return inst_ ? vt_->last_error(inst_) : create_error_; }

  // create + configure + activate; fails the test on any error.
  void start() {
    ASSERT_EQ(create_status_, HAPTEL_OK) << create_error_;
    info_ = {};
    info_.struct_size = sizeof info_;
    ASSERT_EQ(vt_->configure(inst_, &info_), HAPTEL_OK) << error();
    ASSERT_EQ(vt_->activate(inst_), HAPTEL_OK) << error();
  }
  haptel_status configure() {
    info_ = {};
    info_.struct_size = sizeof info_;
    return vt_->configure(inst_, &info_);
  }
  const haptel_backend_info& info() const { return info_; }

  haptel_robot_state read() {
    haptel_robot_state s{};
    s.struct_size = sizeof s;
    last_read_ = vt_->read_state(inst_, &s);
    EXPECT_EQ(last_read_, HAPTEL_OK) << error();
    return s;
  }
  // Steps `seconds` of simulated time, returning the last state.
  haptel_robot_state run(double seconds) {
    haptel_robot_state s{};
    const int n = static_cast<int>(seconds / (static_cast<double>(info_.period_ns) * 1e-9) + 0.5);
    for (int i = 0; i < n; ++i) s = read();
    return s;
  }
  haptel_status command(int32_t mode, const std::vector<double>& qd = {}, double g_r = 0.0) {
    haptel_robot_command c{};
    c.struct_size = sizeof c;
    c.mode = mode;
    for (std::size_t i = 0; i < qd.size() && i < HAPTEL_MAX_JOINTS; ++i) c.qd[i] = qd[i];
    c.g_r = g_r;
    return vt_->write_command(inst_, &c);
  }
  std::vector<haptel_true_contact> contacts() {
    std::vector<haptel_true_contact> out(64);
    for (auto& c : out) c.struct_size = sizeof c;
    out.resize(vt_->true_contacts(inst_, out.data(), static_cast<uint32_t>(out.size())));
    return out;
  }
  haptel_task_state task() {
    haptel_task_state t{};
    t.struct_size = sizeof t;
    EXPECT_EQ(vt_->task_state(inst_, &t), HAPTEL_OK);
    return t;
  }
  void stop() { vt_->stop(inst_); }
  haptel_status deactivate() { return vt_->deactivate(inst_); }
  const std::vector<std::string>& log() const { return log_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  const haptel_backend_vtable& vtable() const { return *vt_; }
  void* instance() const { return inst_; }

 private:
  Options opts_;
  const haptel_backend_vtable* vt_ = nullptr;
  haptel_test::ParamList params_;
  haptel_host host_{};
  void* inst_ = nullptr;
  haptel_status create_status_ = HAPTEL_E_INTERNAL;
  std::string create_error_;
  haptel_backend_info info_{};
  haptel_status last_read_ = HAPTEL_OK;
  std::vector<std::string> log_, warnings_;
  long long messages_ = 0;
};

}  // namespace haptel::bullet::testing
