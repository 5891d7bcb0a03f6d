// Eq. 14: threshold on the force magnitude, the 15x scale, clamping to 0..255, byte values, motor order.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "stage_test_util.hpp"
#include "stages/haptic_map.hpp"

using namespace stage_test;
using haptel::stages::kPaperMotorAxes;
using haptel::stages::map_channel;
using haptel::stages::parse_motor_axes;

namespace {
std::array<double, 4> motors(double a, double b, double c, double d) { return {a, b, c, d}; }
}  // namespace

TEST(HapticMap, BelowOrAtThresholdIsSilent) {
  auto out = map_channel({3, 3, 0}, 5.0, 15.0, kPaperMotorAxes);  // |f| = 4.24 N
  EXPECT_FALSE(out.active);
  EXPECT_EQ(out.motors, motors(0, 0, 0, 0));
  EXPECT_FALSE(map_channel({4, -3, 0}, 5.0, 15.0, kPaperMotorAxes).active);  // exactly 5 N: not above
}

TEST(HapticMap, PaperMappingByHand) {
  // f = (4, -3.2, 0): 15 * [max(0,4), -min(0,4), max(0,-3.2), -min(0,-3.2)] = (60, 0, 0, 48).
  const auto out = map_channel({4, -3.2, 0}, 5.0, 15.0, kPaperMotorAxes);
  EXPECT_TRUE(out.active);
  EXPECT_EQ(out.motors, motors(60, 0, 0, 48));
  // f_z counts for the threshold but drives no motor.
  const auto z = map_channel({0.2, 0, 10}, 5.0, 15.0, kPaperMotorAxes);
  EXPECT_TRUE(z.active);
  EXPECT_EQ(z.motors, motors(3, 0, 0, 0));
}

TEST(HapticMap, ClampedToTheByteAndRoundedToWholeValues) {
  EXPECT_EQ(map_channel({-20, 30, 0}, 5.0, 15.0, kPaperMotorAxes).motors, motors(0, 255, 255, 0));
  const auto r = map_channel({5.03, 0, 0}, 5.0, 15.0, kPaperMotorAxes);  // 75.45 -> 75
  EXPECT_EQ(r.motors, motors(75, 0, 0, 0));
  for (double m : map_channel({7.77, -6.01, 1}, 5.0, 15.0, kPaperMotorAxes).motors) EXPECT_EQ(m, std::round(m));
}

TEST(HapticMap, ConfigurableMotorOrderAndAxes) {
  const auto axes = parse_motor_axes("-y,+x,+z,-x");
  const auto out = map_channel({2, -4, 6}, 5.0, 15.0, axes);
  EXPECT_EQ(out.motors, motors(60, 30, 90, 0));
  EXPECT_EQ(parse_motor_axes("+x,-x,+y,-y"), kPaperMotorAxes);
  EXPECT_EQ(parse_motor_axes(" +x , -x,+y,-y "), kPaperMotorAxes);
}

TEST(HapticMap, BadMotorAxesAreRejectedWithWhatWasExpected) {
  for (const char* bad : {"+x,-x,+y", "+x,-x,+y,-y,+z", "+w,-x,+y,-y", "x,-x,+y,-y", ""}) {
    try {
      parse_motor_axes(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("expected four signed axes"), std::string::npos);
    }
  }
}

TEST(HapticMap, NonFiniteForceIsSilent) { EXPECT_FALSE(map_channel({NAN, 100, 0}, 5.0, 15.0, kPaperMotorAxes).active); }
