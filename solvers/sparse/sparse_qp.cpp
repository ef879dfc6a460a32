#include "sparse_qp.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <numeric>
#include <vector>

#include "sparse_qp_impl.hpp"

namespace mrqp {

using namespace sparse_detail;

bool SparseQpSolver::Impl::buildStructure() {
  const int n = data.n;
  const int m = data.m;
  allRows.resize(m);
  std::iota(allRows.begin(), allRows.end(), 0);
  polishKkt.clear();
  if (!admmKkt.build(data, allRows)) return false;
  x.setZero(n);
  xPrev.setZero(n);
  px.setZero(n);
  kty.setZero(n);
  dx.setZero(n);
  z.setZero(m);
  y.setZero(m);
  yPrev.setZero(m);
  zt.setZero(m);
  rho.setZero(m);
  rhoInv.setZero(m);
  kx.setZero(m);
  dy.setZero(m);
  rhs.setZero(n + m);
  work.setZero(n + m);
  polRhs.setZero(n + m);
  polSol.setZero(n + m);
  polRes.setZero(n + m);
  polDiag.setConstant(m, kPolishDelta);
  polKx.setZero(m);
  candX.setZero(n);
  candY.setZero(m);
  certY.setZero(m);
  active.assign(m, Act::Inactive);
  activeRows.reserve(m);
  activePos.assign(m, -1);
  basePos.assign(m, -1);
  borderSlot.assign(m, -1);
  border.reserve(m);
  cachedBorder.reserve(2 * kMaxBorder);
  // Left uninitialized: every entry is written before it is read, and pages never written
  // (most of them, when polishing needs few corrections) are never faulted in.
  borderW.resize(n + m, 2 * kMaxBorder);
  borderScaled.resize(n + m, kMaxBorder);
  borderS.resize(kMaxBorder, kMaxBorder);
  borderGram.resize(2 * kMaxBorder, 2 * kMaxBorder);
  basePivInv.setZero(n + m);
  borderG.setZero(kMaxBorder);
  borderSol.setZero(kMaxBorder);
  polWork.setZero(n + m);
  borderLu = Eigen::PartialPivLU<Eigen::MatrixXd>(kMaxBorder);
  for (Eigen::VectorXd* v :
       {&ipSL, &ipSU, &ipLL, &ipLU, &ipDSL, &ipDSU, &ipDLL, &ipDLU, &ipDiag, &ipKdx}) {
    v->setZero(m);
  }
  return true;
}

void SparseQpSolver::Impl::setupRho() {
  for (int r = 0; r < data.m; ++r) {
    double lo = data.loScaled[r];
    double hi = data.hiScaled[r];
    double v;
    if (lo == -kInf && hi == kInf)
      v = kRhoMin;
    else if (hi - lo < kRhoEqualityWidth)
      v = kRhoEqualityFactor * rhoBar;
    else
      v = rhoBar;
    rho[r] = std::clamp(v, kRhoMin, kRhoMax);
    rhoInv[r] = 1.0 / rho[r];
  }
}

bool SparseQpSolver::Impl::factorAdmm(QpStatus& failure) {
  ++stats.factorizations;
  switch (admmKkt.factorize(data, opt.sigma, rhoInv.data())) {
    case KktSystem::Result::Ok:
      return true;
    case KktSystem::Result::Singular:
      failure = QpStatus::NumericalFailure;
      return false;
    // The KKT matrix has inertia (n, m) exactly when H + σI + Kᵀdiag(ρ)K ≻ 0, which holds
    // for every positive semi-definite H.
    case KktSystem::Result::Indefinite:
      failure = QpStatus::NotConvex;
      return false;
  }
  return false;
}

void SparseQpSolver::Impl::admmStep() {
  const int n = data.n;
  const int m = data.m;
  const double alpha = opt.alpha;
  rhs.head(n) = opt.sigma * x - data.qScaled;
  rhs.tail(m) = z - rhoInv.cwiseProduct(y);
  admmKkt.solve(rhs.data());
  // x̃ = rhs.head(n), ν = rhs.tail(m), z̃ = z + (ν − y)/ρ; zt holds the relaxed z.
  zt = alpha * (z + rhoInv.cwiseProduct(rhs.tail(m) - y)) + (1.0 - alpha) * z;
  x = alpha * rhs.head(n) + (1.0 - alpha) * x;
  for (int r = 0; r < m; ++r) {
    double v = zt[r] + rhoInv[r] * y[r];
    double zn = std::clamp(v, data.loScaled[r], data.hiScaled[r]);
    y[r] += rho[r] * (zt[r] - zn);
    z[r] = zn;
  }
}

void SparseQpSolver::Impl::computeResiduals() {
  const int n = data.n;
  const int m = data.m;
  sparse_detail::multiply(data.K, data.kScaled, x.data(), kx.data());
  sparse_detail::symmetricMultiply(data.P, data.pScaled, x.data(), px.data());
  sparse_detail::multiplyTransposed(data.K, data.kScaled, y.data(), kty.data());
  Check c{};
  for (int r = 0; r < m; ++r) {
    double e = 1.0 / data.E[r];
    c.prim = std::max(c.prim, std::abs(kx[r] - z[r]) * e);
    c.normKx = std::max(c.normKx, std::abs(kx[r]) * e);
    c.normZ = std::max(c.normZ, std::abs(z[r]) * e);
    c.scaledPrim = std::max(c.scaledPrim, std::abs(kx[r] - z[r]));
    c.scaledPrimNorm = std::max({c.scaledPrimNorm, std::abs(kx[r]), std::abs(z[r])});
  }
  for (int j = 0; j < n; ++j) {
    double e = 1.0 / (data.c * data.D[j]);
    double q = data.qScaled[j];
    double res = px[j] + q + kty[j];
    c.dual = std::max(c.dual, std::abs(res) * e);
    c.normPx = std::max(c.normPx, std::abs(px[j]) * e);
    c.normKty = std::max(c.normKty, std::abs(kty[j]) * e);
    c.normQ = std::max(c.normQ, std::abs(q) * e);
    c.scaledDual = std::max(c.scaledDual, std::abs(res));
    c.scaledDualNorm = std::max({c.scaledDualNorm, std::abs(px[j]), std::abs(kty[j]), std::abs(q)});
  }
  check = c;
}

bool SparseQpSolver::Impl::converged(double epsAbs, double epsRel) const {
  double epsPrim = epsAbs + epsRel * std::max(check.normKx, check.normZ);
  double epsDual = epsAbs + epsRel * std::max({check.normPx, check.normKty, check.normQ});
  return check.prim <= epsPrim && check.dual <= epsDual;
}

// OSQP's certificate: δy = y_k − y_{k−1}, restricted to the polar of the recession cone of
// the ranges, with Kᵀδy ≈ 0 and uᵀδy₊ + lᵀδy₋ < 0.
bool SparseQpSolver::Impl::primalInfeasible() {
  const int m = data.m;
  if (m == 0) return false;
  double norm = 0.0;
  for (int r = 0; r < m; ++r) {
    double d = y[r] - yPrev[r];
    bool loInf = data.loScaled[r] == -kInf;
    bool hiInf = data.hiScaled[r] == kInf;
    if (loInf && hiInf)
      d = 0.0;
    else if (hiInf)
      d = std::min(d, 0.0);
    else if (loInf)
      d = std::max(d, 0.0);
    dy[r] = d;
    norm = std::max(norm, std::abs(d * data.E[r]));
  }
  if (norm <= kDivisionTol) return false;
  double support = 0.0;
  for (int r = 0; r < m; ++r) {
    if (dy[r] > 0)
      support += data.hiScaled[r] * dy[r];
    else if (dy[r] < 0)
      support += data.loScaled[r] * dy[r];
  }
  double eps = opt.epsPrimalInfeasible * norm;
  if (!(support < -eps)) return false;
  sparse_detail::multiplyTransposed(data.K, data.kScaled, dy.data(), dx.data());
  for (int j = 0; j < data.n; ++j) {
    if (std::abs(dx[j] / data.D[j]) >= eps) return false;
  }
  return true;
}

bool SparseQpSolver::Impl::dualInfeasible() {
  const int n = data.n;
  double norm = 0.0;
  for (int j = 0; j < n; ++j) {
    dx[j] = x[j] - xPrev[j];
    norm = std::max(norm, std::abs(dx[j] * data.D[j]));
  }
  if (norm <= kDivisionTol) return false;
  double eps = opt.epsDualInfeasible * norm;
  if (!(data.qScaled.dot(dx) / data.c < -eps)) return false;
  sparse_detail::symmetricMultiply(data.P, data.pScaled, dx.data(), work.data());
  for (int j = 0; j < n; ++j) {
    if (std::abs(work[j] / (data.c * data.D[j])) > eps) return false;
  }
  sparse_detail::multiply(data.K, data.kScaled, dx.data(), work.data());
  for (int r = 0; r < data.m; ++r) {
    double v = work[r] / data.E[r];
    if (data.hiScaled[r] != kInf && v > eps) return false;
    if (data.loScaled[r] != -kInf && v < -eps) return false;
  }
  return true;
}

// OSQP's rule: balance the primal and dual residuals, each relative to its own terms.
bool SparseQpSolver::Impl::adaptRho() {
  double prim = check.scaledPrim / (check.scaledPrimNorm + kDivisionTol);
  double dual = check.scaledDual / (check.scaledDualNorm + kDivisionTol);
  double estimate = std::clamp(rhoBar * std::sqrt(prim / (dual + kDivisionTol)), kRhoMin, kRhoMax);
  if (estimate > kAdaptTolerance * rhoBar || estimate * kAdaptTolerance < rhoBar) {
    rhoBar = estimate;
    setupRho();
    return true;
  }
  return false;
}

void SparseQpSolver::Impl::writeSolution(const Eigen::VectorXd& xu, const Eigen::VectorXd& yu,
                                         QpSolution& sol) {
  const int n = data.n;
  sol.x = xu;
  sol.yEq = yu.head(data.me);
  sol.yIneq = yu.segment(data.me, data.mi);
  sol.yBound.resize(n);
  for (int j = 0; j < n; ++j) sol.yBound[j] = data.boundRow[j] >= 0 ? yu[data.boundRow[j]] : 0.0;
  sol.objective = data.objective(xu);
}

void SparseQpSolver::Impl::writeAdmmSolution(QpSolution& sol) {
  candX = data.D.cwiseProduct(x);
  candY = data.E.cwiseProduct(y) / data.c;
  writeSolution(candX, candY, sol);
}

void SparseQpSolver::Impl::writeConflict(QpSolution& sol) {
  // dy holds the projected certificate from primalInfeasible(); unscale it, then report
  // the rows carrying its largest entries, largest first.
  std::vector<int> rows;
  double largest = 0.0;
  for (int r = 0; r < data.m; ++r) largest = std::max(largest, std::abs(dy[r] * data.E[r]));
  for (int r = 0; r < data.m; ++r) {
    if (dy[r] != 0.0 && std::abs(dy[r] * data.E[r]) >= kConflictFraction * largest) {
      rows.push_back(r);
    }
  }
  std::sort(rows.begin(), rows.end(), [this](int a, int b) {
    return std::abs(dy[a] * data.E[a]) > std::abs(dy[b] * data.E[b]);
  });
  // A Farkas certificate needs at most n + 1 rows.
  if (rows.size() > static_cast<std::size_t>(data.n) + 1) rows.resize(data.n + 1);
  for (int r : rows) sol.conflict.push_back(data.rowRef(r, dy[r] > 0));
}

// The KKT residuals of `sol` on the problem as given: the unscaled data, with the multipliers
// laid out by row as the solver stacks them (the measure of kktResiduals, without its dense
// products or allocations).
KktResiduals SparseQpSolver::Impl::certify(const QpSolution& sol) {
  for (int r = 0; r < data.m; ++r) {
    const int o = data.origin[r];
    switch (data.kind[r]) {
      case RowKind::Equality:
        certY[r] = sol.yEq[o];
        break;
      case RowKind::Inequality:
        certY[r] = sol.yIneq[o];
        break;
      case RowKind::Bound:
        certY[r] = sol.yBound[o];
        break;
    }
  }
  return data.residuals(sol.x, certY);
}

void SparseQpSolver::Impl::solve(const QpProblem& qp, QpSolution& sol) {
  stats = Stats{};
  const long solvesBefore = admmKkt.solves() + polishKkt.solves();
  sol.conflict.clear();
  sol.iterations = 0;
  sol.objective = 0.0;

  SparseQpData::Load load = data.load(qp);
  if (load == SparseQpData::Load::Invalid) {
    admmKkt.clear();
    polishKkt.clear();
    haveWarm = false;
    sol.status = QpStatus::InvalidInput;
    return;
  }
  if (load == SparseQpData::Load::NewPattern || !admmKkt.built()) {
    stats.newPattern = true;
    if (!buildStructure()) {
      admmKkt.clear();
      sol.status = QpStatus::NumericalFailure;
      return;
    }
  }
  const int n = data.n;
  const int m = data.m;
  bool warm = opt.warmStart && haveWarm && wsX.size() == n && wsYEq.size() == data.me &&
              wsYIneq.size() == data.mi;
  // A warm start on the same pattern keeps the previous scaling: the data moved little, and
  // the previous factorizations stay good preconditioners for the new scaled matrices.
  if (warm && !stats.newPattern && data.hasScaling())
    data.rescale();
  else
    data.equilibrate(std::max(0, opt.scalingIterations));

  if (!warm) rhoBar = rhoStart;
  setupRho();
  if (warm) {
    x = wsX.cwiseQuotient(data.D);
    for (int r = 0; r < m; ++r) {
      double yr = 0.0;
      switch (data.kind[r]) {
        case RowKind::Equality:
          yr = wsYEq[data.origin[r]];
          break;
        case RowKind::Inequality:
          yr = wsYIneq[data.origin[r]];
          break;
        case RowKind::Bound:
          yr = wsYBound[data.origin[r]];
          break;
      }
      y[r] = data.c * yr / data.E[r];
    }
    sparse_detail::multiply(data.K, data.kScaled, x.data(), z.data());
    z = z.cwiseMax(data.loScaled).cwiseMin(data.hiScaled);
  } else {
    x.setZero();
    y.setZero();
    z = Eigen::VectorXd::Zero(m).cwiseMax(data.loScaled).cwiseMin(data.hiScaled);
  }
  stats.warmStarted = warm;

  auto finish = [&](QpStatus status) {
    // Never optimal with a non-finite answer (e.g. a bound or right-hand side so large that
    // the scaled iterates overflow): that is a numerical failure.
    if (status == QpStatus::Optimal &&
        !(std::isfinite(sol.objective) && sol.x.allFinite() && sol.yEq.allFinite() &&
          sol.yIneq.allFinite() && sol.yBound.allFinite()))
      status = QpStatus::NumericalFailure;
    // Judged on the problem as given, not on the equilibrated copy the iterations saw: a
    // residual that is small after scaling can hide a point far from the optimum.
    stats.kkt = status == QpStatus::Optimal ? certify(sol) : KktResiduals{};
    if (status == QpStatus::Optimal && !(stats.kkt.max() <= opt.kktTolerance))
      status = QpStatus::Inaccurate;
    sol.status = status;
    stats.rho = rhoBar;
    stats.solves = admmKkt.solves() + polishKkt.solves() - solvesBefore;
    if (status == QpStatus::Optimal) {
      // Learned only when far from the configured ρ (kRhoLearnRatio): near it, the configured
      // one was tuned for such problems, and a cold start from it polishes better.
      if (sol.iterations > 0)
        rhoStart = rhoBar > kRhoLearnRatio * opt.rho || rhoBar * kRhoLearnRatio < opt.rho ? rhoBar
                                                                                          : opt.rho;
      haveWarm = true;
      wsX = sol.x;
      wsYEq = sol.yEq;
      wsYIneq = sol.yIneq;
      wsYBound = sol.yBound;
    } else {
      haveWarm = false;
      rhoBar = rhoStart = opt.rho;
    }
  };

  // From a warm start the previous active set is often still right: one reduced solve
  // replaces the whole ADMM run.
  if (warm && opt.polish && wsActIneq.size() == static_cast<std::size_t>(data.mi) &&
      wsActBound.size() == static_cast<std::size_t>(n) && polish(sol, Guess::FromPrevious)) {
    stats.polished = true;
    finish(QpStatus::Optimal);
    return;
  }

  QpStatus failure = QpStatus::NumericalFailure;
  if (!factorAdmm(failure)) {
    writeAdmmSolution(sol);
    finish(failure);
    return;
  }

  double polishLevel = kFirstPolishLevel;
  int polishFailures = 0;
  bool triedFallback = false;
  const int maxIter = std::max(1, opt.maxIterations);
  for (int iter = 1; iter <= maxIter; ++iter) {
    bool checkNow = iter % kCheckInterval == 0 || iter == maxIter;
    // The infeasibility certificates compare iterates a whole check interval apart: single
    // steps oscillate too much for the certificate tests.
    if (iter % kCheckInterval == 1) {
      xPrev = x;
      yPrev = y;
    }
    admmStep();
    sol.iterations = iter;
    if (!checkNow) continue;

    computeResiduals();
    if (!std::isfinite(check.prim) || !std::isfinite(check.dual)) {
      writeAdmmSolution(sol);
      finish(QpStatus::NumericalFailure);
      return;
    }
    bool done = converged(opt.epsAbs, opt.epsRel);
    if (opt.polish && (done || converged(polishLevel, polishLevel) || iter == maxIter)) {
      // The first guess leaves out rows whose multiplier is within the residual level of
      // zero (see guessActiveSet()); when that fails, OSQP's plain guess is tried as well.
      if (polish(sol, Guess::FromIterate, done ? 0.0 : polishLevel) ||
          (!done && polish(sol, Guess::FromIterate, 0.0))) {
        stats.polished = true;
        finish(QpStatus::Optimal);
        return;
      }
      polishLevel *= 0.1;
      ++polishFailures;
      // ADMM identifies the active set slowly on degenerate or badly conditioned problems;
      // an interior-point solve converges there in a few tens of factorizations.
      if (!triedFallback &&
          (done || iter == maxIter || polishFailures >= kIpmAfterPolishFailures)) {
        triedFallback = true;
        if (fallback(sol)) {
          finish(QpStatus::Optimal);
          return;
        }
        if (!factorAdmm(failure)) {
          writeAdmmSolution(sol);
          finish(failure);
          return;
        }
      }
    }
    if (done) {
      writeAdmmSolution(sol);
      guessActiveSet();
      rememberActiveSet();
      finish(QpStatus::Optimal);
      return;
    }
    if (primalInfeasible()) {
      writeAdmmSolution(sol);
      writeConflict(sol);
      finish(QpStatus::Infeasible);
      return;
    }
    if (dualInfeasible()) {
      // Unbounded below: H is singular along a feasible descent direction. There is no
      // separate status for it; the fix is the same as for a non-convex H (regularize).
      writeAdmmSolution(sol);
      finish(QpStatus::NotConvex);
      return;
    }
    if (opt.adaptiveRho && iter % kAdaptInterval == 0 && adaptRho() && !factorAdmm(failure)) {
      writeAdmmSolution(sol);
      finish(failure);
      return;
    }
  }
  writeAdmmSolution(sol);
  finish(QpStatus::MaxIterations);
}

SparseQpSolver::SparseQpSolver() : SparseQpSolver(Options{}) {}

SparseQpSolver::SparseQpSolver(const Options& options) : impl_(std::make_unique<Impl>(options)) {}

SparseQpSolver::~SparseQpSolver() = default;

void SparseQpSolver::solve(const QpProblem& qp, QpSolution& solution) {
  try {
    impl_->solve(qp, solution);
  } catch (const std::exception&) {
    // Only allocation can throw in here; report it instead of unwinding into a control loop.
    impl_->admmKkt.clear();
    impl_->polishKkt.clear();
    impl_->haveWarm = false;
    impl_->data.clear();
    solution.status = QpStatus::NumericalFailure;
  }
}

void SparseQpSolver::reset() {
  // The learned first ρ survives: a contact change alters the problem little (see rhoStart).
  impl_->haveWarm = false;
  impl_->rhoBar = impl_->rhoStart;
}

const SparseQpSolver::Options& SparseQpSolver::options() const {
  return impl_->opt;
}

void SparseQpSolver::setOptions(const Options& options) {
  impl_->opt = options;
  impl_->rhoBar = impl_->rhoStart = options.rho;
}

const SparseQpSolver::Stats& SparseQpSolver::stats() const {
  return impl_->stats;
}

const Binding<SparseQpSolver::Options>& SparseQpSolver::Options::binding() {
  using O = Options;
  static const Binding<O> b = std::move(
      Binding<O>("sparse",
                 "ADMM (OSQP-style) on a sparse LDLT with polishing, for large block-sparse QPs")
          .field("max_iterations", &O::maxIterations,
                 {.doc = "ADMM iteration limit (then MaxIterations)", .min = 1.0})
          .field("eps_abs", &O::epsAbs,
                 {.doc = "absolute tolerance of the ADMM residuals", .min = 0.0})
          .field("eps_rel", &O::epsRel,
                 {.doc = "relative tolerance of the ADMM residuals (not both 0)", .min = 0.0})
          .field("rho", &O::rho,
                 positive("ADMM penalty of cold starts (a converged run's, when more than 10x "
                          "away, replaces it)"))
          .field("sigma", &O::sigma, positive("proximal regularization of x"))
          .field("alpha", &O::alpha,
                 {.doc = "over-relaxation",
                  .min = 0.0,
                  .max = 2.0,
                  .exclusiveMin = true,
                  .exclusiveMax = true})
          .field(
              "polish", &O::polish,
              {.doc = "refine to an exact active-set solution (and the interior-point fallback)"})
          .field("warm_start", &O::warmStart,
                 {.doc = "start from the previous solution when the sizes are unchanged"})
          .field("adaptive_rho", &O::adaptiveRho, {.doc = "adapt rho from the residual ratio"})
          .field("reuse_factorization", &O::reuseFactorization,
                 {.doc = "warm starts first try the previous polishing factorization"})
          .field("scaling_iterations", &O::scalingIterations,
                 {.doc = "Ruiz equilibration passes (0: none)", .min = 0.0})
          .field("kkt_tolerance", &O::kktTolerance,
                 {.doc = "optimal only when every KKT residual of the problem as given (relative: "
                         "stationarity, rows, signs, complementarity, duality gap) is at most "
                         "this, otherwise inaccurate; with polish off, raise it to what ADMM's "
                         "eps gives (about 1e-3)",
                  .min = 0.0,
                  .exclusiveMin = true}));
  return b;
}

SparseQpSolver::Options SparseQpSolver::Options::fromConfig(const ConfigNode& config) {
  Options o = binding().load(config);
  if (o.epsAbs == 0.0 && o.epsRel == 0.0) config.fail("eps_abs and eps_rel cannot both be 0");
  return o;
}

}  // namespace mrqp
