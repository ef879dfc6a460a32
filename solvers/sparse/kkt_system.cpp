#include "kkt_system.hpp"

namespace mrqp::sparse_detail {

bool KktSystem::build(const SparseQpData& data, const std::vector<int>& rows,
                      const KktSystem* orderFrom) {
  built_ = false;
  factored_ = false;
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

  // Source positions in the unpermuted pattern; turned into permuted slots below.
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

  const std::vector<int>* ordering = nullptr;
  if (orderFrom != nullptr && orderFrom->built_ &&
      orderFrom->size() == n + static_cast<int>(data.m)) {
    rowPos_.assign(data.m, -1);
    for (int t = 0; t < na; ++t) rowPos_[rows[t]] = t;
    ordering_.clear();
    for (int v : orderFrom->symbolic_.permutation()) {
      if (v < n)
        ordering_.push_back(v);
      else if (rowPos_[v - n] >= 0)
        ordering_.push_back(n + rowPos_[v - n]);
    }
    ordering = &ordering_;
  }
  if (!symbolic_.analyze(pattern_, ordering)) return false;
  for (int& s : slotP_) s = symbolic_.slot(s);
  for (int& s : slotXDiag_) s = symbolic_.slot(s);
  for (int& s : slotK_) s = symbolic_.slot(s);
  for (int& s : slotRowDiag_) s = symbolic_.slot(s);
  numeric_.prepare(symbolic_);
  built_ = true;
  return true;
}

KktSystem::Result KktSystem::factorize(const SparseQpData& data, double xDiag,
                                       const double* rowDiag) {
  std::vector<double>& v = numeric_.values();
  for (int j = 0; j < n_; ++j) v[slotXDiag_[j]] = xDiag;
  for (std::size_t p = 0; p < slotP_.size(); ++p) {
    if (pDiagonal_[p])
      v[slotP_[p]] += data.pScaled[p];
    else
      v[slotP_[p]] = data.pScaled[p];
  }
  int k = 0;
  for (std::size_t t = 0; t < rows_.size(); ++t) {
    for (int e = data.rowPtr[rows_[t]]; e < data.rowPtr[rows_[t] + 1]; ++e) {
      v[slotK_[k++]] = data.kScaled[data.rowSrc[e]];
    }
    v[slotRowDiag_[t]] = -rowDiag[t];
  }
  factored_ = false;
  if (!numeric_.factorize(symbolic_)) return Result::Singular;
  if (numeric_.positivePivots() != n_) return Result::Indefinite;
  factored_ = true;
  return Result::Ok;
}

}  // namespace mrqp::sparse_detail
