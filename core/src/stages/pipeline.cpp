// One control cycle of the paper's chain; see pipeline.hpp for the order and pipeline_config.hpp for the
// parameters. Kinematics are computed once per cycle and shared: T_B_E and J_B_E from the model, T_B_S
// and J_B_S from them through the constant tip->sensor transform (both are fixed to the last link).
#include "stages/pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "stages/clutch.hpp"
#include "stages/grasp_map.hpp"
#include "stages/hand_inertia.hpp"
#include "stages/haptic_map.hpp"
#include "stages/ik_dls.hpp"
#include "stages/limits.hpp"
#include "stages/observer2_estimator.hpp"
#include "stages/observer_estimator.hpp"
#include "stages/pose_map.hpp"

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

EstimatorInput read_measurements(const haptel_robot_state& s) {
  EstimatorInput in;
  in.q = vec6(s.q);
  in.qd = vec6(s.qd);
  in.current_A = vec6(s.current_A);
  in.w_S = vec6(s.w_S);
  return in;
}

bool measurements_finite(const haptel_robot_state& s, const EstimatorInput& in) {
  return s.n_joints == kJoints && in.q.allFinite() && in.qd.allFinite() && in.current_A.allFinite() &&
         in.w_S.allFinite();
}

// Where the operator's hand sends the robot: clutch (Eq. 4) -> pose map (Eq. 5) -> workspace -> IK
// (Eq. 2) -> limits.
struct Motion {
  bool tracking = false;  // the hand sample holds a valid pose
  bool engaged = false;   // the clutch couples hand and robot
  Isometry3d T_B_D = Isometry3d::Identity();
  Vector6 qd = Vector6::Zero();  // rad/s
  bool clipped = false;          // T_B_D was outside the workspace box
  bool finite = true;
};

}  // namespace

struct Pipeline::Impl {
  Impl(const PipelineConfig& config, const model::RobotModel& m);
  ContactLocator make_locator() const;
  void kinematics(const Vector6& q, EstimatorInput& in) const;
  void start(const haptel_robot_state& s);
  void add_bias_sample(const Vector6& w_S, const Matrix3d& R_B_S);
  CycleResult unreadable_state(const haptel_robot_state& s);
  ContactEstimate estimate(EstimatorInput& in, double dt, Vector6& residual);
  HapticChannels haptic_channels(const ContactEstimate& est) const;
  Motion motion(const haptel_hand_sample& hand, const EstimatorInput& in, double dt);
  void guard(const haptel_robot_state& s, const ContactEstimate& est, Motion& motion, CycleResult& out);

  const model::RobotModel& model;
  PipelineConfig cfg;
  StaticEstimator estimator;
  std::optional<ObserverEstimator> observer;    // the momentum observer's arm estimate
  std::optional<Observer2Estimator> observer2;  // or the second-order observer's
  std::optional<ContactLocator> locator;        // the contact_point map's
  HandInertia hand_inertia;
  std::array<std::size_t, kJoints> link_of_joint{};
  std::array<Vector3d, kJoints> cog_of_joint{};
  mutable std::vector<Isometry3d> link_poses;
  Clutch clutch;
  JointLimitConfig limits;
  Isometry3d T_E_S = Isometry3d::Identity();
  bool started = false;
  bool bias_requested = false;
  Vector6 bias_sum_S = Vector6::Zero();  // of the readings taken so far into the bias
  int bias_taken = 0;                    // how many; the bias is complete at cfg.bias_samples
  double g_r = 0.0;                      // hand closure command, held while tracking is lost
};

