// The real-hardware backend: a UR5 (CB3 or e-Series) over RTDE and an ATI Net F/T wrist sensor over RDT.
//
//   configure  -- RTDE handshake and stream started, Net F/T streaming: read_state works, no program runs
//   activate   -- the URScript control program (control_script.cpp) is sent and reports ready; from the
//                 first write_command on it follows the commands, and stops the arm on its own when they
//                 stop coming (watchdog_s), when told to, or when the session's registers change hands
//   read_state -- blocks until the robot's next RTDE data package (the robot paces the loop: clock
//                 EXTERNAL); the latest F/T record rides along
//   stop       -- a STOP command through the registers and a stopj program on the script port: whichever
//                 path still works brings the arm to rest
// With hand: softhand_qb, the SoftHand (softhand/softhand_driver.hpp) is brought up first at configure;
// read_state takes its measurement, write_command sends it g_r, and stop leaves it holding (motor on,
// no new set points) so a grasped object is not dropped.
// Frames: q, qd, currents are UR's joint values (the model uses UR's joint angles without offsets, so no
// conversion); w_S is the ATI reading turned into the model's S (ft_rpy). The controller's base frame is
// Rot_z(pi) of base_link, which matters only for Cartesian values; this backend reads none.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>

#include "backend_config.hpp"
#include "control_script.hpp"
#include "dashboard.hpp"
#include "haptel/sdk/plugin.hpp"
#include "net.hpp"
#include "netft_client.hpp"
#include "rtde_client.hpp"
#include "script_sender.hpp"
#include "softhand_driver.hpp"
#include "ur_modes.hpp"

namespace haptel::ur_rtde {
namespace {

int64_t to_ns(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }

class UrRtdeBackend final : public sdk::Backend {
 public:
  UrRtdeBackend(const sdk::Host& host, const sdk::Params& p) : host_(host), cfg_(parse_config(p)) {}
  ~UrRtdeBackend() override {
    stop();
    if (ft_)
      host_.info("Net F/T: " + std::to_string(ft_->lost_total()) + " records lost, " +
                 std::to_string(ft_->link_error_records()) + " skipped for a passing link error, " +
                 std::to_string(ft_->latch_resets()) + " threshold latch resets");
    if (hand_)
      host_.info(hand_->describe() + ": " + std::to_string(hand_->replies()) + " measurements, " +
                 std::to_string(hand_->late_cycles()) + " cycles reused the previous one, " +
                 std::to_string(hand_->bad_checksums()) + " replies refused for their checksum, " +
                 std::to_string(hand_->write_drops()) + " writes dropped; left holding its position");
    hand_.reset();  // port closed, the motor left on
    ft_.reset();    // "stop streaming", thread joined
    rtde_.reset();  // PAUSE, socket closed
  }

  static std::span<const haptel_param_spec> params() { return param_specs(); }

  haptel_status configure(haptel_backend_info& info) override {
    if (!configured_) {
      if (const haptel_status st = connect(); st != HAPTEL_OK) {
        ft_.reset();
        rtde_.reset();
        hand_.reset();
        return st;
      }
      configured_ = true;
    }
    info.n_joints = 6;
    info.period_ns = to_ns(1.0 / rtde_->frequency_hz());
    info.clock = HAPTEL_CLOCK_EXTERNAL;
    info.capabilities = HAPTEL_CAP_CURRENTS | (ft_ ? HAPTEL_CAP_WRENCH : 0u);
    static const char* kNames[] = {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                                   "wrist_1_joint",      "wrist_2_joint",       "wrist_3_joint"};
    for (int i = 0; i < 6; ++i) std::snprintf(info.joint_names[i], HAPTEL_NAME_LEN, "%s", kNames[i]);
    return HAPTEL_OK;
  }

