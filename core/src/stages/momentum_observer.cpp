#include "stages/momentum_observer.hpp"

#include <algorithm>
#include <cmath>

namespace haptel::stages {

namespace {
// Largest joint displacement of the finite-difference step along q̇, rad: small enough for a truncation
// error ~1e-6 of Ṁ, large enough that rounding in M (~1e-15 relative) stays ~1e-9.
constexpr double kFdStepRad = 1e-6;
}  // namespace

ObserverDynamics observer_dynamics(const Matrix6& M, const Matrix6& M_ahead, double h, const Vector6& qd,
                                   const Vector6& C_qd) {
  ObserverDynamics d;
  d.p = M * qd;
  const Vector6 Mdot_qd = h > 0.0 ? Vector6(((M_ahead - M) / h) * qd) : Vector6::Zero();
  d.Ct_qd = Mdot_qd - C_qd;
  return d;
}

ObserverDynamics observer_dynamics(const model::RobotModel& model, const Vector6& q, const Vector6& qd) {
  const Matrix6 M = model.mass(q);
  const Vector6 C_qd = model.coriolis(q, qd);
  const double speed = qd.cwiseAbs().maxCoeff();
  if (!(speed > 1e-12)) return observer_dynamics(M, M, 0.0, qd, C_qd);  // Ṁ q̇ and C q̇ are O(q̇²) ≈ 0
  // Ṁ = dM(q + s q̇)/ds at s = 0: one step of h seconds along the current motion.
  const double h = kFdStepRad / speed;
  const Matrix6 M_ahead = model.mass(q + h * qd);
  return observer_dynamics(M, M_ahead, h, qd, C_qd);
}

void MomentumObserver::reset(const Vector6& p0) {
  p0_ = p0;
  integral_.setZero();
  r_.setZero();
  band_.setZero();
  a_prev_.setZero();
  p_prev_ = p0;
  lagged_.setZero();
  lag_prev_.setZero();
  have_prev_ = false;
  have_lag_prev_ = false;
}

const Vector6& MomentumObserver::lag(const Vector6& x, double dt) {
  // update() gives, per sample, r_k = r_{k−1} + α (u_k − r_{k−1}) with α = K dt / (1 + K dt) (backward
  // Euler on the feedback) and u_k = ½ (τ_ext,k + τ_ext,k−1) (the trapezoidal model integral): the same
  // filter on x.
  const double k = config_.gain;
  const double alpha = k * dt / (1.0 + k * dt);
  const Vector6 u = have_lag_prev_ ? Vector6(0.5 * (x + lag_prev_)) : x;
  lagged_ += alpha * (u - lagged_);
  // x is sampled like τ: what it does between two samples (the hand's inertial pulse in a sudden stop)
  // reaches r through the momentum but not through these samples, with the same bound α |Δx|.
  if (have_lag_prev_) band_ += alpha * (x - lag_prev_).cwiseAbs();
  lag_prev_ = x;
  have_lag_prev_ = true;
  return lagged_;
}

const Vector6& MomentumObserver::update(const Vector6& p, const Vector6& tau, const Vector6& Ct_qd, const Vector6& g,
                                        const Vector6& F, double dt, const Vector6& qd_change) {
  const double k = config_.gain;
  const Vector6 a = tau + Ct_qd - g - F;
  // The model part by the trapezoidal rule (its O(dt²) error would otherwise show up in r as
  // −(dt/2)·p̈ during fast motion); the residual's own feedback by backward Euler.
  const Vector6 a_step = have_prev_ ? Vector6(0.5 * (a + a_prev_)) : a;
  // r = K (p − p0 − (I + a_step dt + r dt))  =>  r (1 + K dt) = K (p − p0 − I − a_step dt).
  // The period's momentum change beyond what the model and the previous residual explain: the new
  // information r takes in, α of it per unit time.
  const Vector6 unexplained = p - p_prev_ - (a_step + r_) * dt;
  r_ = (k / (1.0 + k * dt)) * (p - p0_ - integral_ - a_step * dt);
  integral_ += (a_step + r_) * dt;
  const double alpha = k * dt / (1.0 + k * dt);
  band_ = (1.0 - alpha) * band_ + (have_prev_ ? Vector6(alpha * (a - a_prev_).cwiseAbs()) : Vector6::Zero());
  if (config_.pulse_accel > 0.0 && dt > 0.0)
    for (int i = 0; i < kJoints; ++i)
      if (std::abs(qd_change[i]) > config_.pulse_accel * dt) band_[i] += alpha * std::abs(unexplained[i]) / dt;
  p_prev_ = p;
  a_prev_ = a;
  have_prev_ = true;
  return r_;
}

}  // namespace haptel::stages
