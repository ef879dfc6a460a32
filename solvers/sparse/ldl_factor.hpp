#pragma once
/// @file
/// Supernodal sparse LDLᵀ of symmetric quasi-definite matrices (AMD ordering, SuiteSparse
/// LDL's elimination tree, dense Eigen kernels per supernode), split into a symbolic part
/// shared by several numeric factorizations of the same pattern.

#include <cstddef>
#include <limits>
#include <memory>
#include <vector>

namespace mrqp::sparse_detail {

/// Doubles whose memory is kept across resizes that fit it and whose entries start
/// uninitialized: for buffers written before they are read (a factor is zeroed by every
/// factorization anyway), so a fresh solver never zeroes, nor faults in, pages twice.
class Scratch {
 public:
  /// Makes room for `n` entries; their values are unspecified after a growth.
  void resize(std::size_t n) {
    if (n > capacity_) {
      data_ = std::make_unique_for_overwrite<double[]>(n);
      capacity_ = n;
    }
    size_ = n;
  }
  std::size_t size() const { return size_; }
  double* data() { return data_.get(); }
  const double* data() const { return data_.get(); }
  double& operator[](std::size_t i) { return data_[i]; }
  double operator[](std::size_t i) const { return data_[i]; }

 private:
  std::unique_ptr<double[]> data_;
  std::size_t size_ = 0, capacity_ = 0;
};

/// Upper triangle (diagonal included) of a symmetric matrix in compressed-column form.
/// Every column must hold its diagonal entry; rows within a column need not be sorted.
struct UpperCsc {
  int n = 0;                ///< Order of the matrix.
  std::vector<int> colPtr;  ///< n + 1 column starts.
  std::vector<int> rowIdx;  ///< Row of each entry (≤ its column).
};

/// Fill-reducing ordering, elimination tree and supernodes of one sparsity pattern.
///
/// analyze() maps every entry of the caller's pattern to its place in the factor's storage,
/// so numeric factorizations are fed by a scatter and never see the permutation. Columns of L
/// with nested structure are grouped into supernodes (dense column blocks), relaxed so that
/// a few explicit zeros buy larger blocks: constraint rows eliminated just before the
/// variables they touch join those variables' block.
class LdlSymbolic {
 public:
  /// Orders `pattern` with AMD (or takes `ordering`: pivot k is original index
  /// ordering[k]), postorders the elimination tree and finds the supernodes. Returns false
  /// when AMD rejects the pattern (it is invalid or memory ran out).
  bool analyze(const UpperCsc& pattern, const std::vector<int>* ordering = nullptr);
  /// The fill-reducing order: pivot k is original index permutation()[k].
  const std::vector<int>& permutation() const { return perm_; }

  /// Order of the analyzed matrix (0 before analyze()).
  int size() const { return n_; }
  /// Number of entries of the analyzed pattern.
  int numEntries() const { return static_cast<int>(entryPos_.size()); }
  /// Number of supernodes.
  int numSupernodes() const { return static_cast<int>(superFirst_.size()) - 1; }
  /// Number of stored entries of the supernodal factor (explicit zeros included).
  long factorEntries() const { return storage_; }

 private:
  friend class LdlNumeric;
  void permute(const UpperCsc& pattern);
  void buildLower();
  // Finds the supernodes and their row structures, and orders each one's independent
  // leading pivots first (colPtr_ and the lower structure are then stale: layout() reads the
  // caller's pattern through the final order instead).
  void findSupernodes();
  void orderLeads(const std::vector<int>& childHead, const std::vector<int>& childNext);
  // Storage offsets and the position of every entry of `pattern` in it.
  void layout(const UpperCsc& pattern);

