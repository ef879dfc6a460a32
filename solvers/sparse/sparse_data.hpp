#pragma once
/// @file
/// The dense QpProblem read into stacked sparse form `l' ≤ K x ≤ u'`, `K = [A; C; I_b]`
/// (I_b: one unit row per variable with a finite bound), with a pattern cache and Ruiz
/// equilibration. Internal to the sparse solver.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "mrqp/qp/qp_problem.hpp"

namespace mrqp::sparse_detail {

/// A compressed-column sparse matrix.
struct Csc {
  int rows = 0;
  int cols = 0;
  std::vector<int> colPtr;  ///< cols + 1 column starts.
  std::vector<int> rowIdx;  ///< Row of each entry, increasing within a column.
  std::vector<double> values;
  /// Number of stored entries.
  int nnz() const { return colPtr.empty() ? 0 : colPtr.back(); }
};

/// out = M x for the symmetric matrix whose upper triangle `upper` holds (with `values`).
void symmetricMultiply(const Csc& upper, const std::vector<double>& values, const double* x,
                       double* out);
/// out = K x.
void multiply(const Csc& k, const std::vector<double>& values, const double* x, double* out);
/// out = Kᵀ y.
void multiplyTransposed(const Csc& k, const std::vector<double>& values, const double* y,
                        double* out);

/// Which block of the QpProblem a row of K comes from.
enum class RowKind : std::uint8_t { Equality, Inequality, Bound };

/// The QP in stacked sparse form, unscaled and scaled.
///
/// Scaled problem: P̄ = c·D·P·D, q̄ = c·D·q, K̄ = E·K·D, l̄ = E·l', ū = E·u'; its solution maps
/// back as x = D x̄, y = E ȳ / c.
class SparseQpData {
 public:
  /// Result of load().
  enum class Load : std::uint8_t {
    SamePattern,  ///< Values refreshed within the cached pattern (no new symbolic analysis).
    NewPattern,   ///< Sizes or pattern changed; everything depending on it must be rebuilt.
    Invalid,      ///< Size mismatch, non-finite data, asymmetric H, or an empty range.
  };

  /// Reads `qp`. A new pattern that is a subset of the cached one counts as the same
  /// pattern (the missing entries are stored as zeros), so entries that become exactly zero
  /// for a while do not cost a symbolic analysis. A pattern that is not a subset but adds
  /// few entries (at most kUnionSlack of them, same bounded variables) is replaced by its
  /// union with the cached one, so that a few alternating patterns cost one analysis each
  /// and then none.
  Load load(const QpProblem& qp);
  /// Forgets the cached pattern.
  void clear();

  /// Computes D, E, c with `iterations` Ruiz passes and the scaled data.
  void equilibrate(int iterations);
  /// Scales the current data with the D, E, c of the last equilibrate() (same pattern):
  /// one pass instead of a Ruiz iteration each, for a control loop whose data drift slowly.
  void rescale();
  /// Whether rescale() can be used (a scaling exists for the current pattern).
  bool hasScaling() const {
    return D.size() == n && E.size() == m && m == static_cast<int>(kind.size());
  }

  /// Scaled KKT-style residuals of an unscaled candidate (x, y per row of K), computed as
  /// mrqp::kktResiduals would on the dense problem.
  KktResiduals residuals(const Eigen::VectorXd& x, const Eigen::VectorXd& y);

  /// Objective ½xᵀHx + gᵀx of an unscaled point.
  double objective(const Eigen::VectorXd& x);

  /// Reference to the row `r` of K as a constraint of the QpProblem.
  QpRowRef rowRef(int r, bool upper) const;

  int n = 0;   ///< Variables.
  int me = 0;  ///< Equality rows (K rows [0, me)).
  int mi = 0;  ///< Inequality rows (K rows [me, me + mi)).
  int m = 0;   ///< Rows of K (me + mi + bounded variables).

  Csc P;  ///< Upper triangle of H (diagonal entries only where nonzero), unscaled values.
  Csc K;  ///< Stacked constraints, unscaled values.
  /// K by rows (pattern only): entries rowPtr[r]..rowPtr[r+1] of row r, their columns, and
  /// where their values sit in K.values / kScaled. Columns increase within a row.
  std::vector<int> rowPtr, rowCol, rowSrc;
  Eigen::VectorXd q, lo, hi;  ///< Unscaled cost and row ranges of K.
  std::vector<int> origin;    ///< Per K row: index in A, in C, or the variable.
  std::vector<RowKind> kind;  ///< Per K row.
  std::vector<int> boundRow;  ///< Per variable: its K row, or -1 when unbounded.

  std::vector<double> pScaled, kScaled;  ///< Scaled values on the patterns of P and K.
  Eigen::VectorXd qScaled, loScaled, hiScaled;
  Eigen::VectorXd D, E;  ///< Variable and row scaling.
  double c = 1.0;        ///< Cost scaling.

 private:
  void buildRows();
  // A new pattern is united with the cached one when that adds at most this fraction of
  // its entries (see load()).
  static constexpr double kUnionSlack = 0.05;
  Csc oldP_, oldK_, scratch_;
  std::vector<int> oldBoundRow_;
  // Workspace of residuals() and equilibrate().
  Eigen::VectorXd wx_, wx2_, wx3_, wm_, wm2_;
};

}  // namespace mrqp::sparse_detail
