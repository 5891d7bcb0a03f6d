// The `bullet` backend plug-in: a simulated UR5 with the ATI Gamma wrist sensor and the soft hand in a
// cluttered scene, behind the same C ABI as the real robot. Clock STEPPED: every read_state() advances
// the world by one control period (physics steps of 1/physics_hz) under the last command, then reports
// what a UR reports: q, q̇, motor currents, plus the wrist wrench, the hand closure and the safety mode.
//
// Motor currents: I_j = (τ_servo,j + n_j) / K_τ,true,j, with τ_servo the servo torque the physics
// applied (averaged over the period's physics steps) and n_j Gaussian. The physics applies the joint
// friction −F(q̇) separately, so τ_servo = link-side torque + friction: the currents carry τ_motor +
// friction exactly as a real drive's do. The estimator's K_τ and friction are the *_nominal values.
//
// Wrist sensor sign convention (used by Eq. 7–8): w_S is the wrench the hand side exerts on the sensor,
// in S, about S's origin. A hand of mass m at rest reads f_S = R_B_Sᵀ (m g_B) plus the bias.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>

#include "arm_servo.hpp"
#include "async_camera.hpp"  // the wrist camera: its own thread, its module loaded on demand
#include "backend_config.hpp"
#include "haptel/scene/scene.hpp"
#include "haptel/sdk/output_file.hpp"
#include "haptel/sdk/plugin.hpp"
#include "haptel/sdk/random.hpp"
#include "joint_friction.hpp"
#include "protective_stop.hpp"
#include "robot_spec.hpp"
#include "simulation.hpp"
#include "soft_hand.hpp"

namespace haptel::bullet {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Start pose when neither the scene nor the parameters give one: the shipped scenes' (hand 0.42 m above
// the table, palm down, fingers along +x of B).
constexpr std::array<double, 6> kReadyPose{0.0, -1.5708, 1.5708, 0.0, 1.5708, -1.5708};
// The frame id of the wrist camera's /camera messages (OpenCV convention, wrist_camera.hpp).
constexpr const char* kCameraFrameId = "camera";

// An existing file: `path` as given (absolute or relative to the working folder), else relative to each
// of `bases` in turn. Returns "" if none exists.
std::string resolve_file(const std::string& path, std::initializer_list<fs::path> bases) {
  if (path.empty()) return "";
  std::error_code ec;
  if (fs::exists(path, ec)) return fs::absolute(path, ec).string();
  if (fs::path(path).is_absolute()) return "";
  for (const auto& b : bases)
    if (!b.empty() && fs::exists(b / path, ec)) return (b / path).string();
  return "";
}

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

class BulletBackend final : public sdk::Backend {
 public:
  BulletBackend(const sdk::Host& host, const sdk::Params& p)
      : host_(host),
        cfg_(parse_backend_config(p)),
        noise_q_(host.seed() ^ 0x51ull),
        noise_i_(host.seed() ^ 0xA3ull),
        noise_w_(host.seed() ^ 0x7Full) {
    dt_ns_ = static_cast<int64_t>(std::llround(1e9 / cfg_.physics_hz));
    substeps_ = static_cast<int>(std::llround(cfg_.period_s * cfg_.physics_hz));
    sensor_every_ = std::max(1, static_cast<int>(std::llround(cfg_.physics_hz / cfg_.sensor_rate_hz)));
    message_.reserve(200);
  }

  ~BulletBackend() override { finish_outputs(); }

  static std::span<const haptel_param_spec> params() { return backend_params(); }

  haptel_status configure(haptel_backend_info& info) override {
    if (sim_) return fail(HAPTEL_E_STATE, "configure: already configured");
    try {
      build();
    } catch (const RobotError& e) {
      return fail(HAPTEL_E_CONFIG, e.what());
    } catch (const scene::SceneError& e) {
      return fail(HAPTEL_E_CONFIG, e.what());
    } catch (const CameraError& e) {
      return fail(HAPTEL_E_CONFIG, std::string("camera: ") + e.what());
    }
    info.n_joints = 6;
    info.period_ns = dt_ns_ * substeps_;
    info.clock = HAPTEL_CLOCK_STEPPED;
    info.capabilities = HAPTEL_CAP_CURRENTS | HAPTEL_CAP_WRENCH | HAPTEL_CAP_GROUND_TRUTH;
    for (int j = 0; j < 6; ++j) {
      const auto& b =
          sim_->spec().bodies[static_cast<std::size_t>(sim_->spec().arm_joints[static_cast<std::size_t>(j)])];
      std::snprintf(info.joint_names[j], HAPTEL_NAME_LEN, "%s", b.joint_name.c_str());
    }
    return HAPTEL_OK;
  }

