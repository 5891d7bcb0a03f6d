#include "servo_constraint.hpp"

#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <algorithm>

namespace haptel::bullet {

JointServoConstraint::JointServoConstraint(btMultiBody* body, const std::vector<int>& links, int refresh_steps)
    : btMultiBodyConstraint(body, nullptr, links.empty() ? -1 : links.front(), -1, static_cast<int>(links.size()),
                            false, MULTIBODY_CONSTRAINT_1DOF_JOINT_MOTOR),
      links_(links),
      target_(links.size(), 0.0),
      max_impulse_(links.size(), 0.0),
      refresh_steps_(std::max(1, refresh_steps)) {
  finalizeMultiDof();
}

void JointServoConstraint::finalizeMultiDof() {
  allocateJacobiansMultiDof();
  dof_.clear();
  for (std::size_t r = 0; r < links_.size(); ++r) {
    const int d = 6 + m_bodyA->getLink(links_[r]).m_dofOffset;
    dof_.push_back(d);
    btScalar* jac = jacobianA(static_cast<int>(r));
    std::fill(jac, jac + m_jacSizeA, btScalar(0));
    jac[d] = 1;  // the row acts on its joint alone
  }
  response_.assign(links_.size() * static_cast<std::size_t>(m_jacSizeA), 0.0);
  m_numDofsFinalized = m_jacSizeBoth;
  steps_since_refresh_ = -1;
}

// The island of the whole multibody (any collider of it), as Bullet's own motors report it.
int JointServoConstraint::getIslandIdA() const {
  if (const btMultiBodyLinkCollider* col = m_bodyA->getBaseCollider()) return col->getIslandTag();
  for (int i = 0; i < m_bodyA->getNumLinks(); ++i)
    if (m_bodyA->getLink(i).m_collider) return m_bodyA->getLink(i).m_collider->getIslandTag();
  return -1;
}

int JointServoConstraint::getIslandIdB() const { return getIslandIdA(); }

void JointServoConstraint::createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                                                const btContactSolverInfo& /*info*/) {
  if (m_numDofsFinalized != m_jacSizeBoth) finalizeMultiDof();
  const int n = m_jacSizeA;  // 6 base dofs + the body's joint dofs
  const bool refresh = steps_since_refresh_ < 0 || steps_since_refresh_ + 1 >= refresh_steps_;
  steps_since_refresh_ = refresh ? 0 : steps_since_refresh_ + 1;

  // The body's slot in the solver's accumulated velocity changes (shared with its contacts).
  int vel_index = m_bodyA->getCompanionId();
  if (vel_index < 0) {
    vel_index = data.m_deltaVelocities.size();
    m_bodyA->setCompanionId(vel_index);
    data.m_deltaVelocities.resize(data.m_deltaVelocities.size() + n);
  }
  const btScalar* v = m_bodyA->getVelocityVector();

  for (int r = 0; r < getNumRows(); ++r) {
    const auto ri = static_cast<std::size_t>(r);
    btMultiBodySolverConstraint& c = rows.expandNonInitializing();
    c.m_orgConstraint = this;
    c.m_orgDofIndex = r;
    c.m_multiBodyA = m_bodyA;
    c.m_linkA = links_[ri];
    c.m_multiBodyB = nullptr;
    c.m_linkB = -1;
    c.m_solverBodyIdA = -1;
    c.m_solverBodyIdB = -1;
    c.m_deltaVelAindex = vel_index;
    c.m_deltaVelBindex = -1;
    c.m_jacBindex = -1;
    c.m_jacAindex = data.m_jacobians.size();
    data.m_jacobians.resize(data.m_jacobians.size() + n);
    data.m_deltaVelocitiesUnitImpulse.resize(data.m_deltaVelocitiesUnitImpulse.size() + n);
    btScalar* jac = &data.m_jacobians[c.m_jacAindex];
    btScalar* response = &data.m_deltaVelocitiesUnitImpulse[c.m_jacAindex];
    const btScalar* row_jac = jacobianA(r);
    std::copy(row_jac, row_jac + n, jac);
    btScalar* cached = &response_[ri * static_cast<std::size_t>(n)];
    if (refresh) m_bodyA->calcAccelerationDeltasMultiDof(jac, cached, data.scratch_r, data.scratch_v);
    std::copy(cached, cached + n, response);

    const btVector3 zero(0, 0, 0);
    c.m_relpos1CrossNormal = c.m_contactNormal1 = c.m_relpos2CrossNormal = c.m_contactNormal2 = zero;
    c.m_angularComponentA = c.m_angularComponentB = zero;
    const int d = dof_[ri];
    const btScalar inv_inertia = response[d];  // J M⁻¹ Jᵀ for a unit row at joint d
    c.m_jacDiagABInv = inv_inertia > SIMD_EPSILON ? btScalar(1) / inv_inertia : btScalar(0);
    c.m_rhs = (target_[ri] - v[d]) * c.m_jacDiagABInv;
    c.m_rhsPenetration = 0;
    c.m_cfm = 0;
    c.m_friction = 0;
    c.m_lowerLimit = -max_impulse_[ri];
    c.m_upperLimit = max_impulse_[ri];
    c.m_appliedImpulse = 0;
    c.m_appliedPushImpulse = 0;
    c.m_originalContactPoint = nullptr;
    c.m_overrideNumSolverIterations = -1;
    c.m_frictionIndex = -1;
  }
}

}  // namespace haptel::bullet
