// Drives the real libur_rtde_backend.so the way the runtime does: dlopen, the entry point, the C vtable,
// every declared parameter passed (its default unless the test sets it). The host log is thread-safe: the
// plug-in's Net F/T thread logs too.
#pragma once

#include <gtest/gtest.h>

#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "backend_library.hpp"
#include "haptel/backend_abi.h"

namespace haptel::ur_rtde::testing {

inline const haptel_descriptor& ur_rtde_descriptor() { return haptel_test::backend_descriptor(HAPTEL_UR_RTDE_PLUGIN); }

class UrRtdePlugin {
 public:
  explicit UrRtdePlugin(const std::map<std::string, std::string>& params)
      : vt_(static_cast<const haptel_backend_vtable*>(ur_rtde_descriptor().vtable)), params_(ur_rtde_descriptor(), params) {
    host_.struct_size = sizeof host_;
    host_.ctx = this;
    host_.log = [](void* ctx, int32_t level, const char*, const char* msg) {
      auto* self = static_cast<UrRtdePlugin*>(ctx);
      std::lock_guard<std::mutex> lock(self->log_mutex_);
      self->log_.push_back(std::to_string(level) + " " + msg);
    };
    host_.now_ns = [](void*) -> int64_t { return 0; };
    host_.urdf_path = "";
    host_.scene_path = "";
    host_.out_dir = "";
    host_.seed = 1;
    host_.realtime = 1;
    char err[256] = "";
    create_status_ = vt_->create(&host_, params_.data(), params_.size(), &inst_, err, sizeof err);
    create_error_ = err;
  }
  ~UrRtdePlugin() { destroy(); }
  UrRtdePlugin(const UrRtdePlugin&) = delete;
  UrRtdePlugin& operator=(const UrRtdePlugin&) = delete;

  // Without stop(): destroy() itself must leave the robot at rest.
  void destroy() {
    if (inst_) vt_->destroy(inst_);
    inst_ = nullptr;
  }

  haptel_status create_status() const { return create_status_; }
  const std::string& create_error() const { return create_error_; }
  std::string error() const { return inst_ ? vt_->last_error(inst_) : create_error_; }

  haptel_status configure() {
    info_ = {};
    info_.struct_size = sizeof info_;
    return vt_->configure(inst_, &info_);
  }
  const haptel_backend_info& info() const { return info_; }
  haptel_status activate() { return vt_->activate(inst_); }
  haptel_status deactivate() { return vt_->deactivate(inst_); }
  void stop() { vt_->stop(inst_); }

  haptel_status read(haptel_robot_state& s) {
    s = {};
    s.struct_size = sizeof s;
    return vt_->read_state(inst_, &s);
  }
  haptel_robot_state read_ok() {
    haptel_robot_state s{};
    const haptel_status st = read(s);
    EXPECT_EQ(st, HAPTEL_OK) << error();
    return s;
  }
  haptel_status command(int32_t mode, const std::vector<double>& qd = {}) {
    haptel_robot_command c{};
    c.struct_size = sizeof c;
    c.mode = mode;
    for (std::size_t i = 0; i < qd.size() && i < HAPTEL_MAX_JOINTS; ++i) c.qd[i] = qd[i];
    return vt_->write_command(inst_, &c);
  }

  std::vector<std::string> log() const {
    std::lock_guard<std::mutex> lock(log_mutex_);
    return log_;
  }
  bool logged(const std::string& fragment) const {
    for (const auto& l : log())
      if (l.find(fragment) != std::string::npos) return true;
    return false;
  }
  const haptel_backend_vtable& vtable() const { return *vt_; }

 private:
  const haptel_backend_vtable* vt_ = nullptr;
  haptel_test::ParamList params_;
  haptel_host host_{};
  void* inst_ = nullptr;
  haptel_status create_status_ = HAPTEL_E_INTERNAL;
  std::string create_error_;
  haptel_backend_info info_{};
  mutable std::mutex log_mutex_;
  std::vector<std::string> log_;
};

}  // namespace haptel::ur_rtde::testing
