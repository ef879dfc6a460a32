#pragma once
/// @file
/// The interface every QP solver plugin implements.

#include <memory>
#include <string>

#include "mrqp/qp/qp_problem.hpp"

namespace mrqp {

/// A QP solver. Implementations are created by name from the plugin registry
/// (`"dense-active-set"`, `"sparse"`) and keep their workspace between calls, so that a
/// control loop solving problems of a fixed size allocates nothing after the first solve.
class QpSolver {
 public:
  virtual ~QpSolver() = default;

  /// Solves `qp` into `solution`, which is resized as needed (only when sizes change).
  /// Never throws on numerical trouble: the status says what happened. May warm start from
  /// the previous call when the sizes are unchanged and warm starting is enabled.
  virtual void solve(const QpProblem& qp, QpSolution& solution) = 0;

  /// Forgets the warm-start state (active set, factorization), e.g. after a contact change.
  virtual void reset() = 0;

  /// The registered type name of this solver.
  virtual std::string typeName() const = 0;
};

}  // namespace mrqp
