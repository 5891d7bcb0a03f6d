// The second-order momentum observer (momentum_observer2.hpp) as the pipeline's arm contact estimator.
//
// As with the first-order one (observer_estimator.hpp), the observer runs on the arm up to the wrist
// sensor, the hand's whole load taken from the sensor; here that load is an input of the observer's
// model (J_Sᵀ w_load, trapezoidal like the other sampled terms), so its estimate is τ_k itself. What the
// estimate cannot tell from its own sampling error (MomentumObserver2::sampling_uncertainty) is not a
// contact: |τ_k,i| is reduced by that band, to zero.
#pragma once

#include "model/robot_model.hpp"
#include "stages/estimator_static.hpp"
#include "stages/momentum_observer2.hpp"
#include "stages/stage_types.hpp"

namespace haptel::stages {

class Observer2Estimator {
 public:
  // `model` is the whole robot with its hand; the observer keeps a copy without the hand's mass.
  // `joints` gives the friction model (Eq. 12 and the viscous term).
  Observer2Estimator(const model::RobotModel& model, const MomentumObserver2Config& observer,
                     const StaticEstimatorConfig& joints);

  // Starts the observer at the state (q, q̇); a non-finite state leaves it as it was.
  void reset(const Vector6& q, const Vector6& qd);
  // One sample: sets estimate.tau_k (estimate.tau must hold Eq. 3's motor torques, the period's mean)
  // and returns the unbanded estimate. w_load_B: the hand's whole load at S (reading less bias), in B.
  Vector6 update(const EstimatorInput& in, const Vector6& w_load_B, double dt, ContactEstimate& estimate);

 private:
  model::RobotModel arm_model_;
  MomentumObserver2 observer_;
  StaticEstimatorConfig joints_;
  Vector6 qd_prev_ = Vector6::Zero();
};

}  // namespace haptel::stages
