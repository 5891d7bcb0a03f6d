// The simulated robot as a tree of rigid bodies, in plain data: one body per URDF link (the arm, the
// flange, the wrist sensor, the hand's mount), then the soft hand's own bodies appended by soft_hand.cpp.
// multibody_builder.cpp turns it into a Bullet btMultiBody.
//
// Frames: every body has its URDF link frame L. T_P_J is the joint frame at q = 0 in the parent's link
// frame (the URDF joint origin); the child's link frame is the joint frame turned by q about `axis_J`.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace haptel::bullet {

struct RobotError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class JointKind { Fixed, Revolute, Prismatic, Spherical };

struct CollisionPrimitive {
  enum Kind { Box, Cylinder, Sphere } kind = Box;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box: full extents; cylinder: radius, length (z); sphere: radius
  Eigen::Isometry3d T_L_G = Eigen::Isometry3d::Identity();  // shape frame in the link frame
};

// Which part of the robot a body belongs to (for contact filtering and the ground truth).
enum class BodyGroup { Base, Arm, Hand };

struct BodySpec {
  std::string name;         // URDF link name, or the soft hand's body name
  std::string report_name;  // name in the ground truth: the URDF link it belongs to
  int parent = -1;          // index into the spec list; -1 for the root (the fixed base)
  JointKind joint = JointKind::Fixed;
  std::string joint_name;
  Eigen::Isometry3d T_P_J = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();                  // unit, in the joint (= child link) frame
  double lower = 0, upper = 0, velocity_limit = 0, effort_limit = 0;  // URDF <limit>, SI
  double mass = 0.0;
  Eigen::Vector3d com_L = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_L = Eigen::Matrix3d::Zero();  // about the CoM, axes of L, kg·m²
  std::vector<CollisionPrimitive> shapes;
  BodyGroup group = BodyGroup::Arm;
  std::array<float, 3> colour{0.75f, 0.75f, 0.78f};
};

struct RobotSpec {
  std::vector<BodySpec> bodies;             // bodies[0] is the root; every parent index is smaller than its child's
  std::vector<int> arm_joints;              // body indices of the movable URDF joints, base to tip (the 6 UR joints)
  int find(const std::string& name) const;  // -1 if absent
  // True when body `b` is `ancestor` or lies below it in the tree.
  bool is_descendant(int b, int ancestor) const;
};

// Reads the URDF (urdfdom) into a RobotSpec: every link with its inertial (rotated into the link frame)
// and its collision boxes, cylinders and spheres. Throws RobotError naming the file and the link or joint.
RobotSpec load_urdf(const std::string& path);

// Forward kinematics of the spec at joint positions q (one value per arm joint): T_B_L for every body.
// Independent of Bullet; the tests use it to check the multibody. Bodies past the arm keep joint 0.
std::vector<Eigen::Isometry3d> forward_kinematics(const RobotSpec& spec, const std::vector<double>& q);

}  // namespace haptel::bullet
