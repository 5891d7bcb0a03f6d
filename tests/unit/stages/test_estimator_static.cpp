// The static estimator: Eq. 3, 7-8 (incl. the hand-only reading in many orientations and the bias),
// 10-12 and 13 in both forms, each against values worked by hand or built another way.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>

#include "stage_test_util.hpp"
#include "stages/estimator_static.hpp"

using namespace stage_test;
using haptel::stages::arm_wrench;
using haptel::stages::ArmWrenchMap;
using haptel::stages::ContactEstimate;
using haptel::stages::EstimatorInput;
using haptel::stages::friction_torque;
using haptel::stages::hand_gravity_wrench;
using haptel::stages::StaticEstimator;
using haptel::stages::StaticEstimatorConfig;
using haptel::stages::torques_from_currents;
using haptel::stages::transform_wrench;

namespace {
const Vector3d kGravity(0, 0, -9.81);

// The sensor reading of a hand hanging from S (load the hand puts on the sensor), built in B: its
// weight acts at the CoG; moment about S's origin = (p_cog − p_S) × f, all then rotated into S.
Vector6 hand_only_reading(const Isometry3d& T_B_S, double m, const Vector3d& cog_S) {
  const Vector3d f_B = m * kGravity;
  const Vector3d p_cog_B = T_B_S * cog_S;
  const Vector3d n_B = (p_cog_B - T_B_S.translation()).cross(f_B);
  Vector6 w;
  w << T_B_S.linear().transpose() * f_B, T_B_S.linear().transpose() * n_B;
  return w;
}
}  // namespace

TEST(EstimatorStatic, Eq3TorqueFromCurrent) {
  const Vector6 k = v6(13.2, 13.2, 13.2, 9.3, 9.3, 9.3);
  EXPECT_LT((torques_from_currents(v6(1, 2, -1, 0.5, 1, -2), k) - v6(13.2, 26.4, -13.2, 4.65, 9.3, -18.6)).norm(),
            1e-12);
}

TEST(EstimatorStatic, Eq7And8HandWeightInTheSensorFrameByHand) {
  const double m = 0.5;  // weight 4.905 N
  // Sensor z up (R = I): the weight pulls along -z_S; CoG 2 cm off axis gives a moment about y.
  EXPECT_LT(
      (hand_gravity_wrench(Matrix3d::Identity(), m, {0.02, 0, 0.06}, kGravity) - v6(0, 0, -4.905, 0, 0.0981, 0)).norm(),
      1e-12);
  // Tool pointing down (R = Rx(pi)): the weight pulls along +z_S, away from the flange.
  EXPECT_LT((hand_gravity_wrench(Rx(kPi), m, {0.02, 0, 0.06}, kGravity) - v6(0, 0, 4.905, 0, -0.0981, 0)).norm(),
            1e-12);
  // Tool horizontal along +x_B (R = Ry(pi/2): x_S points down): weight along +x_S, moment 0.06 * 4.905 about y.
  EXPECT_LT((hand_gravity_wrench(Ry(kPi / 2), m, {0, 0, 0.06}, kGravity) - v6(4.905, 0, 0, 0, 0.2943, 0)).norm(),
            1e-12);
}

TEST(EstimatorStatic, Eq8ARotatedSensorCarryingOnlyTheHandReadsZero) {
  StaticEstimatorConfig cfg;
  cfg.hand_mass = 0.5;
  cfg.r_H_S = {0.01, -0.02, 0.06};
  const StaticEstimator dut(cfg);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-kPi, kPi);
  for (int k = 0; k < 25; ++k) {
    const Isometry3d T_B_S = pose({0.4, 0.1, 0.3}, Rz(u(rng)) * Ry(u(rng)) * Rx(u(rng)));
    EstimatorInput in;
    in.T_B_S = in.T_B_E = T_B_S;
    in.w_S = hand_only_reading(T_B_S, cfg.hand_mass, cfg.r_H_S);
    ContactEstimate out;
    dut.estimate_hand(in, out);
    EXPECT_LT(out.w_w_S.norm(), 1e-12) << "orientation " << k;
  }
}

TEST(EstimatorStatic, BiasTakenOnceRemovesAConstantSensorOffsetEverywhere) {
  StaticEstimatorConfig cfg;
  StaticEstimator dut(cfg);
  const Vector6 offset = v6(1.5, -0.7, 3.0, 0.05, -0.02, 0.01);
  const Isometry3d at_start = pose({0.4, 0.1, 0.3}, Rx(2.5));
  dut.capture_bias(hand_only_reading(at_start, cfg.hand_mass, cfg.r_H_S) + offset, at_start.linear());
  EXPECT_LT((dut.bias() - offset).norm(), 1e-12);
  for (const Matrix3d& R : {Rx(0.3), Ry(-1.2), Matrix3d(Rz(2.0) * Rx(1.0))}) {
    EstimatorInput in;
    in.T_B_S = in.T_B_E = pose({0.4, 0.1, 0.3}, R);
    in.w_S = hand_only_reading(in.T_B_S, cfg.hand_mass, cfg.r_H_S) + offset;
    ContactEstimate out;
    dut.estimate_hand(in, out);
    EXPECT_LT(out.w_w_S.norm(), 1e-12);
  }
}

