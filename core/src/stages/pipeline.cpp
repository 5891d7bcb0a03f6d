// One control cycle of the paper's chain; see pipeline.hpp for the order and stage_config.hpp for the
// parameters. Kinematics are computed once per cycle and shared: T_B_E and J_B_E from the model, T_B_S
// and J_B_S from them through the constant tip->sensor transform (both are fixed to the last link).
#include "stages/pipeline.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "stages/clutch.hpp"
#include "stages/estimator_static.hpp"
#include "stages/grasp_map.hpp"
#include "stages/haptic_map.hpp"
#include "stages/ik_dls.hpp"
#include "stages/limits.hpp"
#include "stages/momentum_observer.hpp"
#include "stages/pose_map.hpp"
#include "stages/safety_monitor.hpp"
#include "stages/stage_config.hpp"

namespace haptel::stages {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Vector6 vec6(const double* x) { return Eigen::Map<const Vector6>(x); }

Matrix3d skew(const Vector3d& v) {
  Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

// The tracker's pose, column-major 4x4, with its rotation re-orthonormalised (trackers and recordings
// hand over slightly non-orthonormal matrices). Returns false if it is not finite.
bool hand_pose(const double* T, Isometry3d& out) {
  const Eigen::Map<const Eigen::Matrix4d> m(T);
  if (!m.allFinite()) return false;
  Eigen::Quaterniond q(Matrix3d(m.topLeftCorner<3, 3>()));
  if (!(q.norm() > 1e-9)) return false;
  q.normalize();
  out.setIdentity();
  out.linear() = q.toRotationMatrix();
  out.translation() = m.topRightCorner<3, 1>();
  return true;
}

void put_pose(log::LogRow& row, int offset, const Isometry3d& T) {
  Eigen::Quaterniond q(T.linear());
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // one sign for the log: w >= 0
  row.put(offset, T.translation(), 3);
  row.put(offset + 3, q.coeffs(), 4);  // Eigen's coeffs() order is x y z w
}

}  // namespace

struct Pipeline::Impl {
  Impl(const config::Values& values, const model::RobotModel& m)
      : model(m), cfg(read_pipeline_config(values)), estimator(cfg.estimation), observer(cfg.observer) {
    // Sensor and tip ride on the last link (fixed joints after wrist 3), so T_E_S is constant.
    T_E_S = model.T_S_E().inverse(Eigen::Isometry);
    // Eq. 7-8 must use the hand that g(q) includes, or a resting hand would show up as a contact.
    const double tol = 1e-9;
    if (std::abs(model.hand_mass_kg() - cfg.estimation.hand_mass) > tol ||
        (model.hand_cog_E() - cfg.hand_cog_E).norm() > tol)
      throw config::ConfigError("robot.hand_mass, robot.hand_cog: the robot model was built with another hand (" +
                                std::to_string(model.hand_mass_kg()) +
                                " kg); build it from stages::model_spec_from_config()");
    if ((model.spec().gravity_B - cfg.estimation.g_B).norm() > tol)
      throw config::ConfigError("robot.gravity: the robot model was built with another gravity vector; build it "
                                "from stages::model_spec_from_config()");
    cfg.estimation.r_H_S = model.hand_cog_S();  // Eq. 8's r_H: sensor origin -> hand CoG, in S
    estimator = StaticEstimator(cfg.estimation);
    // The observer's model ends at the sensor: what lies beyond it (the hand's weight, its inertia, the
    // soft wrist's swing, hand contacts) is measured by the sensor as one load on the arm. With the hand
    // in the model as well, its inertial force would be counted twice (once in M q̈, once in w_S) and every
    // acceleration of the hand would show on the arm channel.
    if (cfg.estimator == EstimatorKind::MomentumObserver) arm_model.emplace(model.with_hand_mass(0.0));
    // The contact_link map's point per joint: the centre of mass of the link that joint moves.
    const auto& links = model.links();
    for (int i = 0; i < kJoints; ++i)
      for (std::size_t l = 0; l < links.size(); ++l)
        if (links[l].joint_index == i) {
          link_of_joint[static_cast<std::size_t>(i)] = l;
          cog_of_joint[static_cast<std::size_t>(i)] = model.link_cog(l);
          break;
        }
    model.link_poses(Vector6::Zero(), link_poses);  // sizes the scratch vector once
    if (cfg.estimation.arm_wrench_map == ArmWrenchMap::ContactPoint) locator.emplace(make_locator());
    // Joint limits: the URDF's position and velocity limits, and the configured speed limit if lower.
    const auto& jl = model.joint_limits();
    if (static_cast<int>(jl.size()) != kJoints)
      throw config::ConfigError("robot.urdf: expected a chain of 6 joints, got " + std::to_string(jl.size()));
    for (int i = 0; i < kJoints; ++i) {
      const auto& l = jl[static_cast<std::size_t>(i)];
      limits.q_min[i] = l.lower_rad;
      limits.q_max[i] = l.upper_rad;
      const double urdf_v = l.velocity_rad_s > 0.0 ? l.velocity_rad_s : cfg.joint_velocity_limit;
      limits.qd_max[i] = std::min(urdf_v, cfg.joint_velocity_limit);
    }
    limits.ee_speed_max = cfg.ee_speed_limit;
  }

