#include "kkt_system.hpp"

#include <algorithm>
#include <limits>

namespace mrqp::sparse_detail {

bool KktSystem::build(const SparseQpData& data, const std::vector<int>& rows) {
  built_ = false;
  factored_ = false;
  shared_ = nullptr;
  rows_ = rows;
  const int n = data.n;
  const int na = static_cast<int>(rows.size());
  const int nn = n + na;
  const Csc& P = data.P;
  n_ = n;
  pattern_.n = nn;
  pattern_.colPtr.assign(nn + 1, 0);
  for (int j = 0; j < n; ++j) {
    int count = 1;  // the diagonal, present even where H has none
    for (int p = P.colPtr[j]; p < P.colPtr[j + 1]; ++p) count += P.rowIdx[p] != j;
    pattern_.colPtr[j + 1] = count;
  }
  int numK = 0;
  for (int t = 0; t < na; ++t) {
    int len = data.rowPtr[rows[t] + 1] - data.rowPtr[rows[t]];
    pattern_.colPtr[n + t + 1] = len + 1;
    numK += len;
  }
  for (int j = 0; j < nn; ++j) pattern_.colPtr[j + 1] += pattern_.colPtr[j];
  pattern_.rowIdx.assign(pattern_.colPtr[nn], 0);

  // Positions in the pattern, which index the factorization's values.
  slotP_.resize(P.nnz());
  slotXDiag_.resize(n);
  slotK_.resize(numK);
  slotRowDiag_.resize(na);
  pDiagonal_.assign(P.nnz(), 0);
  for (int j = 0; j < n; ++j) {
    int q = pattern_.colPtr[j];
    for (int p = P.colPtr[j]; p < P.colPtr[j + 1]; ++p) {
      if (P.rowIdx[p] == j) continue;
      slotP_[p] = q;
      pattern_.rowIdx[q++] = P.rowIdx[p];
    }
    slotXDiag_[j] = q;
    pattern_.rowIdx[q] = j;
    for (int p = P.colPtr[j]; p < P.colPtr[j + 1]; ++p) {
      if (P.rowIdx[p] == j) {
        slotP_[p] = q;
        pDiagonal_[p] = 1;
      }
    }
  }
  int k = 0;
  for (int t = 0; t < na; ++t) {
    int q = pattern_.colPtr[n + t];
    for (int e = data.rowPtr[rows[t]]; e < data.rowPtr[rows[t] + 1]; ++e) {
      slotK_[k++] = q;
      pattern_.rowIdx[q++] = data.rowCol[e];
    }
    slotRowDiag_[t] = q;
    pattern_.rowIdx[q] = n + t;
  }

  if (!symbolic_.analyze(pattern_)) return false;
  numeric_.prepare(symbolic_);
  built_ = true;
  return true;
}

void KktSystem::share(const SparseQpData& data, const std::vector<int>& rows,
                      const KktSystem& full) {
  // The workspace is sized for the analysis of `full`: a system that already shares it
  // (full is rebuilt only after clear()) only changes its row subset.
  const bool prepared = built_ && shared_ == &full;
  rows_ = rows;
  n_ = data.n;
  shared_ = &full;
  rowPos_.assign(data.m, -1);
  for (std::size_t t = 0; t < rows.size(); ++t) rowPos_[rows[t]] = static_cast<int>(t);
  expanded_.resize(full.size());
  if (!prepared) numeric_.prepare(full.symbolic_);
  factored_ = false;
  built_ = true;
}

KktSystem::Result KktSystem::factorize(const SparseQpData& data, double xDiag,
                                       const double* rowDiag) {
  // A shared system writes through the slots of the full one, all of whose rows are there.
  const KktSystem& src = shared_ ? *shared_ : *this;
  double* v = numeric_.values();
  for (int j = 0; j < n_; ++j) v[src.slotXDiag_[j]] = xDiag;
  for (std::size_t p = 0; p < src.slotP_.size(); ++p) {
    if (src.pDiagonal_[p])
      v[src.slotP_[p]] += data.pScaled[p];
    else
      v[src.slotP_[p]] = data.pScaled[p];
  }
  int k = 0;
  for (std::size_t t = 0; t < src.rows_.size(); ++t) {
    for (int e = data.rowPtr[src.rows_[t]]; e < data.rowPtr[src.rows_[t] + 1]; ++e) {
      v[src.slotK_[k++]] = data.kScaled[data.rowSrc[e]];
    }
    double diag = kDecoupled;
    if (!shared_)
      diag = rowDiag[t];
    else if (rowPos_[src.rows_[t]] >= 0)
      diag = rowDiag[rowPos_[src.rows_[t]]];
    v[src.slotRowDiag_[t]] = -diag;
  }
  factored_ = false;
  // The rows a shared system leaves out are dropped exactly rather than perturbing the rest.
  const double decouple = shared_ ? 0.5 * kDecoupled : std::numeric_limits<double>::infinity();
  if (!numeric_.factorize(symbolic(), decouple)) return Result::Singular;
  if (numeric_.positivePivots() != n_) return Result::Indefinite;
  factored_ = true;
  return Result::Ok;
}

void KktSystem::solve(double* rhs, int count, int stride, LdlNumeric::Half half) {
  if (half != LdlNumeric::Half::Upper) solves_ += count;  // a split solve counts once
  if (!shared_) {
    numeric_.solve(symbolic_, rhs, count, stride, half);
    return;
  }
  // Rows left out have a zero right-hand side; their solution entries are dropped.
  const int m = static_cast<int>(rowPos_.size());
  const int full = n_ + m;
  const auto need = static_cast<std::size_t>(full) * count;
  if (expanded_.size() < need) expanded_.resize(need);
  for (int c = 0; c < count; ++c) {
    const double* b = rhs + static_cast<long>(c) * stride;
    double* e = expanded_.data() + static_cast<long>(c) * full;
    std::copy(b, b + n_, e);
    for (int r = 0; r < m; ++r) e[n_ + r] = rowPos_[r] >= 0 ? b[n_ + rowPos_[r]] : 0.0;
  }
  // Either half keeps the rows left out at zero: they are decoupled, with a zero right-hand
  // side, so dropping their entries is exact in each half too.
  numeric_.solve(shared_->symbolic_, expanded_.data(), count, full, half);
  for (int c = 0; c < count; ++c) {
    double* b = rhs + static_cast<long>(c) * stride;
    const double* e = expanded_.data() + static_cast<long>(c) * full;
    std::copy(e, e + n_, b);
    for (int r = 0; r < m; ++r) {
      if (rowPos_[r] >= 0) b[n_ + rowPos_[r]] = e[n_ + r];
    }
  }
}

}  // namespace mrqp::sparse_detail
