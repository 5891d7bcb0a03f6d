// The momentum observer (momentum_observer.hpp) as the pipeline's arm contact estimator.
//
// The observer runs on the arm up to the wrist sensor: what lies beyond the sensor (the hand's weight,
// its inertia, the soft wrist's swing, hand contacts) the sensor measures as one load on the arm. With
// the hand in the observer's model as well, its inertial force would be counted twice (once in M q̈,
// once in w_S) and every acceleration of the hand would show on the arm channel.
//
// τ_ext of the arm is the hand's whole load at S plus τ_k, the former seen through the residual's lag
// too, so τ_k = r − lag(J_Sᵀ w_load). What the residual cannot tell from its own sampling error
// (MomentumObserver::sampling_uncertainty) is not a contact: |τ_k,i| is reduced by that band, to zero.
#pragma once

#include "model/robot_model.hpp"
#include "stages/estimator_static.hpp"
#include "stages/momentum_observer.hpp"
#include "stages/stage_types.hpp"

namespace haptel::stages {

class ObserverEstimator {
 public:
  // `model` is the whole robot with its hand; the observer keeps a copy without the hand's mass.
  // `joints` gives the friction model (Eq. 12 and the viscous term).
  ObserverEstimator(const model::RobotModel& model, const MomentumObserverConfig& observer,
                    const StaticEstimatorConfig& joints);

  // Starts the observer's integral at the state (q, q̇); a non-finite state leaves it as it was.
  void reset(const Vector6& q, const Vector6& qd);
  // One sample: sets estimate.tau_k (estimate.tau must hold Eq. 3's motor torques) and returns the
  // residual r. w_load_B: the hand's whole load at S (the sensor's reading less its bias), in B.
  Vector6 update(const EstimatorInput& in, const Vector6& w_load_B, double dt, ContactEstimate& estimate);

 private:
  model::RobotModel arm_model_;
  MomentumObserver observer_;
  StaticEstimatorConfig joints_;
  Vector6 qd_prev_ = Vector6::Zero();  // the previous sample's measured q̇ (the observer's pulse guard)
};

}  // namespace haptel::stages
