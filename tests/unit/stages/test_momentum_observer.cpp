// The generalised momentum observer: first-order convergence to a constant external torque with time
// constant 1/K_O; C^T q̇ against a second method; and on the real UR5 model, a zero residual during free
// motion with accelerations, where the static estimator (Eq. 10) shows spurious torques.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "stage_test_util.hpp"
#include "stages/estimator_static.hpp"
#include "stages/momentum_observer.hpp"

using namespace stage_test;
using haptel::model::RobotModel;
using haptel::stages::friction_torque;
using haptel::stages::MomentumObserver;
using haptel::stages::MomentumObserverConfig;
using haptel::stages::observer_dynamics;
using haptel::stages::StaticEstimatorConfig;

TEST(MomentumObserver, ConvergesToAConstantExternalTorqueWithTimeConstantOneOverK) {
  const double K = 50.0, dt = 0.0002;
  MomentumObserver dut(MomentumObserverConfig{K});
  dut.reset(Vector6::Zero());
  const Vector6 g = v6(0, 40, 15, 2, 0.5, 0);
  const Vector6 tau_ext = v6(3, -8, 5, 1, -0.5, 0.2);
  // At rest M q̈ + g = τ + τ_ext, so the motors carry τ = g − τ_ext.
  const Vector6 tau = g - tau_ext;
  double t = 0.0;
  for (int k = 1; k <= 1000; ++k) {  // 0.2 s = 10 time constants
    const Vector6& r = dut.update(Vector6::Zero(), tau, Vector6::Zero(), g, Vector6::Zero(), dt);
    t = k * dt;
    const double expected_fraction = 1.0 - std::exp(-K * t);  // ṙ = K (τ_ext − r), r(0) = 0
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(r[i], expected_fraction * tau_ext[i], 0.01 * std::abs(tau_ext[i]) + 1e-12);
    if (k == 100) {  // t = 1/K: 63 %
      EXPECT_NEAR(r[1] / tau_ext[1], 1.0 - std::exp(-1.0), 0.01);
    }
  }
  EXPECT_LT((dut.residual() - tau_ext).norm(), 1e-3 * tau_ext.norm());
}

