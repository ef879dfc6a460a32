#include "ldl_factor.hpp"

#include <amd.h>
// ldl.h, unlike amd.h, declares its functions without C linkage for C++.
extern "C" {
#include <ldl.h>
}

#include <cmath>

namespace mrqp::sparse_detail {

bool LdlSymbolic::analyze(const UpperCsc& pattern, const std::vector<int>* ordering) {
  n_ = pattern.n;
  const int nnz = pattern.colPtr[n_];
  perm_.resize(n_);
  std::vector<int>& pinv = pinv_;
  pinv.resize(n_);
  if (ordering != nullptr) {
    if (static_cast<int>(ordering->size()) != n_) return false;
    perm_ = *ordering;
  } else if (n_ > 0) {
    double control[AMD_CONTROL];
    double info[AMD_INFO];
    amd_defaults(control);
    // KKT rows of dense-ish constraints must not be postponed to the end as "dense": their
    // elimination order matters for the fill, and n is small enough for exact treatment.
    control[AMD_DENSE] = -1.0;
    int status =
        amd_order(n_, pattern.colPtr.data(), pattern.rowIdx.data(), perm_.data(), control, info);
    if (status != AMD_OK && status != AMD_OK_BUT_JUMBLED) return false;
  }
  for (int k = 0; k < n_; ++k) pinv[perm_[k]] = k;

  // Upper triangle of P·A·Pᵀ, with the slot of every source entry recorded.
  colPtr_.assign(n_ + 1, 0);
  for (int j = 0; j < n_; ++j) {
    for (int p = pattern.colPtr[j]; p < pattern.colPtr[j + 1]; ++p) {
      int i = pattern.rowIdx[p];
      int pi = pinv[i];
      int pj = pinv[j];
      ++colPtr_[(pi > pj ? pi : pj) + 1];
    }
  }
  for (int j = 0; j < n_; ++j) colPtr_[j + 1] += colPtr_[j];
  std::vector<int>& next = next_;
  next.assign(colPtr_.begin(), colPtr_.end() - 1);
  rowIdx_.resize(nnz);
  slot_.resize(nnz);
  for (int j = 0; j < n_; ++j) {
    for (int p = pattern.colPtr[j]; p < pattern.colPtr[j + 1]; ++p) {
      int pi = pinv[pattern.rowIdx[p]];
      int pj = pinv[j];
      int col = pi > pj ? pi : pj;
      int q = next[col]++;
      rowIdx_[q] = pi > pj ? pj : pi;
      slot_[p] = q;
    }
  }

  lp_.assign(n_ + 1, 0);
  parent_.assign(n_, -1);
  lnz_.assign(n_, 0);
  flag_.assign(n_, 0);
  if (n_ > 0) {
    ldl_symbolic(n_, colPtr_.data(), rowIdx_.data(), lp_.data(), parent_.data(), lnz_.data(),
                 flag_.data(), nullptr, nullptr);
  }
  return true;
}

void LdlNumeric::prepare(const LdlSymbolic& s) {
  const int n = s.n_;
  ax_.assign(s.rowIdx_.size(), 0.0);
  li_.assign(n == 0 ? 0 : s.lp_[n], 0);
  lx_.assign(li_.size(), 0.0);
  d_.assign(n, 0.0);
  y_.assign(n, 0.0);
  pattern_.assign(n, 0);
  flag_.assign(n, 0);
  lnz_.assign(n, 0);
  work_.assign(n, 0.0);
  positive_ = 0;
}

bool LdlNumeric::factorize(const LdlSymbolic& s) {
  const int n = s.n_;
  if (n == 0) {
    positive_ = 0;
    return true;
  }
  // LDL never reads the symbolic arrays it is handed as writable; its C interface just
  // lacks const.
  int done = ldl_numeric(n, const_cast<int*>(s.colPtr_.data()), const_cast<int*>(s.rowIdx_.data()),
                         ax_.data(), const_cast<int*>(s.lp_.data()),
                         const_cast<int*>(s.parent_.data()), lnz_.data(), li_.data(), lx_.data(),
                         d_.data(), y_.data(), pattern_.data(), flag_.data(), nullptr, nullptr);
  positive_ = 0;
  if (done != n) return false;
  for (int k = 0; k < n; ++k) {
    if (!std::isfinite(d_[k])) return false;
    if (d_[k] > 0.0) ++positive_;
  }
  return true;
}

void LdlNumeric::solve(const LdlSymbolic& s, double* rhs) {
  const int n = s.n_;
  if (n == 0) return;
  for (int k = 0; k < n; ++k) work_[k] = rhs[s.perm_[k]];
  int* lp = const_cast<int*>(s.lp_.data());
  ldl_lsolve(n, work_.data(), lp, li_.data(), lx_.data());
  ldl_dsolve(n, work_.data(), d_.data());
  ldl_ltsolve(n, work_.data(), lp, li_.data(), lx_.data());
  for (int k = 0; k < n; ++k) rhs[s.perm_[k]] = work_[k];
}

}  // namespace mrqp::sparse_detail
