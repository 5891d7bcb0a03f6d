// Randomised, seeded episodes of the contact benchmark (`haptel bench contacts`).
//
// An episode is planned completely before it runs, from (seed, index) alone, so any shard of a sweep
// plans exactly the episodes one whole run would:
//   - a start configuration and a chain of joint-space moves between random reachable, collision-free
//     configurations, with peak end-effector speeds up to 0.5 m/s; some moves end in a SUDDEN STOP (the
//     velocity command drops to zero at cruise speed, the controller brakes at its acceleration limit);
//   - kind `scripted`: one or two scripted forces (5-60 N, random direction into the link's surface, at a
//     random point of a random link's collision shape, random onset and duration);
//   - kind `obstacle`: a soft box placed in the path of a random link during a move, so the arm runs into
//     it, presses a few millimetres, holds, backs off and moves on;
//   - kind `free`: motion only (false alarms).
// Every episode also has contact-free motion before and after its contacts.
//
// Frames: configurations in rad; poses and forces in B (the robot base). The plan's velocity(t) is the
// joint velocity command for the control period starting at t.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "model/robot_model.hpp"
#include "truth/primitives.hpp"

namespace haptel::bench {

using Vector6 = Eigen::Matrix<double, 6, 1>;

enum class EpisodeKind { Scripted = 0, Obstacle = 1, Free = 2 };
const char* kind_name(EpisodeKind kind);

// A straight line qa -> qb in joint space, timed by a path parameter s(t) in [0, 1].
struct Move {
  double t0 = 0.0;        // s, start
  double duration = 0.0;  // s
  Vector6 qa = Vector6::Zero(), qb = Vector6::Zero();
  // Smooth moves follow a quintic (minimum-jerk) s(t). Sudden-stop moves ramp up their speed over
  // `ramp` s (raised cosine), cruise at ds/dt = `cruise`, and end at full speed: the command drops to 0.
  bool sudden_stop = false;
  double ramp = 0.0;    // s
  double cruise = 0.0;  // 1/s
  // Where the arm comes to rest: qb, or for a sudden stop qb plus each joint's run-on while the
  // controller brakes from cruise speed at its acceleration limit (v|v| / 2a).
  Vector6 q_rest = Vector6::Zero();
  double brake_accel = 0.0;  // rad/s², the controller's ramp a (sudden stops)
  // Where the arm is at t >= end() while it runs on after a sudden stop (each joint decelerating at a).
  Vector6 run_on(double t) const;
  double s(double t) const;
  double s_dot(double t) const;
  double end() const { return t0 + duration; }
};

struct PlannedForce {
  std::string link;
  int link_index = -1;                            // in RobotModel::link_names()
  Eigen::Vector3d p_L = Eigen::Vector3d::Zero();  // application point in the link frame, m
  Eigen::Vector3d f_B = Eigen::Vector3d::Zero();  // N
  double start_s = 0.0, end_s = 0.0;
};

struct PlannedObstacle {
  std::string name;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box, full extents, m
  Eigen::Isometry3d T_B_O = Eigen::Isometry3d::Identity();
  std::string material = "soft";
  int aimed_link = -1;   // the link the approach was aimed at (the ground truth decides what touches)
  double depth_m = 0.0;  // planned penetration of the aimed link
};

struct EpisodePlan {
  int index = 0;
  uint64_t seed = 0;
  EpisodeKind kind = EpisodeKind::Free;
  double duration_s = 0.0;
  double warmup_s = 0.0;  // not scored: the estimators take the sensor bias and settle
  Vector6 q0 = Vector6::Zero();
  std::vector<Move> moves;  // in time order, not overlapping
  std::vector<PlannedForce> forces;
  std::vector<PlannedObstacle> obstacles;
  std::vector<double> stop_times;  // s, when a sudden-stop move's command drops to zero

  // Planned joint velocity / position at t (rad/s, rad).
  Vector6 velocity(double t) const;
  Vector6 position(double t) const;
  // Backend seed of this episode (noise streams).
  uint64_t backend_seed() const;
};

struct PlannerSettings {
  double period_s = 0.008;
  double episode_s = 3.5;
  double warmup_s = 0.3;
  double ee_speed_max = 0.5;         // m/s, peak end-effector speed of a move (teleoperation reaches up to 0.5 m/s)
  double ee_speed_min = 0.05;        // m/s
  double approach_speed_max = 0.25;  // m/s, moves into an obstacle
  double joint_accel_max = 10.0;     // rad/s², planned (the servo's ramp is 15 rad/s²)
  double servo_accel = 15.0;         // rad/s², the backend's velocity ramp (max_joint_accel)
  double sudden_stop_share = 0.4;    // of the moves
  double force_min_N = 5.0, force_max_N = 60.0;
  double force_duration_min_s = 0.1, force_duration_max_s = 1.0;
  double share_scripted = 0.45, share_obstacle = 0.35;  // the rest: free motion
  double depth_min_m = 0.004, depth_max_m = 0.016;      // soft obstacle penetration
  double hold_min_s = 0.2, hold_max_s = 0.8;            // pressing against an obstacle
  // Scripted forces are placed so the planned joint torques stay below this share of the protective-stop
  // limits (42 N·m joints 1-3, 10 N·m joints 4-6): the benchmark measures estimation, not stops.
  double torque_share = 0.8;
  std::array<double, 6> torque_limits{42, 42, 42, 10, 10, 10};
  // Planned configurations keep this far from the table and obstacles (paths: half of it). The upper arm's
  // joint-2 housing always sits 2.9 cm above the table top, so more would exclude every configuration.
  double clearance_m = 0.02;
};

// Plans episodes. Holds its own collision world and uses `model` for kinematics: one planner per thread.
class EpisodePlanner {
 public:
  EpisodePlanner(const model::RobotModel& model, std::vector<truth::RobotShape> robot_shapes, truth::SceneShape table,
                 const PlannerSettings& settings);
  ~EpisodePlanner();
  EpisodePlanner(const EpisodePlanner&) = delete;
  EpisodePlanner& operator=(const EpisodePlanner&) = delete;

  // Episode `index` of the sweep `seed`; `attempt` > 0 draws another plan for the same index (the runner
  // re-draws an episode whose simulation starts in contact, see contact_bench.cpp).
  EpisodePlan plan(uint64_t seed, int index, int attempt = 0) const;
  const PlannerSettings& settings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The scene file of an episode (assets/scenes format: table, robot.q0, the obstacles, the scripted
// forces), so the backend and the ground truth read the same world.
std::string scene_yaml(const EpisodePlan& plan, const truth::SceneShape& table);

}  // namespace haptel::bench
