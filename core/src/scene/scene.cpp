// YAML → Scene. Every field is checked where it is read, and every message says file:line, the field's
// path (objects[2].size) and what was expected, so a typo in a scene never becomes a silent default.
#include "haptel/scene/scene.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "haptel/sdk/input_bounds.hpp"

namespace haptel::scene {

namespace {
// A scene of a few hundred objects is a few hundred kilobytes.
constexpr std::size_t kMaxSceneBytes = std::size_t{4} << 20;
// The world a scene may describe: what a simulation builds in reasonable time, around a robot arm.
constexpr std::size_t kMaxObjects = 500;
constexpr double kWorldHalfSize = 10.0;                          // m: |x|, |y|, |z| of every position
constexpr double kMaxDimension = 10.0;                           // m: a box's extent, a radius, a height
constexpr double kMaxMass = 1000.0;                              // kg
constexpr double kMaxJointAngle = 2 * 3.141592653589793 + 1e-9;  // rad: a UR joint turns ±2π
}  // namespace

namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<Material> make_materials() {
  std::vector<Material> m(5);
  // Foam rubber: compliant contact (a few mm per 10 N), grippy, very light, so the arm can push it.
  m[0] = {"soft", 0.9, 0.0, 2500.0, 40.0, 35.0, {0.95, 0.80, 0.15}};
  // Polystyrene: stiff contact, light.
  m[1] = {"hard", 0.5, 0.0, 0.0, 0.0, 60.0, {0.92, 0.92, 0.96}};
  // The wooden table.
  m[2] = {"wood", 0.6, 0.0, 0.0, 0.0, 600.0, {0.55, 0.38, 0.22}};
  // The soft red target ball: compliant and grippy, ~50 g for 8 cm.
  m[3] = {"ball", 1.0, 0.0, 1500.0, 15.0, 190.0, {0.85, 0.05, 0.05}};
  // Anything stiff and heavy (fixtures, weights).
  m[4] = {"rigid", 0.5, 0.0, 0.0, 0.0, 1000.0, {0.45, 0.45, 0.5}};
  return m;
}

// Locates messages: "file:line: field: ".
struct Where {
  const std::string& file;
  std::string at(const YAML::Node& node, const std::string& field) const {
    const auto mark = node.Mark();
    const int line = mark.line >= 0 ? mark.line + 1 : 0;
    return file + ":" + std::to_string(line) + ": " + field + ": ";
  }
  [[noreturn]] void fail(const YAML::Node& node, const std::string& field, const std::string& what) const {
    throw SceneError(at(node, field) + what);
  }
};

int line_of(const YAML::Node& node) { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

double read_number(const Where& w, const YAML::Node& node, const std::string& field) {
  if (!node.IsScalar()) w.fail(node, field, "expected a number");
  try {
    const double v = node.as<double>();
    if (!std::isfinite(v)) w.fail(node, field, "expected a finite number, got '" + node.Scalar() + "'");
    return v;
  } catch (const YAML::Exception&) {
    w.fail(node, field, "expected a number, got '" + node.Scalar() + "'");
  }
}

std::string read_string(const Where& w, const YAML::Node& node, const std::string& field) {
  if (!node.IsScalar()) w.fail(node, field, "expected a string");
  return node.Scalar();
}

bool read_bool(const Where& w, const YAML::Node& node, const std::string& field) {
  if (!node.IsScalar()) w.fail(node, field, "expected true or false");
  try {
    return node.as<bool>();
  } catch (const YAML::Exception&) {
    w.fail(node, field, "expected true or false, got '" + node.Scalar() + "'");
  }
}

std::vector<double> read_numbers(const Where& w, const YAML::Node& node, const std::string& field, std::size_t n_min,
                                 std::size_t n_max) {
  if (!node.IsSequence()) w.fail(node, field, "expected a list of numbers, e.g. [0.1, 0.2, 0.3]");
  if (node.size() < n_min || node.size() > n_max) {
    const std::string want =
        n_min == n_max ? std::to_string(n_min) : std::to_string(n_min) + " to " + std::to_string(n_max);
    w.fail(node, field, "expected " + want + " numbers, got " + std::to_string(node.size()));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < node.size(); ++i)
    out.push_back(read_number(w, node[i], field + "[" + std::to_string(i) + "]"));
  return out;
}

Eigen::Vector3d read_vec3(const Where& w, const YAML::Node& node, const std::string& field) {
  const auto v = read_numbers(w, node, field, 3, 3);
  return {v[0], v[1], v[2]};
}

std::array<double, 3> read_colour(const Where& w, const YAML::Node& node, const std::string& field) {
  const auto v = read_numbers(w, node, field, 3, 3);
  for (std::size_t i = 0; i < 3; ++i)
    if (v[i] < 0.0 || v[i] > 1.0)
      w.fail(node[i], field + "[" + std::to_string(i) + "]", "expected an RGB value in [0, 1]");
  return {v[0], v[1], v[2]};
}

// Rejects keys the format does not know, listing the ones it does.
void check_keys(const Where& w, const YAML::Node& map, const std::string& field, const std::set<std::string>& known) {
  if (!map.IsMap()) w.fail(map, field, "expected a map");
  for (const auto& kv : map) {
    const std::string key = kv.first.Scalar();
    if (known.count(key) == 0) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      w.fail(kv.first, field.empty() ? key : field + "." + key, "unknown key (expected one of: " + list + ")");
    }
  }
}

// pose: {xyz: [x, y, z], rpy: [roll, pitch, yaw]}; rpy as in URDF: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Isometry3d read_pose(const Where& w, const YAML::Node& node, const std::string& field) {
  check_keys(w, node, field, {"xyz", "rpy"});
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (!node["xyz"]) w.fail(node, field, "missing 'xyz' (the centre in B, m)");
  T.translation() = read_vec3(w, node["xyz"], field + ".xyz");
  if (!(T.translation().cwiseAbs().maxCoeff() <= kWorldHalfSize))
    w.fail(node["xyz"], field + ".xyz", "expected a position within ±10 m of the base");
  if (node["rpy"]) {
    const Eigen::Vector3d rpy = read_vec3(w, node["rpy"], field + ".rpy");
    T.linear() =
        (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
  }
  return T;
}

Shape read_shape(const Where& w, const YAML::Node& node, const std::string& field) {
  const std::string s = read_string(w, node, field);
  if (s == "box") return Shape::Box;
  if (s == "cylinder") return Shape::Cylinder;
  if (s == "sphere") return Shape::Sphere;
  w.fail(node, field, "expected box, cylinder or sphere, got '" + s + "'");
}

Eigen::Vector3d read_size(const Where& w, const YAML::Node& node, const std::string& field, Shape shape) {
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  switch (shape) {
    case Shape::Box: {
      if (!node.IsSequence() || node.size() != 3) w.fail(node, field, "a box takes [x, y, z] full extents in m");
      size = read_vec3(w, node, field);
      break;
    }
    case Shape::Cylinder: {
      if (!node.IsSequence() || node.size() != 2) w.fail(node, field, "a cylinder takes [radius, height] in m");
      const auto v = read_numbers(w, node, field, 2, 2);
      size = {v[0], v[1], 0.0};
      break;
    }
    case Shape::Sphere: {
      if (!node.IsSequence() || node.size() != 1) w.fail(node, field, "a sphere takes [radius] in m");
      size = {read_numbers(w, node, field, 1, 1)[0], 0.0, 0.0};
      break;
    }
  }
  const int n = shape == Shape::Box ? 3 : shape == Shape::Cylinder ? 2 : 1;
  for (int i = 0; i < n; ++i)
    if (!(size[i] > 0.0 && size[i] <= kMaxDimension))
      w.fail(node, field, "every dimension must be positive and at most 10 m");
  return size;
}

SceneObject read_object(const Where& w, const YAML::Node& node, const std::string& field,
                        const std::string& default_material) {
  check_keys(w, node, field, {"name", "shape", "size", "pose", "material", "mass", "static", "colour"});
  SceneObject o;
  o.line = line_of(node);
  if (!node["name"]) w.fail(node, field, "missing 'name'");
  o.name = read_string(w, node["name"], field + ".name");
  if (o.name.empty() || o.name.size() >= 32) w.fail(node["name"], field + ".name", "expected 1 to 31 characters");
  if (!node["shape"]) w.fail(node, field, "missing 'shape' (box, cylinder or sphere)");
  o.shape = read_shape(w, node["shape"], field + ".shape");
  if (!node["size"]) w.fail(node, field, "missing 'size'");
  o.size = read_size(w, node["size"], field + ".size", o.shape);
  if (!node["pose"]) w.fail(node, field, "missing 'pose' ({xyz: [...], rpy: [...]} in B)");
  o.T_B_O = read_pose(w, node["pose"], field + ".pose");
  const std::string mat = node["material"] ? read_string(w, node["material"], field + ".material") : default_material;
  try {
    o.material = material(mat);
  } catch (const SceneError& e) {
    w.fail(node["material"], field + ".material", e.what());
  }
  o.colour = node["colour"] ? read_colour(w, node["colour"], field + ".colour") : o.material.colour;
  o.is_static = node["static"] ? read_bool(w, node["static"], field + ".static") : false;
  if (node["mass"]) {
    if (o.is_static)
      w.fail(node["mass"], field + ".mass", "a static object has no mass; remove 'mass' or set static: false");
    o.mass_kg = read_number(w, node["mass"], field + ".mass");
    if (!(o.mass_kg > 0.0 && o.mass_kg <= kMaxMass))
      w.fail(node["mass"], field + ".mass", "expected a positive mass of at most 1000 kg");
  } else if (!o.is_static) {
    o.mass_kg = o.material.density * o.volume();
  }
  return o;
}

ScriptedForce read_force(const Where& w, const YAML::Node& node, const std::string& field) {
  check_keys(w, node, field, {"link", "point", "force", "start", "end"});
  ScriptedForce f;
  f.line = line_of(node);
  for (const char* key : {"link", "force", "start", "end"})
    if (!node[key]) w.fail(node, field, std::string("missing '") + key + "'");
  f.link = read_string(w, node["link"], field + ".link");
  if (node["point"]) f.p_L = read_vec3(w, node["point"], field + ".point");
  f.f_B = read_vec3(w, node["force"], field + ".force");
  f.start_s = read_number(w, node["start"], field + ".start");
  f.end_s = read_number(w, node["end"], field + ".end");
  if (f.start_s < 0.0) w.fail(node["start"], field + ".start", "expected a time >= 0 s");
  if (!(f.end_s > f.start_s)) w.fail(node["end"], field + ".end", "expected a time after start");
  return f;
}

SceneObject default_table() {
  SceneObject t;
  t.name = "table";
  t.shape = Shape::Box;
  t.size = {1.02, 0.75, 0.04};
  // The robot base stands near the middle of one long edge, facing the table.
  t.T_B_O.translation() = Eigen::Vector3d(0.40, 0.0, -0.02);
  t.material = material("wood");
  t.colour = t.material.colour;
  t.is_static = true;
  return t;
}

}  // namespace

