// What the synthetic operator can perceive: armband frames through a detection threshold, a confusion
// matrix and a reaction time; the screen through the camera's rate, delay and field of view.
#include <gtest/gtest.h>

#include <cstring>

#include "touch.hpp"
#include "vision.hpp"

namespace op = haptel::op;

namespace {

haptel_haptic_frame frame(const char* site, double t_s, std::array<double, 4> v) {
  haptel_haptic_frame f{};
  f.struct_size = sizeof f;
  f.t_ns = static_cast<int64_t>(t_s * 1e9);
  std::snprintf(f.site, sizeof f.site, "%s", site);
  f.n_actuators = 4;
  for (int i = 0; i < 4; ++i) f.intensity[i] = v[static_cast<std::size_t>(i)];
  return f;
}

const std::array<Eigen::Vector2d, 4> kPaperDirs = {Eigen::Vector2d(1, 0), Eigen::Vector2d(-1, 0), Eigen::Vector2d(0, 1),
                                                   Eigen::Vector2d(0, -1)};

haptel_operator_view view_at(double t_s, const Eigen::Isometry3d& T_B_E) {
  haptel_operator_view v{};
  v.struct_size = sizeof v;
  v.t_ns = static_cast<int64_t>(t_s * 1e9);
  Eigen::Map<Eigen::Matrix4d>(v.T_B_E) = T_B_E.matrix();
  return v;
}

}  // namespace

TEST(OperatorTouch, AFrameIsFeltOneReactionTimeLaterAndNotBefore) {
  op::Touch touch(0.06, 0.2, op::paper_confusion(1.0), kPaperDirs, 1);
  touch.feel(frame("upper_arm", 1.0, {0.0, 0.0, 0.5, 0.0}));
  op::TouchPercept p;
  EXPECT_FALSE(touch.next(1.199, p));
  ASSERT_TRUE(touch.next(1.2, p));
  EXPECT_EQ(p.site, op::kUpperArm);
  EXPECT_TRUE(p.felt);
  EXPECT_DOUBLE_EQ(p.intensity, 0.5);
  EXPECT_NEAR(p.push_E.y(), 1.0, 1e-12);  // motor 3 stands for +y_E
  EXPECT_NEAR(p.push_E.x(), 0.0, 1e-12);
}

TEST(OperatorTouch, BelowTheDetectionThresholdNothingIsFelt) {
  op::Touch touch(0.06, 0.2, op::paper_confusion(1.0), kPaperDirs, 1);
  touch.feel(frame("forearm", 0.0, {0.059, 0.0, 0.03, 0.0}));
  op::TouchPercept p;
  ASSERT_TRUE(touch.next(1.0, p));  // the band's frame is still noticed as quiet
  EXPECT_FALSE(p.felt);
  EXPECT_FALSE(touch.next(1.0, p));
}

TEST(OperatorTouch, MotorsAreNamedAtTheConfusionMatrixRate) {
  op::Touch touch(0.06, 0.0, op::paper_confusion(0.92), kPaperDirs, 7);
  int right = 0, wrong_band = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    touch.feel(frame("forearm", i * 0.2, {0.0, 0.8, 0.0, 0.0}));  // forearm motor 2: -x_E
    op::TouchPercept p;
    while (touch.next(i * 0.2, p)) {
      if (!p.felt) continue;
      if (p.site == op::kForearm && p.push_E.x() < -0.99) ++right;
      if (p.site == op::kUpperArm) ++wrong_band;
    }
  }
  // 92 % named right; the 8 % spread over 7 others, 4 of them on the other band (4.57 %).
  EXPECT_NEAR(right / double(n), 0.92, 0.006);
  EXPECT_NEAR(wrong_band / double(n), 0.08 * 4.0 / 7.0, 0.005);
}

