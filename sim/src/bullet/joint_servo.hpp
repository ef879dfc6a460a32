#pragma once
// Private to the Bullet backend: an implicit joint spring-damper solved as a compliant
// velocity constraint inside Bullet's multibody solver.

#include "bullet_includes.hpp"

namespace mrqp::bullet {

/// An implicit PD servo on one 1-DoF joint of a btMultiBody:
///   tau = kp (qRef - q_next) + kd (vRef - v_next),  clamped to [tauMin, tauMax],
/// with q_next = q + dt v_next the positions Bullet integrates after solving. Written as a
/// soft velocity constraint (CFM = 1 / ((kp dt + kd) dt)), it is unconditionally stable:
/// stiff gains on light links at 1 ms would make an explicit PD blow up. The same row with
/// kp = spring stiffness and no clamp is an implicit passive spring-damper.
/// Bullet's btMultiBodyJointMotor cannot express this: it has no compliance, so its "gains"
/// are dimensionless fractions of a dead-beat correction instead of N·m/rad.
class JointServo : public btMultiBodyConstraint {
 public:
  /// Servo on the joint of Bullet link `link` (>= 0) of `body`.
  JointServo(btMultiBody* body, int link);

  /// Stiffness (N·m/rad or N/m) and damping (N·m·s/rad or N·s/m); both 0 disables the row.
  void setGains(double kp, double kd) {
    kp_ = kp;
    kd_ = kd;
  }
  /// Setpoint: joint position and velocity.
  void setTarget(double q, double v) {
    qRef_ = q;
    vRef_ = v;
  }
  /// Bounds of the servo's effort during a step (N·m or N).
  void setEffortBounds(double lower, double upper) {
    tauMin_ = lower;
    tauMax_ = upper;
  }
  /// Generalized force the servo applied during the last step (impulse / dt).
  double lastEffort(double dt) const { return lastImpulse_ / dt; }

  // Bullet's constraint interface.
  void finalizeMultiDof() override;
  int getIslandIdA() const override;
  int getIslandIdB() const override { return -1; }
  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override;
  void debugDraw(btIDebugDraw*) override {}

  /// Reads the impulse the solver wrote back (call after each step).
  void collectImpulse() { lastImpulse_ = m_data.size() > 0 ? m_data[0] : 0.0; }

 private:
  double kp_ = 0, kd_ = 0, qRef_ = 0, vRef_ = 0;
  double tauMin_ = -1e30, tauMax_ = 1e30;
  double lastImpulse_ = 0;
  int dof_ = 0;  // index of the joint's DoF in Bullet's velocity vector
};

}  // namespace mrqp::bullet
