// Eq. 1 (grasp angle) and Eq. 6 (hand command, with the sign the paper's text fixes).
#include <gtest/gtest.h>

#include <cmath>

#include "stage_test_util.hpp"
#include "stages/grasp_map.hpp"

using namespace stage_test;
using haptel::stages::grasp_angle;
using haptel::stages::grasp_command;

TEST(GraspMap, Eq1AngleBetweenDistalPhalanxAndHandDirection) {
  EXPECT_NEAR(grasp_angle({0, 0, 1}, {0, 0, 1}), 0.0, 1e-7);
  EXPECT_NEAR(grasp_angle({1, 0, 0}, {0, 1, 0}), kPi / 2, 1e-12);
  EXPECT_NEAR(grasp_angle({1, 0, 0}, {-1, 0, 0}), kPi, 1e-7);
  EXPECT_NEAR(grasp_angle({1, 0, 0}, {0.5, std::sqrt(3.0) / 2, 0}), kPi / 3, 1e-12);
  // Lengths do not matter, only directions.
  EXPECT_NEAR(grasp_angle({2, 0, 0}, {0, 0, 5}), kPi / 2, 1e-12);
  EXPECT_NEAR(grasp_angle({3, 3, 0}, {1, 0, 0}), kPi / 4, 1e-12);
}

TEST(GraspMap, Eq1UndefinedDirectionsGiveNaN) {
  EXPECT_TRUE(std::isnan(grasp_angle({0, 0, 0}, {1, 0, 0})));
  EXPECT_TRUE(std::isnan(grasp_angle({NAN, 0, 0}, {1, 0, 0})));
}

TEST(GraspMap, Eq6ZeroOpenOneClosedNotTheMinusSignAsPrinted) {
  EXPECT_DOUBLE_EQ(grasp_command(0.0), 0.0);       // index parallel to the palm: 0 % closure
  EXPECT_DOUBLE_EQ(grasp_command(kPi / 4), 0.25);  // the printed -g_h/pi would give -0.25
  EXPECT_DOUBLE_EQ(grasp_command(kPi / 2), 0.5);
  EXPECT_DOUBLE_EQ(grasp_command(kPi), 1.0);   // bent 180 deg: 100 %
  EXPECT_DOUBLE_EQ(grasp_command(-0.1), 0.0);  // clamped
  EXPECT_DOUBLE_EQ(grasp_command(4.0), 1.0);
  EXPECT_TRUE(std::isnan(grasp_command(NAN)));
}
