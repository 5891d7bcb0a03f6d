#include "stages/observer2_estimator.hpp"

#include <algorithm>
#include <cmath>

#include "stages/momentum_observer.hpp"

namespace haptel::stages {

Observer2Estimator::Observer2Estimator(const model::RobotModel& model, const MomentumObserver2Config& observer,
                                       const StaticEstimatorConfig& joints)
    : arm_model_(model.with_hand_mass(0.0)), observer_(observer), joints_(joints) {}

void Observer2Estimator::reset(const Vector6& q, const Vector6& qd) {
  if (q.allFinite() && qd.allFinite()) observer_.reset(arm_model_.mass(q) * qd);
  qd_prev_ = qd;
}

Vector6 Observer2Estimator::update(const EstimatorInput& in, const Vector6& w_load_B, double dt,
                                   ContactEstimate& estimate) {
  const ObserverDynamics dyn = observer_dynamics(arm_model_, in.q, in.qd);
  const Vector6 F = friction_torque(in.qd, joints_);
  // The hand's load acts on the arm at S: J_Sᵀ w_load is its share of the joint torques (the sign the
  // first-order observer subtracts from its residual).
  const Vector6 b = dyn.Ct_qd - arm_model_.gravity(in.q) - F + in.J_B_S.transpose() * w_load_B;
  const Vector6 qd_change = qd_prev_.allFinite() ? Vector6(in.qd - qd_prev_) : Vector6::Zero();
  const Vector6 tau_hat = observer_.update(dyn.p, estimate.tau, b, dt, qd_change);
  qd_prev_ = in.qd;
  const Vector6& band = observer_.sampling_uncertainty();
  for (int i = 0; i < kJoints; ++i)
    estimate.tau_k[i] = std::copysign(std::max(0.0, std::abs(tau_hat[i]) - band[i]), tau_hat[i]);
  return tau_hat;
}

}  // namespace haptel::stages
