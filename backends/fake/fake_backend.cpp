// A kinematic stand-in for a 6-joint robot: joint velocities follow the command through a first-order
// lag and integrate to positions; currents come from a simple configurable model; the wrist sensor reads
// a scripted wrench. It can inject faults (a failed read, a timeout, a NaN, a protective stop) so every
// fault path of the runtime can be exercised without hardware.
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "haptel/sdk/plugin.hpp"

namespace {

constexpr haptel_param_spec kParams[] = {
    {"period_s", HAPTEL_PARAM_NUMBER, "s", "0.008", "control period (UR5 CB3: 0.008, e-Series: 0.002)"},
    {"clock", HAPTEL_PARAM_STRING, "", "stepped",
     "stepped (runtime steps it) or external (paces the loop like a robot)"},
    {"q0", HAPTEL_PARAM_NUMBER_LIST, "rad", "0,-1.5708,1.5708,-1.5708,-1.5708,0", "initial joint positions"},
    {"lag_s", HAPTEL_PARAM_NUMBER, "s", "0.02", "time constant of the joint velocity response"},
    {"currents_A", HAPTEL_PARAM_NUMBER_LIST, "A", "0,0,0,0,0,0", "constant part of the motor currents"},
    {"viscous_A_per_rad_s", HAPTEL_PARAM_NUMBER, "A/(rad/s)", "0", "current per unit joint velocity"},
    {"wrench_S", HAPTEL_PARAM_NUMBER_LIST, "N,N·m", "0,0,0,0,0,0", "wrench the wrist sensor reads in frame S"},
    {"wrench_start_s", HAPTEL_PARAM_NUMBER, "s", "0", "when wrench_S starts"},
    {"wrench_end_s", HAPTEL_PARAM_NUMBER, "s", "1e9", "when wrench_S ends"},
    {"fault_at_cycle", HAPTEL_PARAM_INT, "", "-1", "read_state returns E_IO at this cycle (-1: never)"},
    {"timeout_at_cycle", HAPTEL_PARAM_INT, "", "-1", "read_state returns E_TIMEOUT at this cycle"},
    {"nan_at_cycle", HAPTEL_PARAM_INT, "", "-1", "q1 reads NaN at this cycle"},
    {"protective_stop_at_cycle", HAPTEL_PARAM_INT, "", "-1", "the robot reports a protective stop at this cycle"},
};

class FakeBackend final : public haptel::sdk::Backend {
 public:
  FakeBackend(const haptel::sdk::Host& host, const haptel::sdk::Params& p) : host_(host) {
    period_s_ = p.number("period_s");
    if (!(period_s_ > 0)) throw haptel::sdk::ConfigError("period_s: must be positive");
    const std::string clock = p.string("clock");
    if (clock != "stepped" && clock != "external")
      throw haptel::sdk::ConfigError("clock: expected stepped or external, got '" + clock + "'");
    external_ = clock == "external";
    const auto q0 = p.numbers("q0");
    if (q0.size() != 6)
      throw haptel::sdk::ConfigError("q0: expected 6 joint positions, got " + std::to_string(q0.size()));
    const auto currents = p.numbers("currents_A");
    if (currents.size() != 6) throw haptel::sdk::ConfigError("currents_A: expected 6 values");
    const auto wrench = p.numbers("wrench_S");
    if (wrench.size() != 6) throw haptel::sdk::ConfigError("wrench_S: expected 6 values");
    for (int i = 0; i < 6; ++i) {
      q_[i] = q0[static_cast<std::size_t>(i)];
      current0_[i] = currents[static_cast<std::size_t>(i)];
      wrench_[i] = wrench[static_cast<std::size_t>(i)];
    }
    lag_s_ = p.number("lag_s");
    viscous_ = p.number("viscous_A_per_rad_s");
    wrench_start_ = p.number("wrench_start_s");
    wrench_end_ = p.number("wrench_end_s");
    fault_at_ = p.integer("fault_at_cycle");
    timeout_at_ = p.integer("timeout_at_cycle");
    nan_at_ = p.integer("nan_at_cycle");
    pstop_at_ = p.integer("protective_stop_at_cycle");
  }

  static std::span<const haptel_param_spec> params() { return kParams; }

  haptel_status configure(haptel_backend_info& info) override {
    info.n_joints = 6;
    info.period_ns = static_cast<int64_t>(std::llround(period_s_ * 1e9));
    info.clock = external_ ? HAPTEL_CLOCK_EXTERNAL : HAPTEL_CLOCK_STEPPED;
    info.capabilities = HAPTEL_CAP_CURRENTS | HAPTEL_CAP_WRENCH;
    static const char* names[] = {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                                  "wrist_1_joint",      "wrist_2_joint",       "wrist_3_joint"};
    for (int i = 0; i < 6; ++i) std::snprintf(info.joint_names[i], HAPTEL_NAME_LEN, "%s", names[i]);
    configured_ = true;
    return HAPTEL_OK;
  }

