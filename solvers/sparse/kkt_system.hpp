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
  /// Assembles the pattern for the rows `rows` of K (increasing) and analyzes it.
  bool build(const SparseQpData& data, const std::vector<int>& rows);
  /// A system over the rows `rows` of K (increasing) that shares the pattern and analysis of
  /// `full` (a built system over all rows of K): the rows left out keep their place with a
  /// diagonal of −kDecoupled, which decouples them (their multipliers come out ~1/kDecoupled
  /// of their residual) and perturbs the others by that much, for iterative refinement to
  /// remove. It saves the symbolic analysis of every new row subset. `full` must outlive
  /// this system or be rebuilt only after clear().
  void share(const SparseQpData& data, const std::vector<int>& rows, const KktSystem& full);
  /// Forgets the pattern.
  void clear() {
    built_ = false;
    factored_ = false;
    shared_ = nullptr;
    rows_.clear();
  }
  /// Whether build() succeeded for the current data pattern.
  bool built() const { return built_; }
  /// Whether the last factorize() since build() succeeded (its factors are usable).
  bool factored() const { return factored_; }
  /// The rows of K in the matrix, in order.
  const std::vector<int>& rows() const { return rows_; }
  /// Order of the matrix: n + rows().size().
  int size() const { return n_ + static_cast<int>(rows_.size()); }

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
  void solve(double* rhs) { solve(rhs, 1, size()); }
  /// Solves in place for `count` right-hand sides, column j at rhs + j·stride; `half`
  /// applies only one half of the solve (see LdlNumeric::Half).
  void solve(double* rhs, int count, int stride, LdlNumeric::Half half = LdlNumeric::Half::Both);
  /// Pivot of entry `i` (< size()) in the last factorization: with y = Lower half of b,
  /// z = Lower half of c, bᵀ·M⁻¹·c = Σᵢ yᵢ zᵢ / pivot(i).
  double pivot(int i) const {
    if (!shared_) return numeric_.pivot(symbolic_, i);
    const int full = i < n_ ? i : n_ + rows_[i - n_];
    return numeric_.pivot(shared_->symbolic_, full);
  }
  /// Number of right-hand sides solved for so far (never reset).
  long solves() const { return solves_; }

  /// Diagonal of the rows a shared system leaves out (see share()).
  static constexpr double kDecoupled = 1e10;

 private:
  const LdlSymbolic& symbolic() const { return shared_ ? shared_->symbolic_ : symbolic_; }

  bool built_ = false;
  bool factored_ = false;
  const KktSystem* shared_ = nullptr;
  long solves_ = 0;
  int n_ = 0;
  std::vector<int> rows_;
  UpperCsc pattern_;
  LdlSymbolic symbolic_;
  LdlNumeric numeric_;
  // Positions in the pattern (and the factorization's values): per entry of P, per variable
  // (diagonal), per entry of the selected rows (in row order), per selected row (diagonal).
  std::vector<int> slotP_, slotXDiag_, slotK_, slotRowDiag_;
  std::vector<char> pDiagonal_;
  // For a shared system: position of each row of K in rows(), or −1; and the expanded
  // right-hand sides.
  std::vector<int> rowPos_;
  std::vector<double> expanded_;
};

}  // namespace mrqp::sparse_detail
