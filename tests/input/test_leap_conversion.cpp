// The Leap -> L/H conversion and Eq. 1 against frames worked out by hand (no call to the code under
// test builds an expected value). Frame definitions: plugins/input_leap/README.md "Frames".
//
// Device frame D (Leap): x right, y up, z towards the operator, mm.
// L: x right, y forward (away from the operator), z up, m.   So v_L = (x_D, -z_D, y_D) / 1000 for points.
// H: z = hand direction, y = palm normal, x = y × z.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hand_reading.hpp"
#include "leap_frame.hpp"
#include "leap_test_frames.hpp"
#include "leap_to_runtime.hpp"

namespace {

using haptel::leap::HandInL;
using haptel::leap::LeapHand;
using std::numbers::pi;

constexpr double kTol = 1e-12;

LeapHand hand(Eigen::Vector3d palm_mm, Eigen::Vector3d normal, Eigen::Vector3d direction, Eigen::Vector3d dip_mm,
              Eigen::Vector3d btip_mm, bool right = true) {
  LeapHand h;
  h.is_right = right;
  h.palm_position_D_mm = palm_mm;
  h.palm_normal_D = normal;
  h.direction_D = direction;
  h.has_index = true;
  h.index_dip_D_mm = dip_mm;
  h.index_btip_D_mm = btip_mm;
  return h;
}

HandInL convert(const LeapHand& h) {
  HandInL out;
  std::string why;
  EXPECT_TRUE(haptel::leap::leap_hand_to_L(h, out, why)) << why;
  return out;
}

void expect_matrix_near(const Eigen::Matrix3d& actual, const Eigen::Matrix3d& expected, double tol) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(actual(r, c), expected(r, c), tol) << "at (" << r << "," << c << ")";
}

TEST(InputLeapConversion, DeviceToTrackerRotationMapsUpAndTowardsTheOperator) {
  const Eigen::Matrix3d R = haptel::leap::R_L_D();
  // Leap up (+y_D) is L up (+z_L); towards the operator (+z_D) is backwards in L (-y_L); x unchanged.
  EXPECT_TRUE(R * Eigen::Vector3d(0, 1, 0) == Eigen::Vector3d(0, 0, 1));
  EXPECT_TRUE(R * Eigen::Vector3d(0, 0, 1) == Eigen::Vector3d(0, -1, 0));
  EXPECT_TRUE(R * Eigen::Vector3d(1, 0, 0) == Eigen::Vector3d(1, 0, 0));
  EXPECT_DOUBLE_EQ(R.determinant(), 1.0);  // right-handed to right-handed
}

TEST(InputLeapConversion, RightHandPalmDownFingersForwardIndexStraight) {
  // 30 mm right, 200 mm above, 50 mm towards the operator; palm down, fingers pointing away from the
  // operator; index distal bone along the hand direction.
  const HandInL out = convert(hand({30, 200, 50}, {0, -1, 0}, {0, 0, -1}, {30, 200, -40}, {30, 200, -62}));
  EXPECT_NEAR(out.T_L_H.translation().x(), 0.030, kTol);
  EXPECT_NEAR(out.T_L_H.translation().y(), -0.050, kTol);
  EXPECT_NEAR(out.T_L_H.translation().z(), 0.200, kTol);
  // x_H = right (1,0,0), y_H = palm normal = down (0,0,-1), z_H = forward (0,1,0); columns of R_L_H.
  Eigen::Matrix3d expected;
  expected << 1, 0, 0,  //
      0, 0, 1,          //
      0, -1, 0;
  expect_matrix_near(out.T_L_H.linear(), expected, kTol);
  EXPECT_NEAR(out.g_h, 0.0, 1e-7);  // acos near 1 loses half the digits
}

