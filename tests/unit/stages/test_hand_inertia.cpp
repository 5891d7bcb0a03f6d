// The hand-inertia compensation's kinematics and error band, worked by hand: joint 1 turns the sensor
// frame about z of B at q̇₁ rad/s and moves its origin along x at 1 m/s per rad/s; the hand's CoG sits
// 0.1 m along x of S, with S turned 90° about z, so in B it sits 0.1 m along y:
//   v_cog = q̇₁ ((1, 0, 0) + (0, 0, 1) × (0, 0.1, 0)) = q̇₁ (0.9, 0, 0).
#include <gtest/gtest.h>

#include "stage_test_util.hpp"
#include "stages/hand_inertia.hpp"

using namespace stage_test;
using haptel::stages::ContactEstimate;
using haptel::stages::discount_hand_force;
using haptel::stages::HandInertia;

namespace {

constexpr double kMass = 0.5;
constexpr double kDt = 0.01;

Matrix6 joint1_turns_the_sensor() {
  Matrix6 J = Matrix6::Zero();
  J(0, 0) = 1.0;  // linear x
  J(5, 0) = 1.0;  // angular z
  return J;
}

}  // namespace

TEST(HandInertia, AccelerationIsTheBackwardDifferenceOfTheCogVelocityInB) {
  HandInertia h(kMass, Vector3d(0.1, 0, 0));
  const Matrix6 J = joint1_turns_the_sensor();
  const Matrix3d R_B_S = Rz(kPi / 2);
  const auto first = h.update(J, R_B_S, v6(1, 0, 0, 0, 0, 0), kDt);
  EXPECT_EQ(first.a_cog_B, Vector3d::Zero());  // no previous velocity yet
  EXPECT_EQ(first.band_N, 0.0);
  const auto second = h.update(J, R_B_S, v6(2, 0, 0, 0, 0, 0), kDt);
  EXPECT_LT((second.a_cog_B - Vector3d(90.0, 0, 0)).norm(), 1e-9);  // 0.9 m/s in 0.01 s
  EXPECT_EQ(second.band_N, 0.0);                                    // no previous acceleration yet
  // The acceleration stops: the band is m |Δa| = 0.5 · 90 N.
  const auto third = h.update(J, R_B_S, v6(2, 0, 0, 0, 0, 0), kDt);
  EXPECT_LT(third.a_cog_B.norm(), 1e-9);
  EXPECT_NEAR(third.band_N, 45.0, 1e-9);
  // Steady: no change of acceleration, no band.
  EXPECT_NEAR(h.update(J, R_B_S, v6(2, 0, 0, 0, 0, 0), kDt).band_N, 0.0, 1e-9);
}

TEST(HandInertia, ResetForgetsThePreviousSamples) {
  HandInertia h(kMass, Vector3d(0.1, 0, 0));
  const Matrix6 J = joint1_turns_the_sensor();
  h.update(J, Matrix3d::Identity(), v6(1, 0, 0, 0, 0, 0), kDt);
  h.reset();
  EXPECT_EQ(h.update(J, Matrix3d::Identity(), v6(3, 0, 0, 0, 0, 0), kDt).a_cog_B, Vector3d::Zero());
}

TEST(HandInertia, DiscountShrinksTheHandForceByTheBandAndLeavesTheTorques) {
  ContactEstimate est;
  est.w_w_S << 3, 4, 0, 0.1, 0.2, 0.3;  // |f| = 5 N
  est.w_w_E << 0, 3, 4, 0.4, 0.5, 0.6;
  est.tau_e = v6(1, 2, 3, 4, 5, 6);
  ContactEstimate kept = est;
  discount_hand_force(2.0, kept);  // 3 of 5 N remain
  EXPECT_LT((kept.w_w_S.head<3>() - Vector3d(1.8, 2.4, 0)).norm(), 1e-12);
  EXPECT_LT((kept.w_w_E.head<3>() - Vector3d(0, 1.8, 2.4)).norm(), 1e-12);
  EXPECT_EQ(kept.w_w_S.tail<3>(), est.w_w_S.tail<3>());
  EXPECT_EQ(kept.tau_e, est.tau_e);
  ContactEstimate gone = est;
  discount_hand_force(6.0, gone);
  EXPECT_EQ(gone.w_w_S.head<3>(), Vector3d::Zero());
  ContactEstimate untouched = est;
  discount_hand_force(0.0, untouched);
  EXPECT_EQ(untouched.w_w_S, est.w_w_S);
}
