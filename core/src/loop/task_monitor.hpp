// The task's success rule (paper Sec. IV-C): the object held, at least run.success_height_m above the
// table, for run.success_hold_s without a break.
#pragma once

#include <Eigen/Core>
#include <limits>

#include "haptel/backend_abi.h"

namespace haptel::loop {

class TaskMonitor {
 public:
  TaskMonitor(double success_height_m, double success_hold_s) : height_m_(success_height_m), hold_s_(success_hold_s) {}

  // One report of the backend's task at runtime time t_s. True at the cycle the task is completed.
  bool update(double t_s, const haptel_task_state& task);
  bool known() const { return known_; }  // the backend has reported a task
  bool done() const { return completion_time_s_ >= 0; }
  double completion_time_s() const { return completion_time_s_; }
  // The object's last reported position, B; NaN until one is known.
  const Eigen::Vector3d& target_p_B() const { return target_p_B_; }

 private:
  double height_m_, hold_s_;
  bool known_ = false;
  double held_since_s_ = -1.0;
  double completion_time_s_ = -1.0;
  Eigen::Vector3d target_p_B_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
};

}  // namespace haptel::loop