  haptel_status activate() override {
    if (!configured_) return fail(HAPTEL_E_STATE, "activate before configure");
    if (active_) return HAPTEL_OK;
    if (const haptel_status st = pull(to_ns(cfg_.read_timeout_s)); st != HAPTEL_OK) return st;
    if (haptel_safety_mode(last_.safety_mode) != HAPTEL_SAFETY_NORMAL)
      return fail(HAPTEL_E_FAULT, "cannot activate: the robot reports safety mode " +
                                      std::to_string(last_.safety_mode) + " (" + safety_mode_name(last_.safety_mode) +
                                      "); clear it on the teach pendant");
    if (last_.robot_mode != ur::kRobotModeRunning)
      return fail(HAPTEL_E_FAULT, "cannot activate: robot mode " + std::to_string(last_.robot_mode) + " (" +
                                      robot_mode_name(last_.robot_mode) +
                                      "); power the arm on and release the brakes first");

    if (const haptel_status st = check_remote_control(); st != HAPTEL_OK) return st;

    // A fresh session id: the program ignores register values that do not carry it (an earlier run's).
    session_ = static_cast<int32_t>((net::monotonic_ns() / 1000) % 2000000000) + 1;
    if (session_ == last_.program_session) ++session_;
    seq_ = 0;
    RtdeInputs idle;
    idle.mode = kModeIdle;
    idle.session = session_;
    if (rtde_->send(idle) != 0) return fail(HAPTEL_E_IO, rtde_->error());

    ControlScriptConfig sc;
    sc.register_base = rtde_->register_base();
    sc.session = session_;
    sc.accel_rad_s2 = cfg_.accel_rad_s2;
    sc.stop_accel_rad_s2 = cfg_.stop_accel_rad_s2;
    sc.step_s = 1.0 / rtde_->frequency_hz();
    sc.command_timeout_s = cfg_.watchdog_s;
    sc.rtde_watchdog_hz = 1.0 / (2.0 * cfg_.watchdog_s);  // the backstop fires after the program's own check
    // Listening before the program goes: what the controller says about it names a rejected program.
    std::optional<PrimaryListener> controller;
    if (cfg_.primary_port != 0) {
      try {
        controller.emplace(cfg_.rtde.host, cfg_.primary_port, cfg_.rtde.connect_timeout_s);
      } catch (const std::exception& e) {
        host_.warn(std::string("cannot listen to the controller's primary interface (a rejected program will "
                               "only show as a timeout): ") +
                   e.what());
      }
    }
    try {
      send_script(cfg_.rtde.host, cfg_.script_port, control_script(sc), cfg_.rtde.connect_timeout_s, 0.5);
    } catch (const std::exception& e) {
      return fail(HAPTEL_E_IO, e.what());
    }
    program_sent_ = true;
    stopped_ = false;
    ControllerWords said;  // what the controller said while the program started

    const int64_t deadline = net::monotonic_ns() + to_ns(cfg_.activate_timeout_s);
    for (;;) {
      if (const haptel_status st = pull(to_ns(cfg_.read_timeout_s)); st != HAPTEL_OK) {
        stop();
        return st;
      }
      if (last_.program_session == session_ && last_.program_state == kProgramWaiting &&
          last_.runtime_state == ur::kRuntimePlaying)
        break;
      if (controller)
        if (const std::string refused = controller_refusal(controller->poll(), &said); !refused.empty()) {
          stop();
          return fail(HAPTEL_E_FAULT, "the controller did not run the URScript control program sent to " +
                                          cfg_.rtde.host + ":" + std::to_string(cfg_.script_port) + ": " + refused);
        }
      if (haptel_safety_mode(last_.safety_mode) != HAPTEL_SAFETY_NORMAL) {
        stop();
        return fail(HAPTEL_E_FAULT, std::string("safety mode ") + safety_mode_name(last_.safety_mode) +
                                        " while the control program started");
      }
      if (net::monotonic_ns() > deadline) {
        stop();
        return fail(
            HAPTEL_E_TIMEOUT,
            "the URScript control program sent to " + cfg_.rtde.host + ":" + std::to_string(cfg_.script_port) +
                " did not report ready within " + std::to_string(cfg_.activate_timeout_s) + " s (runtime_state " +
                runtime_state_name(last_.runtime_state) +
                "; an e-Series robot must be in Remote Control mode; check the pendant's log for a script error)" +
                (said.said.empty() ? "" : "; the controller said: " + said.said));
      }
    }
    active_ = true;
    if (hand_) hand_->resume();
    return HAPTEL_OK;
  }

