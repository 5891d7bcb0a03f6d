// What the runtime shows an operator model (input_abi.h, haptel_operator_view): the robot hand's pose
// from the measured joints, the hand's closure, the safety state, the target object the world reports,
// and where the world touches the hand or wrist. Built from the backend's state and the simulated world
// only, never from the ground-truth observers, so an operator sees the same with the ground truth off.
#pragma once

#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include "haptel/backend_abi.h"
#include "haptel/input_abi.h"

namespace haptel::loop {

class OperatorViewBuilder {
 public:
  // `hand_links`: the robot links a camera on the wrist shows (from the wrist sensor to the tip).
  explicit OperatorViewBuilder(std::vector<std::string> hand_links);

  // T_B_E: the robot hand's pose from the measured joints (the pipeline's); allocation-free.
  const haptel_operator_view& build(int64_t t_ns, const haptel_robot_state& state, const Eigen::Isometry3d& T_B_E,
                                    const haptel_task_state* task, std::span<const haptel_true_contact> contacts);

 private:
  bool is_hand_link(const char* name) const;

  std::vector<std::string> hand_links_;
  haptel_operator_view view_{};
};

}  // namespace haptel::loop
