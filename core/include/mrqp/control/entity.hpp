#pragma once
/// @file
/// An entity of the multi-robot world: a robot, a free object, an articulated object or the
/// fixed environment, with its model, state and workspace.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "mrqp/model/data.hpp"
#include "mrqp/model/model.hpp"

namespace mrqp {

/// What an entity is, which fixes its actuation.
enum class EntityKind {
  Robot,        ///< Actuated joints; floating or fixed base (the base is never actuated).
  Object,       ///< A free-floating object (box, bag): no actuation at all.
  Articulated,  ///< An articulated object (door): passive joints with springs and dampers.
  Environment,  ///< Fixed and rigid (ground, table): no variables.
};
/// "robot", "object", "articulated", "environment".
const char* toString(EntityKind kind);

/// A passive joint spring and damper: tau = −stiffness (q − rest) − damping qdot.
struct JointSpring {
  int dof = 0;  ///< Velocity index in the entity's model.
  double stiffness = 0;
  double damping = 0;
  double rest = 0;
};

/// One entity: model (shared, immutable), state (q, v), workspace, and the last solution.
class Entity {
 public:
  Entity(std::string name, std::shared_ptr<const Model> model, EntityKind kind);

  const std::string& name() const { return name_; }
  EntityKind kind() const { return kind_; }
  const Model& model() const { return *model_; }
  const std::shared_ptr<const Model>& modelPointer() const { return model_; }
  /// Replaces the model by one of the same structure (same nq, nv and bodies) that differs
  /// in its parameters, e.g. an object's estimated inertia. No allocation; the state, the
  /// workspace and the last solution stay. Throws Error when the structure differs.
  void setModel(std::shared_ptr<const Model> model);
  int nq() const { return model_->nq(); }
  int nv() const { return model_->nv(); }
  /// Mass of the entity's moving bodies (what gravity pulls on through contacts).
  double mass() const { return model_->totalMass(); }

  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& v() const { return v_; }
  /// Sets the state; throws Error on a size mismatch or NaN.
  void setState(const Eigen::VectorXd& q, const Eigen::VectorXd& v);
  /// Sets the state without checks or allocation (the control loop).
  void assignState(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    q_ = q;
    v_ = v;
  }

  Data& data() { return data_; }
  const Data& data() const { return data_; }

  /// Velocity indices driven by motors (empty for objects and the environment).
  const std::vector<int>& actuatedDofs() const { return actuated_; }
  bool isActuated(int dof) const { return actuatedMask_[static_cast<std::size_t>(dof)]; }
  /// Passive springs on joints (articulated objects).
  const std::vector<JointSpring>& springs() const { return springs_; }
  void setSprings(std::vector<JointSpring> springs);
  /// Generalized passive torques from springs and model damping at the current state.
  void passiveTorques(Eigen::VectorXd& tau) const;

  /// v += qdd dt, then q ⊕= v dt (semi-implicit Euler with the last accelerations). No
  /// allocation.
  void integrateAccelerations(double dt);

  /// Whether the entity's dynamics is part of the QP (false in single-robot mode for objects).
  bool inQp() const { return inQp_; }
  void setInQp(bool in) { inQp_ = in; }

  /// Accelerations and joint torques of the last solved tick.
  const Eigen::VectorXd& qdd() const { return qdd_; }
  const Eigen::VectorXd& tau() const { return tau_; }
  Eigen::VectorXd& mutableQdd() { return qdd_; }
  Eigen::VectorXd& mutableTau() { return tau_; }

 private:
  std::string name_;
  std::shared_ptr<const Model> model_;
  EntityKind kind_;
  Eigen::VectorXd q_, v_, qdd_, tau_, step_;
  Data data_;
  std::vector<int> actuated_;
  std::vector<bool> actuatedMask_;
  std::vector<JointSpring> springs_;
  bool inQp_ = true;
};

}  // namespace mrqp