  haptel_status deactivate() override {
    if (active_) stop();
    active_ = false;
    stopped_ = false;  // back to "configured": the arm holds, no program runs
    return HAPTEL_OK;
  }

  haptel_status read_state(haptel_robot_state& s) override {
    if (!configured_) return fail(HAPTEL_E_STATE, "read_state before configure");
    if (const haptel_status st = pull(to_ns(cfg_.read_timeout_s)); st != HAPTEL_OK) return st;
    s.n_joints = 6;
    s.t_ns = std::llround(last_.timestamp_s * 1e9);
    for (int i = 0; i < HAPTEL_MAX_JOINTS; ++i) {
      s.q[i] = i < 6 ? last_.q[i] : 0.0;
      s.qd[i] = i < 6 ? last_.qd[i] : 0.0;
      s.current_A[i] = i < 6 ? last_.current_A[i] : 0.0;
    }
    if (ft_) {
      if (const uint32_t bad = ft_->fault_status(); bad != 0)
        return fail(HAPTEL_E_FAULT, "Net F/T status " + netft::describe_status(bad));
      const NetftSample f = ft_->latest();
      const int64_t age = net::monotonic_ns() - f.rx_ns;
      if (age > to_ns(cfg_.ft_timeout_s))
        return fail(HAPTEL_E_TIMEOUT, "no Net F/T record from " + cfg_.netft.host + " for " +
                                          std::to_string(age / 1000000) + " ms (limit " +
                                          std::to_string(std::llround(cfg_.ft_timeout_s * 1e3)) + " ms)");
      for (int i = 0; i < 6; ++i) s.w_S[i] = f.w_S[static_cast<std::size_t>(i)];
      s.w_S_t_ns = f.rx_ns + clock_offset_ns_;  // host receive time on the controller's clock
    } else {
      for (double& v : s.w_S) v = 0.0;
      s.w_S_t_ns = s.t_ns;
    }
    if (const haptel_status st = read_hand(s); st != HAPTEL_OK) return st;

    const bool program_ok = last_.program_session == session_ && last_.runtime_state == ur::kRuntimePlaying;
    s.robot_mode = stopped_                                                             ? HAPTEL_ROBOT_STOPPED
                   : active_ && program_ok && last_.robot_mode == ur::kRobotModeRunning ? HAPTEL_ROBOT_RUNNING
                                                                                        : HAPTEL_ROBOT_IDLE;
    s.safety_mode = haptel_safety_mode(last_.safety_mode);
    s.safety_detail[0] = '\0';
    if (s.safety_mode != HAPTEL_SAFETY_NORMAL) {
      std::snprintf(s.safety_detail, sizeof s.safety_detail, "UR safety_mode %d (%s)", last_.safety_mode,
                    safety_mode_name(last_.safety_mode));
    } else if (active_ && !stopped_) {
      // The program we rely on for motion (and for the watchdog) must be the one running.
      if (last_.program_session != session_) {
        s.safety_mode = HAPTEL_SAFETY_FAULT;
        std::snprintf(s.safety_detail, sizeof s.safety_detail, "control program replaced by another program");
      } else if (last_.runtime_state != ur::kRuntimePlaying) {
        s.safety_mode = HAPTEL_SAFETY_FAULT;
        if (last_.program_state == kProgramCommandTimeout)
          std::snprintf(s.safety_detail, sizeof s.safety_detail,
                        "watchdog: no command for %.0f ms, program stopped the arm", cfg_.watchdog_s * 1e3);
        else
          std::snprintf(s.safety_detail, sizeof s.safety_detail, "control program not running (runtime_state %s)",
                        runtime_state_name(last_.runtime_state));
      } else if (last_.robot_mode != ur::kRobotModeRunning) {
        s.safety_mode = HAPTEL_SAFETY_FAULT;
        std::snprintf(s.safety_detail, sizeof s.safety_detail, "robot mode %d (%s)", last_.robot_mode,
                      robot_mode_name(last_.robot_mode));
      }
    }
    return HAPTEL_OK;
  }