  haptel_status activate() override {
    if (!sim_) return fail(HAPTEL_E_STATE, "activate: configure first");
    if (stopped_) return fail(HAPTEL_E_STATE, "activate: the robot was stopped; a stopped simulation stays stopped");
    if (camera_settings_ && !camera_) {
      const sdk::Host host = host_;  // the view's /camera: each rendered frame, no extra ones
      camera_ = std::make_unique<AsyncCamera>(
          *camera_settings_, camera_max_drawables_, [host](int64_t t_ns, int width, int height, const uint8_t* rgb) {
            const auto w = static_cast<uint32_t>(width);
            host.publish_image(kCameraFrameId, t_ns, w, static_cast<uint32_t>(height), 3 * w, rgb);
          });
    }
    active_ = true;
    servo_->hold_at(current_q());
    servo_->command(ArmServo::Mode::Hold, {});
    return HAPTEL_OK;
  }

  haptel_status deactivate() override {
    if (active_) servo_->command(ArmServo::Mode::Hold, {});
    active_ = false;
    finish_outputs();  // the trial is over: close the video, write the last frame
    log_profile();     // after the camera's thread has finished: its figures are final
    return HAPTEL_OK;
  }

  void stop() noexcept override {
    stopped_ = true;
    if (servo_ && sim_) servo_->brake(current_q());
  }

  haptel_status write_command(const haptel_robot_command& cmd) override {
    if (!active_)
      return fail(HAPTEL_E_STATE, "write_command: the backend is not active (commands are refused until activate)");
    for (int j = 0; j < 6; ++j)
      if (!std::isfinite(cmd.qd[j]))
        return fail(HAPTEL_E_CONFIG, "write_command: qd[" + std::to_string(j) + "] is not finite");
    if (!std::isfinite(cmd.g_r)) return fail(HAPTEL_E_CONFIG, "write_command: g_r is not finite");
    g_r_cmd_ = std::clamp(cmd.g_r, 0.0, 1.0);
    if (pstop_->tripped() || stopped_) {
      if (cmd.mode == HAPTEL_CMD_JOINT_VELOCITY) {
        bool moving = false;
        for (int j = 0; j < 6; ++j) moving = moving || cmd.qd[j] != 0.0;
        if (moving)
          return fail(HAPTEL_E_FAULT,
                      pstop_->tripped() ? std::string("protective stop: ") + pstop_->detail() : "the robot is stopped");
      }
      return HAPTEL_OK;
    }
    std::array<double, 6> qd{};
    for (std::size_t j = 0; j < 6; ++j) qd[j] = cmd.qd[j];
    switch (cmd.mode) {
      case HAPTEL_CMD_HOLD:
        servo_->command(ArmServo::Mode::Hold, {});
        break;
      case HAPTEL_CMD_JOINT_VELOCITY:
        servo_->command(ArmServo::Mode::Velocity, qd);
        break;
      case HAPTEL_CMD_STOP:
        servo_->brake(current_q());
        break;
      default:
        return fail(HAPTEL_E_CONFIG, "write_command: unknown mode " + std::to_string(cmd.mode));
    }
    return HAPTEL_OK;
  }

  haptel_status read_state(haptel_robot_state& s) override {
    if (!sim_) return fail(HAPTEL_E_STATE, "read_state: configure first");
    const auto t0 = Clock::now();
    tau_sum_.fill(0.0);
    n_agg_ = 0;
    for (int k = 0; k < substeps_; ++k) physics_step();
    const double inv = 1.0 / substeps_;
    s.n_joints = 6;
    s.t_ns = steps_ * dt_ns_;
    for (int j = 0; j < HAPTEL_MAX_JOINTS; ++j) {
      s.q[j] = s.qd[j] = s.current_A[j] = 0.0;
      if (j >= 6) continue;
      const auto i = static_cast<std::size_t>(j);
      s.q[j] = sim_->q(j) + noise_q_.gaussian(cfg_.q_noise);
      s.qd[j] = sim_->qd(j) + noise_q_.gaussian(cfg_.qd_noise);
      s.current_A[j] = tau_sum_[i] * inv / cfg_.k_tau_true[i] + noise_i_.gaussian(cfg_.current_noise);
    }
    for (int k = 0; k < 6; ++k) s.w_S[k] = w_S_sample_[static_cast<std::size_t>(k)];
    s.w_S_t_ns = w_S_t_ns_;
    s.g_r_measured = g_r_;
    s.hand_current_A = synergy_current_A(sim_->hand_tendon_torque());
    s.robot_mode = stopped_ ? HAPTEL_ROBOT_STOPPED : active_ ? HAPTEL_ROBOT_RUNNING : HAPTEL_ROBOT_IDLE;
    s.safety_mode = pstop_->tripped() ? HAPTEL_SAFETY_PROTECTIVE_STOP : HAPTEL_SAFETY_NORMAL;
    std::snprintf(s.safety_detail, sizeof s.safety_detail, "%s", pstop_->tripped() ? pstop_->detail() : "");
    finish_contacts();
    maybe_render();
    wall_read_s_ += seconds_since(t0);
    ++periods_;
    return HAPTEL_OK;
  }

