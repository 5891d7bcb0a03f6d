// `haptel inspect` (the library half): JSON contract, text report, exit codes, and the published UR5
// reach with the arm alone.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "model/inspect.hpp"
#include "model/robot_model.hpp"
#include "ur5_dh.hpp"

using haptel::model::InspectOptions;
using haptel::model::parse_joint_list;
using haptel::model::run_inspect;

namespace {

struct Result {
  int code;
  std::string out, err;
};

Result inspect(const InspectOptions& o) {
  std::ostringstream out, err;
  const int code = run_inspect(o, out, err);
  return {code, out.str(), err.str()};
}

InspectOptions ur5(std::vector<double> q = {}, std::string tip = "hand", bool json = true) {
  InspectOptions o;
  o.urdf = HAPTEL_UR5_URDF;
  o.q = std::move(q);
  o.tip = std::move(tip);
  o.json = json;
  return o;
}

}  // namespace

TEST(Inspect, JsonHasTheDocumentedKeysAndShapes) {
  const std::vector<double> q = {0.1, -1.2, 1.4, -0.3, 0.9, 0.2};
  const Result r = inspect(ur5(q));
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.is_object());
  for (const char* key : {"tip", "position", "quaternion", "jacobian", "gravity"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["tip"], "hand");
  ASSERT_EQ(j["position"].size(), 3u);
  ASSERT_EQ(j["quaternion"].size(), 4u);
  ASSERT_EQ(j["jacobian"].size(), 6u);
  for (const auto& row : j["jacobian"]) ASSERT_EQ(row.size(), 6u);
  ASSERT_EQ(j["gravity"].size(), 6u);

  // The numbers are the model's, in the documented order (quaternion x, y, z, w; linear rows first).
  haptel::model::ModelSpec spec;
  spec.urdf_path = HAPTEL_UR5_URDF;
  const haptel::model::RobotModel model(spec);
  haptel::model::Vector6 qv;
  for (int i = 0; i < 6; ++i) qv(i) = q[static_cast<std::size_t>(i)];
  const Eigen::Isometry3d T = model.pose(haptel::model::Frame::Tip, qv);
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(j["position"][i].get<double>(), T.translation()(i));
  const Eigen::Quaterniond quat(j["quaternion"][3].get<double>(), j["quaternion"][0].get<double>(),
                                j["quaternion"][1].get<double>(), j["quaternion"][2].get<double>());
  EXPECT_NEAR(quat.angularDistance(Eigen::Quaterniond(T.linear())), 0.0, 1e-12);
  const haptel::model::Matrix6 J = model.jacobian(haptel::model::Frame::Tip, qv);
  for (int r6 = 0; r6 < 6; ++r6) {
    for (int c = 0; c < 6; ++c) EXPECT_DOUBLE_EQ(j["jacobian"][r6][c].get<double>(), J(r6, c));
  }
  const haptel::model::Vector6 g = model.gravity(qv);
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(j["gravity"][i].get<double>(), g(i));
  EXPECT_EQ(j["limits"].size(), 6u);
  EXPECT_EQ(j["links"].size(), 10u);
}

TEST(Inspect, ArmAloneReachesThePublishedDHDistance) {
  const Result r = inspect(ur5({}, "tool0"));
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["tip"], "tool0");
  EXPECT_EQ(j["links"].size(), 8u);  // base_link .. wrist_3_link, tool0
  // Straight arm at q = 0: |a2 + a3| = 0.81725 m along the arm (+x of base_link), d4 + d6 sideways, d1 - d5 up.
  const auto& T = ur5_dh::kDH;
  EXPECT_NEAR(j["position"][0].get<double>(), -(T[1].a + T[2].a), 1e-12);
  EXPECT_NEAR(j["position"][1].get<double>(), T[3].d + T[5].d, 1e-12);
  EXPECT_NEAR(j["position"][2].get<double>(), T[0].d - T[4].d, 1e-12);
  // Arm-only gravity at q = 0 from UR's masses, by hand: joint 2's axis is +y of base_link at q = 0 and
  // passes through x = 0; turning about +y by dq lowers a point at +x by x dq, so holding it takes
  // dU/dq2 = -sum m g x over the links joint 2 carries (upper arm .. wrist 3).
  double expected_g2 = 0;
  const auto F = ur5_dh::frames(haptel::model::Vector6::Zero());
  for (int i = 1; i < 6; ++i) expected_g2 -= ur5_dh::kMass[i] * 9.81 * (F[i] * ur5_dh::kCoM[i]).x();
  EXPECT_NEAR(j["gravity"][1].get<double>(), expected_g2, 1e-9);
  EXPECT_NEAR(j["gravity"][0].get<double>(), 0.0, 1e-9);
}

TEST(Inspect, TextReportShowsChainLimitsPoseJacobianAndGravity) {
  const Result r = inspect(ur5({0, -1.5707963, 0, -1.5707963, 0, 0}, "hand", false));
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* s :
       {"Chain base_link -> hand", "shoulder_pan_joint", "wrist_3_joint", "ft_sensor", "tool0", "Joint limits",
        "6.2832", "150.0000", "28.0000", "Tip pose", "quaternion", "Jacobian", "Gravity torques"}) {
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
  }
}

TEST(Inspect, BadUsageReturnsTwoWithAReason) {
  Result r = inspect(ur5({1, 2, 3}));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("needs 6 joint values"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("got 3"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());

  r = inspect(ur5({}, "gripper"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("tip link 'gripper' not found"), std::string::npos) << r.err;

  InspectOptions o = ur5();
  o.urdf = "/nonexistent.urdf";
  r = inspect(o);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/nonexistent.urdf"), std::string::npos) << r.err;
}

TEST(Inspect, ParsesJointLists) {
  std::vector<double> v;
  std::string error;
  ASSERT_TRUE(parse_joint_list("0.1, -2,3e-1 ,4,5,6", v, error)) << error;
  EXPECT_EQ(v, (std::vector<double>{0.1, -2, 0.3, 4, 5, 6}));
  EXPECT_FALSE(parse_joint_list("1,,2", v, error));
  EXPECT_NE(error.find("joint value 2"), std::string::npos) << error;
  EXPECT_FALSE(parse_joint_list("1,2,x", v, error));
  EXPECT_NE(error.find("'x'"), std::string::npos) << error;
  EXPECT_FALSE(parse_joint_list("1,nan", v, error));
  EXPECT_FALSE(parse_joint_list("", v, error));
}
