// The momentum observer as the arm's estimator, on the UR5 at rest: the motors hold the whole robot
// (g(q) with the hand), the sensor carries the hand's load, and the observer's model stops at the
// sensor. Physics says the arm's external torque is then exactly J_Sᵀ w_load (the hand hanging on the
// sensor) plus any arm contact, so τ_k = r − lag(J_Sᵀ w_load) must be the arm contact alone: zero for a
// hand load however sudden, and the contact's torque once the residual has settled.
#include <gtest/gtest.h>

#include <algorithm>

#include "stage_test_util.hpp"
#include "stages/estimator_static.hpp"
#include "stages/observer_estimator.hpp"

using namespace stage_test;
using haptel::model::Frame;
using haptel::model::RobotModel;
using haptel::stages::ContactEstimate;
using haptel::stages::EstimatorInput;
using haptel::stages::MomentumObserverConfig;
using haptel::stages::ObserverEstimator;
using haptel::stages::StaticEstimatorConfig;

namespace {

constexpr double kDt = 0.008;

struct AtRest {
  RobotModel model{ur5_spec()};
  Vector6 q = ur5_working_posture();
  EstimatorInput in;

  AtRest() {
    in.q = q;
    in.J_B_S = model.jacobian(Frame::Sensor, q);
  }
  // The load at S, in B, of a force f_B at the hand's CoG (the hand's weight, or a push on the palm).
  Vector6 load_at_cog(const Vector3d& f_B) const {
    const Vector3d r_B = model.pose(Frame::Sensor, q).linear() * model.hand_cog_S();
    Vector6 w;
    w << f_B, r_B.cross(f_B);
    return w;
  }
};

}  // namespace

TEST(ObserverEstimator, AHandLoadNeverReachesTheArmAndAnArmContactDoes) {
  AtRest rest;
  ObserverEstimator dut(rest.model, MomentumObserverConfig{}, StaticEstimatorConfig{});
  dut.reset(rest.q, Vector6::Zero());
  const Vector6 weight = rest.load_at_cog(rest.model.hand_mass_kg() * Vector3d(0, 0, -9.81));
  const Vector6 push = rest.load_at_cog(Vector3d(0, 25, -10));
  const Vector6 arm_contact = v6(0, 6.0, -3.0, 0, 0, 0);  // N·m on the shoulder and elbow
  double worst_hand_leak = 0;
  ContactEstimate est;
  for (int k = 0; k < 400; ++k) {
    const bool pushed = k >= 50;        // a hand contact, at once
    const bool arm_touched = k >= 200;  // then an arm contact as well
    const Vector6 w_load_B = weight + (pushed ? push : Vector6::Zero());
    // Motors hold the arm still against everything on it.
    est.tau = rest.model.gravity(rest.q) - rest.in.J_B_S.transpose() * (w_load_B - weight) -
              (arm_touched ? arm_contact : Vector6::Zero());
    const Vector6 r = dut.update(rest.in, w_load_B, kDt, est);
    if (!arm_touched) worst_hand_leak = std::max(worst_hand_leak, est.tau_k.cwiseAbs().maxCoeff());
    if (k == 199) {
      EXPECT_GT(r.norm(), 1.0) << "the residual carries the hand's load";
    }
  }
  EXPECT_LT(worst_hand_leak, 1e-6);
  EXPECT_LT((est.tau_k - arm_contact).norm(), 1e-6) << est.tau_k.transpose();
}
