#include "truth/geometry_sources.hpp"

#include "haptel/scene/scene.hpp"
#include "model/robot_model.hpp"

namespace haptel::truth {

std::vector<RobotShape> robot_shapes_from_urdf(const std::string& urdf_path,
                                               const std::vector<std::string>& link_names) {
  try {
    return model::collision_shapes_from_urdf(urdf_path, link_names);
  } catch (const model::ModelError& e) {
    throw TruthError(std::string(e.what()) + " (ground truth)");
  }
}

std::vector<SceneShape> scene_shapes_from_file(const std::string& scene_path, std::string* target) {
  scene::Scene file;
  try {
    file = scene_path.empty() ? scene::empty_scene() : scene::load_scene(scene_path);
  } catch (const scene::SceneError& e) {
    throw TruthError(e.what());
  }
  auto convert = [](const scene::SceneObject& o) {
    SceneShape s;
    s.name = o.name;
    s.T_B_O = o.T_B_O;
    switch (o.shape) {
      case scene::Shape::Box:
        s.primitive = {Primitive::Box, o.size};
        break;
      case scene::Shape::Cylinder:
        s.primitive = {Primitive::Cylinder, Eigen::Vector3d(o.size.x(), o.size.y(), 0.0)};
        break;
      case scene::Shape::Sphere:
        s.primitive = {Primitive::Sphere, Eigen::Vector3d(o.size.x(), 0.0, 0.0)};
        break;
    }
    return s;
  };
  if (target) *target = file.target;
  std::vector<SceneShape> shapes;
  shapes.push_back(convert(file.table));
  for (const auto& o : file.objects) shapes.push_back(convert(o));
  return shapes;
}

}  // namespace haptel::truth