  // Kinematics of the current state, once per cycle.
  void kinematics(const Vector6& q, EstimatorInput& in) const {
    in.T_B_E = model.pose(model::Frame::Tip, q);
    in.J_B_E = model.jacobian(model::Frame::Tip, q);
    in.T_B_S = in.T_B_E * T_E_S;
    // v_S = v_E + ω × (p_S − p_E): shift the reference point of the linear rows.
    const Vector3d r_ES = in.T_B_S.translation() - in.T_B_E.translation();
    in.J_B_S = in.J_B_E;
    in.J_B_S.topRows<3>() -= skew(r_ES) * in.J_B_E.bottomRows<3>();
    in.g = model.gravity(q);
    if (cfg.estimation.arm_wrench_map == ArmWrenchMap::ContactLink ||
        cfg.estimation.arm_wrench_map == ArmWrenchMap::ContactPoint) {
      model.link_poses(q, link_poses);
      for (std::size_t i = 0; i < static_cast<std::size_t>(kJoints); ++i)
        in.c_link_B[i] = link_poses[link_of_joint[i]] * cog_of_joint[i];
      in.T_B_L = &link_poses;
      in.locator = locator ? &*locator : nullptr;
    }
  }

  ContactLocator make_locator() const {
    try {
      return make_contact_locator(model, cfg.locator);
    } catch (const model::ModelError& e) {
      throw config::ConfigError(std::string("estimation.arm_wrench_map: contact_point needs the arm's collision shapes: ") + e.what());
    } catch (const std::invalid_argument& e) {
      throw config::ConfigError("estimation.arm_wrench_map: contact_point: " + model.spec().urdf_path + ": " + e.what());
    }
  }

  void start(const haptel_robot_state& s) {
    const Vector6 q = vec6(s.q);
    const Vector6 qd = vec6(s.qd);
    const Vector6 w_S = vec6(s.w_S);
    if (q.allFinite() && w_S.allFinite() && cfg.bias_on_start) {
      const Isometry3d T_B_S = model.pose(model::Frame::Tip, q) * T_E_S;
      estimator.capture_bias(w_S, T_B_S.linear());
    }
    if (cfg.estimator == EstimatorKind::MomentumObserver && q.allFinite() && qd.allFinite())
      observer.reset(arm_model->mass(q) * qd);
    qd_prev = qd;
    clutch = Clutch{};
    g_r = std::isfinite(s.g_r_measured) ? std::clamp(s.g_r_measured, 0.0, 1.0) : 0.0;
    bias_requested = false;
    have_v_cog = false;
    have_a_cog = false;
    started = true;
  }

