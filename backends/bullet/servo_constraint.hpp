// The arm's joint servo as ONE Bullet multibody constraint with a row per joint: each row drives its
// joint's velocity to a target with a bounded impulse (torque limit × dt), solved implicitly together
// with the contacts.
//
// Why not six btMultiBodyJointMotor: a motor row's setup runs Bullet's O(links) unit-impulse response
// (calcAccelerationDeltasMultiDof) every step, twice per motor (the motor is written as a constraint
// between the body and itself), and that dominated the step. The response of a joint-space unit
// impulse is a column of the inverse joint-space inertia, which changes only with the configuration;
// here it is computed once every `refresh_steps` steps (one control period) and reused in between.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>

#include <vector>

namespace haptel::bullet {

class JointServoConstraint : public btMultiBodyConstraint {
 public:
  // `links`: the Bullet link index of each servoed 1-DoF joint.
  JointServoConstraint(btMultiBody* body, const std::vector<int>& links, int refresh_steps);

  void set_target(int row, double velocity, double max_impulse) {
    target_[static_cast<std::size_t>(row)] = velocity;
    max_impulse_[static_cast<std::size_t>(row)] = max_impulse;
  }
  // Forces a fresh inverse-inertia column at the next step (after a reset of the configuration).
  void invalidate() { steps_since_refresh_ = -1; }

  void finalizeMultiDof() override;
  int getIslandIdA() const override;
  int getIslandIdB() const override;
  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override;
  void debugDraw(class btIDebugDraw*) override {}

 private:
  std::vector<int> links_;
  std::vector<int> dof_;  // index of each joint in the body's velocity vector (6 + dof offset)
  std::vector<double> target_, max_impulse_;
  std::vector<btScalar> response_;  // rows × (6 + dofs): cached unit-impulse velocity responses
  int refresh_steps_ = 1;
  int steps_since_refresh_ = -1;
};

}  // namespace haptel::bullet