  uint32_t true_contacts(haptel_true_contact* out, uint32_t max) override {
    uint32_t n = 0;
    for (std::size_t i = 0; i < n_agg_ && n < max; ++i) {
      const Aggregate& a = agg_[i];
      haptel_true_contact& c = out[n++];
      std::snprintf(c.link, HAPTEL_NAME_LEN, "%s", sim_->spec().bodies[static_cast<std::size_t>(a.body)].name.c_str());
      std::snprintf(c.other, HAPTEL_NAME_LEN, "%s", sim_->object_name(a.object).c_str());
      for (int k = 0; k < 3; ++k) {
        c.p_B[k] = a.p[k];
        c.n_B[k] = a.n[k];
        c.f_B[k] = a.f[k];
      }
    }
    return n;
  }

  haptel_status task_state(haptel_task_state& out) override {
    out.has_task = sim_ && sim_->has_target() ? 1 : 0;
    out.object_held = 0;
    out.object_height_m = 0.0;
    out.object_p_B[0] = out.object_p_B[1] = out.object_p_B[2] = 0.0;
    if (!out.has_task) return HAPTEL_OK;
    out.object_held = sim_->target_held() ? 1 : 0;
    out.object_height_m = sim_->target_height_above_table();
    const Eigen::Vector3d p = sim_->T_B_object(sim_->target_index()).translation();
    for (int k = 0; k < 3; ++k) out.object_p_B[k] = p[k];
    return HAPTEL_OK;
  }

 private:
  // A true contact summed over one control period, per (robot link, other body).
  struct Aggregate {
    int body = -1, object = 0;
    Eigen::Vector3d f = Eigen::Vector3d::Zero(), p = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Zero();
    double weight = 0.0;
  };

  std::array<double, 6> current_q() const {
    std::array<double, 6> q{};
    for (int j = 0; j < 6; ++j) q[static_cast<std::size_t>(j)] = sim_->q(j);
    return q;
  }

