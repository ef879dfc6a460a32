// Tests of the sparse (ADMM + polishing) QP solver: random feasible QPs of every shape the
// generator makes, block-sparse problems, infeasible and invalid input, the multiplier sign
// convention, warm starting, pattern caching and allocation-free warm solves.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <vector>

#include "allocation_counter.hpp"
#include "mrqp/config/config.hpp"
#include "mrqp/error.hpp"
#include "random_qp.hpp"
#include "sparse_qp.hpp"

namespace mrqp {
namespace {

using testing::RandomQpOptions;

double kkt(const QpProblem& qp, const QpSolution& s) {
  return kktResiduals(qp, s).max();
}

double objectiveAt(const QpProblem& qp, const Eigen::VectorXd& x) {
  return 0.5 * x.dot(qp.H * x) + qp.g.dot(x);
}

// One family of random problems: `count` QPs with n drawn in [5, 200] and options from
// `shape`, all of which must be solved to the KKT tolerance and to the known optimum.
struct Family {
  unsigned seed;
  int count;
  bool degenerate, redundantEq, tightBounds;
  double maxActiveFraction;
  double logCondition;  // conditionNumber = 10^U(0, logCondition)
};

void solveFamily(const Family& f) {
  std::mt19937 rng(f.seed);
  SparseQpSolver solver;
  QpSolution sol;
  double worst = 0.0;
  int polished = 0;
  for (int k = 0; k < f.count; ++k) {
    RandomQpOptions o;
    o.n = std::uniform_int_distribution<int>(5, 200)(rng);
    o.numEq = std::uniform_int_distribution<int>(0, o.n / 3)(rng);
    o.numIneq = std::uniform_int_distribution<int>(0, 2 * o.n)(rng);
    o.activeFraction = std::uniform_real_distribution<double>(0.0, f.maxActiveFraction)(rng);
    o.degenerate = f.degenerate;
    o.redundantEq = f.redundantEq;
    o.tightBounds = f.tightBounds;
    o.conditionNumber =
        std::pow(10.0, std::uniform_real_distribution<double>(0.0, f.logCondition)(rng));
    Eigen::VectorXd optimum;
    QpProblem qp = testing::randomFeasibleQp(rng, o, optimum);
    solver.reset();
    solver.solve(qp, sol);
    const KktResiduals& kr = solver.stats().kkt;
    ASSERT_EQ(sol.status, QpStatus::Optimal)
        << "problem " << k << ": n=" << o.n << " me=" << o.numEq << " mi=" << o.numIneq << " ("
        << toString(sol.status) << ": stationarity " << kr.stationarity << ", equality "
        << kr.primalEquality << ", inequality " << kr.primalInequality << ", sign " << kr.dualSign
        << ", complementarity " << kr.complementarity << ", gap " << kr.dualityGap << "; polished "
        << solver.stats().polished << ", fallback " << solver.stats().fallback << ")";
    const double r = kkt(qp, sol);
    ASSERT_LE(r, 1e-6) << "problem " << k << ": n=" << o.n << " me=" << o.numEq
                       << " mi=" << o.numIneq;
    const double best = objectiveAt(qp, optimum);
    // Optimal means the optimum: the objective within 1e-7 (relative) of the known one.
    EXPECT_LE(std::abs(sol.objective - best), 1e-7 * (1.0 + std::abs(best))) << "problem " << k;
    EXPECT_NEAR(sol.objective, objectiveAt(qp, sol.x), 1e-9 * (1.0 + std::abs(best)));
    ASSERT_EQ(sol.yBound.size(), qp.numVariables());
    ASSERT_EQ(sol.yEq.size(), qp.numEqualities());
    ASSERT_EQ(sol.yIneq.size(), qp.numInequalities());
    EXPECT_TRUE(sol.conflict.empty());
    worst = std::max(worst, r);
    polished += solver.stats().polished;
  }
  ::testing::Test::RecordProperty("worst_kkt", std::to_string(worst));
  ::testing::Test::RecordProperty("polished", polished);
  std::printf("[ family seed %u ] %d QPs, worst KKT residual %.3g, %d polished\n", f.seed, f.count,
              worst, polished);
}

// ---- accuracy on random feasible QPs (1000 in all) ------------------------------------------

TEST(SparseQp, RandomFeasiblePlain) {
  solveFamily({101, 250, false, false, false, 0.5, 3.0});
}
TEST(SparseQp, RandomFeasibleDegenerate) {
  solveFamily({202, 250, true, false, false, 0.6, 3.0});
}
TEST(SparseQp, RandomFeasibleRedundantTight) {
  solveFamily({303, 250, false, true, true, 0.5, 3.0});
}
TEST(SparseQp, RandomFeasibleEverythingIllConditioned) {
  solveFamily({404, 250, true, true, true, 0.6, 4.0});
}

TEST(SparseQp, BlockSparseProblems) {
  SparseQpSolver solver;
  QpSolution sol;
  for (int entities : {2, 3, 4}) {
    for (int n : {150, 200, 300, 400}) {
      std::mt19937 rng(static_cast<unsigned>(7 * entities + n));
      QpProblem qp = testing::blockSparseQp(rng, entities, n / entities);
      solver.reset();
      solver.solve(qp, sol);
      ASSERT_EQ(sol.status, QpStatus::Optimal) << entities << " entities, n=" << n;
      EXPECT_LE(kkt(qp, sol), 1e-6) << entities << " entities, n=" << n;
      EXPECT_TRUE(solver.stats().polished);
    }
  }
}

// ---- the multiplier sign convention ---------------------------------------------------------

TEST(SparseQp, SignConventionMatchesQpProblem) {
  // min ½|x|² with x0 ≥ 1 (a bound, lower side active), x1 ≤ −1 (an inequality row, upper
  // side active) and x2 = 2 (an equality): each multiplier is known in closed form.
  QpProblem qp;
  qp.resize(3, 1, 1);
  qp.H.setIdentity();
  qp.g.setZero();
  qp.xl[0] = 1.0;
  qp.C(0, 1) = 1.0;
  qp.u[0] = -1.0;
  qp.A(0, 2) = 1.0;
  qp.b[0] = 2.0;
  SparseQpSolver solver;
  QpSolution sol;
  solver.solve(qp, sol);
  ASSERT_EQ(sol.status, QpStatus::Optimal);
  EXPECT_NEAR(sol.x[0], 1.0, 1e-9);
  EXPECT_NEAR(sol.x[1], -1.0, 1e-9);
  EXPECT_NEAR(sol.x[2], 2.0, 1e-9);
  // H x + g + Aᵀy + Cᵀz + w = 0: lower side active → negative, upper side → positive.
  EXPECT_NEAR(sol.yBound[0], -1.0, 1e-9);
  EXPECT_NEAR(sol.yIneq[0], 1.0, 1e-9);
  EXPECT_NEAR(sol.yEq[0], -2.0, 1e-9);
  EXPECT_EQ(sol.yBound[1], 0.0);
  EXPECT_EQ(sol.yBound[2], 0.0);
  EXPECT_NEAR(sol.objective, 0.5 * (1.0 + 1.0 + 4.0), 1e-9);
  EXPECT_LE(kkt(qp, sol), 1e-12);
}

// ---- infeasible problems --------------------------------------------------------------------

bool validRef(const QpProblem& qp, const QpRowRef& r) {
  switch (r.kind) {
    case QpRowRef::Kind::Equality:
      return r.index >= 0 && r.index < qp.numEqualities();
    case QpRowRef::Kind::Inequality:
      return r.index >= 0 && r.index < qp.numInequalities();
    case QpRowRef::Kind::Bound:
      return r.index >= 0 && r.index < qp.numVariables();
  }
  return false;
}

TEST(SparseQp, RandomInfeasibleAreNeverOptimal) {
  std::mt19937 rng(55);
  SparseQpSolver solver;
  QpSolution sol;
  int infeasible = 0;
  const int count = 200;
  for (int k = 0; k < count; ++k) {
    const int n = std::uniform_int_distribution<int>(2, 120)(rng);
    QpProblem qp = testing::randomInfeasibleQp(rng, n);
    solver.solve(qp, sol);  // also checks that nothing carries over from the last problem
    ASSERT_NE(sol.status, QpStatus::Optimal) << "problem " << k << ", n=" << n;
    if (sol.status == QpStatus::Infeasible) {
      ++infeasible;
      EXPECT_FALSE(sol.conflict.empty()) << "problem " << k;
      for (const QpRowRef& r : sol.conflict) EXPECT_TRUE(validRef(qp, r)) << "problem " << k;
    }
  }
  // ADMM's certificate converges slowly when the gap is small relative to the data; with
  // the default iteration limit it is found for all but a few (the rest stop at the limit).
  EXPECT_GE(infeasible, count * 97 / 100);
  std::printf("[ infeasible ] %d of %d certified\n", infeasible, count);
}

TEST(SparseQp, ConflictNamesTheContradictoryRows) {
  // x0 + x1 ≥ 3 with x0 ≤ 1 and x1 ≤ 1, plus an unrelated feasible row on x2.
  QpProblem qp;
  qp.resize(3, 0, 2);
  qp.H.setIdentity();
  qp.C.row(0) << 1.0, 1.0, 0.0;
  qp.l[0] = 3.0;
  qp.C.row(1) << 0.0, 0.0, 1.0;
  qp.l[1] = -1.0;
  qp.u[1] = 1.0;
  qp.xu[0] = 1.0;
  qp.xu[1] = 1.0;
  SparseQpSolver solver;
  QpSolution sol;
  solver.solve(qp, sol);
  ASSERT_EQ(sol.status, QpStatus::Infeasible);
  auto has = [&](QpRowRef::Kind kind, Eigen::Index index, bool upper) {
    return std::any_of(sol.conflict.begin(), sol.conflict.end(), [&](const QpRowRef& r) {
      return r.kind == kind && r.index == index && r.upper == upper;
    });
  };
  EXPECT_TRUE(has(QpRowRef::Kind::Inequality, 0, false));
  EXPECT_TRUE(has(QpRowRef::Kind::Bound, 0, true));
  EXPECT_TRUE(has(QpRowRef::Kind::Bound, 1, true));
  EXPECT_FALSE(has(QpRowRef::Kind::Inequality, 1, false));
  EXPECT_FALSE(has(QpRowRef::Kind::Inequality, 1, true));
  EXPECT_EQ(sol.conflict.size(), 3u);
}

TEST(SparseQp, InconsistentEqualitiesAreInfeasible) {
  QpProblem qp;
  qp.resize(2, 2, 0);
  qp.H.setIdentity();
  qp.A << 1.0, 1.0, 2.0, 2.0;
  qp.b << 1.0, 3.0;
  SparseQpSolver solver;
  QpSolution sol;
  solver.solve(qp, sol);
  ASSERT_EQ(sol.status, QpStatus::Infeasible);
  ASSERT_EQ(sol.conflict.size(), 2u);
  for (const QpRowRef& r : sol.conflict) EXPECT_EQ(r.kind, QpRowRef::Kind::Equality);
}

// ---- invalid input --------------------------------------------------------------------------

QpProblem smallValidQp() {
  std::mt19937 rng(3);
  RandomQpOptions o;
  o.n = 6;
  o.numEq = 1;
  o.numIneq = 5;
  return testing::randomFeasibleQp(rng, o);
}

TEST(SparseQp, InvalidInputIsReportedNotThrown) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<QpProblem> bad;
  auto add = [&](auto edit) {
    QpProblem qp = smallValidQp();
    edit(qp);
    bad.push_back(qp);
  };
  add([&](QpProblem& qp) { qp.H(1, 2) = qp.H(2, 1) = nan; });
  add([&](QpProblem& qp) { qp.H(0, 0) = kInf; });
  add([&](QpProblem& qp) { qp.g[3] = nan; });
  add([&](QpProblem& qp) { qp.A(0, 1) = nan; });
  add([&](QpProblem& qp) { qp.b[0] = kInf; });
  add([&](QpProblem& qp) { qp.C(2, 4) = -kInf; });
  add([&](QpProblem& qp) { qp.l[1] = nan; });
  add([&](QpProblem& qp) { qp.xu[2] = nan; });
  add([&](QpProblem& qp) { qp.l[0] = 1.0, qp.u[0] = 0.0; });    // l > u
  add([&](QpProblem& qp) { qp.xl[1] = 2.0, qp.xu[1] = 1.0; });  // xl > xu
  add([&](QpProblem& qp) { qp.l[0] = kInf, qp.u[0] = kInf; });  // unreachable side
  add([&](QpProblem& qp) { qp.H(0, 1) += 1.0; });               // not symmetric
  add([&](QpProblem& qp) { qp.g.resize(5); });                  // size mismatches
  add([&](QpProblem& qp) { qp.b.resize(2); });
  add([&](QpProblem& qp) { qp.C.conservativeResize(5, 5); });
  add([&](QpProblem& qp) { qp.xl.resize(3); });
  add([&](QpProblem& qp) { qp.H.conservativeResize(6, 5); });
  SparseQpSolver solver;
  QpSolution sol;
  for (std::size_t k = 0; k < bad.size(); ++k) {
    EXPECT_NO_THROW(solver.solve(bad[k], sol));
    EXPECT_EQ(sol.status, QpStatus::InvalidInput) << "case " << k;
    // A valid problem right after is solved normally: no stale state.
    QpProblem good = smallValidQp();
    solver.solve(good, sol);
    EXPECT_EQ(sol.status, QpStatus::Optimal) << "after case " << k;
  }
}

TEST(SparseQp, NonConvexAndUnboundedAreNotOptimal) {
  SparseQpSolver solver;
  QpSolution sol;
  QpProblem indefinite;
  indefinite.resize(2, 0, 0);
  indefinite.H << 1.0, 0.0, 0.0, -1.0;
  indefinite.g << 1.0, 1.0;
  solver.solve(indefinite, sol);
  EXPECT_EQ(sol.status, QpStatus::NotConvex);

  // Positive semi-definite H with a descent direction along its null space.
  QpProblem unbounded;
  unbounded.resize(2, 0, 1);
  unbounded.H << 1.0, 0.0, 0.0, 0.0;
  unbounded.g << 0.0, -1.0;
  unbounded.C << 1.0, 0.0;
  unbounded.l << -1.0;
  unbounded.u << 1.0;
  solver.solve(unbounded, sol);
  EXPECT_NE(sol.status, QpStatus::Optimal);
}

TEST(SparseQp, SemidefiniteHessianWithBoundedDirections) {
  // H = 0 on x1 but the bounds keep the problem bounded: an LP-like variable.
  QpProblem qp;
  qp.resize(2, 0, 1);
  qp.H << 2.0, 0.0, 0.0, 0.0;
  qp.g << -2.0, 1.0;
  qp.C << 1.0, 1.0;
  qp.l << -kInf;
  qp.u << 3.0;
  qp.xl << -kInf, -1.0;
  qp.xu << kInf, 5.0;
  SparseQpSolver solver;
  QpSolution sol;
  solver.solve(qp, sol);
  ASSERT_EQ(sol.status, QpStatus::Optimal);
  EXPECT_NEAR(sol.x[0], 1.0, 1e-8);
  EXPECT_NEAR(sol.x[1], -1.0, 1e-8);
  EXPECT_LE(kkt(qp, sol), 1e-9);
}

TEST(SparseQp, EdgeShapes) {
  SparseQpSolver solver;
  QpSolution sol;
  QpProblem empty;
  empty.resize(0, 0, 0);
  solver.solve(empty, sol);
  EXPECT_EQ(sol.status, QpStatus::Optimal);
  EXPECT_EQ(sol.x.size(), 0);

  QpProblem unconstrained;
  unconstrained.resize(3, 0, 0);
  unconstrained.H = Eigen::Vector3d(1.0, 2.0, 4.0).asDiagonal();
  unconstrained.g << -1.0, -2.0, -4.0;
  solver.solve(unconstrained, sol);
  ASSERT_EQ(sol.status, QpStatus::Optimal);
  EXPECT_LE((sol.x - Eigen::Vector3d::Ones()).norm(), 1e-9);

  QpProblem freeRows = smallValidQp();
  freeRows.C.conservativeResize(freeRows.C.rows() + 1, Eigen::NoChange);
  freeRows.C.row(freeRows.C.rows() - 1).setOnes();
  freeRows.l.conservativeResize(freeRows.C.rows());
  freeRows.u.conservativeResize(freeRows.C.rows());
  freeRows.l[freeRows.C.rows() - 1] = -kInf;
  freeRows.u[freeRows.C.rows() - 1] = kInf;
  solver.solve(freeRows, sol);
  ASSERT_EQ(sol.status, QpStatus::Optimal);
  EXPECT_EQ(sol.yIneq[freeRows.C.rows() - 1], 0.0);
  EXPECT_LE(kkt(freeRows, sol), 1e-9);
}

// ---- warm start, reset, pattern cache ----------------------------------------------------------

TEST(SparseQp, WarmStartMatchesColdStartOnSequences) {
  for (int n : {70, 130}) {
    std::mt19937 rng(static_cast<unsigned>(n));
    std::vector<QpProblem> seq = n == 70 ? testing::wbcSequence(rng, 70, 8, 100, 25, 120)
                                         : testing::wbcSequence(rng, 130, 16, 180, 45, 60);
    SparseQpSolver warm;
    SparseQpSolver::Options coldOptions;
    coldOptions.warmStart = false;
    SparseQpSolver cold(coldOptions);
    QpSolution ws, cs;
    int warmPolishedAtOnce = 0, reused = 0;
    long warmIterations = 0, coldIterations = 0;
    for (std::size_t k = 0; k < seq.size(); ++k) {
      warm.solve(seq[k], ws);
      cold.solve(seq[k], cs);
      ASSERT_EQ(ws.status, QpStatus::Optimal) << "n=" << n << " step " << k;
      ASSERT_EQ(cs.status, QpStatus::Optimal) << "n=" << n << " step " << k;
      EXPECT_LE(kkt(seq[k], ws), 1e-6);
      EXPECT_LE(kkt(seq[k], cs), 1e-6);
      // H ≻ 0: the optimum is unique, so both must find the same point.
      EXPECT_LE((ws.x - cs.x).norm(), 1e-6 * (1.0 + cs.x.norm())) << "n=" << n << " step " << k;
      EXPECT_NEAR(ws.objective, cs.objective, 1e-8 * (1.0 + std::abs(cs.objective)));
      if (k > 0) {
        EXPECT_TRUE(warm.stats().warmStarted);
      }
      EXPECT_FALSE(cold.stats().warmStarted);
      warmPolishedAtOnce += k > 0 && ws.iterations == 0;
      reused += warm.stats().factorizationsReused;
      EXPECT_EQ(cold.stats().factorizationsReused, 0);
      warmIterations += ws.iterations;
      coldIterations += cs.iterations;
    }
    // Along a slowly varying sequence the previous active set is usually still right.
    EXPECT_GE(warmPolishedAtOnce, static_cast<int>(seq.size()) / 2) << "n=" << n;
    EXPECT_LT(warmIterations, coldIterations / 4) << "n=" << n;
    // ... and its polishing factorization, as a preconditioner of the new data.
    EXPECT_GE(reused, static_cast<int>(seq.size()) / 2) << "n=" << n;
  }
}

TEST(SparseQp, WarmStartWithoutFactorizationReuse) {
  std::mt19937 rng(77);
  std::vector<QpProblem> seq = testing::wbcSequence(rng, 40, 6, 50, 12, 40);
  SparseQpSolver::Options o;
  o.reuseFactorization = false;
  SparseQpSolver solver(o);
  QpSolution sol;
  for (const QpProblem& qp : seq) {
    solver.solve(qp, sol);
    ASSERT_EQ(sol.status, QpStatus::Optimal);
    EXPECT_LE(kkt(qp, sol), 1e-6);
    EXPECT_EQ(solver.stats().factorizationsReused, 0);
  }
}

TEST(SparseQp, BlockSparseSequenceWarmStarts) {
  // A block-sparse problem whose data drift: the cost and the sides move a little per step.
  std::mt19937 rng(88);
  QpProblem base = testing::blockSparseQp(rng, 3, 60);
  SparseQpSolver warm;
  SparseQpSolver::Options coldOptions;
  coldOptions.warmStart = false;
  SparseQpSolver cold(coldOptions);
  QpSolution ws, cs;
  std::normal_distribution<double> noise(0.0, 1e-3);
  QpProblem qp = base;
  for (int k = 0; k < 20; ++k) {
    for (Eigen::Index j = 0; j < qp.g.size(); ++j) qp.g[j] += noise(rng);
    warm.solve(qp, ws);
    cold.solve(qp, cs);
    ASSERT_EQ(ws.status, QpStatus::Optimal) << "step " << k;
    ASSERT_EQ(cs.status, QpStatus::Optimal) << "step " << k;
    EXPECT_LE(kkt(qp, ws), 1e-6);
    EXPECT_LE((ws.x - cs.x).norm(), 1e-6 * (1.0 + cs.x.norm())) << "step " << k;
  }
}

TEST(SparseQp, ResetForgetsTheWarmStart) {
  std::mt19937 rng(9);
  std::vector<QpProblem> seq = testing::wbcSequence(rng, 30, 4, 40, 10, 3);
  SparseQpSolver solver;
  QpSolution sol;
  solver.solve(seq[0], sol);
  solver.solve(seq[1], sol);
  EXPECT_TRUE(solver.stats().warmStarted);
  solver.reset();
  solver.solve(seq[2], sol);
  EXPECT_FALSE(solver.stats().warmStarted);
  EXPECT_EQ(sol.status, QpStatus::Optimal);
  EXPECT_GT(sol.iterations, 0);
}

TEST(SparseQp, PatternIsCachedAndSubsetsReuseIt) {
  std::mt19937 rng(21);
  QpProblem qp = testing::blockSparseQp(rng, 3, 30);
  SparseQpSolver solver;
  QpSolution sol;
  solver.solve(qp, sol);
  EXPECT_TRUE(solver.stats().newPattern);
  solver.reset();
  solver.solve(qp, sol);
  EXPECT_FALSE(solver.stats().newPattern);

  // An entry that becomes exactly zero keeps the pattern (stored as an explicit zero).
  QpProblem fewer = qp;
  Eigen::Index row = 0, col = 0;
  fewer.C.cwiseAbs().maxCoeff(&row, &col);
  fewer.C(row, col) = 0.0;
  solver.solve(fewer, sol);
  EXPECT_FALSE(solver.stats().newPattern);
  ASSERT_EQ(sol.status, QpStatus::Optimal);
  EXPECT_LE(kkt(fewer, sol), 1e-6);

  // A new entry (coupling two blocks) forces a new analysis, and the result is still right.
  QpProblem more = qp;
  more.H(0, qp.numVariables() - 1) = more.H(qp.numVariables() - 1, 0) = 0.05;
  solver.solve(more, sol);
  EXPECT_TRUE(solver.stats().newPattern);
  ASSERT_EQ(sol.status, QpStatus::Optimal);
  EXPECT_LE(kkt(more, sol), 1e-6);

  // So does a change of which variables are bounded.
  QpProblem bounded = qp;
  bounded.xl[1] = -100.0;
  solver.solve(bounded, sol);
  EXPECT_TRUE(solver.stats().newPattern);
  EXPECT_EQ(sol.status, QpStatus::Optimal);
}

TEST(SparseQp, WarmSolveWithUnchangedActiveSetAllocatesNothing) {
  std::mt19937 rng(17);
  std::vector<QpProblem> seq = testing::wbcSequence(rng, 40, 6, 50, 12, 2);
  SparseQpSolver solver;
  QpSolution sol;
  solver.solve(seq[0], sol);
  solver.solve(seq[0], sol);  // same problem: the previous active set is right again
  ASSERT_EQ(sol.status, QpStatus::Optimal);
  long allocations = 0;
  {
    testing::AllocationCounter counter;
    solver.solve(seq[0], sol);
    allocations = counter.count();
  }
  EXPECT_EQ(sol.status, QpStatus::Optimal);
  EXPECT_EQ(sol.iterations, 0);
  EXPECT_EQ(allocations, 0);
}

// ---- options --------------------------------------------------------------------------------

TEST(SparseQp, OptionsFromConfig) {
  ConfigNode c = ConfigNode::loadString(
      "max_iterations: 50\neps_abs: 1e-4\neps_rel: 1e-3\nrho: 0.5\nsigma: 1e-5\n"
      "polish: false\nwarm_start: false\nadaptive_rho: false\nalpha: 1.2\n"
      "scaling_iterations: 3\nreuse_factorization: false\n");
  SparseQpSolver::Options o = SparseQpSolver::Options::fromConfig(c);
  EXPECT_EQ(o.maxIterations, 50);
  EXPECT_DOUBLE_EQ(o.epsAbs, 1e-4);
  EXPECT_DOUBLE_EQ(o.epsRel, 1e-3);
  EXPECT_DOUBLE_EQ(o.rho, 0.5);
  EXPECT_DOUBLE_EQ(o.sigma, 1e-5);
  EXPECT_FALSE(o.polish);
  EXPECT_FALSE(o.warmStart);
  EXPECT_FALSE(o.adaptiveRho);
  EXPECT_DOUBLE_EQ(o.alpha, 1.2);
  EXPECT_EQ(o.scalingIterations, 3);
  EXPECT_FALSE(o.reuseFactorization);

  SparseQpSolver::Options d = SparseQpSolver::Options::fromConfig(ConfigNode());
  EXPECT_TRUE(d.polish);
  EXPECT_TRUE(d.warmStart);
  EXPECT_TRUE(d.adaptiveRho);

  EXPECT_THROW(SparseQpSolver::Options::fromConfig(ConfigNode::loadString("rho: -1\n")),
               ConfigError);
  EXPECT_THROW(SparseQpSolver::Options::fromConfig(ConfigNode::loadString("alpha: 2.5\n")),
               ConfigError);
  EXPECT_THROW(SparseQpSolver::Options::fromConfig(ConfigNode::loadString("max_iterations: 0\n")),
               ConfigError);
  EXPECT_THROW(SparseQpSolver::Options::fromConfig(ConfigNode::loadString("polish: maybe\n")),
               ConfigError);
}

// A random feasible QP of 30 variables, 4 equalities and 40 inequalities, κ(H) = 100: one
// that ADMM alone solves to its tolerance.
QpProblem smallWellConditionedQp(std::mt19937& rng) {
  RandomQpOptions ro;
  ro.n = 30;
  ro.numEq = 4;
  ro.numIneq = 40;
  ro.conditionNumber = 1e2;
  return testing::randomFeasibleQp(rng, ro);
}

TEST(SparseQp, WithoutPolishingAdmmMeetsItsTolerance) {
  std::mt19937 rng(31);
  SparseQpSolver::Options o;
  o.polish = false;
  o.epsAbs = o.epsRel = 1e-6;
  o.kktTolerance = 1e-3;  // what ADMM alone is held to (Optimal is judged on the given problem)
  o.maxIterations = 20000;
  SparseQpSolver solver(o);
  QpSolution sol;
  for (int k = 0; k < 20; ++k) {
    const QpProblem qp = smallWellConditionedQp(rng);
    solver.reset();
    solver.solve(qp, sol);
    ASSERT_EQ(sol.status, QpStatus::Optimal);
    EXPECT_FALSE(solver.stats().polished);
    EXPECT_LE(kkt(qp, sol), 1e-3);
  }
}

// ADMM alone reaches its own tolerance in its scaled terms; judged on the problem as given
// with the default tolerance, that is not the optimum, and the status says so.
TEST(SparseQp, AnUnpolishedPointIsInaccurateNotOptimal) {
  std::mt19937 rng(31);
  SparseQpSolver::Options o;
  o.polish = false;
  SparseQpSolver solver(o);
  QpSolution sol;
  int inaccurate = 0;
  for (int k = 0; k < 20; ++k) {
    const QpProblem qp = smallWellConditionedQp(rng);
    solver.reset();
    solver.solve(qp, sol);
    ASSERT_TRUE(sol.status == QpStatus::Optimal || sol.status == QpStatus::Inaccurate)
        << toString(sol.status);
    const double r = kkt(qp, sol);
    if (sol.status == QpStatus::Inaccurate) {
      ++inaccurate;
      EXPECT_GT(r, o.kktTolerance);
      EXPECT_NEAR(solver.stats().kkt.max(), r, 1e-12 + 1e-9 * r);
    } else {
      EXPECT_LE(r, o.kktTolerance);
    }
  }
  EXPECT_GT(inaccurate, 10);
  EXPECT_STREQ(toString(QpStatus::Inaccurate), "inaccurate");
}

TEST(SparseQp, IterationLimitIsReported) {
  std::mt19937 rng(41);
  RandomQpOptions ro;
  ro.n = 60;
  ro.numEq = 5;
  ro.numIneq = 100;
  QpProblem qp = testing::randomFeasibleQp(rng, ro);
  SparseQpSolver::Options o;
  o.maxIterations = 3;
  o.polish = false;
  SparseQpSolver solver(o);
  QpSolution sol;
  solver.solve(qp, sol);
  EXPECT_EQ(sol.status, QpStatus::MaxIterations);
  EXPECT_EQ(sol.iterations, 3);
}

}  // namespace
}  // namespace mrqp

namespace mrqp {
namespace {

// A right-hand side so large that the solution overflows: whatever the solver reaches, it
// never reports it as optimal (it used to say optimal with objective -nan).
TEST(SparseQp, NeverOptimalWithANonFiniteAnswer) {
  for (double huge : {1e200, 1e300, 1.7e308}) {
    QpProblem qp;
    qp.resize(2, 1, 0);
    qp.H.setIdentity();
    qp.g.setZero();
    qp.A << 1, 1;
    qp.b << huge;
    SparseQpSolver solver;
    QpSolution sol;
    solver.solve(qp, sol);
    if (sol.status == QpStatus::Optimal) {
      EXPECT_TRUE(std::isfinite(sol.objective)) << huge;
      EXPECT_TRUE(sol.x.allFinite()) << huge;
      EXPECT_LE(kkt(qp, sol), 1e-6 * huge) << huge;
    }
  }
}

}  // namespace
}  // namespace mrqp
