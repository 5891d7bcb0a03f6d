// The second-order momentum observer: its response against the backward-difference discretisation of
// ÿ + 2ζω ẏ + ω² y = ω² u and, for a small period, against the continuous step response worked out by
// hand; no estimate without contact when a joint stops within a period (the period's mean current
// carries the brake); its sampling band covering the trapezoid's error of a point-sampled term; on the
// UR5, a known contact torque recovered during motion; and, as the pipeline's estimator, a hand load
// that never reaches the arm.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "stage_test_util.hpp"
#include "stages/estimator_static.hpp"
#include "stages/momentum_observer.hpp"
#include "stages/momentum_observer2.hpp"
#include "stages/observer2_estimator.hpp"

using namespace stage_test;
using haptel::model::Frame;
using haptel::model::RobotModel;
using haptel::stages::ContactEstimate;
using haptel::stages::EstimatorInput;
using haptel::stages::friction_torque;
using haptel::stages::MomentumObserver;
using haptel::stages::MomentumObserver2;
using haptel::stages::MomentumObserver2Config;
using haptel::stages::MomentumObserverConfig;
using haptel::stages::Observer2Estimator;
using haptel::stages::observer_dynamics;
using haptel::stages::StaticEstimatorConfig;

namespace {

MomentumObserver2Config config(const Vector6& w, double zeta, double pulse_accel = 0.0) {
  MomentumObserver2Config c;
  c.bandwidth = w;
  c.damping = zeta;
  c.pulse_accel = pulse_accel;
  return c;
}

// At rest, without gravity, the motors holding against an external torque u: ṗ = 0 = τ + u, so the
// period's mean motor torque is −u.
Vector6 held_against(const Vector6& u) { return -u; }

}  // namespace

TEST(MomentumObserver2, ResponseIsTheBackwardDifferenceSecondOrderSystem) {
  // Per joint: (y_k − 2 y_{k−1} + y_{k−2}) / dt² + L1 (y_k − y_{k−1}) / dt + L2 y_k = L2 u_k, solved for
  // y_k by hand, with y = 0 before the first sample; a step first, then an input that changes every
  // period, on joints with different bandwidths and damping 1.3.
  const double dt = 0.008, zeta = 1.3;
  const Vector6 w = v6(400, 300, 250, 150, 120, 100);
  MomentumObserver2 dut(config(w, zeta));
  dut.reset(Vector6::Zero());
  Vector6 y1 = Vector6::Zero(), y2 = Vector6::Zero();
  for (int k = 1; k <= 60; ++k) {
    const Vector6 u = k < 30 ? v6(3, -8, 5, 1, -0.5, 0.2) : Vector6(v6(1, 2, -3, 0.4, 0.3, -0.2) * std::sin(0.7 * k));
    const Vector6& y = dut.update(Vector6::Zero(), held_against(u), Vector6::Zero(), dt);
    for (int i = 0; i < 6; ++i) {
      const double l1 = 2.0 * zeta * w[i], l2 = w[i] * w[i];
      const double expected =
          ((2.0 / (dt * dt) + l1 / dt) * y1[i] - y2[i] / (dt * dt) + l2 * u[i]) / (1.0 / (dt * dt) + l1 / dt + l2);
      EXPECT_NEAR(y[i], expected, 1e-9 * (1.0 + std::abs(expected))) << "k " << k << " joint " << i;
      y2[i] = y1[i];
      y1[i] = expected;
    }
  }
}

TEST(MomentumObserver2, StepResponseApproachesTheContinuousSecondOrderOneForASmallPeriod) {
  // Critically damped: y(t) = 1 − e^(−ωt) (1 + ωt); overdamped (ζ = 2), with s1,2 = −ω (ζ ∓ √(ζ² − 1)):
  // y(t) = 1 + (s2 e^(s1 t) − s1 e^(s2 t)) / (s1 − s2). No overshoot either way, unit gain at DC.
  const double dt = 1e-5, w = 100.0;
  for (double zeta : {1.0, 2.0}) {
    MomentumObserver2 dut(config(Vector6::Constant(w), zeta));
    dut.reset(Vector6::Zero());
    const Vector6 u = v6(3, -8, 5, 1, -0.5, 0.2);
    const double s1 = -w * (zeta - std::sqrt(zeta * zeta - 1.0)), s2 = -w * (zeta + std::sqrt(zeta * zeta - 1.0));
    for (int k = 1; k <= 20000; ++k) {  // 0.2 s: 20 / ω
      const Vector6& y = dut.update(Vector6::Zero(), held_against(u), Vector6::Zero(), dt);
      const double t = k * dt;
      const double fraction = zeta == 1.0 ? 1.0 - std::exp(-w * t) * (1.0 + w * t)
                                          : 1.0 + (s2 * std::exp(s1 * t) - s1 * std::exp(s2 * t)) / (s1 - s2);
      if (k % 100 == 0) {
        for (int i = 0; i < 6; ++i) EXPECT_NEAR(y[i] / u[i], fraction, 2e-3) << "zeta " << zeta << " t " << t;
      }
      EXPECT_LE((y.array() / u.array()).maxCoeff(), 1.0 + 1e-9);
    }
    if (zeta == 1.0) {
      EXPECT_LT((dut.estimate() - u).norm(), 1e-6 * u.norm());  // 21 e^(−20) of the step is left
    }
  }
}

