// Contact isolation: the most distal joint above its threshold.
#include <gtest/gtest.h>

#include "stage_test_util.hpp"
#include "stages/isolation.hpp"

using namespace stage_test;
using haptel::stages::most_distal_joint;

TEST(Isolation, MostDistalJointAboveThreshold) {
  const Vector6 thr = v6(2, 2, 2, 0.5, 0.5, 0.5);
  EXPECT_EQ(most_distal_joint(Vector6::Zero(), thr), 0);
  EXPECT_EQ(most_distal_joint(v6(5, 3, 1, 0, 0, 0), thr), 2);  // joint 3's 1 N·m is below its 2 N·m
  EXPECT_EQ(most_distal_joint(v6(5, 3, 2.5, 0.6, 0.1, 0), thr), 4);
  EXPECT_EQ(most_distal_joint(v6(-3, 0, 0, 0, 0, 0), thr), 1);  // magnitude, either sign
  EXPECT_EQ(most_distal_joint(v6(0, 0, 0, 0, 0, -0.51), thr), 6);
  EXPECT_EQ(most_distal_joint(v6(2, 2, 2, 0.5, 0.5, 0.5), thr), 0);  // strictly above
}
