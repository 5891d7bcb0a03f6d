// The physical world of a simulated trial: a Bullet btMultiBodyDynamicsWorld holding the robot (arm,
// wrist sensor, soft hand) as ONE Featherstone multibody, the table and static obstacles as plain
// collision objects, and the pushable obstacles and the target as rigid bodies.
//
// One step() is one physics step. What happens inside a step, in order:
//   1. the arm servo's velocity targets and torque limits (set_servo) go to the servo constraint
//      (servo_constraint.hpp), solved implicitly with the contacts;
//   2. joint friction (add_arm_torque), the hand's synergy and wrist springs and the scripted external
//      forces active at time t are applied as forces;
//   3. Bullet steps; afterwards the contacts, the sensor wrench and the motor torques of that step are
//      read out and kept until the next step.
//
// Frames: B = world = the robot base frame. Every pose here is T_B_<thing>, every vector is in B unless
// its name says otherwise.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "haptel/scene/scene.hpp"
#include "robot_spec.hpp"
#include "soft_hand.hpp"

namespace haptel::bullet {

using Vector6 = Eigen::Matrix<double, 6, 1>;

struct SimSettings {
  double dt = 0.001;           // physics step, s
  int solver_iterations = 10;  // sequential-impulse iterations per step
  // How often the servo's inverse-inertia columns are recomputed (steps); between refreshes the impulses
  // it reports drift from the torques the motion needed (the backend refreshes every step).
  int servo_refresh_steps = 8;
};

// One contact the robot has, from Bullet's manifolds (or a scripted force), during the last step.
struct ContactSample {
  int body = -1;    // robot body index in the RobotSpec
  int object = -1;  // scene object index, kTable for the table, kScripted for a scripted force
  Eigen::Vector3d p_B = Eigen::Vector3d::Zero();  // contact point on the robot, m
  Eigen::Vector3d n_B = Eigen::Vector3d::Zero();  // unit normal from the other body into the robot
  Eigen::Vector3d f_B = Eigen::Vector3d::Zero();  // force on the robot, N
};

// Something the camera draws: a primitive at a pose with a colour.
struct Drawable {
  CollisionPrimitive::Kind kind = CollisionPrimitive::Box;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // as CollisionPrimitive::size
  Eigen::Isometry3d T_B_G = Eigen::Isometry3d::Identity();
  std::array<float, 3> colour{0.7f, 0.7f, 0.7f};
};

class Simulation {
 public:
  static constexpr int kTable = -2;
  static constexpr int kScripted = -3;

  // Builds the world. Throws RobotError / scene::SceneError for a scripted force on an unknown link.
  Simulation(RobotSpec spec, SoftHandLayout hand, scene::Scene scene, const SimSettings& settings);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  const RobotSpec& spec() const { return spec_; }
  const scene::Scene& scene() const { return scene_; }
  const SoftHandLayout& hand() const { return hand_; }
  double dt() const { return settings_.dt; }
  int n_arm() const { return static_cast<int>(spec_.arm_joints.size()); }

  // Puts the arm at q (rad) at rest, hand open, wrist straight.
  void reset_arm(const std::vector<double>& q);
  double q(int j) const;
  double qd(int j) const;

  // Per-step inputs.
  void set_servo(int j, double velocity_target, double max_torque);  // rad/s, N·m
  void add_arm_torque(int j, double tau);                            // N·m, this step only
  void set_hand_closure(double g_r) { g_r_ = g_r; }                  // [0, 1]
  double hand_tendon_torque() const { return tendon_torque_; }       // N·m, Σ|finger spring torque|, last step
  void step(double t);  // t: simulated time at the start of the step, s (for the scripted forces)

  // Outputs of the last step.
  double motor_torque(int j) const;  // servo torque, N·m (applied impulse / dt)
  // Wrist sensor: the wrench the hand side exerts on the sensor, in S = `ft_sensor`, about S's origin.
  // A hand of mass m at rest reads f_S = R_B_Sᵀ (m g_B).
  Vector6 sensor_wrench_S() const { return w_S_; }
  const std::vector<ContactSample>& contacts() const { return contacts_; }
  // External joint torques of the last step's contacts and scripted forces, τ_ext = Σ J_cᵀ f, N·m.
  const std::vector<double>& external_torques() const { return tau_ext_; }
  // Resultant of the contact and scripted forces on the end effector (flange and everything after it).
  Eigen::Vector3d end_effector_force_B() const { return f_ee_B_; }

  Eigen::Isometry3d T_B_L(int body) const;  // URDF link frame of a robot body
  int body_index(const std::string& name) const { return spec_.find(name); }
  int sensor_body() const { return sensor_body_; }
  int flange_body() const { return flange_body_; }

  // The target object (the ball): pose, whether it touches the hand and nothing else, lowest point.
  bool has_target() const { return target_ >= 0; }
  Eigen::Isometry3d T_B_object(int object) const;
  int target_index() const { return target_; }
  bool target_held() const { return target_touch_hand_ && !target_touch_other_; }
  bool target_touches_hand() const { return target_touch_hand_; }
  double target_height_above_table() const;

  // What Bullet holds for each multibody link (base first), for checking the URDF conversion: the spec
  // bodies it carries, its mass, CoM and inertia tensor in B, and its joint axis in B (zero if none).
  struct BulletLink {
    std::vector<int> bodies;
    double mass = 0;
    Eigen::Vector3d com_B = Eigen::Vector3d::Zero();
    Eigen::Matrix3d inertia_B = Eigen::Matrix3d::Zero();
    Eigen::Vector3d axis_B = Eigen::Vector3d::Zero();
  };
  std::vector<BulletLink> bullet_links() const;

  std::string object_name(int object) const;
  // Pairs of bodies (scene objects, the table, robot links) that overlap by more than `tolerance` m in
  // the current state, as "a/b: 12.3 mm" lines: a scene whose objects start inside each other explodes.
  std::vector<std::string> overlaps(double tolerance) const;
  // How many scene objects are awake (not put to sleep by Bullet's deactivation), for the profile.
  int awake_objects() const;
  // Appends everything visible (robot shapes, table, objects) with its current pose.
  void drawables(std::vector<Drawable>& out) const;

 private:
  struct Impl;
  void build_world();
  void build_robot();
  void build_scene();
  void apply_hand_springs();
  void apply_scripted_forces(double t);
  void read_contacts();
  void read_sensor();
  void freeze_resting_objects();
  int robot_body(int host, int compound_child) const;  // the spec body a robot collider's child shape belongs to

  RobotSpec spec_;
  SoftHandLayout hand_;
  scene::Scene scene_;
  SimSettings settings_;
  std::unique_ptr<Impl> impl_;
  double g_r_ = 0.0;
  double tendon_torque_ = 0.0;
  int sensor_body_ = -1;
  int flange_body_ = -1;
  int target_ = -1;
  bool target_touch_hand_ = false;
  bool target_touch_other_ = false;
  Vector6 w_S_ = Vector6::Zero();
  std::vector<ContactSample> contacts_;
  std::vector<double> tau_ext_;
  Eigen::Vector3d f_ee_B_ = Eigen::Vector3d::Zero();
  struct ResolvedForce {
    int body;
    const scene::ScriptedForce* force;
  };
  std::vector<ResolvedForce> scripted_;
};

}  // namespace haptel::bullet
