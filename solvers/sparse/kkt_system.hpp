#pragma once
/// @file
/// Quasi-definite KKT matrices `[P̄ + dI, K̄_Sᵀ; K̄_S, −diag(e)]` over a subset S of the rows
/// of K, assembled into a cached symbolic factorization. Internal to the sparse solver.

#include <vector>

#include "ldl_factor.hpp"
#include "sparse_data.hpp"

namespace mrqp::sparse_detail {

/// One KKT matrix pattern (for a fixed row subset) with its factorization.
class KktSystem {
 public:
  /// Assembles the pattern for the rows `rows` of K (increasing) and analyzes it. With
  /// `orderFrom` (a system over all rows of K), its fill-reducing order restricted to these
  /// rows is used instead of a new AMD ordering: eliminating a subgraph in the induced order
  /// fills no more than the full graph does. Returns false when the ordering fails.
  bool build(const SparseQpData& data, const std::vector<int>& rows,
             const KktSystem* orderFrom = nullptr);
  /// Forgets the pattern.
  void clear() {
    built_ = false;
    factored_ = false;
    rows_.clear();
  }
  /// Whether build() succeeded for the current data pattern.
  bool built() const { return built_; }
  /// Whether the last factorize() since build() succeeded (its factors are usable).
  bool factored() const { return factored_; }
  /// The rows of K in the matrix, in order.
  const std::vector<int>& rows() const { return rows_; }
  /// Order of the matrix: n + rows().size().
  int size() const { return symbolic_.size(); }

  /// Outcome of factorize().
  enum class Result : unsigned char {
    Ok,
    Singular,    ///< A zero or non-finite pivot.
    Indefinite,  ///< Inertia not (n, |S|): P̄ + xDiag·I + K̄_Sᵀ diag(1/e) K̄_S is not ≻ 0.
  };
  /// Writes the scaled data with `xDiag` added to the diagonal of P̄ and `-rowDiag[t]` on
  /// the diagonal of row t, then factorizes.
  Result factorize(const SparseQpData& data, double xDiag, const double* rowDiag);
  /// Solves in place with the last factorization (`rhs` has size() entries: x part first).
  void solve(double* rhs) { numeric_.solve(symbolic_, rhs); }

 private:
  bool built_ = false;
  bool factored_ = false;
  int n_ = 0;
  std::vector<int> rows_;
  UpperCsc pattern_;
  LdlSymbolic symbolic_;
  LdlNumeric numeric_;
  // Slots in the permuted value array: per entry of P, per variable (diagonal), per entry
  // of the selected rows (in row order), per selected row (diagonal).
  std::vector<int> slotP_, slotXDiag_, slotK_, slotRowDiag_;
  std::vector<char> pDiagonal_;
  std::vector<int> ordering_, rowPos_;  // workspace of build()
};

}  // namespace mrqp::sparse_detail
