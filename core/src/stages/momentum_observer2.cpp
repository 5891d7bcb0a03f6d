#include "stages/momentum_observer2.hpp"

#include <cmath>

namespace haptel::stages {

void MomentumObserver2::reset(const Vector6& p0) {
  p_hat_ = p0;
  tau_hat_.setZero();
  b_prev_.setZero();
  band_x_.setZero();
  band_tau_.setZero();
  have_prev_ = false;
}

const Vector6& MomentumObserver2::update(const Vector6& p, const Vector6& tau_mean, const Vector6& b, double dt,
                                         const Vector6& qd_change) {
  const Vector6& w = config_.bandwidth;
  const Vector6 l1 = 2.0 * config_.damping * w;
  const Vector6 l2 = w.cwiseProduct(w);
  const Vector6 d = Vector6::Ones() + l1 * dt + l2 * (dt * dt);
  const Vector6 b_step = have_prev_ ? Vector6(0.5 * (b + b_prev_)) : b;
  // The period's momentum change beyond what the model and the current estimate explain.
  const Vector6 innovation = p - p_hat_ - (tau_mean + b_step + tau_hat_) * dt;
  const Vector6 eps = innovation.cwiseQuotient(d);
  p_hat_ = p - eps;
  tau_hat_ += (l2 * dt).cwiseProduct(eps);

  // The band: the same observer's response to the momentum errors sampling may have made this period
  // (an offset of the measured p that the observer absorbs over ~1/ω).
  Vector6 injected = have_prev_ ? Vector6((b - b_prev_).cwiseAbs() * dt) : Vector6::Zero();
  if (config_.pulse_accel > 0.0 && dt > 0.0)
    for (int i = 0; i < kJoints; ++i)
      if (std::abs(qd_change[i]) > config_.pulse_accel * dt) injected[i] += std::abs(innovation[i]);
  const Vector6 band_eps = (band_x_ + injected - band_tau_ * dt).cwiseQuotient(d);
  band_x_ = band_eps;
  band_tau_ = (band_tau_ + (l2 * dt).cwiseProduct(band_eps)).cwiseMax(0.0);

  b_prev_ = b;
  have_prev_ = true;
  return tau_hat_;
}

}  // namespace haptel::stages