TEST(EstimatorStatic, Eq8AContactOnTheHandIsWhatRemains) {
  const StaticEstimator dut{StaticEstimatorConfig{}};
  const Isometry3d T_B_S = pose({0.4, 0.1, 0.3}, Ry(0.8));
  const Vector6 contact_S = v6(3, -4, 12, 0.3, 0.1, -0.2);
  EstimatorInput in;
  in.T_B_S = in.T_B_E = T_B_S;
  in.w_S = hand_only_reading(T_B_S, 0.5, {0, 0, 0.06}) + contact_S;
  ContactEstimate out;
  dut.estimate_hand(in, out);
  EXPECT_LT((out.w_w_S - contact_S).norm(), 1e-12);
  EXPECT_LT((out.w_w_E - contact_S).norm(), 1e-12);  // E = S here
}

TEST(EstimatorStatic, WrenchChangeOfFrameMovesTheMomentToTheNewPoint) {
  // S sits 0.1 m along z of E; a 1 N force along x at S has moment (0, 0.1, 0) about E's origin.
  const Vector6 w_E = transform_wrench(pose({0, 0, 0.1}), v6(1, 0, 0, 0, 0, 0));
  EXPECT_LT((w_E - v6(1, 0, 0, 0, 0.1, 0)).norm(), 1e-15);
  // With a rotation: S turned 90 deg about z of E: x_S = y_E.
  const Vector6 w_E2 = transform_wrench(pose({0, 0, 0.1}, Rz(kPi / 2)), v6(1, 0, 0, 0, 0, 0.5));
  EXPECT_LT((w_E2 - v6(0, 1, 0, -0.1, 0, 0.5)).norm(), 1e-15);
}

TEST(EstimatorStatic, Eq12SigmoidFriction) {
  const Vector6 L = v6(7.8, 11.0, 8.0, 2.0, 2.0, 2.0);
  EXPECT_LT(friction_torque(Vector6::Zero(), L, 50).norm(), 1e-15);
  // 2L/(1 + e^(-50 v)) − L = L tanh(25 v): at 0.01 rad/s, L tanh(0.25) = 0.2449187 L.
  const Vector6 F = friction_torque(Vector6::Constant(0.01), L, 50);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(F[i], L[i] * 0.24491866240370913, 1e-12);
  EXPECT_LT((friction_torque(Vector6::Constant(-0.01), L, 50) + F).norm(), 1e-12);  // odd
  EXPECT_LT((friction_torque(Vector6::Constant(2.0), L, 50) - L).norm(), 1e-12);    // saturates at L
}

TEST(EstimatorStatic, ViscousFrictionAddsBTimesVelocityToEq12) {
  // F_i = L_i tanh(25 v) + b_i v. At v = 0.4 rad/s, tanh(10) = 0.99999999587769... ~ 1 - 4.1e-9.
  StaticEstimatorConfig cfg;
  cfg.friction_viscous = v6(0.8, 0.8, 0.6, 0.15, 0.15, 0.15);
  const Vector6 qd = v6(0.4, -0.4, 0.4, -0.4, 0.4, -0.4);
  const Vector6 F = friction_torque(qd, cfg);
  const double tanh10 = 0.99999999587769273;
  for (int i = 0; i < 6; ++i) {
    const double sign = qd[i] > 0 ? 1.0 : -1.0;
    EXPECT_NEAR(F[i], sign * (cfg.friction_L[i] * tanh10 + cfg.friction_viscous[i] * 0.4), 1e-12) << i;
  }
  // The default (zero b) is exactly the paper's Eq. 12.
  const StaticEstimatorConfig paper;
  EXPECT_LT((friction_torque(qd, paper) - friction_torque(qd, paper.friction_L, 50)).norm(), 1e-15);
}