  const model::RobotModel& model;
  std::optional<model::RobotModel> arm_model;  // the momentum observer's: the arm up to the sensor
  std::optional<ContactLocator> locator;       // the contact_point map's
  std::array<std::size_t, kJoints> link_of_joint{};
  std::array<Vector3d, kJoints> cog_of_joint{};
  mutable std::vector<Isometry3d> link_poses;
  Vector3d v_cog_prev = Vector3d::Zero();  // hand_inertia: the hand CoG's velocity last cycle
  Vector3d a_cog_prev = Vector3d::Zero();  // and its acceleration
  bool have_v_cog = false;
  bool have_a_cog = false;
  PipelineConfig cfg;
  StaticEstimator estimator;
  MomentumObserver observer;
  Vector6 qd_prev = Vector6::Zero();  // the previous sample's measured q̇ (the observer's pulse guard)
  Clutch clutch;
  JointLimitConfig limits;
  Isometry3d T_E_S = Isometry3d::Identity();
  bool started = false;
  bool bias_requested = false;
  double g_r = 0.0;  // hand closure command, held while tracking is lost
};

Pipeline::Pipeline(const config::Values& values, const model::RobotModel& model)
    : impl_(std::make_unique<Impl>(values, model)) {}

Pipeline::~Pipeline() = default;

void Pipeline::start(const haptel_robot_state& s) { impl_->start(s); }

void Pipeline::request_bias() { impl_->bias_requested = true; }

void Pipeline::cycle(const haptel_robot_state& s, const haptel_hand_sample& hand, double dt_s, CycleResult& out,
                     log::LogRow& row) {
  Impl& m = *impl_;
  out = CycleResult{};
  out.command.struct_size = sizeof(haptel_robot_command);
  out.command.t_ns = s.t_ns;
  const double dt = dt_s > 1e-9 ? dt_s : 1e-9;

  EstimatorInput in;
  in.q = vec6(s.q);
  in.qd = vec6(s.qd);
  in.current_A = vec6(s.current_A);
  in.w_S = vec6(s.w_S);
  row.put(log::col::q, in.q, 6);
  row.put(log::col::qd, in.qd, 6);
  row.put(log::col::I, in.current_A, 6);
  row.put(log::col::w, in.w_S, 6);
  row[log::col::tracking] = hand.tracking_valid ? 1.0 : 0.0;
  row[log::col::g_h] = hand.g_h;

  const bool state_finite = s.n_joints == kJoints && in.q.allFinite() && in.qd.allFinite() &&
                            in.current_A.allFinite() && in.w_S.allFinite();
  if (!state_finite) {
    // Nothing downstream can be trusted: stop, log what was read, leave the estimates empty.
    SafetyInput si;
    si.state_finite = false;
    const SafetyVerdict v = check_safety(si, m.cfg.safety);
    out.command.mode = HAPTEL_CMD_STOP;
    out.command.g_r = m.g_r;
    out.safety_code = v.code;
    out.stop = true;
    if (s.n_joints == kJoints)
      std::memcpy(out.safety_detail, v.detail, sizeof out.safety_detail);
    else
      std::snprintf(out.safety_detail, sizeof out.safety_detail, "robot reports %u joints, the model has 6",
                    static_cast<unsigned>(s.n_joints));
    m.clutch.release();
    for (int c : {log::col::tau, log::col::ww, log::col::tau_e, log::col::tau_k, log::col::wk, log::col::r})
      for (int i = 0; i < 6; ++i) row[c + i] = kNaN;
    for (int i = 0; i < 7; ++i) row[log::col::D + i] = row[log::col::E + i] = kNaN;
    for (int i = 0; i < 6; ++i) row[log::col::cmd_qd + i] = 0.0;
    row[log::col::clutch] = 0.0;
    row[log::col::g_r] = m.g_r;
    row[log::col::safety] = v.code;
    row[log::col::fa_on] = row[log::col::ua_on] = 0.0;
    row[log::col::iso] = 0.0;
    return;
  }

  if (!m.started) m.start(s);
  m.kinematics(in.q, in);
  double hand_inertia_band_N = 0.0;
  if (m.cfg.estimation.hand_inertia) {
    // The CoG's velocity from this cycle's Jacobian, its acceleration by a backward difference (q̈ is
    // not measured; over 8 ms the difference is the period's mean acceleration).
    const Vector3d r_B = in.T_B_S.linear() * m.cfg.estimation.r_H_S;
    const Vector3d w = in.J_B_S.bottomRows<3>() * in.qd;
    const Vector3d v_cog = in.J_B_S.topRows<3>() * in.qd + w.cross(r_B);
    in.a_cog_B = m.have_v_cog && dt > 0.0 ? Vector3d((v_cog - m.v_cog_prev) / dt) : Vector3d::Zero();
    // The sensor reads the hand's load at the sample; the difference gives the period's mean
    // acceleration. Where the acceleration changes from one period to the next (a sudden stop's brake
    // begins or ends between two samples, and the soft wrist swings with it) the two can differ by up to
    // that change: m_H |Δa| of the hand's reading is the compensation's own error, not a contact.
    hand_inertia_band_N = m.have_a_cog ? m.cfg.estimation.hand_mass * (in.a_cog_B - m.a_cog_prev).norm() : 0.0;
    m.a_cog_prev = in.a_cog_B;
    m.have_a_cog = m.have_v_cog;
    m.v_cog_prev = v_cog;
    m.have_v_cog = in.qd.allFinite();
  }
  if (m.bias_requested) {
    m.estimator.capture_bias(in.w_S, in.T_B_S.linear());
    m.bias_requested = false;
  }

  // ---- estimation (reads the state only) ----
  ContactEstimate est;
  m.estimator.estimate(in, est);
  Vector6 r = Vector6::Constant(kNaN);
  if (m.cfg.estimator == EstimatorKind::MomentumObserver) {
    const ObserverDynamics dyn = observer_dynamics(*m.arm_model, in.q, in.qd);
    const Vector6 F = friction_torque(in.qd, m.cfg.estimation);
    const Vector6 qd_change = m.qd_prev.allFinite() ? Vector6(in.qd - m.qd_prev) : Vector6::Zero();
    r = m.observer.update(dyn.p, est.tau, dyn.Ct_qd, m.arm_model->gravity(in.q), F, dt, qd_change);
    m.qd_prev = in.qd;
    // τ_ext of the arm = the hand's whole load at S (the sensor's reading less its bias) + τ_k, the former
    // seen through the residual's lag too.
    const Vector6 w_hand_load_B = rotate_wrench(in.T_B_S.linear(), in.w_S - m.estimator.bias());
    est.tau_k = r - m.observer.lag(in.J_B_S.transpose() * w_hand_load_B, dt);
    // What the residual cannot tell from its sampling error is not a contact.
    const Vector6& band = m.observer.sampling_uncertainty();
    for (int i = 0; i < kJoints; ++i)
      est.tau_k[i] = std::copysign(std::max(0.0, std::abs(est.tau_k[i]) - band[i]), est.tau_k[i]);
    m.estimator.finish_arm(in, est);
  }

  if (hand_inertia_band_N > 0.0) {
    // The hand's contact force less what the inertia compensation cannot vouch for (see above).
    const double f = est.w_w_S.head<3>().norm();
    const double keep = f > hand_inertia_band_N ? (f - hand_inertia_band_N) / f : 0.0;
    est.w_w_S.head<3>() *= keep;
    est.w_w_E.head<3>() *= keep;
  }

  // ---- haptic map (Eq. 14) ----
  const HapticChannel fa = map_channel(est.w_w_E.head<3>(), m.cfg.haptic.threshold_N, m.cfg.haptic.scale,
                                       m.cfg.haptic.forearm_axes);
  const HapticChannel ua = map_channel(est.w_k_E.head<3>(), m.cfg.haptic.threshold_N, m.cfg.haptic.scale,
                                       m.cfg.haptic.upper_arm_axes);
  out.haptics.forearm = fa.motors;
  out.haptics.upper_arm = ua.motors;
  out.haptics.forearm_active = fa.active;
  out.haptics.upper_arm_active = ua.active;

  // ---- command: clutch (Eq. 4) -> pose map (Eq. 5) -> workspace -> IK (Eq. 2) -> limits ----
  ClutchInput ci;
  ci.clutch_pressed = hand.clutch != 0;
  ci.tracking_valid = hand.tracking_valid != 0 && hand_pose(hand.T_L_H, ci.T_L_H);
  ci.T_B_E = in.T_B_E;
  const ClutchOutput clu = m.clutch.update(ci);

  Isometry3d T_B_D = in.T_B_E;  // holding: the desired pose is where the robot is
  Vector6 qd_cmd = Vector6::Zero();
  bool clipped = false;
  bool command_finite = true;
  if (clu.engaged) {
    T_B_D = desired_pose(m.clutch.T_B_E0(), m.clutch.T_L_H0(), ci.T_L_H, m.cfg.motion_scaling);
    clipped = clamp_to_workspace(T_B_D, m.cfg.workspace);
    qd_cmd = ik_velocity(in.J_B_E, in.T_B_E, T_B_D, m.cfg.ik);
    const LimitReport lr = apply_limits(in.q, dt, in.J_B_E, m.limits, qd_cmd);
    command_finite = !lr.non_finite;
    out.command.mode = HAPTEL_CMD_JOINT_VELOCITY;
  } else {
    out.command.mode = HAPTEL_CMD_HOLD;
  }
  // ---- grasp (Eq. 6): follow the operator while tracked, else keep the last closure ----
  if (ci.tracking_valid && std::isfinite(hand.g_h)) m.g_r = grasp_command(hand.g_h);
  for (int i = 0; i < kJoints; ++i) out.command.qd[i] = qd_cmd[i];
  out.command.g_r = m.g_r;

  // ---- safety ----
  SafetyInput si;
  si.backend_safety_mode = s.safety_mode;
  si.estimate_finite = est.w_w_E.allFinite() && est.tau_e.allFinite() && est.tau_k.allFinite() &&
                       est.w_k_E.allFinite();
  si.command_finite = command_finite && qd_cmd.allFinite() && std::isfinite(m.g_r);
  si.f_ee_E = est.w_w_E.head<3>() + est.w_k_E.head<3>();
  si.tau_ext = est.tau_e + est.tau_k;
  const SafetyVerdict v = check_safety(si, m.cfg.safety);
  if (v.stop) {
    out.command.mode = HAPTEL_CMD_STOP;
    for (int i = 0; i < HAPTEL_MAX_JOINTS; ++i) out.command.qd[i] = 0.0;
    qd_cmd.setZero();
    out.stop = true;
    out.safety_code = v.code;
    std::memcpy(out.safety_detail, v.detail, sizeof out.safety_detail);
    m.clutch.release();
  } else if (clipped) {
    out.safety_code = kSafetyWorkspace;
  }

  // ---- log row ----
  row.put(log::col::tau, est.tau, 6);
  row.put(log::col::ww, est.w_w_E, 6);
  row.put(log::col::tau_e, est.tau_e, 6);
  row.put(log::col::tau_k, est.tau_k, 6);
  row.put(log::col::wk, est.w_k_E, 6);
  row.put(log::col::r, r, 6);
  row[log::col::clutch] = clu.engaged ? 1.0 : 0.0;
  row[log::col::g_r] = m.g_r;
  put_pose(row, log::col::D, T_B_D);
  put_pose(row, log::col::E, in.T_B_E);
  row[log::col::safety] = out.safety_code;
  row.put(log::col::cmd_qd, qd_cmd, 6);
  row[log::col::fa_on] = fa.active ? 1.0 : 0.0;
  row[log::col::ua_on] = ua.active ? 1.0 : 0.0;
  row[log::col::iso] = est.isolation;
}

}  // namespace haptel::stages
