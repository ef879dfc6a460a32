#pragma once
/// @file
/// Rows of an entity's equation of motion, M qdd + N = Σ ±Jᵀ G λ + Sᵀ τ, as QP rows over its
/// accelerations and the forces of its contacts. The dynamics constraint keeps the
/// unactuated rows (τ known: an equality), torque_limits the actuated ones (τ bounded): both
/// lay out and refill their coefficients here, so the two can never disagree on signs.

#include <vector>

#include "mrqp/control/world.hpp"
#include "mrqp/qp/constraint.hpp"
#include "mrqp/qp/variable_layout.hpp"

namespace mrqp {

/// One entity's equation of motion on a chosen list of its DoFs, laid out in a ConstraintRows
/// set: slot 0 holds the entity's accelerations, slots 1.. the forces of every contact it
/// takes part in (in layout order). Row r reads M[k] qdd − Σ ±(JᵀG)[k] λ = τ[k] − N[k] with
/// k = dofs()[r]; the sides (τ known or bounded) are the caller's.
class EquationOfMotionRows {
 public:
  /// Resets `set` to `type` with one row per entry of `dofs` and adds the acceleration block
  /// of `entity` and the force block of each contact of `entity` in `layout`.
  EquationOfMotionRows(const World& world, const VariableLayout& layout, int entity,
                       std::vector<int> dofs, ConstraintRows::Type type, ConstraintRows& set);

  /// The entities whose accelerations are variables of `layout`, in layout order: those
  /// with an equation of motion in the QP.
  static std::vector<int> entitiesOf(const VariableLayout& layout);

  /// The entity whose equation this is.
  int entity() const { return entity_; }
  /// The DoFs (velocity indices) of the rows, in row order.
  const std::vector<int>& dofs() const { return dofs_; }

  /// Refills the coefficients of `set` (laid out by the constructor): the mass matrix's rows
  /// on the accelerations, ∓ (JᵀG)'s rows on each contact's forces. Does not allocate.
  void fillCoefficients(const World& world, ConstraintRows& set) const;

 private:
  struct ContactRef {
    int contact;
    bool isA;  // the entity is the contact's A side (it receives +Gλ)
  };
  int entity_ = -1;
  std::vector<int> dofs_;
  std::vector<ContactRef> contacts_;
};

}  // namespace mrqp
