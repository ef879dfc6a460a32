#pragma once
/// @file
/// The solver-facing quadratic program: plain matrices, no knowledge of robots.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace mrqp {

/// Infinity as used in QP bounds (`l`, `u`, `xl`, `xu`): an absent side of a constraint.
inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// A convex QP `min ½ xᵀHx + gᵀx  s.t.  A x = b,  l ≤ C x ≤ u,  xl ≤ x ≤ xu`.
///
/// Dense storage, as assembled by the formulation; sparse solvers read the pattern from it.
/// `H` must be symmetric positive semi-definite (the dense active-set solver needs it
/// positive definite). Sides of inequalities and bounds may be ±kInf; `l == u` is allowed.
struct QpProblem {
  Eigen::MatrixXd H;   ///< n×n Hessian (symmetric).
  Eigen::VectorXd g;   ///< n linear cost.
  Eigen::MatrixXd A;   ///< me×n equality rows.
  Eigen::VectorXd b;   ///< me right-hand side.
  Eigen::MatrixXd C;   ///< mi×n inequality rows.
  Eigen::VectorXd l;   ///< mi lower sides (−kInf when absent).
  Eigen::VectorXd u;   ///< mi upper sides (+kInf when absent).
  Eigen::VectorXd xl;  ///< n lower variable bounds (−kInf when absent).
  Eigen::VectorXd xu;  ///< n upper variable bounds (+kInf when absent).

  /// Sizes every member for n variables, me equalities and mi inequalities; bounds infinite.
  void resize(Eigen::Index n, Eigen::Index me, Eigen::Index mi);
  Eigen::Index numVariables() const { return H.rows(); }
  Eigen::Index numEqualities() const { return A.rows(); }
  Eigen::Index numInequalities() const { return C.rows(); }
};

/// Outcome of a solve. Anything but Optimal means `x` must not be used.
enum class QpStatus : std::uint8_t {
  Optimal,           ///< KKT conditions hold to the solver's tolerance.
  Infeasible,        ///< The constraints admit no point (see QpSolution::conflict).
  MaxIterations,     ///< Iteration limit reached before convergence.
  NotConvex,         ///< H is not positive (semi-)definite as the solver requires.
  NumericalFailure,  ///< Factorization broke down; the problem may be too ill-conditioned.
  InvalidInput,      ///< Sizes disagree, NaN/Inf in data, or l > u.
  /// A point was found, but the KKT conditions of the problem as given (not the solver's
  /// scaled copy) do not hold to the solver's tolerance: `x` is not the optimum.
  Inaccurate,
};

/// Human-readable name of a status ("optimal", "infeasible", ...).
const char* toString(QpStatus status);

/// Identifies one constraint row of a QpProblem, for conflict reports.
struct QpRowRef {
  /// Which block the row belongs to.
  enum class Kind : std::uint8_t { Equality, Inequality, Bound } kind;
  Eigen::Index index;  ///< Row in A, row in C, or variable index for a bound.
  bool upper;          ///< For inequalities and bounds: the upper side (else lower).
};

/// Primal-dual solution with the sign convention of OSQP:
/// `H x + g + Aᵀ y_eq + Cᵀ y_ineq + y_bound = 0`, where a positive multiplier means the
/// upper side is active and a negative one the lower side (zero when inactive).
struct QpSolution {
  QpStatus status = QpStatus::InvalidInput;
  Eigen::VectorXd x;       ///< n primal solution.
  Eigen::VectorXd yEq;     ///< me multipliers of A x = b.
  Eigen::VectorXd yIneq;   ///< mi multipliers of l ≤ C x ≤ u.
  Eigen::VectorXd yBound;  ///< n multipliers of xl ≤ x ≤ xu.
  double objective = 0.0;  ///< ½ xᵀHx + gᵀx at x.
  int iterations = 0;      ///< Solver-specific count (active-set changes, ADMM steps).
  /// When Infeasible: a small set of rows that cannot hold together (as found by the solver).
  std::vector<QpRowRef> conflict;
};

/// Scaled KKT residuals of a solution, used by tests and by solvers to check themselves.
struct KktResiduals {
  double stationarity = 0.0;      ///< ‖Hx + g + Aᵀy + Cᵀz + w‖∞ / scale
  double primalEquality = 0.0;    ///< ‖Ax − b‖∞ / scale
  double primalInequality = 0.0;  ///< worst violation of l ≤ Cx ≤ u and bounds / scale
  double dualSign = 0.0;          ///< worst multiplier with the wrong sign for its side
  double complementarity = 0.0;   ///< worst |y_i| · slack of the side it claims
  /// |Σ y_i · slack_i| / (1 + |objective|): with stationarity, the gap between the objective
  /// and the dual's value — how far from the optimum the objective may be, relatively.
  double dualityGap = 0.0;
  /// Largest of all the above.
  double max() const;
};

/// Computes the KKT residuals of `sol` for `qp`, each scaled by 1 + the magnitude of the
/// terms it compares (so they read as relative errors).
KktResiduals kktResiduals(const QpProblem& qp, const QpSolution& sol);

}  // namespace mrqp
