#include "joint_servo.hpp"

namespace mrqp::bullet {

// A single-body constraint (no body B): Bullet's own motors pair the body with itself
// (B = the parent link), which doubles the work of every solver iteration on a zero B
// Jacobian. Rows are filled here rather than by fillMultiBodyConstraint, which needs a
// solver body for a missing B.
JointServo::JointServo(btMultiBody* body, int link)
    : btMultiBodyConstraint(body, nullptr, link, -1, 1, false,
                            MULTIBODY_CONSTRAINT_1DOF_JOINT_MOTOR) {
  finalizeMultiDof();
}

void JointServo::finalizeMultiDof() {
  allocateJacobiansMultiDof();
  dof_ = 6 + m_bodyA->getLink(m_linkA).m_dofOffset;  // after the 6 base DoFs
  jacobianA(0)[dof_] = 1;
  m_numDofsFinalized = m_jacSizeBoth;
}

int JointServo::getIslandIdA() const {
  const btMultiBodyLinkCollider* col = m_bodyA->getLink(m_linkA).m_collider;
  return col ? col->getIslandTag() : -1;
}

void JointServo::createConstraintRows(btMultiBodyConstraintArray& rows,
                                      btMultiBodyJacobianData& data,
                                      const btContactSolverInfo& info) {
  if (m_numDofsFinalized != m_jacSizeBoth) finalizeMultiDof();
  const double dt = info.m_timeStep;
  const double damping = kp_ * dt + kd_;
  if (!(damping > 0)) {
    m_data[0] = 0;  // no row this step: report no effort and warm-start nothing
    return;
  }
  const double q = m_bodyA->getJointPos(m_linkA);
  const double vNow = m_bodyA->getJointVel(m_linkA);
  // tau = kp (qRef - q - dt v') + kd (vRef - v') = damping (vTarget - v').
  const double vTarget = (kp_ * (qRef_ - q) + kd_ * vRef_) / damping;

  btMultiBodySolverConstraint& row = rows.expandNonInitializing();
  row.m_multiBodyA = m_bodyA;
  row.m_multiBodyB = nullptr;
  row.m_linkA = m_linkA;
  row.m_linkB = -1;
  row.m_solverBodyIdA = -1;
  row.m_solverBodyIdB = -1;
  row.m_orgConstraint = this;
  row.m_orgDofIndex = 0;
  row.m_frictionIndex = -1;
  row.m_originalContactPoint = nullptr;
  // The solver keeps one velocity-change buffer per multibody (its "companion id") and one
  // Jacobian plus unit-impulse response per row.
  const int ndof = m_bodyA->getNumDofs() + 6;
  row.m_deltaVelAindex = m_bodyA->getCompanionId();
  if (row.m_deltaVelAindex < 0) {
    row.m_deltaVelAindex = data.m_deltaVelocities.size();
    m_bodyA->setCompanionId(row.m_deltaVelAindex);
    data.m_deltaVelocities.resize(data.m_deltaVelocities.size() + ndof);
  }
  row.m_jacAindex = data.m_jacobians.size();
  row.m_jacBindex = -1;
  row.m_deltaVelBindex = -1;
  data.m_jacobians.resize(row.m_jacAindex + ndof);
  data.m_deltaVelocitiesUnitImpulse.resize(row.m_jacAindex + ndof);
  btScalar* jac = &data.m_jacobians[row.m_jacAindex];
  btScalar* response = &data.m_deltaVelocitiesUnitImpulse[row.m_jacAindex];
  for (int i = 0; i < ndof; ++i) jac[i] = jacobianA(0)[i];
  m_bodyA->calcAccelerationDeltasMultiDof(jac, response, data.scratch_r, data.scratch_v);
  const double invMass = response[dof_];  // J M⁻¹ Jᵀ with J the unit row of the joint
  // Bullet's Gauss-Seidel step is  dλ = rhs − cfm'·λ − D·(J Δv). Its fixed point with
  // D = 1/(A + cfm), rhs = D (vTarget − v), cfm' = D cfm is  vTarget − v' = cfm λ,
  // i.e. λ / dt = damping (vTarget − v') for cfm = 1 / (damping dt).
  const double cfm = 1.0 / (damping * dt);
  const double D = 1.0 / (invMass + cfm);
  row.m_jacDiagABInv = D;
  row.m_rhs = (vTarget - vNow) * D;
  row.m_rhsPenetration = 0;
  row.m_cfm = cfm * D;
  row.m_lowerLimit = tauMin_ * dt;
  row.m_upperLimit = tauMax_ * dt;
  row.m_friction = 0;
  row.m_appliedImpulse = 0;
  row.m_appliedPushImpulse = 0;
  const btVector3 zero(0, 0, 0);
  row.m_contactNormal1 = row.m_contactNormal2 = zero;
  row.m_relpos1CrossNormal = row.m_relpos2CrossNormal = zero;
  row.m_angularComponentA = row.m_angularComponentB = zero;
}

}  // namespace mrqp::bullet
