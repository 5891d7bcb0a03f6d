// The calibration's parts against values planted by hand: a motion whose derivative is checked by finite
// differences, and fits that must give back the K_τ, friction and payload that generated the data.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include <unistd.h>

#include "calib/calibrate.hpp"
#include "calib/calibrate_trial.hpp"
#include "calib/excitation.hpp"
#include "calib/excitation_design.hpp"
#include "calib/joint_fit.hpp"
#include "truth/geometry_sources.hpp"
#include "truth/ground_truth.hpp"

using namespace haptel::calib;
using haptel::model::Frame;
using haptel::model::RobotModel;

namespace {

RobotModel ur5_with_hand(double mass = 0.5) {
  haptel::model::ModelSpec spec;
  spec.urdf_path = HAPTEL_UR5_URDF;
  spec.hand_mass_kg = mass;
  spec.hand_cog_E = Eigen::Vector3d(0, 0, 0.06);
  return RobotModel(spec);
}

// Samples of the default motion at 125 Hz from the rigid-body model: the motor currents a robot with
// (k_tau, L, b) would draw, the sensor reading of a hand (m, c_S) behind an offset, and noise.
struct Planted {
  Vector6 k_tau = (Vector6() << 13.6, 12.8, 13.6, 9.0, 9.6, 9.0).finished();
  Vector6 L = (Vector6() << 8.0, 10.7, 8.2, 1.9, 2.1, 1.9).finished();
  Vector6 b = (Vector6() << 0.8, 0.8, 0.6, 0.15, 0.15, 0.15).finished();
  Vector6 offset_S = (Vector6() << 0.4, -0.3, 0.6, 0.02, -0.015, 0.01).finished();
  double hand_kg = 0.52;
  Eigen::Vector3d cog_S = Eigen::Vector3d(0.002, -0.001, 0.07);
};

// rigid_hand: the motors carry the planted hand's full rigid-body dynamics (what a dynamic excitation
// meets), not only the quasi-static load the sensor reports.
std::vector<CalibrationSample> synthetic_samples(const RobotModel& model, const Planted& p, double current_noise_A,
                                                 const Excitation& motion, const Vector6& rotor = Vector6::Zero(),
                                                 bool rigid_hand = false) {
  const RobotModel arm = model.with_hand_mass(0.0);
  haptel::model::ModelSpec with_hand = model.spec();
  with_hand.hand_mass_kg = p.hand_kg;
  with_hand.hand_cog_E = model.T_S_E().inverse() * p.cog_S;
  const RobotModel loaded(with_hand);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<CalibrationSample> out;
  const double dt = 0.008, h = 1e-5;
  Vector6 tau_last = Vector6::Zero();
  for (double t = motion.approach_end_s(); t <= motion.end_s(); t += dt) {
    CalibrationSample s;
    s.t_s = t;
    s.q = motion.position(t);
    s.qd = motion.velocity(t);
    const Vector6 qdd = (motion.velocity(t + h) - motion.velocity(t - h)) / (2 * h);
    // The hand as a point mass at c_S (quasi-static sensor model; its inertia is in neither side here).
    const Eigen::Matrix3d R_B_S = model.pose(Frame::Sensor, s.q).linear();
    const Eigen::Vector3d f_S = R_B_S.transpose() * (p.hand_kg * Eigen::Vector3d(0, 0, -9.81));
    Vector6 load_S;
    load_S << f_S, p.cog_S.cross(f_S);
    s.w_S = p.offset_S + load_S;
    Vector6 load_B;
    load_B << R_B_S * load_S.head<3>(), R_B_S * load_S.tail<3>();
    const Vector6 tau_motor =
        (rigid_hand ? Vector6(loaded.mass(s.q) * qdd + loaded.coriolis(s.q, s.qd) + loaded.gravity(s.q))
                    : Vector6(arm.mass(s.q) * qdd + arm.coriolis(s.q, s.qd) + arm.gravity(s.q) -
                              model.jacobian(Frame::Sensor, s.q).transpose() * load_B)) +
        rotor.cwiseProduct(qdd);
    // The current a drive reports is the period's mean (what the Bullet backend does): the rigid-body
    // torque averaged over the period, the friction at the velocity the servo held through it.
    const Vector6 tau_period = out.empty() ? tau_motor : Vector6(0.5 * (tau_motor + tau_last));
    tau_last = tau_motor;
    for (int j = 0; j < 6; ++j) {
      const double friction = p.L[j] * std::tanh(25.0 * s.qd[j]) + p.b[j] * s.qd[j];
      s.current_A[j] = (tau_period[j] + friction) / p.k_tau[j] + current_noise_A * noise(rng);
    }
    out.push_back(s);
  }
  return out;
}

std::vector<CalibrationSample> synthetic_samples(const RobotModel& model, const Planted& p, double current_noise_A) {
  return synthetic_samples(model, p, current_noise_A, Excitation(ExcitationSettings{}, ExcitationSettings{}.home));
}

}  // namespace