  haptel_status activate() override {
    if (!configured_) return fail(HAPTEL_E_STATE, "activate before configure");
    active_ = true;
    next_packet_ = std::chrono::steady_clock::now();
    return HAPTEL_OK;
  }

  haptel_status deactivate() override {
    active_ = false;
    qd_cmd_.fill(0.0);
    return HAPTEL_OK;
  }

  haptel_status read_state(haptel_robot_state& s) override {
    if (!configured_) return fail(HAPTEL_E_STATE, "read_state before configure");
    if (cycle_ == fault_at_) return fail(HAPTEL_E_IO, "injected fault at cycle " + std::to_string(cycle_));
    if (cycle_ == timeout_at_) return fail(HAPTEL_E_TIMEOUT, "injected timeout at cycle " + std::to_string(cycle_));
    if (external_) {  // a robot sends its packets on its own clock
      next_packet_ += std::chrono::nanoseconds(static_cast<int64_t>(period_s_ * 1e9));
      std::this_thread::sleep_until(next_packet_);
    }
    // Advance one period under the last command: first-order velocity lag, exact discretisation.
    const double a = lag_s_ > 0 ? std::exp(-period_s_ / lag_s_) : 0.0;
    for (int i = 0; i < 6; ++i) {
      const double target = stopped_ || !active_ ? 0.0 : qd_cmd_[i];
      const double qd_new = target + (qd_[i] - target) * a;
      q_[i] += 0.5 * (qd_[i] + qd_new) * period_s_;
      qd_[i] = qd_new;
    }
    ++cycle_;
    const double t = static_cast<double>(cycle_) * period_s_;
    s.n_joints = 6;
    s.t_ns = static_cast<int64_t>(std::llround(t * 1e9));
    for (int i = 0; i < 6; ++i) {
      s.q[i] = q_[i];
      s.qd[i] = qd_[i];
      s.current_A[i] = current0_[i] + viscous_ * qd_[i];
    }
    const bool loaded = t >= wrench_start_ && t < wrench_end_;
    for (int i = 0; i < 6; ++i) s.w_S[i] = loaded ? wrench_[i] : 0.0;
    s.w_S_t_ns = s.t_ns;
    s.g_r_measured = g_r_;
    s.robot_mode = stopped_ ? HAPTEL_ROBOT_STOPPED : active_ ? HAPTEL_ROBOT_RUNNING : HAPTEL_ROBOT_IDLE;
    s.safety_mode = HAPTEL_SAFETY_NORMAL;
    if (cycle_ - 1 == nan_at_) s.q[0] = std::numeric_limits<double>::quiet_NaN();
    if (pstop_at_ >= 0 && cycle_ - 1 >= pstop_at_) {
      stopped_ = true;
      s.safety_mode = HAPTEL_SAFETY_PROTECTIVE_STOP;
      std::snprintf(s.safety_detail, sizeof(s.safety_detail), "injected protective stop at cycle %lld",
                    static_cast<long long>(pstop_at_));
    }
    return HAPTEL_OK;
  }

  haptel_status write_command(const haptel_robot_command& c) override {
    if (!active_) return fail(HAPTEL_E_STATE, "commands are refused until activate()");
    if (c.mode == HAPTEL_CMD_STOP) {
      stop();
      return HAPTEL_OK;
    }
    for (int i = 0; i < 6; ++i) qd_cmd_[i] = c.mode == HAPTEL_CMD_JOINT_VELOCITY ? c.qd[i] : 0.0;
    g_r_ = c.g_r;
    return HAPTEL_OK;
  }

  void stop() noexcept override {
    stopped_ = true;
    qd_cmd_.fill(0.0);
  }

 private:
  haptel::sdk::Host host_;
  double period_s_ = 0.008;
  bool external_ = false;
  double lag_s_ = 0.02, viscous_ = 0, wrench_start_ = 0, wrench_end_ = 1e9;
  long long fault_at_ = -1, timeout_at_ = -1, nan_at_ = -1, pstop_at_ = -1;
  std::array<double, 6> q_{}, qd_{}, qd_cmd_{}, current0_{}, wrench_{};
  double g_r_ = 0;
  long long cycle_ = 0;
  bool configured_ = false, active_ = false, stopped_ = false;
  std::chrono::steady_clock::time_point next_packet_;
};

}  // namespace

HAPTEL_EXPORT_BACKEND(FakeBackend, "fake", "1.0.0")
