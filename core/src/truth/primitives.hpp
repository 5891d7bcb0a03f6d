// The geometry the ground truth works with, as plain data (no FCL types): convex primitives attached to
// a robot link or a scene object. geometry_sources.cpp reads them from the URDF and the scene file,
// contact_world.cpp turns them into FCL collision objects.
#pragma once

#include <Eigen/Geometry>
#include <stdexcept>
#include <string>

#include "model/collision_shapes.hpp"

namespace haptel::truth {

// A bad URDF/scene for the ground truth, or a bad truth.* key: the message names file/key and what was
// expected.
struct TruthError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The robot's shapes come from the model library (model/collision_shapes.hpp): the same data, read
// once from the URDF for the ground truth and the contact locator alike.
using Primitive = model::Primitive;
using RobotShape = model::LinkShape;

// A primitive in the scene, at a pose in the base frame B.
struct SceneShape {
  std::string name;  // the scene object's name ("table", "box_1", "ball")
  Primitive primitive;
  Eigen::Isometry3d T_B_O = Eigen::Isometry3d::Identity();
};

}  // namespace haptel::truth
