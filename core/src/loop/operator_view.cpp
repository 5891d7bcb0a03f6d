#include "loop/operator_view.hpp"

#include <Eigen/Geometry>
#include <cstring>

namespace haptel::loop {

OperatorViewBuilder::OperatorViewBuilder(std::vector<std::string> hand_links) : hand_links_(std::move(hand_links)) {}

bool OperatorViewBuilder::is_hand_link(const char* name) const {
  for (const auto& link : hand_links_)
    if (std::strncmp(link.c_str(), name, HAPTEL_NAME_LEN) == 0) return true;
  return false;
}

const haptel_operator_view& OperatorViewBuilder::build(int64_t t_ns, const haptel_robot_state& state,
                                                       const log::LogRow& row, const haptel_task_state* task,
                                                       std::span<const haptel_true_contact> contacts) {
  view_ = {};
  view_.struct_size = sizeof(view_);
  view_.t_ns = t_ns;
  const Eigen::Vector3d p_B_E(row[log::col::E], row[log::col::E + 1], row[log::col::E + 2]);
  Eigen::Quaterniond q_B_E(row[log::col::E + 6], row[log::col::E + 3], row[log::col::E + 4], row[log::col::E + 5]);
  Eigen::Isometry3d T_B_E = Eigen::Isometry3d::Identity();
  T_B_E.linear() = q_B_E.normalized().toRotationMatrix();
  T_B_E.translation() = p_B_E;
  Eigen::Map<Eigen::Matrix4d>(view_.T_B_E) = T_B_E.matrix();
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
