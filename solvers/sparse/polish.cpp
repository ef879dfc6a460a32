// Polishing: the active-set guess, the reduced KKT solve with refinement, and the
// primal-dual active-set corrections through a bordered (Schur-complement) factorization.

#include <algorithm>
#include <cmath>
#include <vector>

#include "sparse_qp_impl.hpp"

namespace mrqp {

using namespace sparse_detail;

// OSQP's guess: a side is active when the iterate is closer to it than its multiplier is
// large (both scaled). Before ADMM has converged (level > 0, the relative residual level
// reached), multipliers within kGuessMargin·level·‖y‖∞ of zero are noise: such rows sit at
// their bound in z but are mostly inactive at the solution, and leaving them out of the
// guess saves the corrections that would drop them one round at a time (those truly active
// come back as violated rows).
void SparseQpSolver::Impl::guessActiveSet(double level) {
  const double tau = data.m > 0 ? kGuessMargin * level * y.lpNorm<Eigen::Infinity>() : 0.0;
  for (int r = 0; r < data.m; ++r) {
    double lo = data.loScaled[r];
    double hi = data.hiScaled[r];
    if (lo == hi)
      active[r] = Act::Fixed;
    else if (z[r] - lo < -y[r] - tau)
      active[r] = Act::Lower;
    else if (hi - z[r] < y[r] - tau)
      active[r] = Act::Upper;
    else
      active[r] = Act::Inactive;
  }
}

// The previous solve's final active set: when the data drift, the multipliers of the
// previous solution can be smaller than the drift of the sides, and the guess above would
// miss rows that are still active.
void SparseQpSolver::Impl::restoreActiveSet() {
  guessActiveSet();
  for (int r = 0; r < data.m; ++r) {
    if (active[r] == Act::Fixed) continue;
    int o = data.origin[r];
    Act a = Act::Inactive;
    switch (data.kind[r]) {
      case RowKind::Equality:
        a = Act::Fixed;
        break;
      case RowKind::Inequality:
        a = wsActIneq[o];
        break;
      case RowKind::Bound:
        a = wsActBound[o];
        break;
    }
    if (a == Act::Lower && data.loScaled[r] == -kInf) a = Act::Inactive;
    if (a == Act::Upper && data.hiScaled[r] == kInf) a = Act::Inactive;
    // A row that was fixed and is a range now keeps the guess.
    if (a != Act::Fixed) active[r] = a;
  }
}

void SparseQpSolver::Impl::rememberActiveSet() {
  wsActIneq.assign(data.mi, Act::Inactive);
  wsActBound.assign(data.n, Act::Inactive);
  for (int r = 0; r < data.m; ++r) {
    if (data.kind[r] == RowKind::Inequality)
      wsActIneq[data.origin[r]] = active[r];
    else if (data.kind[r] == RowKind::Bound)
      wsActBound[data.origin[r]] = active[r];
  }
}

// out = [P̄, K̄_Sᵀ; K̄_S, 0] s for the polishing rows S: the reduced KKT operator without
// regularization, which iterative refinement drives the residual of to zero.
void SparseQpSolver::Impl::reducedApply(const Eigen::VectorXd& s, Eigen::VectorXd& out) {
  const int n = data.n;
  sparse_detail::symmetricMultiply(data.P, data.pScaled, s.data(), out.data());
  for (std::size_t t = 0; t < activeRows.size(); ++t) {
    int r = activeRows[t];
    double yt = s[n + static_cast<Eigen::Index>(t)];
    double acc = 0.0;
    for (int e = data.rowPtr[r]; e < data.rowPtr[r + 1]; ++e) {
      double v = data.kScaled[data.rowSrc[e]];
      int j = data.rowCol[e];
      out[j] += v * yt;
      acc += v * s[j];
    }
    out[n + static_cast<Eigen::Index>(t)] = acc;
  }
}

bool SparseQpSolver::Impl::factorPolishBase() {
  if (!polishKkt.built() || polishKkt.rows() != activeRows) {
    polishKkt.share(data, activeRows, admmKkt);
  }
  ++stats.factorizations;
  if (polishKkt.factorize(data, kPolishDelta, polDiag.data()) != KktSystem::Result::Ok) {
    return false;
  }
  resetBase();
  return true;
}

void SparseQpSolver::Impl::resetBase() {
  std::fill(basePos.begin(), basePos.end(), -1);
  for (std::size_t t = 0; t < activeRows.size(); ++t) basePos[activeRows[t]] = static_cast<int>(t);
  baseSize = data.n + static_cast<int>(activeRows.size());
  for (int i = 0; i < baseSize; ++i) basePivInv[i] = 1.0 / polishKkt.pivot(i);
  border.clear();
  cachedBorder.clear();
  std::fill(borderSlot.begin(), borderSlot.end(), -1);
}

bool SparseQpSolver::Impl::updateBorder() {
  border.clear();
  for (int r = 0; r < data.m; ++r) {
    bool inBase = basePos[r] >= 0;
    bool inSet = active[r] != Act::Inactive;
    if (inBase != inSet) border.push_back(r);
  }
  const int c = static_cast<int>(border.size());
  if (c > kMaxBorder) return false;
  // Columns L⁻¹·P·B of rows not seen before in this polishing run, solved for together
  // (one pass over the factor for all of them).
  const int firstNew = static_cast<int>(cachedBorder.size());
  for (int r : border) {
    if (borderSlot[r] >= 0) continue;
    if (static_cast<int>(cachedBorder.size()) >= 2 * kMaxBorder) return false;
    int slot = static_cast<int>(cachedBorder.size());
    cachedBorder.push_back(r);
    borderSlot[r] = slot;
    auto col = borderW.col(slot).head(baseSize);
    col.setZero();
    if (basePos[r] >= 0) {
      col[data.n + basePos[r]] = 1.0;
    } else {
      for (int e = data.rowPtr[r]; e < data.rowPtr[r + 1]; ++e) {
        col[data.rowCol[e]] = data.kScaled[data.rowSrc[e]];
      }
    }
  }
  // Only the lower half of the solve: with F = Pᵀ·L·D·Lᵀ·P, b_iᵀF⁻¹b_j = y_iᵀD⁻¹y_j for
  // y = L⁻¹·P·b, so the Gram matrix of the columns y under D⁻¹ gives S, and borderedSolve()
  // needs the columns y only (it splits its own solve around them). The products of the new
  // columns with all cached ones are one matrix product, kept for the polishing run.
  const int numNew = static_cast<int>(cachedBorder.size()) - firstNew;
  if (numNew > 0) {
    polishKkt.solve(borderW.col(firstNew).data(), numNew, static_cast<int>(borderW.rows()),
                    LdlNumeric::Half::Lower);
    const int slots = static_cast<int>(cachedBorder.size());
    auto scaledNew = borderScaled.topLeftCorner(baseSize, numNew);
    scaledNew =
        basePivInv.head(baseSize).asDiagonal() * borderW.block(0, firstNew, baseSize, numNew);
    borderGram.block(0, firstNew, slots, numNew).noalias() =
        borderW.topLeftCorner(baseSize, slots).transpose() * scaledNew;
    borderGram.block(firstNew, 0, numNew, firstNew) =
        borderGram.block(0, firstNew, firstNew, numNew).transpose();
  }
  // S = D_B − Bᵀ F⁻¹ B, with D_B = −δ for added rows (as in the base) and 0 for dropped ones
  // (their multiplier is pinned to zero, which removes their equation).
  auto s = borderS.topLeftCorner(c, c);
  for (int j = 0; j < c; ++j) {
    const int b = borderSlot[border[j]];
    for (int i = 0; i <= j; ++i) s(i, j) = s(j, i) = -borderGram(borderSlot[border[i]], b);
    if (basePos[border[j]] < 0) s(j, j) -= kPolishDelta;
  }
  if (c > 0) {
    borderLu.compute(s);
    if (!std::isfinite(borderLu.rcond()) || borderLu.rcond() < 1e-14) return false;
  }
  return true;
}

// Solves the regularized reduced KKT system of the current active set for `rhs` (in place;
// x part first, then the active rows in increasing order), through the base factorization
// and the border.
void SparseQpSolver::Impl::borderedSolve(Eigen::VectorXd& rhs) {
  const int n = data.n;
  const int c = static_cast<int>(border.size());
  const std::vector<int>& baseRows = polishKkt.rows();
  auto u = polWork.head(baseSize);
  u.head(n) = rhs.head(n);
  for (std::size_t t = 0; t < baseRows.size(); ++t) {
    int r = baseRows[t];
    u[n + static_cast<Eigen::Index>(t)] = activePos[r] >= 0 ? rhs[n + activePos[r]] : 0.0;
  }
  // u = F⁻¹(f − B·v) with v = S⁻¹(h − BᵀF⁻¹f), both through y₀ = L⁻¹·P·f (see
  // updateBorder(): the border columns are held as L⁻¹·P·b).
  polishKkt.solve(u.data(), 1, baseSize, LdlNumeric::Half::Lower);
  if (c > 0) {
    auto g = borderG.head(c);
    const auto piv = basePivInv.head(baseSize).array();
    for (int k = 0; k < c; ++k) {
      int r = border[k];
      double h = basePos[r] < 0 ? rhs[n + activePos[r]] : 0.0;
      g[k] = h - (borderW.col(borderSlot[r]).head(baseSize).array() * piv * u.array()).sum();
    }
    borderSol.head(c) = borderLu.solve(g);
    for (int k = 0; k < c; ++k)
      u -= borderSol[k] * borderW.col(borderSlot[border[k]]).head(baseSize);
  }
  polishKkt.solve(u.data(), 1, baseSize, LdlNumeric::Half::Upper);
  rhs.head(n) = u.head(n);
  for (std::size_t t = 0; t < activeRows.size(); ++t) {
    int r = activeRows[t];
    double v = 0.0;
    if (basePos[r] >= 0) {
      v = u[n + basePos[r]];
    } else {
      for (int k = 0; k < c; ++k) {
        if (border[k] == r) v = borderSol[k];
      }
    }
    rhs[n + static_cast<Eigen::Index>(t)] = v;
  }
}

bool SparseQpSolver::Impl::polish(QpSolution& sol, Guess guess, double level) {
  const int n = data.n;
  const int m = data.m;
  const Csc& K = data.K;
  if (guess == Guess::FromPrevious)
    restoreActiveSet();
  else if (guess == Guess::FromIterate)
    guessActiveSet(level);
  const double yIterMax = m > 0 ? y.lpNorm<Eigen::Infinity>() : 0.0;
  int lastChanges = m + 1;
  bool refactored = false;
  bestPolish = kInf;
  // Accepts the best candidate when it is good enough; the caller goes on otherwise.
  auto settle = [&]() {
    if (!(bestPolish <= kPolishAcceptBest)) return false;
    writeSolution(bestPolishX, bestPolishY, sol);
    active = bestActive;
    rememberActiveSet();
    return true;
  };
  for (int attempt = 0; attempt <= kPolishCorrections; ++attempt) {
    ++stats.polishAttempts;
    activeRows.clear();
    std::fill(activePos.begin(), activePos.end(), -1);
    for (int r = 0; r < m; ++r) {
      if (active[r] != Act::Inactive) {
        activePos[r] = static_cast<int>(activeRows.size());
        activeRows.push_back(r);
      }
    }
    // The first set is factorized; corrections border that factorization with the rows
    // that entered or left (a Schur complement), as long as they are few. A warm start
    // whose active set is the one factorized last time first tries that factorization of
    // the previous data as it is: refinement against the current matrix converges in a
    // few steps when the data moved little.
    bool stale = false;
    if (attempt == 0 && refactored) {
      // The base was just factorized after a rejected stale one.
    } else if (attempt == 0 && guess == Guess::FromPrevious && polishKkt.factored() &&
               polishKkt.rows() == activeRows && opt.reuseFactorization) {
      stale = true;
      ++stats.factorizationsReused;
      resetBase();
    } else if (attempt == 0 || !updateBorder()) {
      if (!factorPolishBase()) return settle();
    }
    const auto na = static_cast<Eigen::Index>(activeRows.size());
    const Eigen::Index nn = n + na;
    // The workspace is sized for all rows; the first n + |S| entries are in use.
    auto rhsS = polRhs.head(nn);
    auto solS = polSol.head(nn);
    auto resS = polRes.head(nn);
    rhsS.head(n) = -data.qScaled;
    polSol.head(n) = x;
    for (Eigen::Index t = 0; t < na; ++t) {
      int r = activeRows[t];
      polRhs[n + t] = active[r] == Act::Upper ? data.hiScaled[r] : data.loScaled[r];
      // Refinement is a proximal-point iteration that keeps the null-space part of its
      // start: starting from the current multipliers splits those of dependent active rows
      // as ADMM did, with the right signs, rather than by least norm.
      polSol[n + t] = y[r];
    }
    double rhsNorm = rhsS.lpNorm<Eigen::Infinity>();
    double last = kInf;
    for (int it = 0; it < kPolishRefinements; ++it) {
      reducedApply(polSol, polRes);
      resS = rhsS - resS;
      double resNorm = resS.lpNorm<Eigen::Infinity>();
      if (!std::isfinite(resNorm)) {
        last = kInf;
        break;
      }
      last = std::min(last, resNorm);
      if (resNorm <= kRefineTolerance * (1.0 + rhsNorm) || (it > 0 && resNorm > last)) break;
      borderedSolve(polRes);
      solS += resS;
    }
    if (stale && !(last <= kStaleTolerance * (1.0 + rhsNorm))) {
      // The old factorization is too far off: factorize and redo this attempt.
      if (!factorPolishBase()) return settle();
      refactored = true;
      --attempt;
      --stats.polishAttempts;
      continue;
    }
    if (!std::isfinite(last)) return settle();

    candX = data.D.cwiseProduct(polSol.head(n));
    candY.setZero();
    for (Eigen::Index t = 0; t < na; ++t) {
      int r = activeRows[t];
      candY[r] = data.E[r] * polSol[n + t] / data.c;
    }
    // Multipliers far beyond those of the iterate mean the rows of the guess are (nearly)
    // dependent with incompatible sides: the guess is wrong, and the corrections computed
    // from such multipliers would only scatter it further.
    double yMax = 0.0;
    for (Eigen::Index t = 0; t < na; ++t) yMax = std::max(yMax, std::abs(polSol[n + t]));
    if (yMax > kPolishBlowUp * (1.0 + yIterMax)) {
      return settle();
    }
    KktResiduals res = data.residuals(candX, candY);
    if (res.max() <= kPolishAccept) {
      writeSolution(candX, candY, sol);
      rememberActiveSet();
      return true;
    }
    // Remember the best candidate: on degenerate problems the corrections can circle
    // around rows that are active with zero multiplier while a candidate is already
    // accurate to far better than ADMM could give.
    if (res.max() < bestPolish) {
      bestPolish = res.max();
      bestPolishX = candX;
      bestPolishY = candY;
      bestActive = active;
    }

    // Primal-dual active-set correction: drop rows whose multiplier has the wrong sign and
    // add rows the reduced solution violates, on the violated side.
    sparse_detail::multiply(K, K.values, candX.data(), polKx.data());
    const double tol = 0.1 * kPolishAccept;
    int changes = 0;
    for (int r = 0; r < m; ++r) {
      double val = polKx[r];
      double lo = data.lo[r];
      double hi = data.hi[r];
      double scale = 1.0 + std::abs(val);
      if (std::isfinite(lo)) scale = std::max(scale, 1.0 + std::abs(lo));
      if (std::isfinite(hi)) scale = std::max(scale, 1.0 + std::abs(hi));
      double yr = candY[r];
      switch (active[r]) {
        case Act::Fixed:
          break;
        case Act::Lower:
          if (yr > 0 && (hi == kInf || yr * std::abs(hi - val) / scale > tol)) {
            active[r] = Act::Inactive;
            ++changes;
          }
          break;
        case Act::Upper:
          if (yr < 0 && (lo == -kInf || -yr * std::abs(val - lo) / scale > tol)) {
            active[r] = Act::Inactive;
            ++changes;
          }
          break;
        case Act::Inactive:
          if ((lo - val) / scale > tol) {
            active[r] = Act::Lower;
            ++changes;
          } else if ((val - hi) / scale > tol) {
            active[r] = Act::Upper;
            ++changes;
          }
          break;
      }
    }
    // Corrections that do not shrink are not converging (primal-dual active-set steps can
    // cycle); ADMM iterations make a better guess.
    if (changes == 0 || changes >= lastChanges) return settle();
    lastChanges = changes;
  }
  return settle();
}

}  // namespace mrqp