TEST(CalibrationExcitation, StartsWhereTheRobotIsEndsAtRestAndItsVelocityIsTheDerivative) {
  const Vector6 q_start = (Vector6() << 0.2, -1.2, 1.0, 0.1, 1.4, -1.0).finished();
  const ExcitationSettings s;
  const Excitation m(s, q_start);
  EXPECT_LT((m.position(0.0) - q_start).norm(), 1e-12);
  EXPECT_LT(m.velocity(0.0).norm(), 1e-12);
  EXPECT_LT((m.position(m.approach_end_s()) - s.home).norm(), 1e-12);
  EXPECT_LT((m.position(m.end_s()) - s.home).norm(), 1e-9);
  EXPECT_LT(m.velocity(m.end_s()).norm(), 1e-9);
  const double h = 1e-6;
  double reach[6] = {0, 0, 0, 0, 0, 0};
  for (double t = 0.05; t < m.end_s(); t += 0.137) {
    const Vector6 fd = (m.position(t + h) - m.position(t - h)) / (2 * h);
    EXPECT_LT((m.velocity(t) - fd).norm(), 1e-6) << "t = " << t;
    if (m.swinging(t))
      for (int j = 0; j < 6; ++j) reach[j] = std::max(reach[j], std::abs(m.position(t)[j] - s.home[j]));
  }
  for (int j = 0; j < 6; ++j) {
    EXPECT_GT(reach[j], 0.9 * s.amplitude[j]) << "joint " << j + 1;
    EXPECT_LE(reach[j], s.amplitude[j] + 1e-9) << "joint " << j + 1;
  }
  // The position correction pulls a lagging robot back onto the reference.
  const double t = m.approach_end_s() + 5.0;
  const Vector6 behind = m.position(t) - Vector6::Constant(0.01);
  EXPECT_LT(((m.command(t, behind) - m.velocity(t)) - Vector6::Constant(s.position_gain * 0.01)).norm(), 1e-12);
  ExcitationSettings bad;
  bad.fade_s = 20.0;
  EXPECT_THROW(Excitation(bad, q_start), std::invalid_argument);
}

TEST(CalibrationFit, RecoversThePlantedPayloadAndJointModel) {
  const RobotModel model = ur5_with_hand();
  const Planted p;
  const auto samples = synthetic_samples(model, p, 0.02);
  const HandPayload hand = fit_hand_payload(model, samples);
  // Offset and weight separate only through the wrist's orientations; the combination the joint fit
  // uses (w_S − offset) is what must be right, and the mass within a few per cent.
  EXPECT_NEAR(hand.mass_kg, p.hand_kg, 0.02 * p.hand_kg);
  EXPECT_LT(hand.residual_rms_N, 1e-6);
  JointFitSettings settings;
  const JointFit fit = fit_joint_model(model, hand.offset_S, samples, settings);

  for (int j = 0; j < 6; ++j) {
    SCOPED_TRACE("joint " + std::to_string(j + 1));
    if (fit.k_tau_fitted[static_cast<std::size_t>(j)]) {
      EXPECT_NEAR(fit.k_tau[j], p.k_tau[j], 0.005 * p.k_tau[j]);
      EXPECT_NEAR(fit.friction_L[j], p.L[j], 0.02 * p.L[j]);
      EXPECT_NEAR(fit.friction_viscous[j], p.b[j], 0.1 * p.b[j] + 0.01);
    } else {
      // K_τ kept at the nominal value: friction comes out in that K_τ's torque units.
      EXPECT_EQ(fit.k_tau[j], settings.k_tau_nominal[j]);
      const double scale = settings.k_tau_nominal[j] / p.k_tau[j];
      EXPECT_NEAR(fit.friction_L[j], p.L[j] * scale, 0.03 * p.L[j]);
    }
  }
  // Joints 2 and 3 carry the arm's weight: K_τ must be identified there.
  EXPECT_TRUE(fit.k_tau_fitted[1]);
  EXPECT_TRUE(fit.k_tau_fitted[2]);
  // The last wrist joint turns the hand about its own axis: no torque to identify K_τ with.
  EXPECT_FALSE(fit.k_tau_fitted[5]);
}

