#pragma once
/// @file
/// The `sparse` QP solver: OSQP-style ADMM on a supernodal sparse LDLᵀ, with polishing.

#include <memory>
#include <string>

#include "mrqp/config/config.hpp"
#include "mrqp/config/schema.hpp"
#include "mrqp/qp/qp_solver.hpp"

namespace mrqp {

/// ADMM solver for large block-sparse QPs (several robots and objects).
///
/// The constraints are stacked as `l' ≤ [A; C; I_b] x ≤ u'` (I_b: unit rows of the bounded
/// variables only, equalities as l' = u'), the data are Ruiz-equilibrated, and each ADMM step
/// solves the quasi-definite system `[H + σI, Kᵀ; K, −diag(1/ρ)]` with one supernodal sparse
/// LDLᵀ factorization (AMD ordering, dense kernels per supernode; the symbolic analysis is
/// redone only when the sparsity pattern of the dense input grows). Once the iterates are close,
/// the active set is guessed from the multipliers and the equality-constrained KKT system of that
/// set is solved exactly (polishing, with primal-dual active-set corrections by Schur-complement
/// updates), so accepted solutions are accurate to round-off, not to ε. Where ADMM identifies the
/// active set too slowly, an interior-point solve on the same KKT pattern supplies it.
/// docs/solvers.md ("sparse") describes the method, its options and measurements.
class SparseQpSolver final : public QpSolver {
 public:
  /// Tuning of the solver; the YAML keys are the snake_case names.
  struct Options {
    int maxIterations = 4000;  ///< ADMM iteration limit.
    double epsAbs = 1e-5;      ///< Absolute tolerance on the primal and dual residuals.
    double epsRel = 1e-5;      ///< Relative tolerance on the primal and dual residuals.
    double rho = 0.01;         ///< Cold-start ADMM penalty (equality rows 1e3·ρ).
    double sigma = 1e-6;       ///< Proximal term on x; keeps the KKT matrix quasi-definite.
    double alpha = 1.6;        ///< Over-relaxation, in (0, 2).
    bool polish = true;        ///< Refine to an exact active-set solution.
    bool warmStart = true;     ///< Start from the previous solution when sizes are unchanged.
    bool adaptiveRho = true;   ///< Rebalance ρ from the residual ratio.
    /// On a warm start with the previous active set, first try the previous polishing
    /// factorization as a preconditioner instead of factorizing the new data.
    bool reuseFactorization = true;
    int scalingIterations = 5;          ///< Ruiz equilibration passes (0: no scaling).
    double epsPrimalInfeasible = 1e-4;  ///< Tolerance of the infeasibility certificate.
    double epsDualInfeasible = 1e-4;    ///< Tolerance of the unboundedness certificate.
    /// A solution is reported Optimal only when every KKT residual of the problem as given
    /// (kktResiduals: stationarity, primal rows, multiplier signs, complementarity, duality
    /// gap, each relative to the magnitudes it compares) is at most this; otherwise Inaccurate.
    /// Polished solutions reach round-off; ADMM alone (polish off) reaches about eps_abs.
    double kktTolerance = 1e-7;

    /// Reads the keys of binding(); absent keys keep their defaults. Throws ConfigError on
    /// unknown keys and out-of-range values.
    static Options fromConfig(const ConfigNode& config);
    /// The keys of the `sparse` solver type, with their docs.
    static const Binding<Options>& binding();
  };

  /// What the last solve did, for tests and benchmarks.
  struct Stats {
    bool polished = false;         ///< The returned solution is the polished one.
    int polishAttempts = 0;        ///< Reduced KKT solves tried (including corrections).
    int factorizations = 0;        ///< Numeric LDLᵀ factorizations.
    long solves = 0;               ///< Right-hand sides solved with a factorization.
    int factorizationsReused = 0;  ///< Polishing factorizations of earlier data reused.
    bool newPattern = false;       ///< The solve had to redo the symbolic analysis.
    bool warmStarted = false;      ///< The solve started from the previous solution.
    bool fallback = false;         ///< The interior-point fallback ran.
    int interiorIterations = 0;    ///< Iterations of the interior-point fallback.
    double rho = 0.0;              ///< ρ at the end of the solve.
    /// The returned point's KKT residuals on the problem as given (what Optimal is judged by;
    /// Inaccurate says they exceed Options::kktTolerance).
    KktResiduals kkt;
  };

  /// A solver with default options.
  SparseQpSolver();
  /// A solver with `options`.
  explicit SparseQpSolver(const Options& options);
  ~SparseQpSolver() override;
  SparseQpSolver(const SparseQpSolver&) = delete;
  SparseQpSolver& operator=(const SparseQpSolver&) = delete;

  void solve(const QpProblem& qp, QpSolution& solution) override;
  void reset() override;
  std::string typeName() const override { return "sparse"; }

  /// The options in use.
  const Options& options() const;
  /// Replaces the options (keeps the cached pattern; the warm start is kept too).
  void setOptions(const Options& options);
  /// Statistics of the last solve.
  const Stats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mrqp
