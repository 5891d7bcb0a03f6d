#include "stages/observer_estimator.hpp"

#include <algorithm>
#include <cmath>

namespace haptel::stages {

ObserverEstimator::ObserverEstimator(const model::RobotModel& model, const MomentumObserverConfig& observer,
                                     const StaticEstimatorConfig& joints)
    : arm_model_(model.with_hand_mass(0.0)), observer_(observer), joints_(joints) {}

void ObserverEstimator::reset(const Vector6& q, const Vector6& qd) {
  if (q.allFinite() && qd.allFinite()) observer_.reset(arm_model_.mass(q) * qd);
  qd_prev_ = qd;
}

Vector6 ObserverEstimator::update(const EstimatorInput& in, const Vector6& w_load_B, double dt,
                                  ContactEstimate& estimate) {
  const ObserverDynamics dyn = observer_dynamics(arm_model_, in.q, in.qd);
  const Vector6 F = friction_torque(in.qd, joints_);
  const Vector6 qd_change = qd_prev_.allFinite() ? Vector6(in.qd - qd_prev_) : Vector6::Zero();
  const Vector6 r = observer_.update(dyn.p, estimate.tau, dyn.Ct_qd, arm_model_.gravity(in.q), F, dt, qd_change);
  qd_prev_ = in.qd;
  estimate.tau_k = r - observer_.lag(in.J_B_S.transpose() * w_load_B, dt);
  const Vector6& band = observer_.sampling_uncertainty();
  for (int i = 0; i < kJoints; ++i)
    estimate.tau_k[i] = std::copysign(std::max(0.0, std::abs(estimate.tau_k[i]) - band[i]), estimate.tau_k[i]);
  return r;
}

}  // namespace haptel::stages