TEST(CalibrationFit, AJointThatDoesNotMoveIsReportedNotFitted) {
  const RobotModel model = ur5_with_hand();
  Planted p;
  auto samples = synthetic_samples(model, p, 0.0);
  for (auto& s : samples) {
    s.qd[2] = 0.0;
    s.current_A[2] = 0.0;
  }
  try {
    (void)fit_joint_model(model, p.offset_S, samples, JointFitSettings{});
    FAIL() << "expected a CalibrationError";
  } catch (const CalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find("joint 3"), std::string::npos) << e.what();
  }
  samples.resize(100);
  EXPECT_THROW((void)fit_joint_model(model, p.offset_S, samples, JointFitSettings{}), CalibrationError);
}

TEST(CalibrationFile, RoundTripsAndNamesTheLineOfABadKey) {
  CalibrationResult r;
  r.fit.k_tau = (Vector6() << 13.5, 12.75, 13.6, 9.1, 9.3, 9.3).finished();
  r.fit.friction_L = (Vector6() << 7.9, 10.6, 8.3, 1.9, 2.0, 2.0).finished();
  r.fit.friction_viscous = (Vector6() << 0.8, 0.9, 0.55, 0.14, 0.15, 0.15).finished();
  const auto dir = std::filesystem::temp_directory_path() / ("haptel_calib_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto good = (dir / "calibration.yaml").string();
  std::ofstream(good) << calibration_yaml(r, "a test");
  const auto overrides = calibration_overrides_from_file(good);
  ASSERT_EQ(overrides.size(), 3u);
  EXPECT_EQ(overrides[0].rfind("estimation.k_tau=13.5", 0), 0u) << overrides[0];
  EXPECT_NE(overrides[2].find("estimation.friction_viscous=0.8"), std::string::npos) << overrides[2];

  const auto bad = (dir / "bad.yaml").string();
  std::ofstream(bad) << "estimation:\n  k_tau: [1, 2, 3, 4, 5, 6]\n  observer_gain: 80\n";
  try {
    (void)calibration_overrides_from_file(bad);
    FAIL() << "expected a CalibrationError";
  } catch (const CalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find(bad + ":3: estimation.observer_gain: unknown key"), std::string::npos)
        << e.what();
  }
  // The identified hand goes to robot.hand_mass / robot.hand_cog (the gravity compensation's).
  r.hand.mass_kg = 0.64;
  r.hand_cog_E = Eigen::Vector3d(0.001, -0.004, 0.065);
  std::ofstream(good) << calibration_yaml(r, "a test");
  const auto with_hand = calibration_overrides_from_file(good);
  ASSERT_EQ(with_hand.size(), 5u);
  EXPECT_EQ(with_hand[3].rfind("robot.hand_mass=0.64", 0), 0u) << with_hand[3];
  EXPECT_EQ(with_hand[4].rfind("robot.hand_cog=0.001", 0), 0u) << with_hand[4];
  EXPECT_NE(with_hand[4].find(",-0.004"), std::string::npos) << with_hand[4];
  std::ofstream(bad) << "estimation:\n  k_tau: [1, 2, 3, 4, 5, 6]\nrobot:\n  hand_mass: 0.6\n  urdf: x.urdf\n";
  try {
    (void)calibration_overrides_from_file(bad);
    FAIL() << "expected a CalibrationError";
  } catch (const CalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find(bad + ":5: robot.urdf: unknown key"), std::string::npos) << e.what();
  }
  std::ofstream(bad) << "estimation:\n  k_tau: [1, 2, 3]\n";
  EXPECT_THROW((void)calibration_overrides_from_file(bad), CalibrationError);
  EXPECT_THROW((void)calibration_overrides_from_file((dir / "missing.yaml").string()), CalibrationError);
  std::filesystem::remove_all(dir);
}

