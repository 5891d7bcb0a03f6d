#include "model/collision_shapes.hpp"
#include "haptel/sdk/input_bounds.hpp"

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <fstream>
#include <sstream>

#include "model/robot_model.hpp"

namespace haptel::model {

namespace {

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  // urdf::Rotation is a unit quaternion (x, y, z, w).
  Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  T.linear() = q.normalized().toRotationMatrix();
  return T;
}

}  // namespace

std::vector<LinkShape> collision_shapes_from_urdf(const std::string& urdf_path,
                                                  const std::vector<std::string>& link_names) {
  std::string text;
  try {
    text = sdk::read_text_file(urdf_path);
    sdk::check_xml_nesting(text, urdf_path);
  } catch (const sdk::InputBoundsError& e) {
    throw ModelError(std::string("URDF ") + e.what());
  }
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
  if (!model) throw ModelError(urdf_path + ": the URDF does not parse (see `haptel inspect` for details)");

  std::vector<LinkShape> shapes;
  for (std::size_t i = 0; i < link_names.size(); ++i) {
    const urdf::LinkConstSharedPtr link = model->getLink(link_names[i]);
    if (!link) throw ModelError(urdf_path + ": link '" + link_names[i] + "' of the robot model is not in the URDF");
    for (const auto& c : link->collision_array) {
      if (!c || !c->geometry) continue;
      LinkShape s;
      s.link = static_cast<int>(i);
      s.T_L_G = to_isometry(c->origin);
      switch (c->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(*c->geometry);
          s.primitive = {Primitive::Box, Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z)};
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& y = static_cast<const urdf::Cylinder&>(*c->geometry);
          s.primitive = {Primitive::Cylinder, Eigen::Vector3d(y.radius, y.length, 0.0)};
          break;
        }
        case urdf::Geometry::SPHERE: {
          const auto& p = static_cast<const urdf::Sphere&>(*c->geometry);
          s.primitive = {Primitive::Sphere, Eigen::Vector3d(p.radius, 0.0, 0.0)};
          break;
        }
        default:
          throw ModelError(urdf_path + ": link '" + link->name +
                           "': collision meshes are not supported; use box, cylinder or sphere");
      }
      if (!(s.primitive.size.maxCoeff() > 0.0))
        throw ModelError(urdf_path + ": link '" + link->name + "': a collision shape has no positive size");
      shapes.push_back(s);
    }
  }
  return shapes;
}

}  // namespace haptel::model