TEST(InputLeapConversion, LeftHandHandshakeIndexBentNinetyDegrees) {
  // Left hand, palm facing right (+x_D), fingers forward; the index distal phalanx bent towards the
  // palm side, i.e. along the palm normal: 90 degrees from the hand direction.
  const HandInL out =
      convert(hand({-80, 150, 0}, {1, 0, 0}, {0, 0, -1}, {-80, 150, -90}, {-60, 150, -90}, /*right=*/false));
  EXPECT_NEAR(out.T_L_H.translation().x(), -0.080, kTol);
  EXPECT_NEAR(out.T_L_H.translation().y(), 0.0, kTol);
  EXPECT_NEAR(out.T_L_H.translation().z(), 0.150, kTol);
  // z_H = forward (0,1,0), y_H = (1,0,0), x_H = y × z = (1,0,0) × (0,1,0) = (0,0,1).
  Eigen::Matrix3d expected;
  expected << 0, 1, 0,  //
      0, 0, 1,          //
      1, 0, 0;
  expect_matrix_near(out.T_L_H.linear(), expected, kTol);
  EXPECT_NEAR(out.T_L_H.linear().determinant(), 1.0, kTol);  // right-handed H for the left hand too
  EXPECT_NEAR(out.g_h, pi / 2, kTol);
}

TEST(InputLeapConversion, HandYawedThirtyDegreesToTheLeft) {
  // Palm down, fingers 30 degrees to the left of straight ahead: d_L = (-sin30, cos30, 0), so
  // d_D = (x_L, z_L, -y_L) = (-0.5, 0, -cos30). H is Rz(30°) applied to the straight-ahead frame:
  // x_H = (cos30, sin30, 0), y_H = (0,0,-1), z_H = (-sin30, cos30, 0).
  const double c = std::cos(pi / 6), s = std::sin(pi / 6);
  const HandInL out = convert(hand({0, 180, 0}, {0, -1, 0}, {-s, 0, -c}, {0, 180, -80}, {-20 * s, 180, -80 - 20 * c}));
  Eigen::Matrix3d expected;
  expected.col(0) = Eigen::Vector3d(c, s, 0);
  expected.col(1) = Eigen::Vector3d(0, 0, -1);
  expected.col(2) = Eigen::Vector3d(-s, c, 0);
  expect_matrix_near(out.T_L_H.linear(), expected, kTol);
}

TEST(InputLeapConversion, MovingTheHandForwardIsPlusZInTheHandFrame) {
  // Eq. 5 maps the hand's motion in H onto the end effector's motion in E. Palm down, moving 100 mm
  // away from the operator (-z_D) must read as +z_H; rising 50 mm (+y_D) as -y_H (y_H is the palm
  // normal, pointing down).
  const HandInL a = convert(hand({0, 200, 0}, {0, -1, 0}, {0, 0, -1}, {0, 200, -80}, {0, 200, -100}));
  const HandInL b = convert(hand({0, 250, -100}, {0, -1, 0}, {0, 0, -1}, {0, 250, -180}, {0, 250, -200}));
  const Eigen::Isometry3d T_H0_H = a.T_L_H.inverse() * b.T_L_H;
  EXPECT_NEAR(T_H0_H.translation().x(), 0.0, kTol);
  EXPECT_NEAR(T_H0_H.translation().y(), -0.050, kTol);
  EXPECT_NEAR(T_H0_H.translation().z(), 0.100, kTol);
}

TEST(InputLeapConversion, NormalNotQuiteOrthogonalKeepsZOnTheHandDirection) {
  // The service's normal and direction are only nearly orthogonal; z_H must stay exactly on the
  // direction and the result must be a rotation.
  const Eigen::Vector3d n = Eigen::Vector3d(0, -1, -0.05).normalized();
  const HandInL out = convert(hand({0, 200, 0}, n, {0, 0, -1}, {0, 200, -80}, {0, 200, -100}));
  const Eigen::Matrix3d R = out.T_L_H.linear();
  EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, kTol);
  EXPECT_NEAR(R.determinant(), 1.0, kTol);
  EXPECT_NEAR((R.col(2) - Eigen::Vector3d(0, 1, 0)).norm(), 0.0, kTol);
  EXPECT_NEAR((R.col(1) - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, kTol);
}

