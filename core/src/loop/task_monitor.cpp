#include "loop/task_monitor.hpp"

namespace haptel::loop {

bool TaskMonitor::update(double t_s, const haptel_task_state& task) {
  if (!task.has_task) return false;
  known_ = true;
  target_p_B_ = Eigen::Map<const Eigen::Vector3d>(task.object_p_B);
  if (!task.object_held || task.object_height_m < height_m_) {
    held_since_s_ = -1.0;
    return false;
  }
  if (held_since_s_ < 0) held_since_s_ = t_s;
  if (t_s - held_since_s_ < hold_s_ || done()) return false;
  completion_time_s_ = t_s;
  return true;
}

}  // namespace haptel::loop
