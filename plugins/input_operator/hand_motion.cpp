#include "hand_motion.hpp"

#include <algorithm>
#include <cmath>

namespace haptel::op {

bool LeapVolume::contains(const Eigen::Vector3d& p_L, double margin) const {
  return ((p_L - centre_L).cwiseAbs().array() <= half_size_m - margin).all();
}

double LeapVolume::reach(const Eigen::Vector3d& from_L, const Eigen::Vector3d& step_L) const {
  double share = 1.0;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(step_L[k]) < 1e-12) continue;
    const double wall = centre_L[k] + (step_L[k] > 0 ? half_size_m : -half_size_m);
    share = std::min(share, std::max(0.0, (wall - from_L[k]) / step_L[k]));
  }
  return share;
}

HandMotion::HandMotion(const Eigen::Vector3d& start_L, const Eigen::Matrix3d& R_L_H, double g_open, double tremor_m,
                       double tremor_hz)
    : from_L_(start_L),
      to_L_(start_L),
      from_R_(R_L_H),
      to_R_(R_L_H),
      g_from_(g_open),
      g_to_(g_open),
      tremor_m_(tremor_m),
      tremor_hz_(tremor_hz) {}

double HandMotion::min_jerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
}

void HandMotion::move(double t_s, const Eigen::Vector3d& p_L, double duration_s) {
  from_L_ = planned_L(t_s);
  to_L_ = p_L;
  move_start_ = t_s;
  move_end_ = t_s + std::max(duration_s, 1e-3);
}

void HandMotion::turn(double t_s, const Eigen::Matrix3d& R, double duration_s) {
  from_R_ = Eigen::Quaterniond(R_L_H(t_s));
  to_R_ = Eigen::Quaterniond(R);
  turn_start_ = t_s;
  turn_end_ = t_s + std::max(duration_s, 1e-3);
}

void HandMotion::grasp(double t_s, double g_to, double duration_s) {
  g_from_ = g_h(t_s);
  g_to_ = g_to;
  grasp_start_ = t_s;
  grasp_end_ = t_s + std::max(duration_s, 1e-3);
}

void HandMotion::hold(double t_s) {
  move(t_s, planned_L(t_s), 1e-3);
  turn(t_s, R_L_H(t_s), 1e-3);
}

Eigen::Vector3d HandMotion::planned_L(double t_s) const {
  const double s = min_jerk((t_s - move_start_) / (move_end_ - move_start_));
  return from_L_ + s * (to_L_ - from_L_);
}

Eigen::Matrix3d HandMotion::R_L_H(double t_s) const {
  const double s = min_jerk((t_s - turn_start_) / (turn_end_ - turn_start_));
  return from_R_.slerp(s, to_R_).toRotationMatrix();
}

Eigen::Vector3d HandMotion::tracked_L(double t_s) const {
  // Tremor: a small oscillation, a different phase on each axis.
  const double w = 2.0 * M_PI * tremor_hz_ * t_s;
  const Eigen::Vector3d tremor(std::sin(w), std::sin(1.13 * w + 1.0), std::sin(0.91 * w + 2.0));
  return planned_L(t_s) + tremor_m_ * tremor;
}

double HandMotion::g_h(double t_s) const {
  const double s = min_jerk((t_s - grasp_start_) / (grasp_end_ - grasp_start_));
  return g_from_ + s * (g_to_ - g_from_);
}

}  // namespace haptel::op