TEST(InputLeapConversion, GraspAngleEquationOne) {
  using haptel::leap::grasp_angle;
  const Eigen::Vector3d d(0, 1, 0);
  EXPECT_NEAR(grasp_angle({0, 3, 0}, d), 0.0, 1e-7);                        // straight, any length
  EXPECT_NEAR(grasp_angle({0, 0, -2}, d), pi / 2, kTol);                    // bent at a right angle
  EXPECT_NEAR(grasp_angle({0, 1, -1}, d), pi / 4, kTol);                    // half way
  EXPECT_NEAR(grasp_angle({0, -1, -std::sqrt(3.0)}, d), 2 * pi / 3, kTol);  // 120 degrees
  EXPECT_NEAR(grasp_angle({0, -5, 0}, d), pi, 1e-7);                        // folded back
}

TEST(InputLeapConversion, DegenerateHandsAreRefusedWithAReason) {
  HandInL out;
  std::string why;
  EXPECT_FALSE(
      haptel::leap::leap_hand_to_L(hand({0, 200, 0}, {0, 0, -1}, {0, 0, -1}, {0, 0, 0}, {0, 0, -1}), out, why));
  EXPECT_EQ(why, "palm normal parallel to the hand direction");
  EXPECT_FALSE(haptel::leap::leap_hand_to_L(hand({0, 200, 0}, {0, -1, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, -1}), out, why));
  EXPECT_EQ(why, "zero palm normal or hand direction");
  LeapHand no_index = hand({0, 200, 0}, {0, -1, 0}, {0, 0, -1}, {0, 0, 0}, {0, 0, -1});
  no_index.has_index = false;
  EXPECT_FALSE(haptel::leap::leap_hand_to_L(no_index, out, why));
  EXPECT_EQ(why, "no index finger for this hand");
  EXPECT_FALSE(haptel::leap::leap_hand_to_L(hand({0, 200, 0}, {0, -1, 0}, {0, 0, -1}, {1, 2, 3}, {1, 2, 3}), out, why));
  EXPECT_EQ(why, "index distal bone has zero length (dip == btip)");
}

// ---- parsing the wire format --------------------------------------------------------------------------

TEST(InputLeapFrame, ParsesHandsAndRebuildsTheIndexDistalBoneFromJoints) {
  haptel::testing::TestHand right;
  right.id = 7;
  right.palm_mm = {10, 220, 30};
  right.dip_mm = {11, 221, -50};
  right.btip_mm = {12, 222, -70};
  right.confidence = 0.75;
  right.pinch = 0.4;
  haptel::testing::TestHand left;
  left.id = 8;
  left.type = "left";
  left.dip_mm = {-1, -2, -3};
  left.btip_mm = {-4, -5, -6};
  const auto msg = haptel::leap::parse_message(haptel::testing::frame_json(1234, 5678901, {left, right}));
  ASSERT_EQ(msg.kind, haptel::leap::MessageKind::Frame);
  EXPECT_EQ(msg.frame.id, 1234);
  EXPECT_EQ(msg.frame.timestamp_us, 5678901);
  ASSERT_EQ(msg.frame.n_hands, 2);
  const LeapHand& r = msg.frame.hands[1];
  EXPECT_TRUE(r.is_right);
  EXPECT_EQ(r.id, 7);
  EXPECT_DOUBLE_EQ(r.confidence, 0.75);
  EXPECT_DOUBLE_EQ(r.pinch_strength, 0.4);
  EXPECT_TRUE(r.palm_position_D_mm == Eigen::Vector3d(10, 220, 30));
  ASSERT_TRUE(r.has_index);
  EXPECT_TRUE(r.index_dip_D_mm == Eigen::Vector3d(11, 221, -50));
  EXPECT_TRUE(r.index_btip_D_mm == Eigen::Vector3d(12, 222, -70));
  const LeapHand& l = msg.frame.hands[0];
  EXPECT_FALSE(l.is_right);
  EXPECT_TRUE(l.index_btip_D_mm == Eigen::Vector3d(-4, -5, -6));  // each hand gets its own index
}

TEST(InputLeapFrame, VersionAndEventMessagesAreRecognised) {
  auto v = haptel::leap::parse_message(R"({"serviceVersion":"2.3.1+33747","version":6})");
  EXPECT_EQ(v.kind, haptel::leap::MessageKind::Version);
  EXPECT_EQ(v.version, 6);
  EXPECT_EQ(v.service_version, "2.3.1+33747");
  v = haptel::leap::parse_message(R"({"version":6})");  // the UltraleapTrackingWebSocket bridge
  EXPECT_EQ(v.kind, haptel::leap::MessageKind::Version);
  v = haptel::leap::parse_message(R"({"event":{"type":"deviceEvent","state":{"attached":true,"streaming":true}}})");
  EXPECT_EQ(v.kind, haptel::leap::MessageKind::Event);
}