  haptel_status write_command(const haptel_robot_command& c) override {
    if (!active_) return fail(HAPTEL_E_STATE, "commands are refused until activate()");
    if (c.mode == HAPTEL_CMD_STOP) {
      stop();
      return HAPTEL_OK;
    }
    if (stopped_) return fail(HAPTEL_E_STATE, "the arm was stopped: deactivate() and activate() again to move");
    RtdeInputs in;
    in.session = session_;
    switch (c.mode) {
      case HAPTEL_CMD_HOLD:
        in.mode = kModeHold;
        break;
      case HAPTEL_CMD_JOINT_VELOCITY:
        in.mode = kModeVelocity;
        for (int i = 0; i < 6; ++i) {
          if (!std::isfinite(c.qd[i]) || std::fabs(c.qd[i]) > cfg_.qd_limit_rad_s) {
            stop();
            char b[128];
            std::snprintf(b, sizeof b,
                          "joint %d velocity %g rad/s is not finite or exceeds qd_limit_rad_s %g: arm stopped", i + 1,
                          c.qd[i], cfg_.qd_limit_rad_s);
            return fail(HAPTEL_E_INTERNAL, b);
          }
          in.qd[i] = c.qd[i];
        }
        break;
      default:
        stop();
        return fail(HAPTEL_E_INTERNAL, "unknown command mode " + std::to_string(c.mode) + ": arm stopped");
    }
    in.seq = next_seq();
    if (rtde_->send(in) != 0) {
      const std::string why = rtde_->error();
      stop();
      return fail(HAPTEL_E_IO, why);
    }
    if (hand_) {
      try {
        hand_->command(c.g_r);
      } catch (const std::exception& e) {
        stop();
        return fail(HAPTEL_E_IO, std::string("hand: ") + e.what() + ": arm stopped");
      }
    }
    return HAPTEL_OK;
  }

  void stop() noexcept override {
    if (hand_) hand_->hold();  // keeps what it grasps: no new set point, motor on
    if (active_) stopped_ = true;
    if (!program_sent_.exchange(false)) return;
    // 1. Through the registers: the program runs stopj and ends within one cycle.
    if (rtde_ && rtde_->connected()) {
      RtdeInputs in;
      in.mode = kModeStop;
      in.session = session_;
      in.seq = next_seq();
      (void)rtde_->send(in);
    }
    // 2. A stopj program on the script port: replaces the control program if the registers did not get
    // through (RTDE down, program stuck). Short timeouts: the robot may be unreachable.
    try {
      send_script(cfg_.rtde.host, cfg_.script_port, stop_script(cfg_.stop_accel_rad_s2),
                  std::min(0.2, cfg_.rtde.connect_timeout_s), 0.05);
    } catch (const std::exception& e) {
      host_.error(std::string("stop: could not send stopj to the script port: ") + e.what() +
                  " (the control program's watchdog stops the arm within watchdog_s)");
    } catch (...) {
    }
  }

 private:
  // A runtime exception (syntax errors included) or the program stopping after it started and before it
  // said ready (a program of an earlier run it replaced stops first): why the controller did not run the
  // program, in its own words; "" while neither came. Text messages are collected in *said.
  struct ControllerWords {
    std::string said;
    bool started = false;
  };
  static std::string controller_refusal(const std::vector<RobotMessage>& messages, ControllerWords* w) {
    for (const RobotMessage& m : messages) {
      if (m.kind == RobotMessage::kText) w->said += (w->said.empty() ? "" : "; ") + m.text;
      if (m.kind == RobotMessage::kRuntimeException) return m.describe();
      const bool ours = m.kind == RobotMessage::kKey && m.text == kControlProgramName;
      if (ours && m.title == "PROGRAM_XXX_STARTED") w->started = true;
      if (ours && m.title == "PROGRAM_XXX_STOPPED" && w->started)
        return "the program stopped before it reported ready" + (w->said.empty() ? "" : " (it said: " + w->said + ")");
    }
    return "";
  }

