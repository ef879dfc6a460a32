// The interior-point fallback for problems where ADMM identifies the active set slowly.

#include <algorithm>
#include <cmath>
#include <vector>

#include "sparse_qp_impl.hpp"

namespace mrqp {

using namespace sparse_detail;

// Mehrotra predictor-corrector interior-point method on the scaled problem, started from
// the current x. Each finite side of an inequality row gets a slack s ≥ 0 and a multiplier
// λ ≥ 0 (y = λ_upper − λ_lower); equality rows keep their free multiplier. The Newton
// system condenses to the ADMM KKT pattern with −1/(λ_l/s_l + λ_u/s_u) on the row
// diagonal, so the same symbolic factorization serves. On success x, y hold the solution
// and `active` the rows whose multiplier exceeds their slack.
bool SparseQpSolver::Impl::interiorPoint() {
  const int n = data.n;
  const int m = data.m;
  const Eigen::VectorXd& lo = data.loScaled;
  const Eigen::VectorXd& hi = data.hiScaled;
  ipSL.setOnes(m);
  ipSU.setOnes(m);
  ipLL.setZero(m);
  ipLU.setZero(m);
  sparse_detail::multiply(data.K, data.kScaled, x.data(), kx.data());
  int sides = 0;
  for (int r = 0; r < m; ++r) {
    if (lo[r] == hi[r]) continue;
    if (lo[r] != -kInf) {
      ipSL[r] = std::max(kx[r] - lo[r], 1.0);
      ipLL[r] = 1.0;
      ++sides;
    }
    if (hi[r] != kInf) {
      ipSU[r] = std::max(hi[r] - kx[r], 1.0);
      ipLU[r] = 1.0;
      ++sides;
    }
    y[r] = ipLU[r] - ipLL[r];
  }
  auto hasLo = [&](int r) { return lo[r] != hi[r] && lo[r] != -kInf; };
  auto hasHi = [&](int r) { return lo[r] != hi[r] && hi[r] != kInf; };
  const double normQ = n > 0 ? data.qScaled.lpNorm<Eigen::Infinity>() : 0.0;
  double bestMerit = kInf;
  double regularization = kIpmRegularization;

  for (int it = 0; it < kIpmIterations; ++it) {
    ++stats.interiorIterations;
    sparse_detail::multiply(data.K, data.kScaled, x.data(), kx.data());
    sparse_detail::symmetricMultiply(data.P, data.pScaled, x.data(), px.data());
    sparse_detail::multiplyTransposed(data.K, data.kScaled, y.data(), kty.data());
    double mu = 0.0;
    double primal = 0.0;
    double scaleP = 1.0;
    for (int r = 0; r < m; ++r) {
      if (lo[r] == hi[r]) {
        primal = std::max(primal, std::abs(kx[r] - lo[r]));
        scaleP = std::max(scaleP, std::abs(lo[r]));
        continue;
      }
      if (hasLo(r)) {
        mu += ipSL[r] * ipLL[r];
        primal = std::max(primal, std::abs(kx[r] - lo[r] - ipSL[r]));
        scaleP = std::max(scaleP, std::abs(lo[r]));
      }
      if (hasHi(r)) {
        mu += ipSU[r] * ipLU[r];
        primal = std::max(primal, std::abs(hi[r] - kx[r] - ipSU[r]));
        scaleP = std::max(scaleP, std::abs(hi[r]));
      }
    }
    mu = sides > 0 ? mu / sides : 0.0;
    double dual = 0.0;
    double scaleD = 1.0 + normQ;
    for (int j = 0; j < n; ++j) {
      dual = std::max(dual, std::abs(px[j] + data.qScaled[j] + kty[j]));
      scaleD = std::max({scaleD, std::abs(px[j]), std::abs(kty[j])});
    }
    if (!std::isfinite(mu) || !std::isfinite(primal) || !std::isfinite(dual)) break;
    // Near the end the condensed system gets too ill-conditioned for further progress and
    // the residuals may grow again: keep the best iterate, which is what polishing needs.
    double merit = std::max({dual / scaleD, primal / scaleP, mu});
    if (merit < bestMerit) {
      bestMerit = merit;
      ipBestX = x;
      ipBestY = y;
      for (int r = 0; r < m; ++r) {
        if (lo[r] == hi[r])
          active[r] = Act::Fixed;
        else if (hasLo(r) && ipLL[r] > ipSL[r])
          active[r] = Act::Lower;
        else if (hasHi(r) && ipLU[r] > ipSU[r])
          active[r] = Act::Upper;
        else
          active[r] = Act::Inactive;
      }
    }
    if (merit <= kIpmTolerance || (mu <= kIpmMu && merit > 10.0 * bestMerit)) break;

    // Row diagonal of the condensed system (1/d, d = Σ λ/s over the finite sides).
    for (int r = 0; r < m; ++r) {
      if (lo[r] == hi[r]) {
        ipDiag[r] = regularization;
        continue;
      }
      double d = 0.0;
      if (hasLo(r)) d += ipLL[r] / ipSL[r];
      if (hasHi(r)) d += ipLU[r] / ipSU[r];
      ipDiag[r] = d > 1e-12 ? std::max(1.0 / d, 1e-14) : 1e12;
    }
    ++stats.factorizations;
    if (admmKkt.factorize(data, regularization, ipDiag.data()) != KktSystem::Result::Ok) {
      // Dependent equality rows or a singular H: regularize more (refinement below makes
      // up for it) and try the iteration again.
      if (regularization >= kIpmMaxRegularization) break;
      regularization *= 100.0;
      continue;
    }

    double sigmaMu = 0.0;
    double alpha = 1.0;
    for (int pass = 0; pass < 2; ++pass) {
      const bool corrector = pass == 1;
      for (int r = 0; r < m; ++r) {
        if (lo[r] == hi[r]) {
          rhs[n + r] = -(kx[r] - lo[r]);
          continue;
        }
        double g = 0.0;
        if (hasLo(r)) {
          double cl = ipSL[r] * ipLL[r];
          if (corrector) cl += ipDSL[r] * ipDLL[r] - sigmaMu;
          double rl = kx[r] - lo[r] - ipSL[r];
          g += (cl + ipLL[r] * rl) / ipSL[r];
        }
        if (hasHi(r)) {
          double cu = ipSU[r] * ipLU[r];
          if (corrector) cu += ipDSU[r] * ipDLU[r] - sigmaMu;
          double ru = hi[r] - kx[r] - ipSU[r];
          g += (-cu - ipLU[r] * ru) / ipSU[r];
        }
        rhs[n + r] = -g * ipDiag[r];
      }
      for (int j = 0; j < n; ++j) rhs[j] = -(px[j] + data.qScaled[j] + kty[j]);
      ipRhs = rhs;
      admmKkt.solve(rhs.data());
      // Refinement against the unregularized system: late iterations have row diagonals
      // spanning many orders of magnitude, and the plain solve loses the digits that the
      // last reductions of the residuals need.
      for (int ref = 0; ref < kIpmRefinements; ++ref) {
        sparse_detail::symmetricMultiply(data.P, data.pScaled, rhs.data(), work.data());
        sparse_detail::multiplyTransposed(data.K, data.kScaled, rhs.data() + n, dx.data());
        for (int j = 0; j < n; ++j) work[j] = ipRhs[j] - work[j] - dx[j];
        sparse_detail::multiply(data.K, data.kScaled, rhs.data(), ipKdx.data());
        for (int r = 0; r < m; ++r) work[n + r] = ipRhs[n + r] - ipKdx[r] + ipDiag[r] * rhs[n + r];
        admmKkt.solve(work.data());
        rhs += work;
      }
      sparse_detail::multiply(data.K, data.kScaled, rhs.data(), ipKdx.data());
      double step = 1.0;
      auto limit = [&step](double v, double dv) {
        if (dv < 0.0) step = std::min(step, -v / dv);
      };
      for (int r = 0; r < m; ++r) {
        if (lo[r] == hi[r]) continue;
        if (hasLo(r)) {
          double cl = ipSL[r] * ipLL[r];
          if (corrector) cl += ipDSL[r] * ipDLL[r] - sigmaMu;
          double ds = ipKdx[r] + (kx[r] - lo[r] - ipSL[r]);
          double dl = (-cl - ipLL[r] * ds) / ipSL[r];
          ipDSL[r] = ds;
          ipDLL[r] = dl;
          limit(ipSL[r], ds);
          limit(ipLL[r], dl);
        }
        if (hasHi(r)) {
          double cu = ipSU[r] * ipLU[r];
          if (corrector) cu += ipDSU[r] * ipDLU[r] - sigmaMu;
          double ds = (hi[r] - kx[r] - ipSU[r]) - ipKdx[r];
          double dl = (-cu - ipLU[r] * ds) / ipSU[r];
          ipDSU[r] = ds;
          ipDLU[r] = dl;
          limit(ipSU[r], ds);
          limit(ipLU[r], dl);
        }
      }
      if (!corrector) {
        double muAff = 0.0;
        for (int r = 0; r < m; ++r) {
          if (hasLo(r)) muAff += (ipSL[r] + step * ipDSL[r]) * (ipLL[r] + step * ipDLL[r]);
          if (hasHi(r)) muAff += (ipSU[r] + step * ipDSU[r]) * (ipLU[r] + step * ipDLU[r]);
        }
        muAff = sides > 0 ? muAff / sides : 0.0;
        double ratio = mu > 0.0 ? muAff / mu : 0.0;
        sigmaMu = ratio * ratio * ratio * mu;
      } else {
        alpha = std::min(1.0, 0.99 * step);
      }
    }
    x += alpha * rhs.head(n);
    for (int r = 0; r < m; ++r) {
      if (lo[r] == hi[r]) {
        y[r] += alpha * rhs[n + r];
        continue;
      }
      if (hasLo(r)) {
        ipSL[r] += alpha * ipDSL[r];
        ipLL[r] += alpha * ipDLL[r];
      }
      if (hasHi(r)) {
        ipSU[r] += alpha * ipDSU[r];
        ipLU[r] += alpha * ipDLU[r];
      }
      y[r] = ipLU[r] - ipLL[r];
    }
  }
  if (!(bestMerit <= kIpmUsable)) return false;
  x = ipBestX;
  y = ipBestY;
  return true;
}

// Interior point, then polishing of its active set; the interior point itself when it is
// accurate but polishing fails. Leaves x, y (scaled) at the interior point either way.
bool SparseQpSolver::Impl::fallback(QpSolution& sol) {
  stats.fallback = true;
  // ADMM continues from its own iterate when the fallback fails.
  ipSavedX = x;
  ipSavedY = y;
  struct Restore {
    Impl& s;
    bool keep = false;
    ~Restore() {
      if (!keep) {
        s.x = s.ipSavedX;
        s.y = s.ipSavedY;
      }
    }
  } restore{*this};
  if (!interiorPoint()) {
    return false;
  }
  if (polish(sol, Guess::AsIs)) {
    stats.polished = true;
    restore.keep = true;
    return true;
  }
  candX = data.D.cwiseProduct(x);
  candY = data.E.cwiseProduct(y) / data.c;
  if (data.residuals(candX, candY).max() <= kIpmAccept) {
    writeSolution(candX, candY, sol);
    rememberActiveSet();
    restore.keep = true;
    return true;
  }
  return false;
}

}  // namespace mrqp