  void build() {
    const fs::path host_urdf = host_.urdf_path(), host_scene = host_.scene_path();
    const fs::path asset_dir = host_urdf.empty() ? fs::path() : host_urdf.parent_path().parent_path();
    std::string urdf = host_.urdf_path();
    if (!cfg_.urdf_param.empty()) {
      urdf = resolve_file(cfg_.urdf_param, {asset_dir, asset_dir / "urdf"});
      if (urdf.empty()) throw RobotError("urdf: file '" + cfg_.urdf_param + "' not found");
    }
    std::string scene_file = host_.scene_path();
    if (!cfg_.scene_param.empty()) {
      scene_file = resolve_file(cfg_.scene_param, {host_scene.parent_path(), asset_dir / "scenes", asset_dir});
      if (scene_file.empty()) throw scene::SceneError("scene: file '" + cfg_.scene_param + "' not found");
    }
    scene::Scene scene = scene_file.empty() ? scene::empty_scene() : scene::load_scene(scene_file);

    RobotSpec spec = load_urdf(urdf);
    if (spec.arm_joints.size() != 6)
      throw RobotError(urdf + ": expected the 6 movable joints of a UR5, found " +
                       std::to_string(spec.arm_joints.size()));
    const int hand = spec.find("hand");
    if (hand < 0) throw RobotError(urdf + ": no 'hand' link (the soft hand is built on it)");
    const BodySpec& hand_urdf = spec.bodies[static_cast<std::size_t>(hand)];
    SoftHandParams hp;
    hp.mass_kg = cfg_.hand_mass_true >= 0.0 ? cfg_.hand_mass_true : hand_urdf.mass * (1.0 + cfg_.mismatch);
    hp.cog_E = cfg_.hand_cog_true.empty()
                   ? Eigen::Vector3d(hand_urdf.com_L + Eigen::Vector3d(0.002, -0.002, 0.004))
                   : Eigen::Vector3d(cfg_.hand_cog_true[0], cfg_.hand_cog_true[1], cfg_.hand_cog_true[2]);
    hp.wrist_stiffness = cfg_.wrist_stiffness;
    hp.wrist_damping = cfg_.wrist_damping;
    hp.finger_stiffness = cfg_.finger_stiffness;
    hp.finger_damping = cfg_.finger_damping;
    hp.finger_max_torque = cfg_.finger_max_torque;
    SoftHandLayout layout = add_soft_hand(spec, hp);

    // The servo's limits come from the URDF (or the effort_limits parameter).
    ArmServo::Limits limits;
    for (std::size_t j = 0; j < 6; ++j) {
      const BodySpec& b = spec.bodies[static_cast<std::size_t>(spec.arm_joints[j])];
      limits.velocity[j] = b.velocity_limit;
      effort_[j] = cfg_.effort_limits.empty() ? b.effort_limit : cfg_.effort_limits[j];
      friction_[j] = {cfg_.friction_L_true[j], cfg_.friction_viscous_true[j], 50.0};
    }
    limits.max_accel = cfg_.max_joint_accel;
    limits.brake_decel = cfg_.brake_decel;
    limits.position_gain = cfg_.servo_position_gain;
    servo_ = std::make_unique<ArmServo>(limits);
    pstop_ = std::make_unique<ProtectiveStopMonitor>(
        ProtectiveStopMonitor::Limits{cfg_.ee_force_limit, cfg_.torque_limits, cfg_.pstop_filter_s});

    std::vector<double> q0(kReadyPose.begin(), kReadyPose.end());
    if (scene.q0) q0.assign(scene.q0->begin(), scene.q0->end());
    if (!cfg_.q0.empty()) q0 = cfg_.q0;

    SimSettings settings;
    settings.dt = 1.0 / cfg_.physics_hz;
    settings.solver_iterations = cfg_.solver_iterations;
    // The servo's inverse-inertia columns every step: solved against columns up to a period old, the
    // impulses it reports (the motor currents) are not the torques the motion needed, by 1.5 % of joint
    // 1's inertial torque and 4-5 % of joint 5's in a brisk motion, which a dynamic calibration reads as
    // a wrong K_tau. Costs 0.1 ms of physics per period.
    settings.servo_refresh_steps = 1;
    sim_ = std::make_unique<Simulation>(std::move(spec), std::move(layout), std::move(scene), settings);
    sim_->reset_arm(q0);
    servo_->hold_at(current_q());
    for (const auto& o : sim_->overlaps(0.001)) host_.warn("scene starts with bodies inside each other: " + o);
    agg_.resize(128);

    if (cfg_.camera) {
      camera_body_ = sim_->body_index(cfg_.camera_link);
      if (camera_body_ < 0) throw RobotError("camera_link: no robot link named '" + cfg_.camera_link + "'");
      T_L_cam_ = Eigen::Isometry3d::Identity();
      T_L_cam_.translation() = cfg_.camera_xyz;
      T_L_cam_.linear() = (Eigen::AngleAxisd(cfg_.camera_rpy.z(), Eigen::Vector3d::UnitZ()) *
                           Eigen::AngleAxisd(cfg_.camera_rpy.y(), Eigen::Vector3d::UnitY()) *
                           Eigen::AngleAxisd(cfg_.camera_rpy.x(), Eigen::Vector3d::UnitX()))
                              .toRotationMatrix();
      CameraSettings cs;
      cs.width = cfg_.camera_width;
      cs.height = cfg_.camera_height;
      cs.fov_y_deg = cfg_.camera_fov_deg;
      cs.fps = cfg_.camera_rate_hz;
      const std::string out = host_.out_dir();
      if (!out.empty()) {
        cs.video_path = (fs::path(out) / cfg_.camera_video).string();
        cs.png_path = (fs::path(out) / "camera.png").string();
        try {  // refused now, before the run, rather than when the camera opens them
          sdk::check_output_path(cs.video_path);
          sdk::check_output_path(cs.png_path);
        } catch (const sdk::OutputFileError& e) {
          throw CameraError(e.what());
        }
      }
      drawables_.reserve(128);
      sim_->drawables(drawables_);
      // The camera's thread starts at activation: it begins by loading the camera module (OpenCV's
      // ~240 libraries), which holds the dynamic loader's lock for ~0.25 s, and every thread the host's
      // other plug-ins create while they start (after this configure) would wait for it.
      camera_settings_ = cs;
      camera_max_drawables_ = 2 * drawables_.size() + 16;
      frame_every_ = std::max<int64_t>(1, std::llround(1e9 / cfg_.camera_rate_hz));
      // Announced now, before the run, so the view advertises a /camera channel for the frames to come.
      host_.publish_image(kCameraFrameId, 0, static_cast<uint32_t>(cs.width), static_cast<uint32_t>(cs.height),
                          3 * static_cast<uint32_t>(cs.width), nullptr);
    }
    host_.info("world built: " + std::to_string(sim_->spec().bodies.size()) + " robot bodies, " +
               std::to_string(sim_->scene().objects.size()) + " scene objects, " + std::to_string(substeps_) +
               " physics steps of " + std::to_string(dt_ns_ / 1000) + " us per period");
  }