  // An e-Series controller ignores a program from the network unless the pendant is in Remote Control mode:
  // ask its dashboard server first, and say so. A CB3 has no such mode. A dashboard that cannot be asked
  // only costs the clear message (the ready timeout still catches an ignored program).
  haptel_status check_remote_control() {
    if (!rtde_->controller().e_series()) return HAPTEL_OK;
    const std::string where = cfg_.rtde.host + ":" + std::to_string(cfg_.dashboard_port);
    try {
      const std::string reply =
          dashboard_query(cfg_.rtde.host, cfg_.dashboard_port, "is in remote control", cfg_.rtde.connect_timeout_s);
      const RemoteControl rc = parse_remote_control(reply);
      if (rc == RemoteControl::kOff)
        return fail(HAPTEL_E_STATE, "cannot activate: the robot is in Local Control mode (dashboard server " + where +
                                        " says so); switch the teach pendant to Remote Control");
      if (rc == RemoteControl::kUnknown)
        host_.warn("dashboard server " + where + " answered '" + reply + "' to 'is in remote control'");
    } catch (const std::exception& e) {
      host_.warn(std::string("could not ask whether the robot is in Remote Control mode: ") + e.what());
    }
    return HAPTEL_OK;
  }

  // The hand first (a wrong port is found without touching the robot), then RTDE and the Net F/T box;
  // the first data package must arrive.
  haptel_status connect() {
    if (cfg_.hand_enabled) {
      try {
        hand_ = std::make_unique<softhand::SoftHandDriver>(cfg_.hand);
        hand_->configure();
      } catch (const softhand::SoftHandError& e) {
        return fail(e.config() ? HAPTEL_E_CONFIG : HAPTEL_E_IO, std::string("hand: ") + e.what());
      }
      host_.info(hand_->describe() + ": closed position " + std::to_string(hand_->position_limit()) +
                 " ticks, motor on");
    }
    auto log = [h = host_](int level, const std::string& m) { h.log(static_cast<haptel_log_level>(level), m); };
    try {
      rtde_ = std::make_unique<RtdeClient>(cfg_.rtde, log);
      rtde_->connect();
    } catch (const RtdeConfigError& e) {
      return fail(HAPTEL_E_CONFIG, e.what());
    } catch (const std::exception& e) {
      return fail(HAPTEL_E_IO, e.what());
    }
    if (const haptel_status st = pull(to_ns(std::max(cfg_.read_timeout_s, cfg_.rtde.connect_timeout_s)));
        st != HAPTEL_OK)
      return st;
    if (!cfg_.ft_enabled) return HAPTEL_OK;

    NetftConfig ft = cfg_.netft;
    if (cfg_.ft_read_calibration) {
      try {
        ft.calibration = netft::parse_netftapi2(
            net::http_get(ft.host, cfg_.ft_http_port, "/netftapi2.xml", cfg_.rtde.connect_timeout_s));
      } catch (const netft::CalibrationError& e) {
        return fail(HAPTEL_E_CONFIG, "Net F/T " + ft.host + ": " + e.what());
      } catch (const std::exception& e) {
        return fail(
            HAPTEL_E_IO,
            std::string("Net F/T calibration (set ft_read_calibration: false to use ft_counts_per_*): ") + e.what());
      }
    }
    host_.info("Net F/T " + ft.host + ": " + std::to_string(ft.calibration.counts_per_force) + " counts/" +
               ft.calibration.force_unit + ", " + std::to_string(ft.calibration.counts_per_torque) + " counts/" +
               ft.calibration.torque_unit);
    try {
      ft_ = std::make_unique<NetftClient>(ft, log);
      ft_->start();
    } catch (const std::exception& e) {
      return fail(HAPTEL_E_IO, e.what());
    }
    if (!ft_->wait_first(std::max(cfg_.ft_timeout_s, cfg_.rtde.connect_timeout_s)))
      return fail(HAPTEL_E_TIMEOUT,
                  "no RDT record from Net F/T " + ft.host + ":" + std::to_string(ft.port) + " within " +
                      std::to_string(std::max(cfg_.ft_timeout_s, cfg_.rtde.connect_timeout_s)) + " s");
    if (cfg_.ft_box_bias) {
      if (!ft_->bias_box(std::max(cfg_.ft_timeout_s, cfg_.rtde.connect_timeout_s)))
        return fail(HAPTEL_E_TIMEOUT, "no Net F/T record after the box's bias command (0x0042)");
      host_.info("Net F/T " + ft.host + ": tared with the box's bias command (0x0042)");
    }
    return HAPTEL_OK;
  }