TEST(MomentumObserver2, NoEstimateWhenAJointStopsWithinAPeriodAndTheCurrentsAreTheMeans) {
  // A sudden stop: joint 2 at 0.1 rad/s brakes to rest within 2.5 ms inside period 5 (M = 2 kg·m², no
  // other term). The period's mean motor torque is the brake's impulse over dt, exactly the momentum
  // change: no external torque, so the estimate must stay zero. The first-order observer, which takes
  // the trapezoid of two means, reads half of the brake's impulse as contact in each of two periods.
  const double dt = 0.008, m = 2.0, v0 = 0.1;
  MomentumObserver2 dut(config(Vector6::Constant(300.0), 1.0));
  MomentumObserver baseline(MomentumObserverConfig{100.0, 0.0});
  const Vector6 p0 = v6(0, m * v0, 0, 0, 0, 0);
  dut.reset(p0);
  baseline.reset(p0);
  double worst = 0, worst_baseline = 0;
  for (int k = 1; k <= 40; ++k) {
    const Vector6 p = k < 5 ? p0 : Vector6::Zero();
    const Vector6 tau_mean = k == 5 ? Vector6(-p0 / dt) : Vector6::Zero();
    worst = std::max(worst, dut.update(p, tau_mean, Vector6::Zero(), dt).cwiseAbs().maxCoeff());
    const Vector6& r = baseline.update(p, tau_mean, Vector6::Zero(), Vector6::Zero(), Vector6::Zero(), dt);
    worst_baseline = std::max(worst_baseline, r.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(worst_baseline, 1.0);  // N·m of "contact" from the trapezoid alone (brake: 25 N·m mean)
}

TEST(MomentumObserver2, SamplingBandCoversTheTrapezoidOfAPointSampledStep) {
  // A point-sampled term b (e.g. the hand's load at the sensor) steps by Δ = 30 N·m a fraction s of the
  // way through period 3 and stays; the momentum follows it exactly. The samples show b before and after,
  // so the trapezoid is off by Δ (½ − s) dt: the estimate's error must stay within the band, which must
  // fade once b is steady again.
  const double dt = 0.008;
  for (double s : {0.05, 0.5, 0.95}) {
    MomentumObserver2 dut(config(Vector6::Constant(300.0), 1.0));
    dut.reset(Vector6::Zero());
    double p = 0.0;
    for (int k = 1; k <= 40; ++k) {
      if (k == 3) p += 30.0 * (1.0 - s) * dt;
      if (k > 3) p += 30.0 * dt;
      const Vector6 b = k >= 3 ? v6(0, 30, 0, 0, 0, 0) : Vector6::Zero();
      const Vector6& y = dut.update(v6(0, p, 0, 0, 0, 0), Vector6::Zero(), b, dt);
      EXPECT_LE(std::abs(y[1]), dut.sampling_uncertainty()[1] + 1e-9) << "s " << s << " k " << k;
      if (k == 3 && s != 0.5) {
        EXPECT_GT(std::abs(y[1]), 0.1);  // the error exists (at s = ½ the trapezoid is exact)
      }
    }
    EXPECT_LT(dut.sampling_uncertainty()[1], 1e-3);
  }
}

TEST(MomentumObserver2, PulseGuardCoversABrakePulseNoSampleShows) {
  // The joint stops within period 4 under a brake pulse that no torque sample shows (a point-sampled
  // load between two samples): the momentum drops by m v0 unexplained. With the velocity's jump above
  // pulse_accel · dt, the band must cover the whole estimate; with the guard off the estimate shows.
  const double dt = 0.008, m = 2.0, v0 = 0.1;
  for (double guard : {8.0, 0.0}) {
    MomentumObserver2 dut(config(Vector6::Constant(300.0), 1.0, guard));
    const Vector6 p0 = v6(0, m * v0, 0, 0, 0, 0);
    dut.reset(p0);
    double worst_over_band = 0;
    for (int k = 1; k <= 30; ++k) {
      const Vector6 p = k < 4 ? p0 : Vector6::Zero();
      const Vector6 qd_change = k == 4 ? v6(0, -v0, 0, 0, 0, 0) : Vector6::Zero();
      const Vector6& y = dut.update(p, Vector6::Zero(), Vector6::Zero(), dt, qd_change);
      worst_over_band = std::max(worst_over_band, std::abs(y[1]) - dut.sampling_uncertainty()[1]);
    }
    if (guard > 0) {
      EXPECT_LE(worst_over_band, 1e-9);
    } else {
      EXPECT_GT(worst_over_band, 1.0);
    }
  }
}

TEST(MomentumObserver2, RecoversAKnownContactTorqueDuringMotionOnTheUr5) {
  // q(t) = q0 + A sin(ω t) on the real UR5 model, motor torques from its inverse dynamics less a constant
  // contact torque: after 1 s the estimate is that torque, while the arm keeps accelerating.
  RobotModel model{ur5_spec()};
  const StaticEstimatorConfig fric;
  const Vector6 q0 = ur5_working_posture();
  const Vector6 A = v6(0.3, 0.2, 0.3, 0.3, 0.3, 0.3);
  const double w = 2.0 * kPi * 0.5, dt = 0.004;
  const Vector6 tau_ext = v6(0, 6, -4, 1, 0, 0);
  MomentumObserver2 dut(config(Vector6::Constant(150.0), 1.0));
  dut.reset(model.mass(q0) * (A * w));
  for (int k = 1; k <= 250; ++k) {
    // The period's mean motor torque, by the midpoint of the period (the true mean to O(dt²)).
    const double tm = (k - 0.5) * dt;
    const Vector6 qm = q0 + A * std::sin(w * tm), qdm = A * w * std::cos(w * tm), qddm = -A * w * w * std::sin(w * tm);
    const Vector6 tau = model.mass(qm) * qddm + model.coriolis(qm, qdm) + model.gravity(qm) +
                        friction_torque(qdm, fric.friction_L, fric.friction_slope) - tau_ext;
    const double t = k * dt;
    const Vector6 q = q0 + A * std::sin(w * t), qd = A * w * std::cos(w * t);
    const auto d = observer_dynamics(model, q, qd);
    const Vector6 b = d.Ct_qd - model.gravity(q) - friction_torque(qd, fric.friction_L, fric.friction_slope);
    dut.update(d.p, tau, b, dt);
  }
  EXPECT_LT((dut.estimate() - tau_ext).norm(), 0.05) << dut.estimate().transpose();
}

TEST(Observer2Estimator, AHandLoadNeverReachesTheArmAndAnArmContactDoes) {
  // On the UR5 at rest: the motors hold gravity (with the hand) and everything pushing; the sensor
  // carries the hand's weight and a push on the palm that starts at once. The hand's load is an input of
  // the observer, so τ_k must stay zero through the push and become the arm contact's torque once it acts.
  RobotModel model{ur5_spec()};
  const Vector6 q = ur5_working_posture();
  EstimatorInput in;
  in.q = q;
  in.J_B_S = model.jacobian(Frame::Sensor, q);
  const Vector3d r_B = model.pose(Frame::Sensor, q).linear() * model.hand_cog_S();
  auto load_at_cog = [&](const Vector3d& f_B) {
    Vector6 wr;
    wr << f_B, r_B.cross(f_B);
    return wr;
  };
  Observer2Estimator dut(model, MomentumObserver2Config{}, StaticEstimatorConfig{});
  dut.reset(q, Vector6::Zero());
  const Vector6 weight = load_at_cog(model.hand_mass_kg() * Vector3d(0, 0, -9.81));
  const Vector6 push = load_at_cog(Vector3d(0, 25, -10));
  const Vector6 arm_contact = v6(0, 6.0, -3.0, 0, 0, 0);
  double worst_hand_leak = 0;
  ContactEstimate est;
  for (int k = 0; k < 400; ++k) {
    const bool arm_touched = k >= 200;
    const Vector6 w_load_B = weight + (k >= 50 ? push : Vector6::Zero());
    est.tau =
        model.gravity(q) - in.J_B_S.transpose() * (w_load_B - weight) - (arm_touched ? arm_contact : Vector6::Zero());
    dut.update(in, w_load_B, 0.008, est);
    if (!arm_touched) worst_hand_leak = std::max(worst_hand_leak, est.tau_k.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_hand_leak, 1e-6);
  EXPECT_LT((est.tau_k - arm_contact).norm(), 1e-6) << est.tau_k.transpose();
}
