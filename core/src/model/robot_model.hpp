// The robot's kinematic and dynamic model, loaded from URDF (urdfdom) into an orocos KDL chain
// base -> tool flange -> wrist sensor -> hand. Used by the control and estimation stages every cycle, so
// every query is allocation-free once constructed (the KDL solvers and scratch arrays are preallocated).
//
// Frames (paper Fig. 3): B robot base (`base_link`), E end effector = the hand frame the operator
// commands (`hand` link, tip of the chain), S the wrist force-torque sensor frame (`ft_sensor` link),
// F the tool flange (`tool0`).
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace KDL {
class Chain;
}  // namespace KDL

namespace haptel::model {

inline constexpr int kJoints = 6;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

// Thrown on a bad URDF or a chain that does not exist; the message names the file (and line where
// urdfdom tells it), the link or joint, and what was expected.
struct ModelError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ModelSpec {
  std::string urdf_path;
  std::string base_link = "base_link";
  // Flange and sensor must lie on the chain base -> tip; an empty name means "the tip" (e.g. to inspect
  // the arm alone with tip_link = "tool0").
  std::string flange_link = "tool0";
  std::string sensor_link = "ft_sensor";
  std::string tip_link = "hand";
  // The hand's mass and centre of gravity (in the tip frame) override the URDF's `hand` inertial when
  // set (mass >= 0): the hand is configuration, the arm is not.
  double hand_mass_kg = -1.0;
  Eigen::Vector3d hand_cog_E = Eigen::Vector3d::Zero();
  Eigen::Vector3d gravity_B = Eigen::Vector3d(0.0, 0.0, -9.81);
};

// One link of the chain, base to tip: its URDF name and the joint that moves it (from its parent).
struct LinkInfo {
  std::string link;
  std::string joint;       // "" for the base link
  std::string joint_type;  // "root", "revolute", "continuous", "prismatic" or "fixed"
  int joint_index = -1;    // index into q for a moving joint, -1 for fixed joints and the base
};

struct JointLimits {
  std::string name;
  double lower_rad = 0, upper_rad = 0, velocity_rad_s = 0, effort_Nm = 0;
};

// Which frame a pose/Jacobian query is about.
enum class Frame { Flange, Sensor, Tip };

// Queries reuse scratch space held inside the model: one RobotModel per thread.
class RobotModel {
 public:
  explicit RobotModel(const ModelSpec& spec);  // throws ModelError
  ~RobotModel();
  RobotModel(RobotModel&&) noexcept;
  RobotModel& operator=(RobotModel&&) noexcept;

  const ModelSpec& spec() const;
  const std::vector<JointLimits>& joint_limits() const;  // kJoints entries, base to tip
  // Names of the chain's links, base to tip: the base link first, then every link of the chain
  // including the fixed ones (tool0, ft_sensor, hand). Same order as links() and link_poses().
  std::vector<std::string> link_names() const;
  const std::vector<LinkInfo>& links() const;
  // Centre of mass of links()[link] in that link's frame (URDF inertial; the origin if it has no mass).
  Eigen::Vector3d link_cog(std::size_t link) const;
  // T_B_<link> for every link in link_names() order (out[0] is the identity: the base). `out` is resized
  // to links().size(), which allocates only when it is too small; pass the same vector every cycle.
  void link_poses(const Vector6& q, std::vector<Eigen::Isometry3d>& out) const;

  // The hand's inertial as the model uses it (URDF, or ModelSpec's override): mass, and CoG in the tip
  // frame E and in the sensor frame S (r_H of paper Eq. 8). Zero if the tip link has no inertial.
  double hand_mass_kg() const;
  Eigen::Vector3d hand_cog_E() const;
  Eigen::Vector3d hand_cog_S() const;
  // Fixed transform from the sensor frame to the tip frame, T_S_E.
  Eigen::Isometry3d T_S_E() const;

  // Pose of `frame` in B at q: T_B_<frame>.
  Eigen::Isometry3d pose(Frame frame, const Vector6& q) const;
  // Geometric Jacobian of `frame`'s origin, expressed in B, linear rows first: [v; w] = J q̇.
  Matrix6 jacobian(Frame frame, const Vector6& q) const;
  // Gravity torques g(q), N·m, of everything the arm carries (links, sensor, hand).
  Vector6 gravity(const Vector6& q) const;
  // Joint-space inertia M(q), kg·m².
  Matrix6 mass(const Vector6& q) const;
  // Coriolis and centrifugal torques C(q, q̇) q̇, N·m.
  Vector6 coriolis(const Vector6& q, const Vector6& qd) const;
  // The KDL chain base -> tip the queries use (for KDL solvers outside the model, e.g. the paper's LMA
  // IK as the benchmark baseline).
  const KDL::Chain& kdl_chain() const;
  // A copy whose hand weighs mass_kg (same CoG, rotational inertia scaled), without reading the URDF
  // again; 0 gives the arm up to the sensor (the momentum observer's model). Throws ModelError.
  RobotModel with_hand_mass(double mass_kg) const;

 private:
  struct Impl;
  explicit RobotModel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace haptel::model