  // The hand's newest measurement into the state (asking for the next one); NaN when there is no hand.
  haptel_status read_hand(haptel_robot_state& s) {
    s.g_r_measured = s.hand_current_A = std::numeric_limits<double>::quiet_NaN();
    if (!hand_) return HAPTEL_OK;
    try {
      hand_->poll();
    } catch (const std::exception& e) {
      return fail(HAPTEL_E_IO, std::string("hand: ") + e.what());
    }
    s.g_r_measured = hand_->reading().closure;
    s.hand_current_A = hand_->reading().current_A;
    return HAPTEL_OK;
  }

  // The next command sequence number: +1 per package, positive, wrapping before int32 overflows.
  int32_t next_seq() {
    int32_t cur = seq_.load();
    int32_t nxt = 0;
    do {
      nxt = cur == std::numeric_limits<int32_t>::max() ? 1 : cur + 1;
    } while (!seq_.compare_exchange_weak(cur, nxt));
    return nxt;
  }

  // Reads the next data package into last_ and maps the client's result onto a status.
  haptel_status pull(int64_t timeout_ns) {
    if (!rtde_) return fail(HAPTEL_E_STATE, "not connected");
    switch (rtde_->read(last_, timeout_ns)) {
      case RtdeClient::Result::kOk:
        break;
      case RtdeClient::Result::kTimeout:
        return fail(HAPTEL_E_TIMEOUT, rtde_->error());
      case RtdeClient::Result::kClosed:
      case RtdeClient::Result::kError:
        return fail(HAPTEL_E_IO, rtde_->error());
    }
    // Controller clock minus host clock, from the least-delayed packages: a receive delay only lowers the
    // candidate, so a slowly decaying maximum tracks the true offset (and clock drift, up to 1.25 ms/s).
    const int64_t candidate = std::llround(last_.timestamp_s * 1e9) - last_.rx_ns;
    clock_offset_ns_ = have_offset_ ? std::max(candidate, clock_offset_ns_ - 10'000) : candidate;
    have_offset_ = true;
    return HAPTEL_OK;
  }

  sdk::Host host_;
  BackendConfig cfg_;
  std::unique_ptr<RtdeClient> rtde_;
  std::unique_ptr<NetftClient> ft_;
  std::unique_ptr<softhand::SoftHandDriver> hand_;
  RtdeState last_;
  bool configured_ = false;
  std::atomic<bool> active_{false}, stopped_{false}, program_sent_{false};
  std::atomic<int32_t> session_{0}, seq_{0};  // stop() may come from another thread
  int64_t clock_offset_ns_ = 0;
  bool have_offset_ = false;
};

}  // namespace
}  // namespace haptel::ur_rtde

HAPTEL_EXPORT_BACKEND(haptel::ur_rtde::UrRtdeBackend, "ur_rtde", "0.1.0")
