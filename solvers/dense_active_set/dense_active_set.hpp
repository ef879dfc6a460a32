#pragma once
/// @file
/// Dense dual active-set QP solver (Goldfarb–Idnani family), registered as "dense-active-set".

#include <memory>
#include <string>

#include "mrqp/qp/qp_solver.hpp"

namespace mrqp {

/// Dual active-set solver for dense, strictly convex QPs (H positive definite).
///
/// Works on the Cholesky factor of H and the factorization `J = L⁻ᵀQ`, `R` of the active
/// constraints, updated by Givens rotations as constraints enter and leave. Starts from the
/// unconstrained (or equality-constrained) minimum, which is dual feasible, and adds violated
/// constraints one at a time, so every iterate is optimal for a subset of the constraints.
/// Variable bounds are handled as unit rows without storing them densely. With warm starting,
/// the previous active set is tried first by one KKT solve (Cholesky of H plus Schur
/// complement); if that is not optimal, the dual method continues from it.
///
/// After the first call at given sizes (n, me, mi), solve() does not allocate.
class DenseActiveSetSolver final : public QpSolver {
 public:
  /// Tuning knobs; the plugin reads them from YAML.
  struct Options {
    /// Cap on active-set changes per solve; 0 means 10·(n + me + mi).
    int maxIterations = 0;
    /// Try the previous call's active set first when the sizes are unchanged.
    bool warmStart = true;
    /// Largest accepted constraint violation, relative to 1 + |row value| (the scaling of
    /// kktResiduals), so the primal residual it reports stays below this.
    double feasibilityTolerance = 1e-9;
  };

  /// What the last solve did, for tests and benchmarks.
  struct Stats {
    bool warmAttempted = false;  ///< A previous active set was available and tried.
    bool warmAccepted = false;   ///< That active set was optimal as it was.
    int activeSetSize = 0;       ///< Constraints in the final active set (bounds included).
  };

  /// A solver with default options.
  DenseActiveSetSolver();
  /// A solver with `options`; throws mrqp::Error when they are out of range.
  explicit DenseActiveSetSolver(const Options& options);
  ~DenseActiveSetSolver() override;
  DenseActiveSetSolver(const DenseActiveSetSolver&) = delete;
  DenseActiveSetSolver& operator=(const DenseActiveSetSolver&) = delete;

  void solve(const QpProblem& qp, QpSolution& solution) override;
  void reset() override;
  std::string typeName() const override;

  /// The options this solver was built with.
  const Options& options() const;
  /// Statistics of the last solve() call.
  const Stats& lastStats() const;

 private:
  struct Workspace;
  std::unique_ptr<Workspace> ws_;
};

}  // namespace mrqp