TEST(InputLeapFrame, MissingOrMistypedFieldsNameTheirPath) {
  try {
    haptel::leap::parse_message(
        R"({"id":1,"timestamp":2,"hands":[{"id":1,"type":"right","palmPosition":[0,0,0],"direction":[0,0,-1]}]})");
    FAIL() << "no throw";
  } catch (const haptel::leap::FrameError& e) {
    EXPECT_EQ(e.path, "hands[0].palmNormal");
    EXPECT_STREQ(e.what(), "hands[0].palmNormal: missing");
  }
  try {
    haptel::leap::parse_message(
        R"({"id":1,"timestamp":2,"hands":[{"id":1,"type":"right","palmPosition":[0,"x",0],"palmNormal":[0,-1,0],"direction":[0,0,-1]}]})");
    FAIL() << "no throw";
  } catch (const haptel::leap::FrameError& e) {
    EXPECT_STREQ(e.what(), "hands[0].palmPosition[1]: expected a number, got string");
  }
  try {
    haptel::leap::parse_message(R"({"id":1,"timestamp":2,"hands":[{"id":1,"type":"middle"}]})");
    FAIL() << "no throw";
  } catch (const haptel::leap::FrameError& e) {
    EXPECT_STREQ(e.what(), "hands[0].type: expected \"left\" or \"right\", got \"middle\"");
  }
  try {
    haptel::leap::parse_message(R"({"id":1,"timestamp":2,"hands":[}")");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("JSON syntax error at byte 32"), std::string::npos) << e.what();
  }
}

// ---- the rules: which hand, confidence, clutch -------------------------------------------------------

TEST(InputLeapRules, HandChoiceConfidenceAndPinchClutch) {
  using namespace haptel::leap;
  haptel::testing::TestHand left;
  left.type = "left";
  left.id = 2;
  left.palm_mm = {-100, 200, 0};
  haptel::testing::TestHand right;
  right.id = 3;
  right.palm_mm = {100, 200, 0};
  right.pinch = 0.9;
  right.dip_mm = {100, 200, -70};
  right.btip_mm = {100, 200, -90};
  const LeapFrame both = parse_message(haptel::testing::frame_json(1, 1, {left, right})).frame;
  const LeapFrame only_left = parse_message(haptel::testing::frame_json(2, 2, {left})).frame;

  ReadingRules rules;
  rules.hand = HandChoice::Right;
  HandReading r = read_hand(both, rules);
  ASSERT_TRUE(r.tracking);
  EXPECT_NEAR(r.pose.T_L_H.translation().x(), 0.100, kTol);
  EXPECT_FALSE(r.clutch);  // clutch_source key: the Leap never engages it

  rules.hand = HandChoice::First;
  EXPECT_NEAR(read_hand(both, rules).pose.T_L_H.translation().x(), -0.100, kTol);
  rules.hand = HandChoice::Left;
  EXPECT_NEAR(read_hand(both, rules).pose.T_L_H.translation().x(), -0.100, kTol);

  rules.hand = HandChoice::Right;
  r = read_hand(only_left, rules);
  EXPECT_FALSE(r.tracking);
  EXPECT_STREQ(r.why_not, "no hand of the configured side in view");

  rules.clutch = ClutchSource::Pinch;
  rules.pinch_threshold = 0.8;
  EXPECT_TRUE(read_hand(both, rules).clutch);
  rules.pinch_threshold = 0.95;
  EXPECT_FALSE(read_hand(both, rules).clutch);

  rules.min_confidence = 1.01;  // nothing is that sure
  r = read_hand(both, rules);
  EXPECT_FALSE(r.tracking);
  EXPECT_FALSE(r.clutch);
  EXPECT_STREQ(r.why_not, "hand confidence below min_confidence");
}

}  // namespace
