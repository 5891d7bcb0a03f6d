// The smallest useful backend: six joints that integrate the commanded velocity. A starting point for
// writing your own (see "Writing a plug-in" in the top-level README.md).
#include <array>

#include "haptel/sdk/plugin.hpp"

namespace {
constexpr haptel_param_spec kParams[] = {
    {"period_s", HAPTEL_PARAM_NUMBER, "s", "0.008", "control period"},
};

class MinimalBackend final : public haptel::sdk::Backend {
 public:
  MinimalBackend(const haptel::sdk::Host&, const haptel::sdk::Params& p) : period_s_(p.number("period_s")) {}
  static std::span<const haptel_param_spec> params() { return kParams; }
  haptel_status configure(haptel_backend_info& info) override {
    info.n_joints = 6;
    info.period_ns = static_cast<int64_t>(period_s_ * 1e9);
    info.clock = HAPTEL_CLOCK_STEPPED;
    return HAPTEL_OK;
  }
  haptel_status activate() override {
    active_ = true;
    return HAPTEL_OK;
  }
  haptel_status read_state(haptel_robot_state& s) override {
    s.n_joints = 6;
    for (int i = 0; i < 6; ++i) {
      q_[i] += qd_[i] * period_s_;
      s.q[i] = q_[i];
      s.qd[i] = qd_[i];
    }
    return HAPTEL_OK;
  }
  haptel_status write_command(const haptel_robot_command& c) override {
    if (!active_) return fail(HAPTEL_E_STATE, "not active");
    for (int i = 0; i < 6; ++i) qd_[i] = c.mode == HAPTEL_CMD_JOINT_VELOCITY ? c.qd[i] : 0.0;
    return HAPTEL_OK;
  }
  void stop() noexcept override { qd_.fill(0.0); }

 private:
  double period_s_;
  bool active_ = false;
  std::array<double, 6> q_{}, qd_{};
};
}  // namespace

HAPTEL_EXPORT_BACKEND(MinimalBackend, "minimal_backend", "0.1.0")