const std::vector<Material>& materials() {
  static const std::vector<Material> all = make_materials();
  return all;
}

const Material& material(const std::string& name) {
  for (const auto& m : materials())
    if (m.name == name) return m;
  std::string list;
  for (const auto& m : materials()) list += (list.empty() ? "" : ", ") + m.name;
  throw SceneError("unknown material '" + name + "' (expected one of: " + list + ")");
}

double SceneObject::volume() const {
  switch (shape) {
    case Shape::Box:
      return size.x() * size.y() * size.z();
    case Shape::Cylinder:
      return kPi * size.x() * size.x() * size.y();
    case Shape::Sphere:
      return 4.0 / 3.0 * kPi * size.x() * size.x() * size.x();
  }
  return 0.0;
}

double SceneObject::bottom_z(const Eigen::Isometry3d& T_B_now) const {
  const Eigen::Matrix3d& R = T_B_now.linear();
  const double cz = T_B_now.translation().z();
  switch (shape) {
    case Shape::Sphere:
      return cz - size.x();
    case Shape::Box: {
      // Half extent along B's z of a rotated box: sum of |R(2, i)| * half size i.
      const double h =
          0.5 * (std::abs(R(2, 0)) * size.x() + std::abs(R(2, 1)) * size.y() + std::abs(R(2, 2)) * size.z());
      return cz - h;
    }
    case Shape::Cylinder: {
      const double axis_z = std::abs(R(2, 2));
      const double radial = std::sqrt(std::max(0.0, 1.0 - axis_z * axis_z));
      return cz - (0.5 * size.y() * axis_z + size.x() * radial);
    }
  }
  return cz;
}

