// Tests of the dense dual active-set QP solver: random feasible and infeasible QPs, invalid
// and non-convex input, degenerate structure, warm starting and allocation-free solves.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <vector>

#include "allocation_counter.hpp"
#include "dense_active_set.hpp"
#include "mrqp/config/config.hpp"
#include "mrqp/error.hpp"
#include "mrqp/plugin/registry.hpp"
#include "random_qp.hpp"

namespace mrqp {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::AllocationCounter;
using testing::RandomQpOptions;

constexpr double kKktTol = 1e-8;

double kktMax(const QpProblem& qp, const QpSolution& s) {
  return kktResiduals(qp, s).max();
}

// The conflict rows alone (with H = I, g = 0) must already be infeasible.
QpProblem conflictSubproblem(const QpProblem& qp, const std::vector<QpRowRef>& conflict) {
  const Eigen::Index n = qp.numVariables();
  std::vector<Eigen::Index> eqRows, ineqRows;
  std::vector<bool> bounded(static_cast<std::size_t>(n), false);
  for (const QpRowRef& ref : conflict) {
    switch (ref.kind) {
      case QpRowRef::Kind::Equality:
        eqRows.push_back(ref.index);
        break;
      case QpRowRef::Kind::Inequality:
        ineqRows.push_back(ref.index);
        break;
      case QpRowRef::Kind::Bound:
        bounded[static_cast<std::size_t>(ref.index)] = true;
        break;
    }
  }
  std::sort(eqRows.begin(), eqRows.end());
  eqRows.erase(std::unique(eqRows.begin(), eqRows.end()), eqRows.end());
  std::sort(ineqRows.begin(), ineqRows.end());
  ineqRows.erase(std::unique(ineqRows.begin(), ineqRows.end()), ineqRows.end());
  QpProblem sub;
  sub.resize(n, static_cast<Eigen::Index>(eqRows.size()),
             static_cast<Eigen::Index>(ineqRows.size()));
  sub.H.setIdentity();
  for (std::size_t k = 0; k < eqRows.size(); ++k) {
    sub.A.row(static_cast<Eigen::Index>(k)) = qp.A.row(eqRows[k]);
    sub.b[static_cast<Eigen::Index>(k)] = qp.b[eqRows[k]];
  }
  for (std::size_t k = 0; k < ineqRows.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    sub.C.row(i) = qp.C.row(ineqRows[k]);
    sub.l[i] = qp.l[ineqRows[k]];
    sub.u[i] = qp.u[ineqRows[k]];
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    if (!bounded[static_cast<std::size_t>(j)]) continue;
    sub.xl[j] = qp.xl[j];
    sub.xu[j] = qp.xu[j];
  }
  return sub;
}

bool validConflict(const QpProblem& qp, const std::vector<QpRowRef>& conflict) {
  for (const QpRowRef& ref : conflict) {
    const Eigen::Index limit = ref.kind == QpRowRef::Kind::Equality     ? qp.numEqualities()
                               : ref.kind == QpRowRef::Kind::Inequality ? qp.numInequalities()
                                                                        : qp.numVariables();
    if (ref.index < 0 || ref.index >= limit) return false;
  }
  return true;
}

RandomQpOptions randomOptions(std::mt19937& rng, int n) {
  RandomQpOptions o;
  o.n = n;
  o.numEq = std::uniform_int_distribution<int>(0, std::max(0, n / 3))(rng);
  o.numIneq = std::uniform_int_distribution<int>(0, 2 * n)(rng);
  o.activeFraction = std::uniform_real_distribution<double>(0.0, 0.6)(rng);
  std::bernoulli_distribution flag(0.35);
  o.degenerate = flag(rng);
  o.redundantEq = flag(rng);
  o.tightBounds = flag(rng);
  o.conditionNumber = std::pow(10.0, std::uniform_real_distribution<double>(0.0, 6.0)(rng));
  return o;
}

int randomSize(std::mt19937& rng) {
  const double p = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
  if (p < 0.85) return std::uniform_int_distribution<int>(5, 50)(rng);
  if (p < 0.97) return std::uniform_int_distribution<int>(51, 120)(rng);
  return std::uniform_int_distribution<int>(121, 200)(rng);
}

// ---- random feasible problems ------------------------------------------------------------

TEST(DenseActiveSet, RandomFeasibleProblemsAreSolvedToKktTolerance) {
  std::mt19937 rng(20240611);
  const int numProblems = 1200;
  double worstKkt = 0.0, worstX = 0.0;
  int optimal = 0;
  for (int k = 0; k < numProblems; ++k) {
    const int n = randomSize(rng);
    RandomQpOptions o = randomOptions(rng, n);
    VectorXd optimum;
    QpProblem qp = testing::randomFeasibleQp(rng, o, optimum);
    DenseActiveSetSolver::Options so;
    so.warmStart = (k % 2) == 0;
    so.feasibilityTolerance = (k % 3) == 0 ? 1e-10 : 1e-9;
    DenseActiveSetSolver solver(so);
    QpSolution sol;
    solver.solve(qp, sol);
    ASSERT_EQ(sol.status, QpStatus::Optimal)
        << "problem " << k << " n=" << n << " me=" << qp.numEqualities()
        << " mi=" << qp.numInequalities() << " degenerate=" << o.degenerate
        << " redundant=" << o.redundantEq << " tight=" << o.tightBounds
        << " cond=" << o.conditionNumber;
    const double kkt = kktMax(qp, sol);
    EXPECT_LE(kkt, kKktTol) << "problem " << k << " n=" << n;
    worstKkt = std::max(worstKkt, kkt);
    // H ≻ 0 makes the optimum unique; its accuracy is limited by the conditioning of H.
    const double xErr =
        (sol.x - optimum).lpNorm<Eigen::Infinity>() / (1.0 + optimum.lpNorm<Eigen::Infinity>());
    EXPECT_LE(xErr, 1e-6 * std::max(1.0, o.conditionNumber / 1e3)) << "problem " << k;
    worstX = std::max(worstX, xErr);
    ++optimal;
    if (so.warmStart) {
      // Same problem again: the previous active set is optimal and must be accepted as is.
      QpSolution again;
      solver.solve(qp, again);
      ASSERT_EQ(again.status, QpStatus::Optimal) << "problem " << k;
      EXPECT_TRUE(solver.lastStats().warmAccepted) << "problem " << k;
      EXPECT_LE(kktMax(qp, again), kKktTol) << "problem " << k;
      EXPECT_LE((again.x - sol.x).lpNorm<Eigen::Infinity>(),
                1e-8 * (1.0 + sol.x.lpNorm<Eigen::Infinity>()));
    }
  }
  EXPECT_EQ(optimal, numProblems);
  RecordProperty("worst_kkt", std::to_string(worstKkt));
  std::printf("[ info ] %d random QPs, worst KKT residual %.3e, worst x error %.3e\n", numProblems,
              worstKkt, worstX);
}

TEST(DenseActiveSet, BadlyScaledProblemsAreSolved) {
  // Tolerances are relative: scaling the cost and individual rows must not matter.
  std::mt19937 rng(4242);
  std::uniform_real_distribution<double> exponent(-1.0, 1.0);
  double worstKkt = 0.0;
  for (int k = 0; k < 300; ++k) {
    RandomQpOptions o = randomOptions(rng, std::uniform_int_distribution<int>(5, 60)(rng));
    o.conditionNumber = std::min(o.conditionNumber, 1e6);
    QpProblem qp = testing::randomFeasibleQp(rng, o);
    const double costScale = std::pow(10.0, 3.0 * exponent(rng));
    qp.H *= costScale;
    qp.g *= costScale;
    for (Eigen::Index i = 0; i < qp.numInequalities(); ++i) {
      const double s = std::pow(10.0, 2.0 * exponent(rng));
      qp.C.row(i) *= s;
      qp.l[i] *= s;
      qp.u[i] *= s;
    }
    for (Eigen::Index i = 0; i < qp.numEqualities(); ++i) {
      const double s = std::pow(10.0, 2.0 * exponent(rng));
      qp.A.row(i) *= s;
      qp.b[i] *= s;
    }
    DenseActiveSetSolver solver;
    QpSolution sol;
    solver.solve(qp, sol);
    ASSERT_EQ(sol.status, QpStatus::Optimal) << "problem " << k;
    const double kkt = kktMax(qp, sol);
    EXPECT_LE(kkt, kKktTol) << "problem " << k << " cost scale " << costScale;
    worstKkt = std::max(worstKkt, kkt);
  }
  std::printf("[ info ] 300 scaled QPs, worst KKT residual %.3e\n", worstKkt);
}

TEST(DenseActiveSet, BlockSparseProblemsAreSolved) {
  std::mt19937 rng(7);
  for (int entities = 1; entities <= 3; ++entities) {
    QpProblem qp = testing::blockSparseQp(rng, entities, 40);
    DenseActiveSetSolver solver;
    QpSolution sol;
    solver.solve(qp, sol);
    ASSERT_EQ(sol.status, QpStatus::Optimal) << entities;
    EXPECT_LE(kktMax(qp, sol), kKktTol);
  }
}

// ---- infeasible problems -----------------------------------------------------------------

TEST(DenseActiveSet, InfeasibleProblemsReportAConflict) {
  std::mt19937 rng(99);
  const int numProblems = 300;
  for (int k = 0; k < numProblems; ++k) {
    const int n = std::uniform_int_distribution<int>(2, 60)(rng);
    QpProblem qp = testing::randomInfeasibleQp(rng, n);
    DenseActiveSetSolver::Options so;
    so.warmStart = (k % 2) == 0;
    DenseActiveSetSolver solver(so);
    QpSolution sol;
    solver.solve(qp, sol);
    ASSERT_EQ(sol.status, QpStatus::Infeasible) << "problem " << k << " n=" << n;
    ASSERT_FALSE(sol.conflict.empty()) << "problem " << k;
    ASSERT_TRUE(validConflict(qp, sol.conflict)) << "problem " << k;
    // The reported rows alone are contradictory.
    QpProblem sub = conflictSubproblem(qp, sol.conflict);
    DenseActiveSetSolver subSolver;
    QpSolution subSol;
    subSolver.solve(sub, subSol);
    EXPECT_EQ(subSol.status, QpStatus::Infeasible)
        << "problem " << k << ": conflict of " << sol.conflict.size() << " rows is feasible";
  }
}

TEST(DenseActiveSet, InconsistentEqualitiesAreInfeasible) {
  QpProblem qp;
  qp.resize(3, 3, 0);
  qp.H.setIdentity();
  qp.A << 1, 0, 0, 0, 1, 0, 1, 1, 0;
  qp.b << 1, 2, 4;  // row 3 = row 1 + row 2 needs b = 3
  DenseActiveSetSolver solver;
  QpSolution sol;
  solver.solve(qp, sol);
  ASSERT_EQ(sol.status, QpStatus::Infeasible);
  EXPECT_EQ(sol.conflict.size(), 3u);
  for (const QpRowRef& ref : sol.conflict) EXPECT_EQ(ref.kind, QpRowRef::Kind::Equality);
}

TEST(DenseActiveSet, ContradictoryBoundAndRowAreInfeasible) {
  QpProblem qp;
  qp.resize(2, 0, 1);
  qp.H.setIdentity();
  qp.C << 1, 1;
  qp.u << -1;  // x0 + x1 ≤ −1 with x ≥ 0
  qp.xl.setZero();
  DenseActiveSetSolver solver;
  QpSolution sol;
  solver.solve(qp, sol);
  ASSERT_EQ(sol.status, QpStatus::Infeasible);
  EXPECT_EQ(sol.conflict.size(), 3u);
}

// ---- invalid and non-convex input ----------------------------------------------------------

QpProblem smallProblem() {
  std::mt19937 rng(3);
  RandomQpOptions o;
  o.n = 6;
  o.numEq = 1;
  o.numIneq = 5;
  return testing::randomFeasibleQp(rng, o);
}

TEST(DenseActiveSet, IndefiniteOrSingularHessianIsNotConvex) {
  QpProblem qp = smallProblem();
  DenseActiveSetSolver solver;
  QpSolution sol;
  QpProblem indefinite = qp;
  indefinite.H(0, 0) = -1.0;
  solver.solve(indefinite, sol);
  EXPECT_EQ(sol.status, QpStatus::NotConvex);
  QpProblem singular = qp;
  Eigen::SelfAdjointEigenSolver<MatrixXd> eig(qp.H);
  VectorXd lambda = eig.eigenvalues();
  lambda[0] = 0.0;
  singular.H = eig.eigenvectors() * lambda.asDiagonal() * eig.eigenvectors().transpose();
  singular.H = (0.5 * (singular.H + singular.H.transpose())).eval();
  solver.solve(singular, sol);
  EXPECT_EQ(sol.status, QpStatus::NotConvex);
  QpProblem zero = qp;
  zero.H.setZero();
  solver.solve(zero, sol);
  EXPECT_EQ(sol.status, QpStatus::NotConvex);
  // The solver is still usable afterwards.
  solver.solve(qp, sol);
  EXPECT_EQ(sol.status, QpStatus::Optimal);
}

TEST(DenseActiveSet, BadDataIsInvalidInput) {
  const QpProblem good = smallProblem();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<QpProblem> bad;
  auto variant = [&](auto edit) {
    QpProblem p = good;
    edit(p);
    bad.push_back(p);
  };
  variant([&](QpProblem& p) { p.g[2] = nan; });
  variant([&](QpProblem& p) { p.H(1, 1) = nan; });
  variant([&](QpProblem& p) { p.H(1, 2) = kInf; });
  variant([&](QpProblem& p) { p.A(0, 0) = nan; });
  variant([&](QpProblem& p) { p.b[0] = kInf; });
  variant([&](QpProblem& p) { p.C(3, 1) = -kInf; });
  variant([&](QpProblem& p) { p.l[0] = nan; });
  variant([&](QpProblem& p) { p.xu[0] = nan; });
  variant([&](QpProblem& p) { p.l[1] = p.u[1] + 1.0; });
  variant([&](QpProblem& p) { p.l[1] = kInf; });
  variant([&](QpProblem& p) { p.u[1] = -kInf; });
  variant([&](QpProblem& p) { p.xl[2] = 1.0, p.xu[2] = 0.0; });
  variant([&](QpProblem& p) { p.g.resize(5); });
  variant([&](QpProblem& p) { p.H.conservativeResize(6, 5); });
  variant([&](QpProblem& p) { p.A.conservativeResize(1, 4); });
  variant([&](QpProblem& p) { p.b.resize(2); });
  variant([&](QpProblem& p) { p.l.resize(4); });
  variant([&](QpProblem& p) { p.xl.resize(3); });
  variant([&](QpProblem& p) { p.H(0, 1) += 1.0; });  // not symmetric
  DenseActiveSetSolver solver;
  for (std::size_t k = 0; k < bad.size(); ++k) {
    QpSolution sol;
    EXPECT_NO_THROW(solver.solve(bad[k], sol));
    EXPECT_EQ(sol.status, QpStatus::InvalidInput) << "variant " << k;
  }
  QpSolution sol;
  solver.solve(good, sol);
  EXPECT_EQ(sol.status, QpStatus::Optimal);
}

TEST(DenseActiveSet, OptionsAreValidated) {
  DenseActiveSetSolver::Options o;
  o.feasibilityTolerance = -1.0;
  EXPECT_THROW(DenseActiveSetSolver{o}, Error);
  o = {};
  o.maxIterations = -3;
  EXPECT_THROW(DenseActiveSetSolver{o}, Error);
  EXPECT_EQ(DenseActiveSetSolver().typeName(), "dense-active-set");
}

TEST(DenseActiveSet, IterationCapGivesMaxIterations) {
  std::mt19937 rng(5);
  RandomQpOptions o;
  o.n = 30;
  o.numEq = 0;
  o.numIneq = 40;
  o.activeFraction = 0.5;
  QpProblem qp = testing::randomFeasibleQp(rng, o);
  DenseActiveSetSolver::Options so;
  so.maxIterations = 2;
  DenseActiveSetSolver solver(so);
  QpSolution sol;
  solver.solve(qp, sol);
  EXPECT_EQ(sol.status, QpStatus::MaxIterations);
  EXPECT_LE(sol.iterations, 2);
}

// ---- small problems with known answers and degenerate structure -----------------------------

TEST(DenseActiveSet, MultiplierSignsFollowTheDocumentedConvention) {
  // min ½|x|² − x0 + x1 + x2 with x0 ≤ 0.5 (bound), x1 ≥ 0 as a row, x2 ≥ −0.25 (bound).
  QpProblem qp;
  qp.resize(3, 0, 1);
  qp.H.setIdentity();
  qp.g << -1, 1, 1;
  qp.C << 0, 1, 0;
  qp.l << 0;
  qp.xu[0] = 0.5;
  qp.xl[2] = -0.25;
  DenseActiveSetSolver solver;
  QpSolution sol;
  solver.solve(qp, sol);
  ASSERT_EQ(sol.status, QpStatus::Optimal);
  EXPECT_NEAR(sol.x[0], 0.5, 1e-12);
  EXPECT_NEAR(sol.x[1], 0.0, 1e-12);
  EXPECT_NEAR(sol.x[2], -0.25, 1e-12);
  EXPECT_NEAR(sol.yBound[0], 0.5, 1e-12);  // upper side active: positive
  EXPECT_NEAR(sol.yIneq[0], -1.0, 1e-12);  // lower side active: negative
  EXPECT_NEAR(sol.yBound[2], -0.75, 1e-12);
  EXPECT_NEAR(sol.objective, 0.5 * (0.25 + 0.0625) - 0.5 - 0.25, 1e-12);
  EXPECT_LE(kktMax(qp, sol), 1e-12);
}

TEST(DenseActiveSet, DegenerateStructuresAreHandled) {
  DenseActiveSetSolver solver;
  QpSolution sol;
  {  // more active rows than variables at a vertex, plus a duplicated row
    QpProblem qp;
    qp.resize(2, 0, 4);
    qp.H.setIdentity();
    qp.g << 1, 1;
    qp.C << 1, 0, 0, 1, 1, 1, 1, 1;
    qp.l << 0, 0, 0, 0;
    solver.solve(qp, sol);
    ASSERT_EQ(sol.status, QpStatus::Optimal);
    EXPECT_LE(sol.x.norm(), 1e-12);
    EXPECT_LE(kktMax(qp, sol), 1e-12);
  }
  {  // consistent duplicated equalities and an equality repeated as a row with l == u
    QpProblem qp;
    qp.resize(3, 3, 1);
    qp.H.setIdentity();
    qp.g << 1, -2, 3;
    qp.A << 1, 1, 0, 2, 2, 0, 0, 1, 1;
    qp.b << 1, 2, 0;
    qp.C << 1, 1, 0;
    qp.l << 1;
    qp.u << 1;
    solver.solve(qp, sol);
    ASSERT_EQ(sol.status, QpStatus::Optimal);
    EXPECT_LE(kktMax(qp, sol), 1e-10);
  }
  {  // tight bounds xl == xu and a row with l == u
    QpProblem qp;
    qp.resize(3, 0, 1);
    qp.H.setIdentity();
    qp.g << 1, 1, 1;
    qp.xl[0] = qp.xu[0] = 2.0;
    qp.C << 0, 1, 1;
    qp.l << 3;
    qp.u << 3;
    solver.solve(qp, sol);
    ASSERT_EQ(sol.status, QpStatus::Optimal);
    EXPECT_NEAR(sol.x[0], 2.0, 1e-14);
    EXPECT_NEAR(sol.x[1] + sol.x[2], 3.0, 1e-12);
    EXPECT_LE(kktMax(qp, sol), 1e-12);
  }
  {  // everything fixed: as many independent equalities as variables
    QpProblem qp;
    qp.resize(2, 2, 1);
    qp.H.setIdentity();
    qp.A.setIdentity();
    qp.b << 1, 2;
    qp.C << 1, 1;
    qp.u << 3;
    solver.solve(qp, sol);
    ASSERT_EQ(sol.status, QpStatus::Optimal);
    EXPECT_LE(kktMax(qp, sol), 1e-12);
  }
}

TEST(DenseActiveSet, ParallelRowsMeetingAtAPointAreNotInfeasible) {
  // Rows 0 and 2 both act on x0 alone and pin it from both sides to the same value up to
  // rounding; with an ill-conditioned H the iterate violates one of them by more than the
  // tolerance while the other is active. That is rounding, not infeasibility. (Data from a
  // randomized stress run, printed with 17 digits.)
  QpProblem qp;
  qp.resize(2, 0, 5);
  qp.H << 0.00017590603597800674, 0.00023517044893876232, 0.00023517044893876232,
      0.00031440189321195212;
  qp.g << -0.0087256056360655327, 0.00048960563122408336;
  qp.C << -3.6501706762847665, 0, 0.39852990332140736, 1.3093632461002092, 0.068311505453563431, 0,
      -0.00039431575787596523, -0.0012800284738388975, -12.48289891675023, 2.5984826373920971;
  qp.l << -kInf, -1.1070710545856397, -kInf, -0.0016007364032738006, -kInf;
  qp.u << 6.4501872985173518, kInf, -0.12071271288268896, 0.0019697753026982445, 21.905156668117353;
  DenseActiveSetSolver solver;
  QpSolution sol;
  solver.solve(qp, sol);
  ASSERT_EQ(sol.status, QpStatus::Optimal);
  EXPECT_LE(kktMax(qp, sol), kKktTol);
  EXPECT_NEAR(sol.x[0], -1.767091972006775, 1e-9);
}

// ---- warm start ----------------------------------------------------------------------------

TEST(DenseActiveSet, WarmStartMatchesColdStartOnSequences) {
  struct Case {
    int n, me, mi, active, steps;
  };
  for (const Case& c : {Case{30, 4, 40, 10, 150}, Case{70, 8, 100, 25, 150}}) {
    std::mt19937 rng(static_cast<unsigned>(c.n));
    std::vector<QpProblem> seq = testing::wbcSequence(rng, c.n, c.me, c.mi, c.active, c.steps);
    DenseActiveSetSolver warm;
    DenseActiveSetSolver::Options coldOptions;
    coldOptions.warmStart = false;
    DenseActiveSetSolver cold(coldOptions);
    QpSolution ws, cs;
    int accepted = 0;
    long warmIterations = 0, coldIterations = 0;
    for (std::size_t k = 0; k < seq.size(); ++k) {
      warm.solve(seq[k], ws);
      cold.solve(seq[k], cs);
      ASSERT_EQ(ws.status, QpStatus::Optimal) << "step " << k;
      ASSERT_EQ(cs.status, QpStatus::Optimal) << "step " << k;
      EXPECT_LE(kktMax(seq[k], ws), kKktTol) << "step " << k;
      EXPECT_LE(kktMax(seq[k], cs), kKktTol) << "step " << k;
      EXPECT_LE((ws.x - cs.x).lpNorm<Eigen::Infinity>(),
                1e-8 * (1.0 + cs.x.lpNorm<Eigen::Infinity>()))
          << "step " << k;
      EXPECT_NEAR(ws.objective, cs.objective, 1e-9 * (1.0 + std::abs(cs.objective)));
      accepted += warm.lastStats().warmAccepted ? 1 : 0;
      warmIterations += ws.iterations;
      coldIterations += cs.iterations;
    }
    // The active set changes rarely, so most warm starts are accepted outright.
    EXPECT_GT(accepted, static_cast<int>(seq.size()) / 2) << "n=" << c.n;
    EXPECT_LT(warmIterations, coldIterations);
    std::printf(
        "[ info ] n=%d: %d/%zu warm starts accepted, iterations warm %ld cold %ld, "
        "active %d\n",
        c.n, accepted, seq.size(), warmIterations, coldIterations, warm.lastStats().activeSetSize);
  }
}

TEST(DenseActiveSet, WarmStartSurvivesSizeChangesAndReset) {
  std::mt19937 rng(11);
  DenseActiveSetSolver solver;
  QpSolution sol;
  int continued = 0;
  for (int k = 0; k < 40; ++k) {
    RandomQpOptions o = randomOptions(rng, 5 + (k % 4) * 7);
    QpProblem qp = testing::randomFeasibleQp(rng, o);
    if (k % 5 == 0) solver.reset();
    solver.solve(qp, sol);
    ASSERT_EQ(sol.status, QpStatus::Optimal) << k;
    EXPECT_LE(kktMax(qp, sol), kKktTol) << k;
    // A perturbed copy of the same size exercises the warm path with a wrong active set,
    // from which the dual method has to continue.
    QpProblem perturbed = qp;
    perturbed.g += VectorXd::Constant(qp.g.size(), 0.3);
    solver.solve(perturbed, sol);
    ASSERT_EQ(sol.status, QpStatus::Optimal) << k;
    EXPECT_LE(kktMax(perturbed, sol), kKktTol) << k;
    if (solver.lastStats().warmAttempted && !solver.lastStats().warmAccepted) ++continued;
  }
  EXPECT_GT(continued, 10);
  solver.reset();
  EXPECT_NO_THROW(solver.reset());
}

// ---- allocation ------------------------------------------------------------------------------

TEST(DenseActiveSet, SolvesAfterTheFirstDoNotAllocate) {
  std::mt19937 rng(2024);
  std::vector<QpProblem> seq = testing::wbcSequence(rng, 70, 8, 100, 25, 60);
  // An infeasible member of the same size: one row pushed above a duplicate's upper side.
  QpProblem infeasible = seq.back();
  infeasible.C.row(1) = infeasible.C.row(0);
  infeasible.l[0] = 10.0;
  infeasible.u[0] = kInf;
  infeasible.l[1] = -kInf;
  infeasible.u[1] = 0.0;

  for (bool warmStart : {true, false}) {
    DenseActiveSetSolver::Options o;
    o.warmStart = warmStart;
    DenseActiveSetSolver solver(o);
    QpSolution sol;
    solver.solve(seq[0], sol);  // sizes the workspace
    ASSERT_EQ(sol.status, QpStatus::Optimal);
    long allocations;
    int optimal = 0;
    {
      AllocationCounter counter;
      for (std::size_t k = 1; k < seq.size(); ++k) {
        solver.solve(seq[k], sol);
        optimal += sol.status == QpStatus::Optimal ? 1 : 0;
        if (k == seq.size() / 2) solver.reset();  // a cold solve in the middle
      }
      solver.solve(infeasible, sol);
      allocations = counter.count();
    }
    EXPECT_EQ(sol.status, QpStatus::Infeasible);
    EXPECT_EQ(optimal, static_cast<int>(seq.size()) - 1);
    EXPECT_EQ(allocations, 0) << (warmStart ? "warm" : "cold");
  }
}

TEST(DenseActiveSet, AllocationCounterSeesEigenAndOperatorNew) {
  // Guards the test above against a counter that silently counts nothing.
  long allocations;
  {
    AllocationCounter counter;
    VectorXd v(100);
    v.setZero();
    std::vector<int> w(10);
    allocations = counter.count();
    EXPECT_EQ(v.sum(), 0.0);
    EXPECT_EQ(w.size(), 10u);
  }
  EXPECT_GE(allocations, 2);
}

// ---- plugin ----------------------------------------------------------------------------------

TEST(DenseActiveSetPlugin, BuildsTheSolverFromYaml) {
  PluginRegistry registry;
  registry.load("dense_active_set");
  std::unique_ptr<QpSolver> solver = registry.createSolver(ConfigNode::loadString(
      "type: dense-active-set\nwarm_start: false\nfeasibility_tolerance: 1e-10\n"));
  ASSERT_TRUE(solver);
  EXPECT_EQ(solver->typeName(), "dense-active-set");
  QpProblem qp = smallProblem();
  QpSolution sol;
  solver->solve(qp, sol);
  EXPECT_EQ(sol.status, QpStatus::Optimal);
  EXPECT_LE(kktMax(qp, sol), kKktTol);

  // max_iterations reaches the solver.
  std::mt19937 rng(5);
  RandomQpOptions o;
  o.n = 30;
  o.numIneq = 40;
  o.activeFraction = 0.5;
  QpProblem hard = testing::randomFeasibleQp(rng, o);
  std::unique_ptr<QpSolver> capped =
      registry.createSolver(ConfigNode::loadString("type: dense-active-set\nmax_iterations: 1\n"));
  capped->solve(hard, sol);
  EXPECT_EQ(sol.status, QpStatus::MaxIterations);

  EXPECT_THROW(registry.createSolver(
                   ConfigNode::loadString("type: dense-active-set\nfeasibility_tolerance: -1\n")),
               ConfigError);
  EXPECT_THROW(
      registry.createSolver(ConfigNode::loadString("type: dense-active-set\nmax_iterations: -2\n")),
      ConfigError);
}

}  // namespace
}  // namespace mrqp