Pipeline::Impl::Impl(const PipelineConfig& config, const model::RobotModel& m)
    : model(m), cfg(config), estimator(cfg.estimation), hand_inertia(cfg.estimation.hand_mass, Vector3d::Zero()) {
  // Sensor and tip ride on the last link (fixed joints after wrist 3), so T_E_S is constant.
  T_E_S = model.T_S_E().inverse(Eigen::Isometry);
  // Eq. 7-8 must use the hand that g(q) includes, or a resting hand would show up as a contact.
  const double tol = 1e-9;
  if (std::abs(model.hand_mass_kg() - cfg.estimation.hand_mass) > tol ||
      (model.hand_cog_E() - cfg.hand_cog_E).norm() > tol)
    throw std::invalid_argument("robot.hand_mass, robot.hand_cog: the robot model was built with another hand (" +
                                std::to_string(model.hand_mass_kg()) +
                                " kg); build it from stages::model_spec_from_config()");
  if ((model.spec().gravity_B - cfg.estimation.g_B).norm() > tol)
    throw std::invalid_argument(
        "robot.gravity: the robot model was built with another gravity vector; build it "
        "from stages::model_spec_from_config()");
  cfg.estimation.r_H_S = model.hand_cog_S();  // Eq. 8's r_H: sensor origin -> hand CoG, in S
  estimator = StaticEstimator(cfg.estimation);
  hand_inertia = HandInertia(cfg.estimation.hand_mass, cfg.estimation.r_H_S);
  if (cfg.estimator == EstimatorKind::MomentumObserver) observer.emplace(model, cfg.observer, cfg.estimation);
  if (cfg.estimator == EstimatorKind::MomentumObserver2) observer2.emplace(model, cfg.observer2, cfg.estimation);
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
    throw std::invalid_argument("robot.urdf: expected a chain of 6 joints, got " + std::to_string(jl.size()));
  for (int i = 0; i < kJoints; ++i) {
    const auto& l = jl[static_cast<std::size_t>(i)];
    limits.q_min[i] = l.lower_rad;
    limits.q_max[i] = l.upper_rad;
    const double urdf_v = l.velocity_rad_s > 0.0 ? l.velocity_rad_s : cfg.joint_velocity_limit;
    limits.qd_max[i] = std::min(urdf_v, cfg.joint_velocity_limit);
  }
  limits.ee_speed_max = cfg.ee_speed_limit;
}

