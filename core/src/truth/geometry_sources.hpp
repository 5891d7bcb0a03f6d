// Where the ground truth's geometry comes from: the robot's URDF collision elements (read with urdfdom,
// the same file the robot model and the Bullet backend load) and the scene file's table and objects
// (haptel::scene, the reader the simulation backends use too, so they all see the same world).
#pragma once

#include <string>
#include <vector>

#include "truth/primitives.hpp"

namespace haptel::truth {

// Every <collision> box, cylinder and sphere of the links named in `link_names` (the robot model's
// chain, base to tip), each tagged with its index in `link_names`. Links outside the list are ignored.
// Throws TruthError naming the file and link for a mesh or an unreadable file.
std::vector<RobotShape> robot_shapes_from_urdf(const std::string& urdf_path,
                                               const std::vector<std::string>& link_names);

// The table and every object of the scene file at `scene_path`, at the poses the file gives (dynamic
// objects at their start pose). An empty path gives the default scene (the table alone), as the Bullet
// backend does. Throws TruthError with the scene reader's "file:line: field: ..." message. `target`, when
// given, receives the name of the scene's task object ("" if none).
std::vector<SceneShape> scene_shapes_from_file(const std::string& scene_path, std::string* target = nullptr);

}  // namespace haptel::truth
