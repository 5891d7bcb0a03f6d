// The ground truth's pruned query (per link, exact FCL queries only for the pairs whose AABB /
// bounding-sphere lower bound can change the answer) against the exhaustive one (every pair queried):
// over many random arm configurations in shipped cluttered scenes, every link's result must be the same
// to the bit: contact flag, points (link point, normal, distance, object, shape), minimum distance and
// nearest object. The configurations are drawn around the scenes' start pose so that many of them touch
// or penetrate the table and the obstacles (counted below, so the test cannot pass on free space alone).
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "model/robot_model.hpp"
#include "truth/contact_world.hpp"
#include "truth/ground_truth.hpp"

namespace {

using haptel::truth::GroundTruth;
using haptel::truth::LinkContacts;
using Vector6 = Eigen::Matrix<double, 6, 1>;

haptel::model::RobotModel make_model() {
  haptel::model::ModelSpec spec;
  spec.urdf_path = HAPTEL_UR5_URDF;
  return haptel::model::RobotModel(spec);
}

void expect_same(const LinkContacts& pruned, const LinkContacts& all, const std::string& where) {
  EXPECT_EQ(pruned.in_contact, all.in_contact) << where;
  EXPECT_EQ(pruned.min_distance, all.min_distance) << where;
  EXPECT_EQ(pruned.nearest_object, all.nearest_object) << where;
  ASSERT_EQ(pruned.n_points, all.n_points) << where;
  for (int k = 0; k < pruned.n_points; ++k) {
    const auto& a = pruned.points[static_cast<std::size_t>(k)];
    const auto& b = all.points[static_cast<std::size_t>(k)];
    EXPECT_EQ(a.object, b.object) << where << " point " << k;
    EXPECT_EQ(a.shape, b.shape) << where << " point " << k;
    EXPECT_EQ(a.distance, b.distance) << where << " point " << k;
    EXPECT_TRUE(a.p_B == b.p_B) << where << " point " << k;
    EXPECT_TRUE(a.n_B == b.n_B) << where << " point " << k;
  }
}

class TruthPruning : public ::testing::TestWithParam<const char*> {};

TEST_P(TruthPruning, SameAsExhaustiveOverRandomConfigurations) {
  const auto model = make_model();
  GroundTruth gt(model, HAPTEL_UR5_URDF, std::string(HAPTEL_ASSET_DIR) + "/scenes/" + GetParam(),
                 haptel::truth::default_truth_values());
  auto& world = gt.world();
  ASSERT_GT(world.n_objects(), 5);
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> around(-1.0, 1.0);
  const Vector6 q0 = (Vector6() << 0, -1.5708, 1.5708, 0, 1.5708, -1.5708).finished();  // the scenes' start pose
  std::vector<Eigen::Isometry3d> T_B_L;
  std::vector<LinkContacts> pruned, all;
  int configs_in_contact = 0, configs_near = 0, links_penetrating = 0, objects_seen = 0;
  std::vector<char> object_nearest(static_cast<std::size_t>(world.n_objects()), 0);
  constexpr int kConfigs = 1500;
  for (int n = 0; n < kConfigs; ++n) {
    Vector6 q = q0;
    for (int j = 0; j < 6; ++j) q[j] += (j < 3 ? 0.8 : 1.5) * around(rng);
    model.link_poses(q, T_B_L);
    world.query(T_B_L, pruned);
    world.query_exhaustive(T_B_L, all);
    ASSERT_EQ(pruned.size(), all.size());
    bool contact = false, near = false;
    for (std::size_t l = 0; l < all.size(); ++l) {
      expect_same(pruned[l], all[l], "config " + std::to_string(n) + " link " + std::to_string(l));
      contact = contact || all[l].in_contact;
      near = near || all[l].min_distance < world.options().distance_cutoff;
      links_penetrating += all[l].min_distance < 0 ? 1 : 0;
      if (all[l].nearest_object >= 0) object_nearest[static_cast<std::size_t>(all[l].nearest_object)] = 1;
    }
    configs_in_contact += contact ? 1 : 0;
    configs_near += near ? 1 : 0;
    if (::testing::Test::HasFailure()) break;  // one bad configuration is enough to read
  }
  for (char c : object_nearest) objects_seen += c;
  // Coverage: the draw must exercise contacts, penetrations, near misses and most of the scene.
  EXPECT_GT(configs_in_contact, kConfigs / 10);
  EXPECT_GT(configs_near, kConfigs / 4);
  EXPECT_GT(links_penetrating, kConfigs / 10);
  EXPECT_GE(objects_seen, world.n_objects() / 2);
  RecordProperty("configs_in_contact", configs_in_contact);
  RecordProperty("configs_near", configs_near);
}

INSTANTIATE_TEST_SUITE_P(ShippedScenes, TruthPruning, ::testing::Values("soft_target_a.yaml", "hard_target_b.yaml"));

}  // namespace