TEST(OperatorTouch, AConfusionMatrixParameterDecidesWhatIsNamed) {
  op::Confusion always_upper{};
  for (auto& row : always_upper) row[4] = 1.0;  // every motor named as upper-arm motor 1
  op::Touch touch(0.06, 0.1, always_upper, kPaperDirs, 3);
  touch.feel(frame("forearm", 0.0, {0.0, 0.0, 0.0, 0.9}));
  op::TouchPercept first, second;
  ASSERT_TRUE(touch.next(0.1, first));
  ASSERT_TRUE(touch.next(0.1, second));
  const op::TouchPercept& upper = first.site == op::kUpperArm ? first : second;
  const op::TouchPercept& fore = first.site == op::kUpperArm ? second : first;
  EXPECT_TRUE(upper.felt);
  EXPECT_NEAR(upper.push_E.x(), 1.0, 1e-12);
  EXPECT_FALSE(fore.felt);
}

TEST(OperatorVision, PicturesArriveAtTheCameraRateAfterTheVisualDelay) {
  op::CameraModel camera;
  camera.rate_hz = 25.0;
  op::Vision vision(camera, 0.15, 0.0, 1);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int k = 0; k <= 50; ++k) {  // 8 ms cycles
    T.translation().x() = 0.01 * k;
    vision.see(view_at(0.008 * k, T));
  }
  EXPECT_FALSE(vision.at(0.149).valid);
  const auto& first = vision.at(0.15);
  ASSERT_TRUE(first.valid);
  EXPECT_DOUBLE_EQ(first.shown_t_s, 0.0);
  // At 0.35 s the newest picture shown was taken at or before 0.2 s, on the camera's 40 ms grid (rounded
  // up to the next 8 ms cycle).
  const auto& later = vision.at(0.35);
  EXPECT_LE(later.shown_t_s, 0.2 + 1e-9);
  EXPECT_GE(later.shown_t_s, 0.2 - 0.048);
  EXPECT_NEAR(later.T_B_E.translation().x(), 0.01 * std::round(later.shown_t_s / 0.008), 1e-9);
}

TEST(OperatorVision, AHandContactOutOfTheCamerasViewIsNotSeen) {
  op::CameraModel camera;
  camera.T_E_C.translation() = Eigen::Vector3d(-0.06, 0.0, -0.06);
  op::Vision vision(camera, 0.1, 0.0, 1);
  const Eigen::Isometry3d T_B_E = Eigen::Isometry3d::Identity();  // camera looks along +z_B here
  auto v = view_at(0.0, T_B_E);
  v.n_hand_contacts = 2;
  const double ahead[3] = {0.0, 0.02, 0.15};   // in front of the hand, in the cone
  const double behind[3] = {0.0, 0.0, -0.20};  // behind the camera
  std::memcpy(v.hand_contact_p_B[0], ahead, sizeof ahead);
  std::memcpy(v.hand_contact_p_B[1], behind, sizeof behind);
  vision.see(v);
  EXPECT_EQ(vision.at(0.1).hand_contacts_in_view, 1);

  op::Vision vision2(camera, 0.1, 0.0, 1);
  auto only_behind = view_at(0.0, T_B_E);
  only_behind.n_hand_contacts = 1;
  std::memcpy(only_behind.hand_contact_p_B[0], behind, sizeof behind);
  vision2.see(only_behind);
  EXPECT_EQ(vision2.at(0.1).hand_contacts_in_view, 0);
}

TEST(OperatorVision, TheBallUnderThePalmIsHiddenByTheHand) {
  op::CameraModel camera;
  camera.T_E_C.translation() = Eigen::Vector3d(-0.06, 0.0, -0.06);
  op::Vision vision(camera, 0.0, 0.0, 1);
  const Eigen::Isometry3d T_B_E = Eigen::Isometry3d::Identity();
  EXPECT_TRUE(vision.in_view(T_B_E, Eigen::Vector3d(0.0, 0.05, 0.35)));   // ahead, clear of the hand
  EXPECT_FALSE(vision.in_view(T_B_E, Eigen::Vector3d(0.06, 0.0, 0.15)));  // at the grasp centre (0.06, 0, 0.14) in E
  EXPECT_FALSE(vision.in_view(T_B_E, Eigen::Vector3d(0.0, 0.0, -0.30)));  // behind
}
