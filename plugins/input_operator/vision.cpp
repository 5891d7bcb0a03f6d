#include "vision.hpp"

#include <algorithm>
#include <cmath>

namespace haptel::op {

Vision::Vision(const CameraModel& camera, double visual_delay_s, double noise_m, uint64_t seed)
    : camera_(camera), delay_s_(visual_delay_s), noise_m_(noise_m), rng_(seed) {}

bool Vision::in_view(const Eigen::Isometry3d& T_B_E, const Eigen::Vector3d& p_B) const {
  const Eigen::Vector3d p_C = (T_B_E * camera_.T_E_C).inverse() * p_B;
  const double d = p_C.norm();
  if (d < 1e-3 || d > camera_.range_m || p_C.z() <= 0) return false;
  const double half_fov = 0.5 * camera_.fov_deg * M_PI / 180.0;
  if (std::acos(std::clamp(p_C.z() / d, -1.0, 1.0)) > half_fov) return false;
  return (T_B_E * camera_.palm_E - p_B).norm() > camera_.occlusion_radius_m;
}

void Vision::see(const haptel_operator_view& view) {
  const double t = static_cast<double>(view.t_ns) * 1e-9;
  if (!have_initial_ && view.target_known) {
    have_initial_ = true;
    initial_target_ = Eigen::Vector3d(view.target_p_B[0], view.target_p_B[1], view.target_p_B[2]);
  }
  if (t + 1e-12 < next_frame_t_s_) return;
  next_frame_t_s_ = t + 1.0 / camera_.rate_hz;
  std::normal_distribution<double> noise(0.0, noise_m_);
  SeenState s;
  s.valid = true;
  s.shown_t_s = t;
  s.seen_t_s = t + delay_s_;
  Eigen::Isometry3d T_B_E;
  T_B_E.matrix() = Eigen::Map<const Eigen::Matrix4d>(view.T_B_E);
  s.T_B_E = T_B_E;
  s.T_B_E.translation() += Eigen::Vector3d(noise(rng_), noise(rng_), noise(rng_));
  s.robot_stopped = view.robot_stopped != 0;
  if (view.target_known) {
    const Eigen::Vector3d target(view.target_p_B[0], view.target_p_B[1], view.target_p_B[2]);
    s.target_in_view = in_view(T_B_E, target);
    if (s.target_in_view) s.target_B = target + Eigen::Vector3d(noise(rng_), noise(rng_), noise(rng_));
  }
  const uint32_t n = std::min<uint32_t>(view.n_hand_contacts, HAPTEL_MAX_SEEN_CONTACTS);
  for (uint32_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p(view.hand_contact_p_B[i][0], view.hand_contact_p_B[i][1], view.hand_contact_p_B[i][2]);
    // A contact on the hand is seen where the camera looks; under the palm the hand itself hides it.
    const Eigen::Vector3d p_C = (T_B_E * camera_.T_E_C).inverse() * p;
    const double d = p_C.norm();
    const bool in_cone = d > 1e-3 && p_C.z() > 0 &&
                         std::acos(std::clamp(p_C.z() / d, -1.0, 1.0)) <= 0.5 * camera_.fov_deg * M_PI / 180.0;
    if (in_cone) ++s.hand_contacts_in_view;
  }
  in_flight_.push_back(s);
}

const SeenState& Vision::at(double t_s) {
  while (!in_flight_.empty() && in_flight_.front().seen_t_s <= t_s + 1e-12) {
    current_ = in_flight_.front();
    in_flight_.pop_front();
  }
  return current_;
}

bool Vision::initial_target(Eigen::Vector3d& out) const {
  if (have_initial_) out = initial_target_;
  return have_initial_;
}

}  // namespace haptel::op
