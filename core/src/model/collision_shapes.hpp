// The robot's collision geometry as plain data: the URDF's <collision> primitives per link of the
// model's chain. The ground truth builds FCL objects from them; the contact locator samples their
// surfaces for candidate contact points.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace haptel::model {

struct Primitive {
  enum Kind { Box, Cylinder, Sphere, Capsule } kind = Box;
  // Box: full extents x, y, z. Cylinder and capsule: radius, length of the axis segment (local z;
  // a capsule's total length is length + 2 radius). Sphere: radius. Unused entries are 0. Metres.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
};

// A primitive fixed to robot link `link` (index into RobotModel::link_names()).
struct LinkShape {
  int link = -1;
  Primitive primitive;
  Eigen::Isometry3d T_L_G = Eigen::Isometry3d::Identity();  // shape frame G in the link frame L
};

// Every <collision> box, cylinder and sphere of the links named in `link_names` (the robot model's
// chain, base to tip), each tagged with its index in `link_names`. Links outside the list are ignored.
// Throws ModelError naming the file and link for a mesh, a shape without size or an unreadable file.
std::vector<LinkShape> collision_shapes_from_urdf(const std::string& urdf_path,
                                                  const std::vector<std::string>& link_names);

}  // namespace haptel::model