  // One physics step: servo → friction → hand → Bullet → sensor, protective stop, ground truth.
  void physics_step() {
    const double dt = sim_->dt();
    const double t = static_cast<double>(steps_ * dt_ns_) * 1e-9;
    const std::array<double, 6> q = current_q();
    if (pstop_->tripped() && servo_->mode() != ArmServo::Mode::Brake) servo_->brake(q);
    const auto& v_target = servo_->update(dt, q);
    for (int j = 0; j < 6; ++j) {
      const auto i = static_cast<std::size_t>(j);
      sim_->set_servo(j, v_target[i], effort_[i]);
      sim_->add_arm_torque(j, -friction_[i].torque(sim_->qd(j)));
    }
    // The synergy motor runs towards the commanded closure at its speed limit.
    const double dg = dt / cfg_.hand_close_time_s;
    g_r_ += std::clamp(g_r_cmd_ - g_r_, -dg, dg);
    sim_->set_hand_closure(g_r_);

    const auto t_phys = Clock::now();
    sim_->step(t);
    wall_physics_s_ += seconds_since(t_phys);
    ++steps_;

    for (int j = 0; j < 6; ++j) tau_sum_[static_cast<std::size_t>(j)] += sim_->motor_torque(j);
    if (steps_ % sensor_every_ == 0) {
      const Vector6 w = sim_->sensor_wrench_S();
      for (std::size_t k = 0; k < 6; ++k)
        w_S_sample_[k] = w[static_cast<Eigen::Index>(k)] + cfg_.sensor_bias[k] +
                         noise_w_.gaussian(k < 3 ? cfg_.sensor_noise_force : cfg_.sensor_noise_torque);
      w_S_t_ns_ = steps_ * dt_ns_;
    }
    std::array<double, 6> tau_ext{};
    for (std::size_t j = 0; j < 6; ++j) tau_ext[j] = sim_->external_torques()[j];
    if (cfg_.protective_stop && pstop_->update(dt, sim_->end_effector_force_B().norm(), tau_ext)) {
      // Into a buffer reserved at construction: the cycle does not allocate, not even for this.
      char line[160];
      std::snprintf(line, sizeof line, "protective stop at t = %.3f s: %s", t, pstop_->detail());
      message_.assign(line);
      host_.warn(message_);
    }
    accumulate_contacts();
    contact_points_ += static_cast<int64_t>(sim_->contacts().size());
  }

  void accumulate_contacts() {
    for (const auto& c : sim_->contacts()) {
      const int body = report_body(c.body);
      std::size_t i = 0;
      while (i < n_agg_ && !(agg_[i].body == body && agg_[i].object == c.object)) ++i;
      if (i == n_agg_) {
        if (n_agg_ == agg_.size()) continue;  // more distinct pairs than slots: keep the first ones
        agg_[i] = Aggregate{};
        agg_[i].body = body;
        agg_[i].object = c.object;
        ++n_agg_;
      }
      Aggregate& a = agg_[i];
      const double w = c.f_B.norm();
      a.f += c.f_B;
      a.p += w * c.p_B;
      a.n += w * c.n_B;
      a.weight += w;
    }
  }

  // Turns the period's sums into means: force averaged over the period's steps, point and normal
  // weighted by force.
  void finish_contacts() {
    const double inv = 1.0 / substeps_;
    for (std::size_t i = 0; i < n_agg_; ++i) {
      Aggregate& a = agg_[i];
      a.f *= inv;
      if (a.weight > 0) a.p /= a.weight;
      if (a.n.norm() > 0) a.n.normalize();
    }
  }