TEST(EstimatorStatic, Eq10And11SplitTheMotorTorqueIntoHandAndArmShares) {
  // Hand-worked, with J_S = I and R_B_S = I: τ_e = w_w; motor torque τ = g + F − τ_e − τ_k.
  StaticEstimatorConfig cfg;
  cfg.hand_mass = 0.0;  // no weight: w_w = w_S
  const StaticEstimator dut(cfg);
  EstimatorInput in;
  in.J_B_S = in.J_B_E = Matrix6::Identity();
  in.g = v6(0, 30, 12, 1.5, 0, 0);
  in.qd = v6(0.01, 0, 0, 0, 0, -0.01);
  const Vector6 w_hand = v6(1, 2, 3, 0.1, 0.2, 0.3);
  const Vector6 tau_k_true = v6(0, 5, -1.5, 0, 0, 0);
  in.w_S = w_hand;
  const Vector6 F = friction_torque(in.qd, cfg.friction_L, cfg.friction_slope);
  const Vector6 tau = in.g + F - w_hand - tau_k_true;
  in.current_A = tau.cwiseQuotient(cfg.k_tau);
  ContactEstimate out;
  dut.estimate(in, out);
  EXPECT_LT((out.tau - tau).norm(), 1e-12);
  EXPECT_LT((out.tau_e - w_hand).norm(), 1e-12);
  EXPECT_LT((out.tau_k - tau_k_true).norm(), 1e-12);
  EXPECT_EQ(out.isolation, 2);  // 5 N·m on joint 2; joint 3's 1.5 N·m is below its 2 N·m
}

TEST(EstimatorStatic, Eq11UsesTheSensorJacobianAndTheWrenchInTheBaseFrame) {
  // Joint i's torque from a wrench at S: J_S^T [R f; R n]. Columns chosen by hand: joint 1 sees f_x of B,
  // joint 2 sees n_z of B.
  StaticEstimatorConfig cfg;
  cfg.hand_mass = 0.0;
  const StaticEstimator dut(cfg);
  EstimatorInput in;
  in.J_B_S.setZero();
  in.J_B_S(0, 0) = 1.0;                                // v_x = q̇1
  in.J_B_S(5, 1) = 1.0;                                // ω_z = q̇2
  in.T_B_S = in.T_B_E = pose({0, 0, 0}, Rz(kPi / 2));  // x_S = y_B, y_S = -x_B
  in.w_S = v6(0, -2, 0, 0, 0, 0.7);                    // f_B = (2, 0, 0), n_B = (0, 0, 0.7)
  ContactEstimate out;
  dut.estimate_hand(in, out);
  EXPECT_LT((out.tau_e - v6(2, 0.7, 0, 0, 0, 0)).norm(), 1e-12);
}

TEST(EstimatorStatic, Eq13BothFormsByHand) {
  const Matrix6 J = v6(2, 2, 2, 1, 1, 1).asDiagonal();
  const Matrix3d R_B_E = Rz(kPi / 2);
  const Vector6 tau_k = v6(2, 4, 0, 0, 0, 1);
  // consistent: (J^T)^-1 τ = (1, 2, 0, 0, 0, 1) in B; into E with Rz(-90): (2, -1, 0, 0, 0, 1).
  EXPECT_LT((arm_wrench(J, R_B_E, tau_k, ArmWrenchMap::Consistent, 0.0) - v6(2, -1, 0, 0, 0, 1)).norm(), 1e-12);
  // paper_literal: J τ = (4, 8, 0, 0, 0, 1) in B -> (8, -4, 0, 0, 0, 1) in E.
  EXPECT_LT((arm_wrench(J, R_B_E, tau_k, ArmWrenchMap::PaperLiteral, 0.0) - v6(8, -4, 0, 0, 0, 1)).norm(), 1e-12);
}

TEST(EstimatorStatic, Eq13ConsistentFormReproducesTheJointTorques) {
  // Second method: the EE wrench w (in B) must give back τ_k through J^T w.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const Matrix3d R_B_E = Ry(0.4) * Rz(-1.1);
  for (int k = 0; k < 10; ++k) {
    Matrix6 J;
    Vector6 tau;
    for (int i = 0; i < 36; ++i) J(i) = u(rng);
    for (int i = 0; i < 6; ++i) tau(i) = 10 * u(rng);
    if (std::abs(J.determinant()) < 0.05) continue;
    const Vector6 w_E = arm_wrench(J, R_B_E, tau, ArmWrenchMap::Consistent, 1e-10);
    Vector6 w_B;
    w_B << R_B_E * w_E.head<3>(), R_B_E * w_E.tail<3>();
    EXPECT_LT((J.transpose() * w_B - tau).norm(), 1e-6 * tau.norm());
  }
}

TEST(EstimatorStatic, Eq13DampedPseudoInverseStaysBoundedAtASingularity) {
  Matrix6 J = Matrix6::Identity();
  J(5, 5) = 1e-9;
  const Vector6 tau = v6(0, 0, 0, 0, 0, 1);
  const Vector6 w = arm_wrench(J, Matrix3d::Identity(), tau, ArmWrenchMap::Consistent, 1e-4);
  EXPECT_LT(w.norm(), 1.0 / (2 * std::sqrt(1e-4)));  // bounded by 1/(2 sqrt(mu)), not 1e9
}