ContactLocator Pipeline::Impl::make_locator() const {
  try {
    return make_contact_locator(model, cfg.locator);
  } catch (const model::ModelError& e) {
    throw std::invalid_argument(
        std::string("estimation.arm_wrench_map: contact_point needs the arm's collision shapes: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("estimation.arm_wrench_map: contact_point: " + model.spec().urdf_path + ": " +
                                e.what());
  }
}

// Kinematics of the current state, once per cycle.
void Pipeline::Impl::kinematics(const Vector6& q, EstimatorInput& in) const {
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

void Pipeline::Impl::start(const haptel_robot_state& s) {
  const Vector6 q = vec6(s.q);
  const Vector6 qd = vec6(s.qd);
  const Vector6 w_S = vec6(s.w_S);
  // The bias is taken from this state's cycle on (estimate()), before anything is estimated from it.
  bias_taken = q.allFinite() && w_S.allFinite() && cfg.bias_on_start ? 0 : cfg.bias_samples;
  if (observer) observer->reset(q, qd);
  if (observer2) observer2->reset(q, qd);
  clutch = Clutch{};
  g_r = std::isfinite(s.g_r_measured) ? std::clamp(s.g_r_measured, 0.0, 1.0) : 0.0;
  bias_requested = false;
  hand_inertia.reset();
  started = true;
}

// One more reading into the bias: the bias so far is the mean of the readings taken (Eq. 8's bias, each
// reading less the hand's weight at its pose).
void Pipeline::Impl::add_bias_sample(const Vector6& w_S, const Matrix3d& R_B_S) {
  estimator.capture_bias(w_S, R_B_S);
  bias_sum_S = bias_taken == 0 ? estimator.bias() : Vector6(bias_sum_S + estimator.bias());
  ++bias_taken;
  if (bias_taken > 1) estimator.set_bias(bias_sum_S / bias_taken);
}

// Nothing downstream of an unreadable state can be trusted: stop, estimate nothing.
CycleResult Pipeline::Impl::unreadable_state(const haptel_robot_state& s) {
  CycleResult out;
  out.command.struct_size = sizeof(haptel_robot_command);
  out.command.t_ns = s.t_ns;
  SafetyInput si;
  si.state_finite = false;
  const SafetyVerdict v = check_safety(si, cfg.safety);
  out.command.mode = HAPTEL_CMD_STOP;
  out.command.g_r = g_r;
  out.safety_code = v.code;
  out.stop = true;
  out.state_finite = false;
  if (s.n_joints == kJoints)
    std::memcpy(out.safety_detail, v.detail, sizeof out.safety_detail);
  else
    std::snprintf(out.safety_detail, sizeof out.safety_detail, "robot reports %u joints, the model has 6",
                  static_cast<unsigned>(s.n_joints));
  clutch.release();
  for (Vector6* x : {&out.estimate.tau, &out.estimate.w_w_S, &out.estimate.w_w_E, &out.estimate.tau_e,
                     &out.estimate.tau_k, &out.estimate.w_k_E})
    x->setConstant(kNaN);
  return out;
}

// The contact estimates of one state: the static estimator's, with the observer's arm torques and the
// hand inertia's compensation when configured. `residual` gets the observer's r (NaN without it; the
// second-order observer's is its τ̂_k before the sampling band, the arm's share only).
ContactEstimate Pipeline::Impl::estimate(EstimatorInput& in, double dt, Vector6& residual) {
  double hand_inertia_band_N = 0.0;
  if (cfg.estimation.hand_inertia) {
    const HandInertiaSample h = hand_inertia.update(in.J_B_S, in.T_B_S.linear(), in.qd, dt);
    in.a_cog_B = h.a_cog_B;
    hand_inertia_band_N = h.band_N;
  }
  if (bias_requested) {
    bias_taken = 0;
    bias_requested = false;
  }
  if (bias_taken < cfg.bias_samples) add_bias_sample(in.w_S, in.T_B_S.linear());
  ContactEstimate est;
  // With an observer, every arm output comes from its τ_k: Eq. 10's τ_k, its isolation and the contact
  // locator's search on it would only be overwritten (the locator is most of the cycle's time).
  if (observer || observer2)
    estimator.estimate_hand(in, est);
  else
    estimator.estimate(in, est);
  residual = Vector6::Constant(kNaN);
  if (observer) {
    const Vector6 w_load_B = rotate_wrench(in.T_B_S.linear(), in.w_S - estimator.bias());
    residual = observer->update(in, w_load_B, dt, est);
    estimator.finish_arm(in, est);
  } else if (observer2) {
    const Vector6 w_load_B = rotate_wrench(in.T_B_S.linear(), in.w_S - estimator.bias());
    residual = observer2->update(in, w_load_B, dt, est);
    estimator.finish_arm(in, est);
  }
  discount_hand_force(hand_inertia_band_N, est);
  return est;
}

// Eq. 14: the hand's contact force on the forearm band, the arm's on the upper-arm band.
HapticChannels Pipeline::Impl::haptic_channels(const ContactEstimate& est) const {
  const HapticMapConfig& h = cfg.haptic;
  const HapticChannel fa = map_channel(est.w_w_E.head<3>(), h.threshold_N, h.scale, h.forearm_axes);
  Vector3d f_arm_E = est.w_k_E.head<3>();
  if (h.direction == HapticDirection::SurfaceNormal && est.n_k_E.norm() > 0) f_arm_E = f_arm_E.norm() * est.n_k_E;
  const HapticChannel ua = map_channel(f_arm_E, h.threshold_N, h.scale, h.upper_arm_axes);
  HapticChannels out;
  out.forearm = fa.motors;
  out.upper_arm = ua.motors;
  out.forearm_active = fa.active;
  out.upper_arm_active = ua.active;
  return out;
}

Motion Pipeline::Impl::motion(const haptel_hand_sample& hand, const EstimatorInput& in, double dt) {
  ClutchInput ci;
  ci.clutch_pressed = hand.clutch != 0;
  ci.tracking_valid = hand.tracking_valid != 0 && hand_pose(hand.T_L_H, ci.T_L_H);
  ci.T_B_E = in.T_B_E;
  Motion out;
  out.tracking = ci.tracking_valid;
  out.engaged = clutch.update(ci).engaged;
  out.T_B_D = in.T_B_E;  // holding: the desired pose is where the robot is
  if (out.engaged) {
    out.T_B_D = desired_pose(clutch.T_B_E0(), clutch.T_L_H0(), ci.T_L_H, cfg.motion_scaling);
    out.clipped = clamp_to_workspace(out.T_B_D, cfg.workspace);
    out.qd = ik_velocity(in.J_B_E, in.T_B_E, out.T_B_D, cfg.ik);
    out.finite = !apply_limits(in.q, dt, in.J_B_E, limits, out.qd).non_finite;
  }
  return out;
}

// The safety monitor's verdict on this cycle's estimates and command; a stop zeroes the command.
void Pipeline::Impl::guard(const haptel_robot_state& s, const ContactEstimate& est, Motion& motion, CycleResult& out) {
  SafetyInput si;
  si.backend_safety_mode = s.safety_mode;
  si.estimate_finite = est.w_w_E.allFinite() && est.tau_e.allFinite() && est.tau_k.allFinite() && est.w_k_E.allFinite();
  si.command_finite = motion.finite && motion.qd.allFinite() && std::isfinite(g_r);
  si.f_ee_E = est.w_w_E.head<3>() + est.w_k_E.head<3>();
  si.tau_ext = est.tau_e + est.tau_k;
  const SafetyVerdict v = check_safety(si, cfg.safety);
  if (v.stop) {
    out.command.mode = HAPTEL_CMD_STOP;
    for (int i = 0; i < HAPTEL_MAX_JOINTS; ++i) out.command.qd[i] = 0.0;
    motion.qd.setZero();
    out.stop = true;
    out.safety_code = v.code;
    std::memcpy(out.safety_detail, v.detail, sizeof out.safety_detail);
    clutch.release();
  } else if (motion.clipped) {
    out.safety_code = kSafetyWorkspace;
  }
}

Pipeline::Pipeline(const PipelineConfig& config, const model::RobotModel& model)
    : impl_(std::make_unique<Impl>(config, model)) {}

Pipeline::~Pipeline() = default;

void Pipeline::start(const haptel_robot_state& s) { impl_->start(s); }

void Pipeline::request_bias() { impl_->bias_requested = true; }

WristBias Pipeline::wrist_bias() const { return {impl_->estimator.bias(), impl_->bias_taken}; }

CycleResult Pipeline::cycle(const haptel_robot_state& s, const haptel_hand_sample& hand, double dt_s) {
  Impl& m = *impl_;
  const double dt = dt_s > 1e-9 ? dt_s : 1e-9;
  EstimatorInput in = read_measurements(s);
  if (!measurements_finite(s, in)) return m.unreadable_state(s);
  if (!m.started) m.start(s);
  m.kinematics(in.q, in);

  CycleResult out;
  out.command.struct_size = sizeof(haptel_robot_command);
  out.command.t_ns = s.t_ns;
  out.estimate = m.estimate(in, dt, out.residual);
  out.haptics = m.haptic_channels(out.estimate);

  Motion motion = m.motion(hand, in, dt);
  out.command.mode = motion.engaged ? HAPTEL_CMD_JOINT_VELOCITY : HAPTEL_CMD_HOLD;
  // Grasp (Eq. 6): follow the operator while tracked, else keep the last closure.
  if (motion.tracking && std::isfinite(hand.g_h)) m.g_r = grasp_command(hand.g_h);
  for (int i = 0; i < kJoints; ++i) out.command.qd[i] = motion.qd[i];
  out.command.g_r = m.g_r;
  m.guard(s, out.estimate, motion, out);

  out.T_B_D = motion.T_B_D;
  out.T_B_E = in.T_B_E;
  out.qd_command = motion.qd;
  out.clutch_engaged = motion.engaged;
  return out;
}

}  // namespace haptel::stages
