#include "loop/operator_view.hpp"

#include <Eigen/Geometry>
#include <cstring>

namespace haptel::loop {

OperatorViewBuilder::OperatorViewBuilder(std::vector<std::string> hand_links) : hand_links_(std::move(hand_links)) {}

namespace {

// The pose as log.csv holds it (a unit quaternion, w >= 0), so what the operator is shown is what a user
// reads in the log's E_* columns, to the last bit.
Eigen::Isometry3d as_logged(const Eigen::Isometry3d& T) {
  Eigen::Quaterniond q(T.linear());
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = q.normalized().toRotationMatrix();
  out.translation() = T.translation();
  return out;
}

}  // namespace

bool OperatorViewBuilder::is_hand_link(const char* name) const {
  for (const auto& link : hand_links_)
    if (std::strncmp(link.c_str(), name, HAPTEL_NAME_LEN) == 0) return true;
  return false;
}

const haptel_operator_view& OperatorViewBuilder::build(int64_t t_ns, const haptel_robot_state& state,
                                                       const Eigen::Isometry3d& T_B_E, const haptel_task_state* task,
                                                       std::span<const haptel_true_contact> contacts) {
  view_ = {};
  view_.struct_size = sizeof(view_);
  view_.t_ns = t_ns;
  Eigen::Map<Eigen::Matrix4d>(view_.T_B_E) = as_logged(T_B_E).matrix();
  view_.g_r_measured = state.g_r_measured;
  view_.robot_stopped = state.safety_mode != HAPTEL_SAFETY_NORMAL || state.robot_mode == HAPTEL_ROBOT_STOPPED;
  if (task != nullptr && task->has_task) {
    view_.target_known = 1;
    for (int k = 0; k < 3; ++k) view_.target_p_B[k] = task->object_p_B[k];
  }
  for (const auto& c : contacts) {
    if (view_.n_hand_contacts >= HAPTEL_MAX_SEEN_CONTACTS) break;
    if (!is_hand_link(c.link)) continue;
    for (int k = 0; k < 3; ++k) view_.hand_contact_p_B[view_.n_hand_contacts][k] = c.p_B[k];
    ++view_.n_hand_contacts;
  }
  return view_;
}

}  // namespace haptel::loop