TEST(EstimatorContactLink, RecoversAForceAtTheLinksCentreOfMassFromItsJointTorques) {
  // Second method: the torques a force f at point c of link 3 (the forearm) causes, τ_i = ∂c/∂q_iᵀ f,
  // with ∂c/∂q_i by finite differences of the forward kinematics; the map must give f back (in E).
  const haptel::model::RobotModel model(ur5_spec());
  const Vector6 q = ur5_working_posture();
  const std::size_t forearm = 3;  // links(): base, shoulder, upper arm, forearm, ...
  ASSERT_EQ(model.links()[forearm].joint_index, 2);
  const Vector3d cog = model.link_cog(forearm);
  auto point = [&](const Vector6& qq) {
    std::vector<Isometry3d> poses;
    model.link_poses(qq, poses);
    return Vector3d(poses[forearm] * cog);
  };
  const Vector3d f_B(12.0, -7.0, 20.0);
  Vector6 tau = Vector6::Zero();
  const double h = 1e-7;
  for (int i = 0; i < 6; ++i) {
    Vector6 dq = Vector6::Zero();
    dq[i] = h;
    tau[i] = ((point(q + dq) - point(q - dq)) / (2 * h)).dot(f_B);
  }
  EXPECT_LT(tau.tail<3>().norm(), 1e-6);  // a forearm force does not load the wrist
  const Isometry3d T_B_E = model.pose(haptel::model::Frame::Tip, q);
  const Matrix6 J = model.jacobian(haptel::model::Frame::Tip, q);
  const Vector6 w = haptel::stages::link_contact_wrench(J, T_B_E, point(q), 3, tau, 1e-12);
  EXPECT_LT((w.head<3>() - T_B_E.linear().transpose() * f_B).norm(), 1e-5) << w.transpose();
  EXPECT_EQ(w.tail<3>().norm(), 0.0);
  // The default damping (levers under ~5 cm not trusted) costs a few per cent here, not the direction.
  const Vector6 wd =
      haptel::stages::link_contact_wrench(J, T_B_E, point(q), 3, tau, StaticEstimatorConfig{}.link_force_damping);
  EXPECT_NEAR(wd.head<3>().norm(), f_B.norm(), 0.1 * f_B.norm());
  EXPECT_GT(wd.head<3>().normalized().dot(T_B_E.linear().transpose() * f_B.normalized()), 0.98);
}

TEST(EstimatorContactLink, StaysSilentWhileNoJointIsAboveItsIsolationThreshold) {
  StaticEstimatorConfig cfg;
  cfg.arm_wrench_map = ArmWrenchMap::ContactLink;
  const StaticEstimator dut(cfg);
  EstimatorInput in;
  in.J_B_E = Matrix6::Identity();
  ContactEstimate out;
  out.tau_k = v6(1.9, -1.9, 1.0, 0.4, 0.4, 0.4);  // all below (2, 2, 2, 0.5, 0.5, 0.5)
  dut.finish_arm(in, out);
  EXPECT_EQ(out.isolation, 0);
  EXPECT_EQ(out.w_k_E.norm(), 0.0);
}

TEST(EstimatorStatic, HandInertiaCompensationRemovesTheLoadOfAnAcceleratingHand) {
  // Newton for the hand: the sensor holds it with m (a − g), so the hand loads the sensor with
  // m (g − a) at its CoG — by hand, in B, then rotated into S like hand_only_reading.
  StaticEstimatorConfig cfg;
  cfg.r_H_S = Vector3d(0.01, -0.02, 0.07);
  Isometry3d T_B_S = Isometry3d::Identity();
  T_B_S.linear() = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 0.5).normalized()).toRotationMatrix();
  T_B_S.translation() = Vector3d(0.4, 0.1, 0.5);
  const Vector3d a_B(3.0, -1.0, -5.0);  // a hard stop's deceleration
  const Vector3d f_B = cfg.hand_mass * (kGravity - a_B);
  const Vector3d n_B = (T_B_S.linear() * cfg.r_H_S).cross(f_B);
  EstimatorInput in;
  in.T_B_S = T_B_S;
  in.T_B_E = T_B_S;
  in.J_B_S = in.J_B_E = Matrix6::Identity();
  in.w_S << T_B_S.linear().transpose() * f_B, T_B_S.linear().transpose() * n_B;
  in.a_cog_B = a_B;
  ContactEstimate out;
  cfg.hand_inertia = true;
  StaticEstimator(cfg).estimate_hand(in, out);
  EXPECT_LT(out.w_w_S.norm(), 1e-12) << out.w_w_S.transpose();
  // The paper's Eq. 8 (weight only) reads the inertial load as a contact of −m a on the hand.
  cfg.hand_inertia = false;
  StaticEstimator(cfg).estimate_hand(in, out);
  EXPECT_LT((T_B_S.linear() * out.w_w_S.head<3>() - (-cfg.hand_mass * a_B)).norm(), 1e-12);
}