  int n_ = 0;
  std::vector<int> perm_;    // perm_[k]: original index of pivot k
  std::vector<int> colPtr_;  // structure of the permuted upper triangle (analyze() only)
  std::vector<int> rowIdx_;
  std::vector<int> parent_;  // elimination tree
  std::vector<int> lnz_;     // entries of each column of L below the diagonal
  // Supernode s holds pivots superFirst_[s] .. superFirst_[s + 1] − 1 and, below them, the
  // rows superRows_[rowPtr_[s] .. rowPtr_[s + 1]) (increasing). Its block of L is stored
  // column-major with leading dimension (columns + rows) from offset superStart_[s].
  std::vector<int> superFirst_, rowPtr_, superRows_, owner_;
  std::vector<long> superStart_;
  std::vector<int> lead_;  // per supernode: leading columns with independent pivots
  long storage_ = 0;
  // Per entry of the analyzed pattern: its position in the factor's storage and its row ≥
  // column in the final order; per pivot, its diagonal entry.
  std::vector<long> entryPos_;
  std::vector<int> entryRow_, entryCol_, diagEntry_;
  int maxRows_ = 0;                   // largest row count below a supernode
  std::vector<int> lowPtr_, lowRow_;  // lower triangle by columns (of colPtr_)
  std::vector<int> pinv_;             // inverse of perm_ (after analyze())
  std::vector<int> next_, flag_;      // workspace of analyze()
};

/// One numeric LDLᵀ factorization on an LdlSymbolic pattern.
class LdlNumeric {
 public:
  /// Sizes the workspace for `symbolic` (allocates; call after each analyze()).
  void prepare(const LdlSymbolic& symbolic);

  /// Values of the analyzed pattern's entries, in its order (every one, before each
  /// factorize(): they start uninitialized).
  double* values() { return ax_.data(); }

  /// Factorizes the current values (no pivoting). Pivots whose diagonal entry is at least
  /// `decoupleAbove` in magnitude are decoupled: their off-diagonal entries are dropped, so
  /// the factorization is exact for the matrix without them. Returns false on a zero or
  /// non-finite pivot.
  bool factorize(const LdlSymbolic& symbolic,
                 double decoupleAbove = std::numeric_limits<double>::infinity());
  /// Number of positive pivots of the last factorization (its inertia, as the matrix is
  /// congruent to D).
  int positivePivots() const { return positive_; }

  /// Which part of the solve with P·A·Pᵀ = L·D·Lᵀ to apply: all of it, only y = L⁻¹·P·b
  /// (returned as Pᵀ·y, in the original order), or only b ← Pᵀ·L⁻ᵀ·D⁻¹·P·b. Lower then
  /// Upper is a whole solve; bᵀA⁻¹c = Σᵢ yᵢ zᵢ / pivot(i) for the Lower halves y, z of b, c.
  enum class Half : unsigned char { Both, Lower, Upper };
  /// Solves in place (`rhs` has size() entries, in the caller's original order).
  void solve(const LdlSymbolic& symbolic, double* rhs) { solve(symbolic, rhs, 1, symbolic.n_); }
  /// Solves in place for `count` right-hand sides, column j at rhs + j·stride.
  void solve(const LdlSymbolic& symbolic, double* rhs, int count, int stride,
             Half half = Half::Both);
  /// Pivot (entry of D) of original index `i` in the last factorization.
  double pivot(const LdlSymbolic& symbolic, int i) const;

 private:
  Scratch ax_;
  Scratch l_;                 // supernodal blocks of L (unit diagonal not stored as 1)
  std::vector<double> d_;     // pivots
  Scratch update_;            // dense update matrix of one supernode
  Scratch scaled_;            // L·D of one supernode
  std::vector<double> work_;  // permuted right-hand sides
  std::vector<double> gather_;
  std::vector<int> map_;         // row → position within the target supernode
  std::vector<char> decoupled_;  // per pivot, of the last factorize()
  bool anyDecoupled_ = false;    // the last factorize() decoupled pivots (maybe none)
  int gatherRows_ = 0;           // rows of a supernode below its leading pivots, at most
  int positive_ = 0;
};

}  // namespace mrqp::sparse_detail