  int report_body(int body) {
    const auto& bodies = sim_->spec().bodies;
    const auto& name = bodies[static_cast<std::size_t>(body)].report_name;
    if (name == bodies[static_cast<std::size_t>(body)].name) return body;
    const int r = sim_->spec().find(name);
    return r >= 0 ? r : body;
  }

  void maybe_render() {
    if (!camera_) return;
    const int64_t t_ns = steps_ * dt_ns_;
    if (t_ns < next_frame_ns_) return;
    next_frame_ns_ += frame_every_;
    drawables_.clear();
    sim_->drawables(drawables_);
    camera_->submit(drawables_, sim_->T_B_L(camera_body_) * T_L_cam_, t_ns);
  }

  void finish_outputs() noexcept {
    try {
      if (camera_) camera_->finish();
    } catch (...) {
    }
  }

  void log_profile() {
    if (periods_ == 0) return;
    char line[400];
    const double per_step_us = steps_ > 0 ? 1e6 * wall_physics_s_ / static_cast<double>(steps_) : 0.0;
    // Render and encode run on the camera's thread; what the simulation thread lost to the camera is
    // the time it waited for it.
    const double render = camera_ ? camera_->render_seconds() : 0.0, encode = camera_ ? camera_->encode_seconds() : 0.0;
    const double camera_wait = camera_ ? camera_->wait_seconds() : 0.0;
    std::snprintf(
        line, sizeof line,
        "profile: %lld physics steps, %.1f s simulated in %.3f s wall; physics %.3f s (%.1f us/step), camera render "
        "%.3f s + "
        "video %.3f s (%d frames), bookkeeping %.3f s; %d of %zu objects awake; %.1f robot contact points per step",
        static_cast<long long>(steps_), static_cast<double>(steps_ * dt_ns_) * 1e-9, wall_read_s_, wall_physics_s_,
        per_step_us, render, encode, camera_ ? camera_->frames() : 0, wall_read_s_ - wall_physics_s_ - camera_wait,
        sim_->awake_objects(), sim_->scene().objects.size(),
        steps_ > 0 ? static_cast<double>(contact_points_) / static_cast<double>(steps_) : 0.0);
    host_.info(line);
    // Also beside the trial's other outputs, for tools that time whole trials (haptel bench sim --runtime).
    if (!host_.out_dir().empty()) {
      try {
        sdk::write_file_atomically((fs::path(host_.out_dir()) / "bullet_profile.txt").string(),
                                   std::string(line) + "\n");
      } catch (const sdk::OutputFileError& e) {
        host_.warn(e.what());
      }
    }
  }

  sdk::Host host_;
  BackendConfig cfg_;
  sdk::Xoshiro256ss noise_q_, noise_i_, noise_w_;  // q and q̇, currents, wrist wrench: one stream each
  int64_t dt_ns_ = 1000000;
  int substeps_ = 8;
  int sensor_every_ = 1;
  std::unique_ptr<Simulation> sim_;
  std::unique_ptr<ArmServo> servo_;
  std::unique_ptr<ProtectiveStopMonitor> pstop_;
  std::array<double, 6> effort_{};
  std::array<JointFriction, 6> friction_{};
  bool active_ = false, stopped_ = false;
  double g_r_cmd_ = 0.0, g_r_ = 0.0;
  int64_t steps_ = 0;
  int64_t periods_ = 0;
  std::array<double, 6> tau_sum_{};
  std::array<double, 6> w_S_sample_{};
  int64_t w_S_t_ns_ = 0;
  std::vector<Aggregate> agg_;
  std::size_t n_agg_ = 0;
  // Camera.
  std::optional<CameraSettings> camera_settings_;  // set when the camera is on; its thread starts at activate()
  std::size_t camera_max_drawables_ = 0;
  std::unique_ptr<AsyncCamera> camera_;
  int camera_body_ = -1;
  Eigen::Isometry3d T_L_cam_ = Eigen::Isometry3d::Identity();
  std::vector<Drawable> drawables_;
  int64_t next_frame_ns_ = 0, frame_every_ = 100000000;
  // Profile.
  double wall_read_s_ = 0.0, wall_physics_s_ = 0.0;
  int64_t contact_points_ = 0;  // robot contact points summed over the physics steps
  std::string message_;         // a log line written inside the cycle (capacity reserved)
};

}  // namespace
}  // namespace haptel::bullet

HAPTEL_EXPORT_BACKEND(haptel::bullet::BulletBackend, "bullet", "0.1.0")
