// The operator's behaviour (paper Sec. IV and Fig. 10): perceive -> decide -> act, each decision taken
// from what the person has seen and felt by then, carried out by the hand in sub-movements.
//
// The plan comes from what the participant knew before the trial: roughly where the ball is (the
// rendering shows its approximate location) and a route past the obstacles in front of it. The person
// steers the robot hand along it by watching the screen: each sub-movement goes a bounded step towards
// the next goal, mapped to the hand through the clutch's relative mapping (a step in E is the same step
// of the hand in H, Eq. 5), and its result is looked at before the next.
// Reactions, each one reaction time after the frame or picture that caused it:
//  - upper-arm vibration: stop, back off along the felt direction and raise the arm; the rest of the
//    route is raised (re-route);
//  - a strong forearm vibration while the robot hand is seen stopped (a hard obstacle: it does not
//    give): stop, back off, turn the hand away (Fig. 10b);
//  - a forearm vibration while the robot hand still moves (a soft obstacle gives): keep pushing,
//    slower (Fig. 10a) — the paper's participants told stiffness from the vibration together with the
//    robot's motion;
//  - forearm vibration near the ball: the palm touches it, close now (faster than by sight);
//  - the robot hand seen falling behind the hand's movement (blocked), one visual reaction time after
//    the picture that shows it, or not having followed a finished movement: back off and raise;
//  - a contact on the robot hand seen by the camera: slower.
// Without the armbands' frames only the picture-based reactions remain.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "decision_log.hpp"
#include "hand_motion.hpp"
#include "subject.hpp"
#include "touch.hpp"
#include "vision.hpp"

namespace haptel::op {

struct TaskPlan {
  std::vector<Eigen::Vector3d> route_B;  // grasp-centre waypoints before the final approach, m
  bool have_target_guess = false;        // else the rendering's (the first view's) target
  Eigen::Vector3d target_guess_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d grasp_offset_B = Eigen::Vector3d::Zero();  // grasp centre relative to the ball
  double approach_height_m = 0.0;                            // the pre-grasp point above the grasp point
  double lift_m = 0.15;
  double g_open = 0.1, g_closed = 0.8 * M_PI;
  int max_grasp_attempts = 2;
};

struct MindParams {
  double max_step_m = 0.08;  // longest sub-movement of the robot hand
  double waypoint_tolerance_m = 0.025;
  double grasp_tolerance_m = 0.012;
  double stall_progress = 0.35;   // seen progress below this share of a movement: stuck
  double strong_level = 0.45;     // forearm intensity felt as a strong contact
  double blocked_lag_m = 0.02;    // the robot hand this far behind the hand's movement is blocked
  double grasp_feel_m = 0.03;     // a forearm contact this near the grasp point is the ball
  double visual_confirm_s = 0.6;  // dwell before closing on sight alone
  double backoff_m = 0.03;        // plus caution x the same
  double raise_m = 0.03;
  double reroute_raise_m = 0.03, reroute_cap_m = 0.09;
  double turn_rad = 0.26;  // one re-orientation of the hand (about the vertical)
};

class Mind {
 public:
  Mind(const Subject& subject, const TaskPlan& plan, const MindParams& params, const LeapVolume& volume,
       const Eigen::Vector3d& palm_E, HandMotion& hand, Vision& vision, Touch& touch, DecisionLog& log);

  void step(double t_s);  // once per sample(): perceive what is due, then decide

 private:
  enum class Phase { Start, Reach, Confirm, Close, Lift, Hold };
  enum class Mode { Idle, Moving, Watching, BackingOff, Releasing, Returning, Engaging };

  void on_touch(double t, const TouchPercept& p, const SeenState& seen);
  void on_picture(double t, const SeenState& seen);
  void decide(double t, const SeenState& seen);
  void plan_reach(double t, const SeenState& seen);
  void evaluate_movement(double t, const SeenState& seen);
  void watch_motion(double t, const SeenState& seen);
  void react_arm(double t, const TouchPercept& p, const SeenState& seen);
  void react_hard(double t, const SeenState& seen);
  void back_off(double t, const SeenState& seen, const Eigen::Vector3d& away_B, const std::string& why);
  void reroute(double raise_m);
  void start_close(double t, const std::string& why);
  void engage(double t, const SeenState& seen);
  bool move_robot(double t, const Eigen::Vector3d& delta_B, double speed_factor, Mode mode);

  Eigen::Vector3d palm_B(const SeenState& seen) const { return seen.T_B_E * palm_E_; }
  Eigen::Vector3d grasp_point() const { return target_belief_ + plan_.grasp_offset_B; }
  Eigen::Vector3d pregrasp_point() const;
  Eigen::Vector3d current_goal() const;
  bool final_approach() const { return goal_index_ >= plan_.route_B.size(); }
  double speed_factor() const;

  Subject subject_;
  TaskPlan plan_;
  MindParams params_;
  LeapVolume volume_;
  Eigen::Vector3d palm_E_;
  HandMotion& hand_;
  Vision& vision_;
  Touch& touch_;
  DecisionLog& log_;

  Phase phase_ = Phase::Start;
  Mode mode_ = Mode::Idle;
  double busy_until_ = 0;
  double last_picture_t_ = -1;
  std::size_t goal_index_ = 0;  // route_B entries, then pre-grasp, then grasp
  Eigen::Vector3d target_belief_ = Eigen::Vector3d::Zero();
  double initial_target_z_ = 0;
  // The clutch's anchors, as the person knows them: a hand step in H0 is the robot's step in E0.
  Eigen::Matrix3d R_L_H0_ = Eigen::Matrix3d::Identity(), R_B_E0_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d intended_B_ = Eigen::Vector3d::Zero(), start_palm_B_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d move_start_L_ = Eigen::Vector3d::Zero();
  bool blocked_seen_ = false, strong_felt_ = false;
  double blocked_since_ = 0;
  Eigen::Vector2d felt_push_E_ = Eigen::Vector2d::Zero();
  double raised_m_ = 0, turned_rad_ = 0;
  bool arm_felt_ = false, forearm_felt_ = false, contact_seen_ = false;
  double last_upper_ = 0;
  int grasp_attempts_ = 0, stalls_ = 0;
};

}  // namespace haptel::op
