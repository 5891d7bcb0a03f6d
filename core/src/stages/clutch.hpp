// Clutch (paper Sec. III-A, Eq. 4). While the operator holds the clutch and the hand is tracked, the
// robot follows the hand's motion relative to where both were when the clutch engaged; otherwise the
// robot holds. On every engagement the anchors T_L_H(0) and T_B_E(0) are stored afresh, from the current
// hand pose and the *measured* end-effector pose, so Eq. 5 gives T_B_D = T_B_E at that instant: the
// command starts from zero error and re-engaging never makes the robot jump, however far the hand moved
// while the clutch was open. Losing tracking counts as releasing the clutch (the hand may move while it
// is unseen), so when tracking returns with the clutch still held the anchors are taken again.
//
// Before the first engagement engaged() is false and the anchors are identity.
#pragma once

#include "stages/stage_types.hpp"

namespace haptel::stages {

struct ClutchInput {
  bool clutch_pressed = false;                // the operator's clutch key
  bool tracking_valid = false;                // the tracker sees the hand (and the sample is finite)
  Isometry3d T_L_H = Isometry3d::Identity();  // hand pose in the tracker frame L
  Isometry3d T_B_E = Isometry3d::Identity();  // measured end-effector pose in the robot base B
};

struct ClutchOutput {
  bool engaged = false;       // the robot follows the hand this cycle
  bool just_engaged = false;  // the anchors were stored this cycle
};

class Clutch {
 public:
  ClutchOutput update(const ClutchInput& in);
  // Forces the clutch open (e.g. after a safety stop): the operator must press it again.
  void release();

  bool engaged() const { return engaged_; }
  // Eq. 4: the anchors stored at the last engagement.
  const Isometry3d& T_L_H0() const { return T_L_H0_; }
  const Isometry3d& T_B_E0() const { return T_B_E0_; }

 private:
  bool engaged_ = false;
  bool latched_open_ = false;  // after release(): wait for the key to be let go before re-engaging
  Isometry3d T_L_H0_ = Isometry3d::Identity();
  Isometry3d T_B_E0_ = Isometry3d::Identity();
};

}  // namespace haptel::stages
