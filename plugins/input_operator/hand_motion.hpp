// The operator's own hand above the tracker: minimum-jerk sub-movements (Flash & Hogan 1985) of the
// palm and of the grasp angle, a physiological tremor on top, and the clutch. The hand lives in the
// tracker's comfortable volume (a box ~0.3 m a side above the Leap): a stroke that would leave it ends at
// its wall, and the person re-clutches (releases, brings the hand back, engages again).
#pragma once

#include <Eigen/Geometry>

namespace haptel::op {

struct LeapVolume {
  Eigen::Vector3d centre_L = Eigen::Vector3d(0.0, 0.0, 0.30);
  double half_size_m = 0.15;
  bool contains(const Eigen::Vector3d& p_L, double margin = 0.0) const;
  // How far along `step_L` from `from_L` (inside) the hand can go before the wall, as a share in [0, 1].
  double reach(const Eigen::Vector3d& from_L, const Eigen::Vector3d& step_L) const;
};

class HandMotion {
 public:
  HandMotion(const Eigen::Vector3d& start_L, const Eigen::Matrix3d& R_L_H, double g_open, double tremor_m,
             double tremor_hz);

  // Starts a sub-movement of the palm from where it is at t_s to p_L (and of its orientation to R_L_H).
  void move(double t_s, const Eigen::Vector3d& p_L, double duration_s);
  void turn(double t_s, const Eigen::Matrix3d& R_L_H, double duration_s);
  void grasp(double t_s, double g_to, double duration_s);
  void hold(double t_s);  // stops where the hand is now
  void set_clutch(bool engaged) { clutch_ = engaged; }

  bool moving(double t_s) const { return t_s < move_end_ || t_s < turn_end_; }
  bool grasping(double t_s) const { return t_s < grasp_end_; }
  bool clutch() const { return clutch_; }
  // The intended pose (no tremor), and what the tracker sees (with tremor).
  Eigen::Vector3d planned_L(double t_s) const;
  Eigen::Matrix3d R_L_H(double t_s) const;
  Eigen::Vector3d tracked_L(double t_s) const;
  double g_h(double t_s) const;

 private:
  static double min_jerk(double s);

  Eigen::Vector3d from_L_, to_L_;
  double move_start_ = 0, move_end_ = 0;
  Eigen::Quaterniond from_R_, to_R_;
  double turn_start_ = 0, turn_end_ = 0;
  double g_from_, g_to_, grasp_start_ = 0, grasp_end_ = 0;
  double tremor_m_, tremor_hz_;
  bool clutch_ = false;
};

}  // namespace haptel::op
