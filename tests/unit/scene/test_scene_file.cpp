// The scene file reader (haptel::scene, haptel/scene/scene.hpp): objects, forces and defaults as the
// format documents them (assets/scenes/README.md), error messages that name the file, the line, the field
// and what was expected, and every shipped scene.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "haptel/scene/scene.hpp"

namespace haptel::scene::testing {
namespace {

std::string asset(const std::string& rel) { return std::string(HAPTEL_ASSET_DIR) + "/" + rel; }

std::string error_of(const std::string& yaml) {
  try {
    parse_scene(yaml, "s.yaml");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

TEST(SceneFile, ParsesObjectsForcesAndDefaults) {
  const Scene s = parse_scene(R"(
name: t
table: {size: [1.0, 0.5, 0.04], pose: {xyz: [0.4, 0, -0.02]}}
robot: {q0: [0, -1, 1, 0, 1, 0]}
objects:
  - {name: ball, shape: sphere, size: [0.04], pose: {xyz: [0.6, 0.1, 0.04]}, material: ball}
  - {name: wall, shape: box, size: [0.1, 0.2, 0.3], pose: {xyz: [0.5, 0, 0.15], rpy: [0, 0, 1.5708]}, material: soft, mass: 0.3}
  - {name: post, shape: cylinder, size: [0.05, 0.2], pose: {xyz: [0.7, 0, 0.1]}, material: hard, static: true}
forces:
  - {link: forearm_link, point: [0.1, 0, 0], force: [0, 0, -10], start: 1, end: 2}
)",
                              "t.yaml");
  EXPECT_EQ(s.name, "t");
  EXPECT_DOUBLE_EQ(s.table_top_z(), 0.0);
  ASSERT_TRUE(s.q0.has_value());
  EXPECT_DOUBLE_EQ((*s.q0)[1], -1.0);
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.target, "ball") << "the ball is the default target";
  EXPECT_NEAR(s.objects[0].mass_kg, 190.0 * 4.0 / 3.0 * M_PI * 0.04 * 0.04 * 0.04, 1e-12)
      << "mass from the material density";
  EXPECT_DOUBLE_EQ(s.objects[1].mass_kg, 0.3);
  EXPECT_TRUE(s.objects[2].is_static);
  EXPECT_EQ(s.objects[1].material.name, "soft");
  EXPECT_GT(s.objects[1].material.contact_stiffness, 0.0) << "foam is compliant";
  EXPECT_EQ(s.objects[2].material.contact_stiffness, 0.0) << "polystyrene is stiff";
  // A box turned 90° about z: its bottom is still half its height below the centre.
  EXPECT_NEAR(s.objects[1].bottom_z(s.objects[1].T_B_O), 0.0, 1e-9);
  // Tipped on its side (90° about x), the 0.2 m box side is vertical.
  Eigen::Isometry3d tipped = s.objects[1].T_B_O;
  tipped.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_NEAR(s.objects[1].bottom_z(tipped), 0.15 - 0.1, 1e-9);
  ASSERT_EQ(s.forces.size(), 1u);
  EXPECT_EQ(s.forces[0].link, "forearm_link");
  EXPECT_DOUBLE_EQ(s.forces[0].f_B.z(), -10.0);
}

TEST(SceneFile, ErrorsNameTheFileTheLineTheFieldAndWhatWasExpected) {
  EXPECT_EQ(error_of("objects:\n  - {name: a, shape: box, size: [0.1, 0.2], pose: {xyz: [0, 0, 0]}}\n"),
            "s.yaml:2: objects[0].size: a box takes [x, y, z] full extents in m");
  EXPECT_EQ(error_of("objects:\n  - {name: a, shape: cone, size: [0.1], pose: {xyz: [0, 0, 0]}}\n"),
            "s.yaml:2: objects[0].shape: expected box, cylinder or sphere, got 'cone'");
  const std::string unknown = error_of("table: {size: [1, 1, 0.1], colour: [1, 0, 0], legs: 4}\n");
  EXPECT_NE(unknown.find("s.yaml:1: table.legs: unknown key"), std::string::npos) << unknown;
  const std::string material =
      error_of("objects:\n\n  - {name: a, shape: sphere, size: [0.1], pose: {xyz: [0, 0, 0]}, material: jelly}\n");
  EXPECT_NE(material.find("s.yaml:3: objects[0].material: unknown material 'jelly'"), std::string::npos) << material;
  EXPECT_NE(error_of("objects:\n  - {name: a, shape: sphere, size: [0.1], pose: {xyz: [0, 0, 0]}}\n  - {name: a, "
                     "shape: sphere, size: [0.1], pose: {xyz: [1, 0, 0]}}\n")
                .find("duplicate object name 'a'"),
            std::string::npos);
  EXPECT_NE(error_of("target: rock\n").find("target: no object named 'rock'"), std::string::npos);
  EXPECT_NE(error_of("forces:\n  - {link: a, force: [0, 0, 1], start: 2, end: 1}\n")
                .find("s.yaml:2: forces[0].end: expected a time after start"),
            std::string::npos);
  EXPECT_NE(error_of("objects: [{name: a, shape: box, size: [1, 1, x], pose: {xyz: [0, 0, 0]}}]\n")
                .find("objects[0].size[2]: expected a number, got 'x'"),
            std::string::npos);
  EXPECT_NE(error_of("name: [unclosed\n").find("YAML syntax error"), std::string::npos);
  EXPECT_NE(
      error_of("objects:\n  - {name: a, shape: box, size: [1, 1, 1], pose: {xyz: [0, 0, 0]}, static: true, mass: 2}\n")
          .find("a static object has no mass"),
      std::string::npos);
}

TEST(SceneFile, AWorldBeyondItsBoundsIsRefused) {
  const std::string box = "{name: a, shape: box, size: [0.1, 0.1, 0.1], pose: {xyz: [0.5, 0, 0.05]}}";
  EXPECT_NE(error_of("objects:\n  - {name: a, shape: box, size: [1e30, 1, 1], pose: {xyz: [0, 0, 0]}}\n")
                .find("s.yaml:2: objects[0].size: every dimension must be positive and at most 10 m"),
            std::string::npos);
  EXPECT_NE(error_of("objects:\n  - {name: a, shape: sphere, size: [0.1], pose: {xyz: [1e300, 0, 0]}}\n")
                .find("objects[0].pose.xyz: expected a position within ±10 m of the base"),
            std::string::npos);
  EXPECT_NE(error_of("objects:\n  - {name: a, shape: sphere, size: [0.1], pose: {xyz: [0, 0, 1]}, mass: 1e30}\n")
                .find("objects[0].mass: expected a positive mass of at most 1000 kg"),
            std::string::npos);
  EXPECT_NE(error_of("robot: {q0: [1e10, 0, 0, 0, 0, 0]}\n").find("robot.q0: expected joint angles within ±2π rad"),
            std::string::npos);
  std::string many = "objects:\n";
  for (int i = 0; i < 501; ++i)
    many += "  - {name: o" + std::to_string(i) + ", shape: sphere, size: [0.01], pose: {xyz: [0, 0, 1]}}\n";
  EXPECT_NE(error_of(many).find("objects: 501 objects, more than the 500 a scene may have"), std::string::npos);
  EXPECT_EQ(error_of("objects:\n  - " + box + "\n"), "");
}

TEST(SceneFile, ShippedScenesLoad) {
  for (const char* name : {"soft_target_a", "soft_target_b", "hard_target_a", "hard_target_b", "validation_fig6"}) {
    const Scene s = load_scene(asset(std::string("scenes/") + name + ".yaml"));
    EXPECT_EQ(s.name, name);
    EXPECT_NEAR(s.table.size.x(), 1.02, 1e-12) << "the paper's 1.02 × 0.75 m table";
    EXPECT_NEAR(s.table.size.y(), 0.75, 1e-12);
    if (std::string(name) == "validation_fig6") {
      EXPECT_TRUE(s.target.empty());
      EXPECT_EQ(s.forces.size(), 2u);
      continue;
    }
    const SceneObject* ball = s.find("ball");
    ASSERT_NE(ball, nullptr) << name;
    EXPECT_EQ(s.target, "ball");
    EXPECT_NEAR(ball->size.x(), 0.04, 1e-12) << "8 cm diameter";
    int soft = 0, hard = 0;
    for (const auto& o : s.objects) {
      soft += o.material.name == "soft";
      hard += o.material.name == "hard";
    }
    EXPECT_GE(name[0] == 's' ? soft : hard, 4) << name << ": the cover is of the scene's material";
  }
}

}  // namespace
}  // namespace haptel::scene::testing
