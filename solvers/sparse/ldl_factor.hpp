#pragma once
/// @file
/// Sparse LDLᵀ of symmetric quasi-definite matrices (SuiteSparse AMD + LDL), split into a
/// symbolic part shared by several numeric factorizations of the same pattern.

#include <vector>

namespace mrqp::sparse_detail {

/// Upper triangle (diagonal included) of a symmetric matrix in compressed-column form.
/// Every column must hold its diagonal entry; rows within a column need not be sorted.
struct UpperCsc {
  int n = 0;                ///< Order of the matrix.
  std::vector<int> colPtr;  ///< n + 1 column starts.
  std::vector<int> rowIdx;  ///< Row of each entry (≤ its column).
};

/// Fill-reducing ordering and elimination tree of one sparsity pattern.
///
/// analyze() maps every entry of the caller's pattern to a slot of the permuted matrix, so
/// numeric factorizations are fed by a scatter and never see the permutation.
class LdlSymbolic {
 public:
  /// Orders `pattern` with AMD (or takes `ordering`: pivot k is original index
  /// ordering[k]) and computes the symbolic factorization. Returns false when AMD rejects
  /// the pattern (it is invalid or memory ran out).
  bool analyze(const UpperCsc& pattern, const std::vector<int>* ordering = nullptr);
  /// The fill-reducing order: pivot k is original index permutation()[k].
  const std::vector<int>& permutation() const { return perm_; }

  /// Order of the analyzed matrix (0 before analyze()).
  int size() const { return n_; }
  /// Slot in the permuted value array of entry `k` of the analyzed pattern.
  int slot(int k) const { return slot_[k]; }
  /// Number of stored entries of the permuted matrix (= entries of the analyzed pattern).
  int numEntries() const { return static_cast<int>(rowIdx_.size()); }
  /// Number of strictly lower entries of L.
  int factorEntries() const { return n_ == 0 ? 0 : lp_[n_]; }

 private:
  friend class LdlNumeric;
  int n_ = 0;
  std::vector<int> perm_;    // perm_[k]: original index of pivot k
  std::vector<int> colPtr_;  // permuted upper triangle
  std::vector<int> rowIdx_;
  std::vector<int> slot_;
  std::vector<int> lp_;      // column starts of L
  std::vector<int> parent_;  // elimination tree
  std::vector<int> lnz_;
  std::vector<int> flag_;
  std::vector<int> pinv_, next_;  // workspace of analyze()
};

/// One numeric LDLᵀ factorization on an LdlSymbolic pattern.
class LdlNumeric {
 public:
  /// Sizes the workspace for `symbolic` (allocates; call after each analyze()).
  void prepare(const LdlSymbolic& symbolic);

  /// Values of the permuted matrix, to be written through LdlSymbolic::slot().
  std::vector<double>& values() { return ax_; }

  /// Factorizes the current values. Returns false on a zero or non-finite pivot.
  bool factorize(const LdlSymbolic& symbolic);
  /// Number of positive pivots of the last factorization (its inertia, as the matrix is
  /// congruent to D).
  int positivePivots() const { return positive_; }

  /// Solves in place (`rhs` has size() entries, in the caller's original order).
  void solve(const LdlSymbolic& symbolic, double* rhs);

 private:
  std::vector<double> ax_;
  std::vector<int> li_;
  std::vector<double> lx_;
  std::vector<double> d_;
  std::vector<double> y_;
  std::vector<int> pattern_;
  std::vector<int> flag_;
  std::vector<int> lnz_;
  std::vector<double> work_;
  int positive_ = 0;
};

}  // namespace mrqp::sparse_detail
