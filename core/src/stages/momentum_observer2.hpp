// Second-order momentum observer with the wrist sensor's load inside the model (ours; beyond the
// first-order residual of momentum_observer.hpp, which stays as the baseline).
//
// The arm up to the wrist sensor obeys ṗ = τ + Cᵀq̇ − g − F + J_Sᵀ w_load + τ_k (p = M q̇, the hand's
// whole load at S measured by the sensor, τ_k the arm's own contact torques). This observer estimates
// τ_k directly as the state of a Luenberger/Kalman-type observer on the momentum:
//     p̂' = τ + Cᵀq̇ − g − F + J_Sᵀ w_load + τ̂_k + L1 (p − p̂),    τ̂_k' = L2 (p − p̂),
// so that τ̂_k = L2 / (s² + L1 s + L2) τ_k: a second-order low pass with ω² = L2, 2 ζ ω = L1 (per joint). Against
// the first-order residual (τ̂ = K / (s + K) τ) it rolls the joint-velocity noise in p off with 1/s
// instead of passing it with a flat gain K, so for the same noise it can afford a wider bandwidth; and
// the hand's load enters the model directly instead of being lagged and subtracted afterwards.
//
// Discretisation, per control period of dt:
//  - the motor torques τ by the rectangle rule: the backends report each period's MEAN current (the
//    Bullet backend averages its physics steps), so τ_k dt is the period's exact torque integral. The
//    first-order observer's trapezoid of two means lags the torque by half a period, and its sampling
//    band then takes every genuine step of τ (a contact's onset, as the servo pushes back) for a
//    sampling error: at a contact's onset it cancelled the first period's response.
//  - the terms sampled at the period's end (Cᵀq̇, g, F, J_Sᵀ w_load) by the trapezoidal rule;
//  - the observer's own feedback by backward Euler, solved in closed form:
//        ν = p_k − p̂_{k−1} − (a_k + τ̂_{k−1}) dt,   ε = ν / (1 + L1 dt + L2 dt²),
//        p̂_k = p_k − ε,   τ̂_k = τ̂_{k−1} + L2 dt ε,
//    which is exactly the backward-difference discretisation of ÿ + L1 ẏ + L2 y = L2 u (y = τ̂, u the
//    period's mean τ_k): stable for every gain and period, unit gain at DC.
// Before reset() the estimate is zero.
#pragma once

#include "stages/stage_types.hpp"

namespace haptel::stages {

struct MomentumObserver2Config {
  // ω per joint, rad/s: the motor-current noise (the same in amperes on every joint) is large against the
  // wrist joints' small contact torques, so they need more averaging than the base joints.
  Vector6 bandwidth = Vector6::Constant(120.0);
  // ζ: >= 1 no overshoot, and sampling_uncertainty() is a strict bound (the response to a momentum
  // error never changes sign); below 1 a faster rise, the band short by the undershoot
  // e^(−πζ/√(1−ζ²)) of that response (4.6 % at 0.7).
  double damping = 1.0;
  // rad/s², as MomentumObserverConfig::pulse_accel: a joint whose measured velocity changes faster than
  // this within a period may have been braked by a load pulse between two of the point samples (the
  // hand's inertia in a sudden stop), so that period's unexplained momentum counts as sampling error.
  // 0: off.
  double pulse_accel = 8.0;
};

class MomentumObserver2 {
 public:
  explicit MomentumObserver2(const MomentumObserver2Config& config) : config_(config) {}

  // Starts the observer at the momentum p0 with τ̂_k = 0.
  void reset(const Vector6& p0);
  // One sample, dt s after the previous one. p = M q̇ of the arm (without the hand), tau_mean the motor
  // torques averaged over the period just ended, b the end-of-period terms Cᵀq̇ − g − F + J_Sᵀ w_load
  // (N·m), qd_change the measured q̇ minus the previous sample's. Returns τ̂_k, N·m.
  const Vector6& update(const Vector6& p, const Vector6& tau_mean, const Vector6& b, double dt,
                        const Vector6& qd_change = Vector6::Zero());
  const Vector6& estimate() const { return tau_hat_; }
  // Bound of τ̂_k's error from sampling, per joint, N·m: the trapezoid of the point-sampled terms can
  // be off by up to |Δb| dt in a period where b steps (or pulses between two samples), plus, on a joint
  // whose velocity jumped, the whole period's unexplained momentum; each such momentum error passes
  // through the observer's own dynamics (its response to an offset of the measured p). Zero without such
  // events; the pipeline treats |τ̂_k| below it as unknown, not as contact.
  const Vector6& sampling_uncertainty() const { return band_tau_; }

 private:
  MomentumObserver2Config config_;
  Vector6 p_hat_ = Vector6::Zero();
  Vector6 tau_hat_ = Vector6::Zero();
  Vector6 b_prev_ = Vector6::Zero();
  Vector6 band_x_ = Vector6::Zero();    // momentum error the band's observer copy has not absorbed yet
  Vector6 band_tau_ = Vector6::Zero();  // sampling_uncertainty()
  bool have_prev_ = false;
};

}  // namespace haptel::stages
