// URDF (urdfdom) → RobotSpec. urdfdom reports parse problems through console_bridge, which would print
// to stderr; they are captured here and put into the exception instead (plug-ins never print).
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "haptel/sdk/input_bounds.hpp"
#include "robot_spec.hpp"

namespace haptel::bullet {

namespace {

class CaptureOutput : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) text_ += (text_.empty() ? "" : "; ") + text;
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

Eigen::Isometry3d to_iso(const urdf::Pose& p) {
  double x = 0, y = 0, z = 0, w = 1;
  p.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}

Eigen::Isometry3d joint_motion(const BodySpec& b, double q) {
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
  if (b.joint == JointKind::Revolute) M.linear() = Eigen::AngleAxisd(q, b.axis_J).toRotationMatrix();
  if (b.joint == JointKind::Prismatic) M.translation() = q * b.axis_J;
  return M;
}

}  // namespace

int RobotSpec::find(const std::string& name) const {
  for (std::size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].name == name) return static_cast<int>(i);
  return -1;
}

bool RobotSpec::is_descendant(int b, int ancestor) const {
  while (b >= 0) {
    if (b == ancestor) return true;
    b = bodies[static_cast<std::size_t>(b)].parent;
  }
  return false;
}

RobotSpec load_urdf(const std::string& path) {
  if (path.empty())
    throw RobotError("no URDF configured (set robot.urdf in the trial config or the backend's 'urdf' parameter)");
  std::string text;
  try {
    text = sdk::read_text_file(path);
    sdk::check_xml_nesting(text, path);
  } catch (const sdk::InputBoundsError& e) {
    throw RobotError(e.what());
  }

  CaptureOutput capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
  console_bridge::restorePreviousOutputHandler();
  if (!model) throw RobotError(path + ": not a valid URDF" + (capture.text().empty() ? "" : ": " + capture.text()));
  urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) throw RobotError(path + ": the URDF has no root link");

  RobotSpec spec;
  std::function<void(const urdf::LinkConstSharedPtr&, int)> add = [&](const urdf::LinkConstSharedPtr& link,
                                                                      int parent) {
    BodySpec b;
    b.name = link->name;
    b.report_name = link->name;
    b.parent = parent;
    b.group = parent < 0 ? BodyGroup::Base : BodyGroup::Arm;
    if (const auto& j = link->parent_joint) {
      b.joint_name = j->name;
      b.T_P_J = to_iso(j->parent_to_joint_origin_transform);
      const Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
      switch (j->type) {
        case urdf::Joint::FIXED:
          b.joint = JointKind::Fixed;
          break;
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
          b.joint = JointKind::Revolute;
          break;
        case urdf::Joint::PRISMATIC:
          b.joint = JointKind::Prismatic;
          break;
        default:
          throw RobotError(path + ": joint '" + j->name +
                           "': only fixed, revolute, continuous and prismatic joints are supported");
      }
      if (b.joint != JointKind::Fixed) {
        if (axis.norm() < 1e-9) throw RobotError(path + ": joint '" + j->name + "': the axis must not be zero");
        b.axis_J = axis.normalized();
        if (j->limits) {
          b.lower = j->limits->lower;
          b.upper = j->limits->upper;
          b.velocity_limit = j->limits->velocity;
          b.effort_limit = j->limits->effort;
        }
        if (j->type == urdf::Joint::CONTINUOUS) {
          b.lower = -1e9;
          b.upper = 1e9;
        }
        if (!(b.effort_limit > 0.0) || !(b.velocity_limit > 0.0))
          throw RobotError(path + ": joint '" + j->name +
                           "': a <limit> with positive effort and velocity is required (the servo uses them)");
      }
    }
    if (const auto& inertial = link->inertial) {
      b.mass = inertial->mass;
      if (b.mass < 0.0) throw RobotError(path + ": link '" + link->name + "': negative mass");
      const Eigen::Isometry3d T_L_I = to_iso(inertial->origin);
      Eigen::Matrix3d I;
      I << inertial->ixx, inertial->ixy, inertial->ixz, inertial->ixy, inertial->iyy, inertial->iyz, inertial->ixz,
          inertial->iyz, inertial->izz;
      b.com_L = T_L_I.translation();
      b.inertia_L = T_L_I.linear() * I * T_L_I.linear().transpose();
    }
    if (b.joint != JointKind::Fixed && !(b.mass > 0.0))
      throw RobotError(path + ": link '" + link->name +
                       "': a link on a movable joint needs an <inertial> with a positive mass");
    for (const auto& c : link->collision_array) {
      if (!c || !c->geometry) continue;
      CollisionPrimitive p;
      p.T_L_G = to_iso(c->origin);
      switch (c->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto* box = static_cast<const urdf::Box*>(c->geometry.get());
          p.kind = CollisionPrimitive::Box;
          p.size = {box->dim.x, box->dim.y, box->dim.z};
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto* cyl = static_cast<const urdf::Cylinder*>(c->geometry.get());
          p.kind = CollisionPrimitive::Cylinder;
          p.size = {cyl->radius, cyl->length, 0.0};
          break;
        }
        case urdf::Geometry::SPHERE: {
          const auto* sph = static_cast<const urdf::Sphere*>(c->geometry.get());
          p.kind = CollisionPrimitive::Sphere;
          p.size = {sph->radius, 0.0, 0.0};
          break;
        }
        default:
          throw RobotError(path + ": link '" + link->name +
                           "': collision meshes are not supported; use box, cylinder or sphere");
      }
      b.shapes.push_back(p);
    }
    const int index = static_cast<int>(spec.bodies.size());
    const bool movable = b.joint != JointKind::Fixed;
    spec.bodies.push_back(std::move(b));
    if (movable) spec.arm_joints.push_back(index);
    for (const auto& child : link->child_links) add(child, index);
  };
  add(root, -1);
  return spec;
}

std::vector<Eigen::Isometry3d> forward_kinematics(const RobotSpec& spec, const std::vector<double>& q) {
  std::vector<Eigen::Isometry3d> T_B_L(spec.bodies.size(), Eigen::Isometry3d::Identity());
  for (std::size_t i = 0; i < spec.bodies.size(); ++i) {
    const BodySpec& b = spec.bodies[i];
    if (b.parent < 0) continue;
    double qi = 0.0;
    for (std::size_t k = 0; k < spec.arm_joints.size() && k < q.size(); ++k)
      if (spec.arm_joints[k] == static_cast<int>(i)) qi = q[k];
    T_B_L[i] = T_B_L[static_cast<std::size_t>(b.parent)] * b.T_P_J * joint_motion(b, qi);
  }
  return T_B_L;
}

}  // namespace haptel::bullet