TEST(CalibrationClearance, PlannedMotionIsCheckedAgainstTheSceneAndTheOffenderNamed) {
  const RobotModel model = ur5_with_hand();
  const auto robot = haptel::truth::robot_shapes_from_urdf(HAPTEL_UR5_URDF, model.link_names());
  const auto table = haptel::truth::scene_shapes_from_file("");  // the default scene: the table alone
  const Excitation motion(ExcitationSettings{}, ExcitationSettings{}.home);
  {
    haptel::truth::GroundTruth truth(model, robot, table,
                                     haptel::truth::read_truth_config(haptel::truth::default_truth_values()));
    const Clearance c = planned_clearance(truth, motion, 0.02);
    // The upright upper arm stands 2.9 cm above its table; everything else is further away.
    EXPECT_GT(c.distance_m, 0.02);
    EXPECT_LT(c.distance_m, 0.05);
    EXPECT_EQ(c.object, "table");
  }
  // A box where the hand is at home: the plan must run into it.
  auto scene = table;
  haptel::truth::SceneShape box;
  box.name = "box_in_the_way";
  box.primitive.kind = haptel::truth::Primitive::Box;
  box.primitive.size = Eigen::Vector3d(0.1, 0.1, 0.1);
  box.T_B_O.translation() = model.pose(Frame::Tip, ExcitationSettings{}.home).translation();
  scene.push_back(box);
  haptel::truth::GroundTruth truth(model, robot, scene,
                                   haptel::truth::read_truth_config(haptel::truth::default_truth_values()));
  const Clearance c = planned_clearance(truth, motion, 0.02);
  EXPECT_LT(c.distance_m, 0.0);
  EXPECT_EQ(c.object, "box_in_the_way");
  EXPECT_FALSE(c.link.empty());
}

// The dynamic identification on planted data: the Fourier design keeps every joint within its amplitude
// and velocity bound, and the fit (all signals filtered alike, a rotor inertia per joint) gives back K_τ
// of joints 1-4 — the sines leave joint 1 unidentified — with a planted rotor inertia; joint 5 is found
// or kept by its standard error (about 2 % here), and joint 6's K_τ is not identifiable (its standard
// error is reported, the nominal kept).
TEST(CalibrationFit, TheFourierExcitationIdentifiesEveryJointWhoseInertiaShows) {
  const RobotModel model = ur5_with_hand(0.52);
  ExcitationSettings e;
  CalibrationOptions o;
  o.excitation = e;
  o = dynamic_identification(o);
  const FourierDesign design = design_fourier_excitation(model, o.excitation, o.fourier);
  const Excitation motion(o.excitation, o.excitation.home, design.terms);
  for (int j = 0; j < 6; ++j) EXPECT_LT(design.condition[j], 20.0) << "joint " << j + 1;
  for (double t = motion.approach_end_s(); t <= motion.end_s(); t += 0.01) {
    const Vector6 dq = motion.position(t) - o.excitation.home, v = motion.velocity(t);
    for (int j = 0; j < 6; ++j) {
      ASSERT_LE(std::abs(dq[j]), o.excitation.amplitude[j] + 1e-9) << "joint " << j + 1 << " t " << t;
      ASSERT_LE(std::abs(v[j]), 1.1 * o.fourier.max_velocity) << "joint " << j + 1 << " t " << t;
    }
  }
  Planted p;
  p.k_tau = (Vector6() << 17.16, 9.24, 17.16, 6.51, 12.09, 6.51).finished();  // 30 % off the nominal values
  const Vector6 rotor = (Vector6() << 0.2, 0.2, 0.1, 0.0, 0.0, 0.0).finished();
  const auto samples = synthetic_samples(model, p, 0.02, motion, rotor, true);
  const HandPayload hand = fit_hand_payload(model, samples, o.payload);
  EXPECT_NEAR(hand.mass_kg, p.hand_kg, 0.01 * p.hand_kg);
  EXPECT_LT((hand.cog_S - p.cog_S).norm(), 0.5e-3);
  EXPECT_GT(hand.mass_se_kg, 0.0);
  EXPECT_LT(hand.mass_se_kg, 0.01 * p.hand_kg);
  const JointFit fit = fit_joint_model(model, hand, samples, o.fit);
  for (int j = 0; j < 5; ++j) {
    SCOPED_TRACE("joint " + std::to_string(j + 1));
    EXPECT_GT(fit.k_tau_se[j], 0.0);
    EXPECT_GT(fit.friction_L_se[j], 0.0);
    if (j == 4 && !fit.k_tau_fitted[4]) {
      EXPECT_GT(fit.k_tau_se[4], o.fit.max_k_tau_se);
      EXPECT_EQ(fit.k_tau[4], o.fit.k_tau_nominal[4]);
      continue;
    }
    EXPECT_TRUE(fit.k_tau_fitted[static_cast<std::size_t>(j)]);
    EXPECT_NEAR(fit.k_tau[j], p.k_tau[j], 0.02 * p.k_tau[j]);
    EXPECT_NEAR(fit.friction_L[j], p.L[j], 0.05 * p.L[j]);
  }
  EXPECT_NEAR(fit.rotor_inertia[0], 0.2, 0.05);
  EXPECT_FALSE(fit.k_tau_fitted[5]);
  EXPECT_GT(fit.k_tau_se[5], o.fit.max_k_tau_se);
  EXPECT_EQ(fit.k_tau[5], o.fit.k_tau_nominal[5]);
}