const SceneObject* Scene::find(const std::string& object_name) const {
  if (object_name == table.name) return &table;
  for (const auto& o : objects)
    if (o.name == object_name) return &o;
  return nullptr;
}

Scene empty_scene() {
  Scene s;
  s.name = "empty";
  s.table = default_table();
  s.target.clear();
  return s;
}

Scene parse_scene(const std::string& yaml_text, const std::string& file) {
  YAML::Node root;
  try {
    sdk::check_yaml_nesting(yaml_text, file);
    root = YAML::Load(yaml_text);
  } catch (const sdk::InputBoundsError& e) {
    throw SceneError(e.what());
  } catch (const YAML::ParserException& e) {
    throw SceneError(file + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  const Where w{file};
  if (!root.IsMap())
    throw SceneError(file + ":1: expected a map with 'table', 'objects', ... (see assets/scenes/README.md)");
  check_keys(w, root, "", {"name", "description", "gravity", "table", "robot", "objects", "target", "forces"});

  Scene s;
  s.file = file;
  s.table = default_table();
  if (root["name"]) s.name = read_string(w, root["name"], "name");
  if (root["description"]) s.description = read_string(w, root["description"], "description");
  if (root["gravity"]) s.gravity_B = read_vec3(w, root["gravity"], "gravity");

  if (const YAML::Node t = root["table"]) {
    check_keys(w, t, "table", {"size", "pose", "material", "colour"});
    if (t["size"]) s.table.size = read_size(w, t["size"], "table.size", Shape::Box);
    if (t["pose"]) s.table.T_B_O = read_pose(w, t["pose"], "table.pose");
    if (t["material"]) {
      try {
        s.table.material = material(read_string(w, t["material"], "table.material"));
      } catch (const SceneError& e) {
        w.fail(t["material"], "table.material", e.what());
      }
      s.table.colour = s.table.material.colour;
    }
    if (t["colour"]) s.table.colour = read_colour(w, t["colour"], "table.colour");
    s.table.line = line_of(t);
  }

  if (const YAML::Node r = root["robot"]) {
    check_keys(w, r, "robot", {"q0"});
    if (r["q0"]) {
      const auto q = read_numbers(w, r["q0"], "robot.q0", 6, 6);
      for (double angle : q)
        if (!(std::abs(angle) <= kMaxJointAngle)) w.fail(r["q0"], "robot.q0", "expected joint angles within ±2π rad");
      std::array<double, 6> q0{};
      for (std::size_t i = 0; i < 6; ++i) q0[i] = q[i];
      s.q0 = q0;
    }
  }

  std::set<std::string> names{"table"};
  if (const YAML::Node objs = root["objects"]) {
    if (!objs.IsSequence()) w.fail(objs, "objects", "expected a list of objects");
    if (objs.size() > kMaxObjects)
      w.fail(objs, "objects", std::to_string(objs.size()) + " objects, more than the 500 a scene may have");
    for (std::size_t i = 0; i < objs.size(); ++i) {
      const std::string field = "objects[" + std::to_string(i) + "]";
      SceneObject o = read_object(w, objs[i], field, "hard");
      if (!names.insert(o.name).second)
        w.fail(objs[i]["name"], field + ".name", "duplicate object name '" + o.name + "'");
      s.objects.push_back(std::move(o));
    }
  }

  if (root["target"]) {
    s.target = read_string(w, root["target"], "target");
    if (!s.target.empty() && s.find(s.target) == nullptr)
      w.fail(root["target"], "target", "no object named '" + s.target + "'");
  } else if (s.find("ball") == nullptr) {
    s.target.clear();  // no ball, no task
  }
  if (!s.target.empty() && s.find(s.target)->is_static)
    w.fail(root["target"] ? root["target"] : root, "target", "the target '" + s.target + "' must not be static");

  if (const YAML::Node forces = root["forces"]) {
    if (!forces.IsSequence()) w.fail(forces, "forces", "expected a list of scripted forces");
    for (std::size_t i = 0; i < forces.size(); ++i)
      s.forces.push_back(read_force(w, forces[i], "forces[" + std::to_string(i) + "]"));
  }
  return s;
}

Scene load_scene(const std::string& path) {
  try {
    return parse_scene(sdk::read_text_file(path, kMaxSceneBytes), path);
  } catch (const sdk::InputBoundsError& e) {
    throw SceneError(e.what());
  }
}

}  // namespace haptel::scene
