// The operator's sight: the screen in front of the person (paper Fig. 8): the wrist camera's image at
// the camera's rate, late by the video pipeline's delay, and a rendering of the robot's configuration.
// What a person reads off it: the robot hand's pose (a few mm of error), the ball while the camera sees
// it, and a contact on the robot hand only where the camera looks. Never the arm: the camera shows the
// hand, and the rendering shows no obstacle.
#pragma once

#include <Eigen/Geometry>
#include <deque>
#include <random>

#include "haptel/input_abi.h"

namespace haptel::op {

struct CameraModel {
  Eigen::Isometry3d T_E_C = Eigen::Isometry3d::Identity();  // camera on the wrist, looking along +z_C
  double fov_deg = 70.0;
  double range_m = 1.5;
  double rate_hz = 30.0;
  // The robot hand hides what lies right at its grasp centre from a camera behind it.
  Eigen::Vector3d palm_E = Eigen::Vector3d(0.06, 0.0, 0.14);
  double occlusion_radius_m = 0.07;
};

struct SeenState {
  bool valid = false;
  double shown_t_s = 0;                                     // time of the robot state in the picture
  double seen_t_s = 0;                                      // when the picture reached the person
  Eigen::Isometry3d T_B_E = Eigen::Isometry3d::Identity();  // as read off the screen (noisy)
  bool robot_stopped = false;
  bool target_in_view = false;
  Eigen::Vector3d target_B = Eigen::Vector3d::Zero();  // valid while target_in_view
  int hand_contacts_in_view = 0;
};

class Vision {
 public:
  Vision(const CameraModel& camera, double visual_delay_s, double noise_m, uint64_t seed);

  void see(const haptel_operator_view& view);
  // The newest picture that has reached the person by t_s (invalid before the first).
  const SeenState& at(double t_s);
  // Whether a point is in the camera's view for the robot hand at T_B_E (and not hidden by the hand).
  bool in_view(const Eigen::Isometry3d& T_B_E, const Eigen::Vector3d& p_B) const;
  // The target as the rendering showed it before the trial: the first view's, if the world reports one.
  bool initial_target(Eigen::Vector3d& out) const;

 private:
  CameraModel camera_;
  double delay_s_, noise_m_;
  std::mt19937_64 rng_;
  double next_frame_t_s_ = 0;
  std::deque<SeenState> in_flight_;
  SeenState current_;
  bool have_initial_ = false;
  Eigen::Vector3d initial_target_ = Eigen::Vector3d::Zero();
};

}  // namespace haptel::op
