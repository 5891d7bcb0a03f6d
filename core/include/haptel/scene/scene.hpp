// haptel scene files: the reader of the world a simulated trial runs in (assets/scenes/*.yaml, format
// documented in assets/scenes/README.md): the table, the obstacles, the target ball, the robot's start
// pose and scripted external forces.
//
// One reader for everyone who needs the world: the core's FCL ground truth, the Bullet backend, and any
// simulation plug-in built out of tree, so they all see the same objects at the same poses and refuse a
// bad file with the same message. Installed with the SDK as the static library haptel::scene
// (find_package(haptel), target_link_libraries(my_plugin PRIVATE haptel::scene)); it links yaml-cpp.
// Plain data, no physics engine's types. A public, installed header: part of the SDK's versioned contract,
// like the ABI headers.
//
// Frames: every pose and force is given in B, the robot base frame (`base_link`: z up, origin on the
// base's mounting face). The table top is where the robot base stands. Units SI.
#ifndef HAPTEL_SCENE_SCENE_HPP
#define HAPTEL_SCENE_SCENE_HPP

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace haptel::scene {

// A scene file problem: the message names the file, the line and the field, and what was expected.
struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class Shape { Box, Cylinder, Sphere };

// Contact and bulk properties of a named material (see materials() for the built-in table).
struct Material {
  std::string name;
  double friction = 0.5;  // Coulomb coefficient, combined with the other body's by product
  double restitution = 0.0;
  double contact_stiffness = 0.0;  // N/m; 0 = rigid contact (Bullet's default constraint)
  double contact_damping = 0.0;    // N·s/m, used with contact_stiffness
  double density = 1000.0;         // kg/m³, for objects without an explicit mass
  std::array<double, 3> colour{0.7, 0.7, 0.7};
};

// The built-in materials: soft (foam rubber), hard (polystyrene), wood (the table), ball (the soft
// target), rigid (anything stiff and heavy). Throws SceneError for an unknown name.
const Material& material(const std::string& name);
const std::vector<Material>& materials();

struct SceneObject {
  std::string name;
  Shape shape = Shape::Box;
  // box: full extents x, y, z; cylinder: radius, height (axis = the object's z); sphere: radius.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Isometry3d T_B_O = Eigen::Isometry3d::Identity();  // pose of the object's centre in B
  Material material;
  bool is_static = false;
  double mass_kg = 0.0;  // > 0 for dynamic objects (explicit or from the material density)
  std::array<double, 3> colour{0.7, 0.7, 0.7};
  int line = 0;  // where it was defined, for messages

  double volume() const;
  // Lowest point of the object in B (z), for its current pose.
  double bottom_z(const Eigen::Isometry3d& T_B_now) const;
};

// A scripted external force on a robot link (the paper's weights on link 4 and on the hand, Fig. 6).
struct ScriptedForce {
  std::string link;              // URDF link name
  Eigen::Vector3d p_L{0, 0, 0};  // application point in the link's URDF frame, m
  Eigen::Vector3d f_B{0, 0, 0};  // force in B, N
  double start_s = 0.0;          // active while start_s <= t < end_s (simulated time since configure)
  double end_s = 0.0;
  int line = 0;
};

struct Scene {
  std::string file;
  std::string name;
  std::string description;
  Eigen::Vector3d gravity_B{0, 0, -9.81};
  SceneObject table;                        // static box named "table"; its top face is table_top_z()
  std::vector<SceneObject> objects;         // obstacles and the target
  std::string target = "ball";              // name of the object the task is about ("" = no task)
  std::optional<std::array<double, 6>> q0;  // robot start pose, rad
  std::vector<ScriptedForce> forces;

  double table_top_z() const { return table.T_B_O.translation().z() + 0.5 * table.size.z(); }
  const SceneObject* find(const std::string& object_name) const;
};

// Reads and validates a scene file. Throws SceneError("file:line: field: what was expected").
Scene load_scene(const std::string& path);
// The same from YAML text (file = the name to use in messages), for tests.
Scene parse_scene(const std::string& yaml_text, const std::string& file);
// The scene used when none is configured: the table alone, no task.
Scene empty_scene();

}  // namespace haptel::scene

#endif  // HAPTEL_SCENE_SCENE_HPP
