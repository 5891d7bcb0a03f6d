// Generalised momentum observer (De Luca et al.; Haddadin, De Luca, Albu-Schäffer, IEEE T-RO 2017) —
// beyond the paper, which neglects M q̈ + C q̇ (its Eq. 10 and stated future work).
//
// With p = M(q) q̇ and the robot's dynamics M q̈ + C q̇ + g + F = τ + τ_ext, the momentum obeys
// ṗ = τ + Cᵀ q̇ − g − F + τ_ext (because Ṁ = C + Cᵀ). The residual
//     r(t) = K_O ( p(t) − ∫₀ᵗ (τ + Cᵀq̇ − g − F + r) ds − p(0) )
// then follows ṙ = K_O (τ_ext − r): a first-order filter of the external joint torque with time constant
// 1/K_O, using only q, q̇ and τ — no acceleration. The pipeline runs it on the arm up to the wrist
// sensor (the hand's mass left out of M, C and g) and takes the hand's whole load from the sensor:
// τ_ext = J_Sᵀ (w_S − bias) + τ_k (same sign convention as the static estimator, on the robot), so the
// arm's share is τ_k = r − lag(J_Sᵀ (w_S − bias)). The hand's inertia is then counted once, measured;
// with the hand in the model too, every hand acceleration (a sudden stop) would leak onto the arm.
//
// Discretisation: the model terms τ + Cᵀq̇ − g − F by the trapezoidal rule, the residual's own feedback
// by backward Euler (the current r), solved for r in closed form: the discrete pole 1/(1 + K_O dt) is
// stable for any gain and period.
// Cᵀ q̇ is obtained as Ṁ q̇ − C q̇, with Ṁ q̇ a directional finite difference of M(q) along q̇.
// Before reset() the residual is zero.
#pragma once

#include "model/robot_model.hpp"
#include "stages/estimator_static.hpp"
#include "stages/stage_types.hpp"

namespace haptel::stages {

struct MomentumObserverConfig {
  double gain = 50.0;  // K_O, 1/s: time constant 1/K_O = 20 ms
  // rad/s²: a joint whose measured velocity changes faster than this within a period may have been
  // braked by a torque pulse shorter than the period (a sudden stop from 0.1 rad/s at the UR's 40 rad/s²
  // lasts 2.5 ms), which no current sample shows; see update(). 0: off.
  double pulse_accel = 8.0;
};

// The dynamic terms the observer needs at one state.
struct ObserverDynamics {
  Vector6 p = Vector6::Zero();      // M(q) q̇, kg·m²/s
  Vector6 Ct_qd = Vector6::Zero();  // Cᵀ(q, q̇) q̇, N·m
};

// Computes p and Cᵀq̇ from the model: M(q), C(q,q̇)q̇ and one more M at q + h q̇ (allocation-free).
ObserverDynamics observer_dynamics(const model::RobotModel& model, const Vector6& q, const Vector6& qd);
// The same from given M(q), M(q + h q̇), C q̇ and the step h, s (exposed for tests).
ObserverDynamics observer_dynamics(const Matrix6& M, const Matrix6& M_ahead, double h, const Vector6& qd,
                                   const Vector6& C_qd);

class MomentumObserver {
 public:
  explicit MomentumObserver(const MomentumObserverConfig& config) : config_(config) {}

  // Starts the integral: p(0) = p0, r = 0.
  void reset(const Vector6& p0);
  // One sample, dt s after the previous one. Returns r (N·m). qd_change: the measured q̇ minus the
  // previous sample's; on a joint where it exceeds pulse_accel · dt, the period's momentum change that
  // the torque samples do not explain (the unseen pulse, or an impact: one looks like the other within a
  // period) is taken as sampling error, i.e. added to sampling_uncertainty(), not read as contact.
  const Vector6& update(const Vector6& p, const Vector6& tau, const Vector6& Ct_qd, const Vector6& g, const Vector6& F,
                        double dt, const Vector6& qd_change = Vector6::Zero());
  const Vector6& residual() const { return r_; }
  // Bound of r's error from sampling: τ is known only at the samples, so when it changes by Δ within a
  // period (a sudden stop's braking torque) the trapezoidal integral can be off by |Δ| dt / 2 for a step,
  // and by up to |Δ| dt for a pulse shorter than two periods seen at one sample; that puts up to α |Δ|
  // into r (α = K dt / (1 + K dt)), decaying with r's own pole; plus, on a joint whose velocity jumped
  // (see update()), α of that period's unexplained momentum rate. Per joint, N·m; the pipeline treats
  // |τ_k| below it as unknown, not as contact.
  const Vector6& sampling_uncertainty() const { return band_; }
  // x passed through the residual's own first-order lag (the same discrete pole): r answers a step of
  // the external torque over ~1/K_O, while τ_e from the wrist sensor steps at once, so subtracting the
  // raw τ_e from r would turn every hand contact's onset into a transient on the arm (τ_k = r − τ_e).
  // τ_k = r − lag(τ_e) keeps a pure hand contact off the arm channel during the transient too. Call it
  // after update() in each sample: x's own sampling error (α |Δx|) joins sampling_uncertainty(), for r
  // integrates the continuous x while the lag sees its samples.
  const Vector6& lag(const Vector6& x, double dt);

 private:
  MomentumObserverConfig config_;
  Vector6 p0_ = Vector6::Zero();
  Vector6 integral_ = Vector6::Zero();
  Vector6 r_ = Vector6::Zero();
  Vector6 a_prev_ = Vector6::Zero();  // τ + Cᵀq̇ − g − F of the previous sample
  Vector6 p_prev_ = Vector6::Zero();
  Vector6 band_ = Vector6::Zero();    // sampling_uncertainty()
  Vector6 lagged_ = Vector6::Zero();  // lag()'s state
  Vector6 lag_prev_ = Vector6::Zero();
  bool have_lag_prev_ = false;
  bool have_prev_ = false;
};

}  // namespace haptel::stages