TEST(MomentumObserver, LagMatchesTheResidualSoAHandContactNeverReachesTheArm) {
  // A pure hand contact: the wrist sensor sees tau_e at once, the residual sees the same torque through
  // its lag. tau_k = r - lag(tau_e) must stay zero through the onset and the release; r - tau_e would not.
  const double K = 50.0, dt = 0.008;
  MomentumObserver dut(MomentumObserverConfig{K});
  dut.reset(Vector6::Zero());
  const Vector6 g = v6(0, 40, 15, 2, 0.5, 0);
  const Vector6 tau_e_on = v6(1.5, -12, 6, 0.8, -0.3, 0.1);
  double worst_lagged = 0, worst_raw = 0;
  for (int k = 1; k <= 100; ++k) {
    const Vector6 tau_e = (k >= 20 && k < 60) ? tau_e_on : Vector6::Zero();
    const Vector6 r = dut.update(Vector6::Zero(), g - tau_e, Vector6::Zero(), g, Vector6::Zero(), dt);
    const Vector6 tau_k = r - dut.lag(tau_e, dt);
    worst_lagged = std::max(worst_lagged, tau_k.cwiseAbs().maxCoeff());
    worst_raw = std::max(worst_raw, (r - tau_e).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_lagged, 1e-9);
  EXPECT_GT(worst_raw, 5.0);  // the raw subtraction shows most of the 12 N·m step on the arm
}

TEST(MomentumObserver, SamplingUncertaintyBoundsTheResidualErrorOfATorqueStepBetweenSamples) {
  // The true motor torque steps by Δ = 40 N·m a fraction s of the way through one period; the samples
  // show only the jump. r's error (against the exact momentum, at rest otherwise) must stay within the
  // bound α |Δ| and the bound must decay by (1 − α) per period, α = K dt / (1 + K dt).
  const double K = 50.0, dt = 0.008, alpha = K * dt / (1.0 + K * dt);
  for (double s : {0.1, 0.5, 0.9}) {
    MomentumObserver dut(MomentumObserverConfig{K});
    dut.reset(Vector6::Zero());
    const Vector6 step = v6(0, 40, 0, 0, 0, 0);
    // The exact momentum change from the step inside period 3: Δ (1 − s) dt, then Δ dt per period.
    double p = 0.0;
    for (int k = 1; k <= 12; ++k) {
      const bool after = k >= 3;
      if (k == 3) p += 40.0 * (1.0 - s) * dt;
      if (k > 3) p += 40.0 * dt;
      const Vector6 tau = after ? step : Vector6::Zero();
      // The "external torque" seen is the momentum the samples cannot explain: no contact acts, so r
      // is pure sampling error here.
      const Vector6& r = dut.update(v6(0, p, 0, 0, 0, 0), tau, Vector6::Zero(), Vector6::Zero(), Vector6::Zero(), dt);
      const double band = dut.sampling_uncertainty()[1];
      EXPECT_LE(std::abs(r[1]), band + 1e-9) << "s = " << s << ", k = " << k;
      if (k >= 3) {
        EXPECT_NEAR(band, std::pow(1.0 - alpha, k - 3) * alpha * 40.0, 1e-9) << "k = " << k;
      }
    }
  }
}

TEST(MomentumObserver, SamplingUncertaintyAlsoBoundsAPulseSeenAtASingleSample) {
  // A 40 N·m pulse of width w centred on sample 5 (seen there only): the trapezoid counts 40 · dt where
  // the truth is 40 · w, the largest error a single sample can hide.
  const double K = 50.0, dt = 0.008;
  for (double w : {0.002, 0.006, 0.012}) {
    MomentumObserver dut(MomentumObserverConfig{K});
    dut.reset(Vector6::Zero());
    double p = 0.0;
    for (int k = 1; k <= 12; ++k) {
      // Momentum gained in period (k−1, k]: the part of the pulse [5dt − w/2, 5dt + w/2] inside it.
      const double lo = std::max((k - 1) * dt, 5 * dt - w / 2), hi = std::min(k * dt, 5 * dt + w / 2);
      if (hi > lo) p += 40.0 * (hi - lo);
      const Vector6 tau = k == 5 ? v6(0, 40, 0, 0, 0, 0) : Vector6::Zero();
      const Vector6& r = dut.update(v6(0, p, 0, 0, 0, 0), tau, Vector6::Zero(), Vector6::Zero(), Vector6::Zero(), dt);
      EXPECT_LE(std::abs(r[1]), dut.sampling_uncertainty()[1] + 1e-9) << "w = " << w << ", k = " << k;
    }
  }
}

// Joint 2 of a unit-inertia joint (p = q̇) coasts at 0.1 rad/s with no torque acting; inside period 6 a
// brake pulse no sample shows stops it. The velocity jump (12.5 rad/s² > pulse_accel) makes that
// period's unexplained momentum sampling error: |r| stays within the band from then on. Without the
// guard the same samples read as a 5.6 N·m contact. A contact while the velocity changes smoothly is
// untouched by it; one that arrives with a jump is hidden for that period, then shows as the band decays.
TEST(MomentumObserver, AnUnseenBrakePulseIsSamplingErrorWhenTheVelocityJumps) {
  const double K = 100.0, dt = 0.008, alpha = K * dt / (1.0 + K * dt);
  for (double pulse_accel : {8.0, 0.0}) {
    MomentumObserver dut(MomentumObserverConfig{K, pulse_accel});
    dut.reset(v6(0, 0.1, 0, 0, 0, 0));
    double worst_excess = 0.0, worst_r = 0.0;
    for (int k = 1; k <= 12; ++k) {
      const double qd = k >= 6 ? 0.0 : 0.1;
      const Vector6 change = v6(0, k == 6 ? -0.1 : 0.0, 0, 0, 0, 0);
      const Vector6& r = dut.update(v6(0, qd, 0, 0, 0, 0), Vector6::Zero(), Vector6::Zero(), Vector6::Zero(),
                                    Vector6::Zero(), dt, change);
      worst_excess = std::max(worst_excess, std::abs(r[1]) - dut.sampling_uncertainty()[1]);
      worst_r = std::max(worst_r, std::abs(r[1]));
    }
    if (pulse_accel > 0.0) {
      EXPECT_LE(worst_excess, 1e-9);
    } else {
      EXPECT_NEAR(worst_r, alpha * 0.1 / dt, 1e-9);  // the unseen impulse, as a one-period contact
      EXPECT_GT(worst_excess, 5.0);
    }
  }
  // A 5 N·m contact on joint 2 while it accelerates smoothly at 6 rad/s² (the motor's 1 N·m sampled):
  // the band stays zero and r reaches the contact.
  {
    MomentumObserver dut(MomentumObserverConfig{K, 8.0});
    dut.reset(Vector6::Zero());
    double qd = 0.0;
    for (int k = 1; k <= 60; ++k) {
      qd += (1.0 + 5.0) * dt;  // the motor's 1 N·m and the contact's 5 N·m accelerate it
      const Vector6& r = dut.update(v6(0, qd, 0, 0, 0, 0), v6(0, 1, 0, 0, 0, 0), Vector6::Zero(), Vector6::Zero(),
                                    Vector6::Zero(), dt, v6(0, 6.0 * dt, 0, 0, 0, 0));
      EXPECT_EQ(dut.sampling_uncertainty()[1], 0.0);
      if (k == 60) {
        EXPECT_NEAR(r[1], 5.0, 1e-6);
      }
    }
  }
  // A 20 N·m impact that stops the joint within one period and keeps pressing: hidden in that period,
  // then more than half of it shows above the band within 5 periods.
  {
    MomentumObserver dut(MomentumObserverConfig{K, 8.0});
    dut.reset(v6(0, 0.1, 0, 0, 0, 0));
    double p = 0.1, shown = 0.0;
    for (int k = 1; k <= 10; ++k) {
      Vector6 change = Vector6::Zero();
      if (k == 3) {
        p = 0.0;  // stopped within the period
        change[1] = -0.1;
      }
      // Held still by the motor against the contact: the motor's sampled torque balances it, τ = −20,
      // and the external 20 N·m keeps p at zero.
      const Vector6 tau = k >= 3 ? v6(0, -20, 0, 0, 0, 0) : Vector6::Zero();
      const Vector6& r =
          dut.update(v6(0, p, 0, 0, 0, 0), tau, Vector6::Zero(), Vector6::Zero(), Vector6::Zero(), dt, change);
      const double above = std::abs(r[1]) - dut.sampling_uncertainty()[1];
      if (k == 3) {
        EXPECT_LE(above, 1e-9);
      }
      if (k >= 8) shown = std::max(shown, above);
    }
    EXPECT_GT(shown, 10.0);
  }
}

TEST(MomentumObserver, SamplingUncertaintyAlsoBoundsTheSensedTorqueItsLagSees) {
  // The robot holds still (τ = g, so the model explains nothing) while the hand's load on joint 2 pulses
  // by 40 N·m for w around sample 5: the momentum gains the whole impulse, the wrist sensor's samples
  // show the pulse at sample 5 only. τ_k = r − lag(τ_S) is then pure sampling error, which the band
  // must cover; the model term contributes nothing to it here. (A pulse that no sample sees is beyond
  // any bound built from samples, for τ_S as for τ.)
  const double K = 50.0, dt = 0.008;
  const Vector6 g = v6(0, 40, 15, 2, 0.5, 0);
  for (double w : {0.002, 0.006, 0.012}) {
    MomentumObserver dut(MomentumObserverConfig{K});
    dut.reset(Vector6::Zero());
    double p = 0.0, worst = 0.0;
    for (int k = 1; k <= 14; ++k) {
      const double lo = std::max((k - 1) * dt, 5 * dt - w / 2), hi = std::min(k * dt, 5 * dt + w / 2);
      if (hi > lo) p += 40.0 * (hi - lo);
      const Vector6 tau_S = k == 5 ? v6(0, 40, 0, 0, 0, 0) : Vector6::Zero();
      const Vector6 r = dut.update(v6(0, p, 0, 0, 0, 0), g, Vector6::Zero(), g, Vector6::Zero(), dt);
      const Vector6 tau_k = r - dut.lag(tau_S, dt);
      EXPECT_LE(std::abs(tau_k[1]), dut.sampling_uncertainty()[1] + 1e-9) << "w = " << w << ", k = " << k;
      worst = std::max(worst, std::abs(tau_k[1]));
    }
    EXPECT_GT(worst, 1.0) << "w = " << w << ": the case must produce an error for the bound to cover";
  }
}

TEST(MomentumObserver, StableAtALargeGainTimesPeriod) {
  MomentumObserver dut(MomentumObserverConfig{500.0});  // K dt = 4 at 8 ms: explicit Euler would diverge
  dut.reset(Vector6::Zero());
  const Vector6 tau_ext = v6(1, 2, 3, 4, 5, 6);
  for (int k = 0; k < 100; ++k)
    dut.update(Vector6::Zero(), -tau_ext, Vector6::Zero(), Vector6::Zero(), Vector6::Zero(), 0.008);
  EXPECT_LT((dut.residual() - tau_ext).norm(), 1e-9);
}

class MomentumObserverUr5 : public ::testing::Test {
 protected:
  RobotModel model{ur5_spec()};
};

TEST_F(MomentumObserverUr5, CoriolisTransposeTermMatchesHalfTheGradientOfTheKineticEnergyForm) {
  // Second method: (C^T q̇)_i = ½ q̇^T (∂M/∂q_i) q̇, with ∂M/∂q_i by central differences.
  const Vector6 q = ur5_working_posture();
  const Vector6 qd = v6(0.8, -0.6, 1.1, 0.9, -1.3, 0.7);
  const auto d = observer_dynamics(model, q, qd);
  const double h = 1e-6;
  for (int i = 0; i < 6; ++i) {
    Vector6 dq = Vector6::Zero();
    dq[i] = h;
    const Matrix6 dM = (model.mass(q + dq) - model.mass(q - dq)) / (2 * h);
    const double expected = 0.5 * qd.dot(dM * qd);
    EXPECT_NEAR(d.Ct_qd[i], expected, 1e-5 + 1e-4 * std::abs(expected)) << "joint " << i + 1;
  }
  EXPECT_LT((d.p - model.mass(q) * qd).norm(), 1e-12);
}

TEST_F(MomentumObserverUr5, ZeroResidualInFreeMotionWhereTheStaticEstimatorSeesSpuriousTorque) {
  // q(t) = q0 + A sin(ω t): accelerations up to A ω², no contact. Motor torques from the model's own
  // inverse dynamics: τ = M q̈ + C q̇ + g + F.
  const StaticEstimatorConfig fric;
  const Vector6 q0 = ur5_working_posture();
  const Vector6 A = v6(0.4, 0.3, 0.4, 0.5, 0.5, 0.6);
  const double w = 2.0 * kPi * 0.8, dt = 0.002;
  auto q_at = [&](double t) { return Vector6(q0 + A * std::sin(w * t)); };
  auto qd_at = [&](double t) { return Vector6(A * w * std::cos(w * t)); };
  auto qdd_at = [&](double t) { return Vector6(-A * w * w * std::sin(w * t)); };

  MomentumObserver dut(MomentumObserverConfig{50.0});
  dut.reset(model.mass(q_at(0)) * qd_at(0));
  double worst_static = 0.0, worst_observer = 0.0;
  for (int k = 1; k <= 1000; ++k) {  // 2 s, 1.6 periods
    const double t = k * dt;
    const Vector6 q = q_at(t), qd = qd_at(t), qdd = qdd_at(t);
    const Vector6 g = model.gravity(q);
    const Vector6 F = friction_torque(qd, fric.friction_L, fric.friction_slope);
    const Vector6 tau = model.mass(q) * qdd + model.coriolis(q, qd) + g + F;
    const auto d = observer_dynamics(model, q, qd);
    const Vector6& r = dut.update(d.p, tau, d.Ct_qd, g, F, dt);
    // Eq. 10 (no hand contact: τ_e = 0) on the same data.
    const Vector6 tau_k_static = g + F - tau;
    worst_static = std::max(worst_static, tau_k_static.cwiseAbs().maxCoeff());
    worst_observer = std::max(worst_observer, r.cwiseAbs().maxCoeff());
  }
  EXPECT_GT(worst_static, 5.0);    // N·m of "contact" that is only inertia
  EXPECT_LT(worst_observer, 0.1);  // the observer accounts for M q̈ + C q̇
  EXPECT_LT(worst_observer, 0.02 * worst_static);
}

TEST_F(MomentumObserverUr5, DetectsAContactDuringMotion) {
  const StaticEstimatorConfig fric;
  const Vector6 q0 = ur5_working_posture();
  const Vector6 A = v6(0.3, 0.2, 0.3, 0.3, 0.3, 0.3);
  const double w = 2.0 * kPi * 0.5, dt = 0.004;
  const Vector6 tau_ext = v6(0, 6, -4, 1, 0, 0);
  MomentumObserver dut(MomentumObserverConfig{50.0});
  dut.reset(model.mass(q0) * (A * w));
  for (int k = 1; k <= 250; ++k) {  // 1 s; contact torque throughout
    const double t = k * dt;
    const Vector6 q = q0 + A * std::sin(w * t), qd = A * w * std::cos(w * t), qdd = -A * w * w * std::sin(w * t);
    const Vector6 g = model.gravity(q);
    const Vector6 F = friction_torque(qd, fric.friction_L, fric.friction_slope);
    const Vector6 tau = model.mass(q) * qdd + model.coriolis(q, qd) + g + F - tau_ext;
    const auto d = observer_dynamics(model, q, qd);
    dut.update(d.p, tau, d.Ct_qd, g, F, dt);
  }
  EXPECT_LT((dut.residual() - tau_ext).norm(), 0.05);
}
