#pragma once
/// @file
/// Internals of SparseQpSolver shared by its source files (sparse_qp.cpp: data, ADMM and
/// the solve loop; polish.cpp: polishing; interior_point.cpp: the fallback).

#include <Eigen/Core>
#include <Eigen/LU>
#include <cstdint>
#include <vector>

#include "kkt_system.hpp"
#include "sparse_data.hpp"
#include "sparse_qp.hpp"

namespace mrqp {
namespace sparse_detail {

inline constexpr double kRhoMin = 1e-6;
inline constexpr double kRhoMax = 1e6;
// Rows whose scaled range is narrower than this are treated as equalities by ADMM (their ρ
// is raised), as OSQP does; polishing still treats them by their true sides.
inline constexpr double kRhoEqualityWidth = 1e-4;
inline constexpr double kRhoEqualityFactor = 1e3;
inline constexpr int kCheckInterval = 5;
inline constexpr int kAdaptInterval = 25;
// Adapt ρ only when the estimate is off by this factor: each change costs a factorization.
inline constexpr double kAdaptTolerance = 5.0;
// A converged run's ρ becomes the next cold start's when it is this far from the configured
// one: twice the adaptation's own tolerance.
inline constexpr double kRhoLearnRatio = 2 * kAdaptTolerance;
inline constexpr double kDivisionTol = 1e-10;
// First residual level (relative to the data, like eps_rel) at which polishing is tried;
// each failure tightens it tenfold.
inline constexpr double kFirstPolishLevel = 1e-2;
// The active-set guess at residual level L ignores multipliers below kGuessMargin·L·‖y‖∞.
inline constexpr double kGuessMargin = 0.3;
// Regularization of the reduced KKT system; iterative refinement removes its effect.
inline constexpr double kPolishDelta = 1e-8;
inline constexpr int kPolishRefinements = 100;
// Refinement stops at this residual relative to the right-hand side (or when it stalls).
inline constexpr double kRefineTolerance = 1e-14;
// Residual a reused (stale) factorization must reach by refinement to be kept.
inline constexpr double kStaleTolerance = 1e-12;
// Active-set corrections (drop wrong-sign rows, add violated ones) per polishing attempt.
inline constexpr int kPolishCorrections = 8;
// Rows entering or leaving the factorized active set that a correction handles by bordering
// (a dense Schur complement) before it refactorizes instead.
inline constexpr int kMaxBorder = 64;
// A polished point is accepted only when all scaled KKT residuals are below this; the
// exact reduced solve reaches it easily when the active set is right.
inline constexpr double kPolishAccept = 1e-9;
// When no correction reaches kPolishAccept, the best candidate is still accepted below this.
inline constexpr double kPolishAcceptBest = 1e-7;
// A polished multiplier this many times larger than those of the iterate rejects the guess.
inline constexpr double kPolishBlowUp = 1e4;
// Rows whose certificate entry is at least this fraction of the largest are reported.
inline constexpr double kConflictFraction = 1e-2;

// Row state of a polishing active set.
enum class Act : std::int8_t { Inactive, Lower, Upper, Fixed };
// Where polishing takes its first active set from.
enum class Guess : std::uint8_t { FromIterate, FromPrevious, AsIs };

inline constexpr int kIpmIterations = 60;
// Interior-point stopping: residuals relative to the data, and the mean complementarity.
// Far below these the condensed system is too ill-conditioned to make progress; polishing
// takes over anyway.
inline constexpr double kIpmTolerance = 1e-10;
inline constexpr double kIpmMu = 1e-10;
// Largest residual of the best iterate for its active set to be worth polishing.
inline constexpr double kIpmUsable = 1e-6;
inline constexpr double kIpmRegularization = 1e-8;
inline constexpr double kIpmMaxRegularization = 1e-4;
inline constexpr int kIpmRefinements = 2;
// The interior point is accepted without polishing when its residuals are this small.
inline constexpr double kIpmAccept = 1e-8;
// Polishing rounds that fail before the interior-point fallback runs.
inline constexpr int kIpmAfterPolishFailures = 2;

}  // namespace sparse_detail

using sparse_detail::Act;
using sparse_detail::Guess;
using sparse_detail::KktSystem;
using sparse_detail::SparseQpData;

/// State and steps of one SparseQpSolver; see docs/solvers.md ("sparse") for the method.
struct SparseQpSolver::Impl {
  Options opt;
  Stats stats;
  SparseQpData data;

  // [P̄ + σI, K̄ᵀ; K̄, −diag(1/ρ)] for ADMM, and the reduced system of the polishing set.
  KktSystem admmKkt;
  KktSystem polishKkt;
  std::vector<int> allRows;

  // ADMM iterates (scaled).
  double rhoBar = 0.1;
  /// Where a cold ADMM run starts: the ρ the last converged run ended with when that is
  /// far from opt.rho (kRhoLearnRatio), else opt.rho. A controller's QPs change little from
  /// tick to tick, and a new pattern after a contact change is still close to the last:
  /// from opt.rho = 0.01, ADMM crawled there (2180 iterations, 58 ms, on a 200-variable QP
  /// whose runs end at ρ ≈ 2), and it crawled as well from any first ρ below 1.
  double rhoStart = 0.1;
  Eigen::VectorXd x, z, y, xPrev, yPrev, zt, rhs, rho, rhoInv;
  Eigen::VectorXd kx, px, kty, dx, dy, work;

  // Residuals of the last check.
  struct Check {
    double prim = 0, dual = 0;  // unscaled
    double normKx = 0, normZ = 0, normPx = 0, normKty = 0, normQ = 0;
    double scaledPrim = 0, scaledDual = 0, scaledPrimNorm = 0, scaledDualNorm = 0;
  } check;

  // Polishing workspace: the active set (and position of each row in it), the factorized
  // base set, and the border of rows that differ from it: its columns as Y = L⁻¹·P·B (the
  // lower half of F⁻¹B), D⁻¹Y for the columns being added, their Gram matrix YᵀD⁻¹Y
  // (= BᵀF⁻¹B) per cached slot, D⁻¹ of the base factorization, and S = D_B − BᵀF⁻¹B.
  std::vector<Act> active;
  std::vector<int> activeRows, activePos;
  std::vector<int> basePos, border, borderSlot, cachedBorder;
  int baseSize = 0;
  Eigen::MatrixXd borderW, borderScaled, borderS, borderGram;
  Eigen::VectorXd basePivInv;
  Eigen::VectorXd borderG, borderSol, polWork;
  Eigen::PartialPivLU<Eigen::MatrixXd> borderLu;
  double bestPolish = kInf;
  Eigen::VectorXd bestPolishX, bestPolishY;
  std::vector<Act> bestActive;
  Eigen::VectorXd polRhs, polSol, polRes, polDiag, polKx, candX, candY;
  Eigen::VectorXd certY;  // certify(): the returned multipliers by stacked row

  // Interior-point workspace: slacks, multipliers and their steps per side of each row.
  Eigen::VectorXd ipSL, ipSU, ipLL, ipLU, ipDSL, ipDSU, ipDLL, ipDLU, ipDiag, ipKdx;
  Eigen::VectorXd ipBestX, ipBestY, ipRhs, ipSavedX, ipSavedY;

  // Warm start (unscaled, per row of the QpProblem) and the last accepted active set.
  bool haveWarm = false;
  Eigen::VectorXd wsX, wsYEq, wsYIneq, wsYBound;
  std::vector<Act> wsActIneq, wsActBound;

  explicit Impl(const Options& o) : opt(o), rhoBar(o.rho), rhoStart(o.rho) {}

  bool buildStructure();
  void setupRho();
  bool factorAdmm(QpStatus& failure);
  void admmStep();
  void computeResiduals();
  bool converged(double epsAbs, double epsRel) const;
  bool primalInfeasible();
  bool dualInfeasible();
  bool adaptRho();
  void guessActiveSet(double level = 0.0);
  void restoreActiveSet();
  void rememberActiveSet();
  bool polish(QpSolution& sol, Guess guess, double level = 0.0);
  bool factorPolishBase();
  void resetBase();
  bool updateBorder();
  void borderedSolve(Eigen::VectorXd& rhs);
  bool interiorPoint();
  bool fallback(QpSolution& sol);
  // The KKT residuals of the returned point on the problem as given (what Optimal means).
  KktResiduals certify(const QpSolution& sol);
  void reducedApply(const Eigen::VectorXd& s, Eigen::VectorXd& out);
  void writeSolution(const Eigen::VectorXd& xu, const Eigen::VectorXd& yu, QpSolution& sol);
  void writeAdmmSolution(QpSolution& sol);
  void writeConflict(QpSolution& sol);
  void solve(const QpProblem& qp, QpSolution& sol);
};

}  // namespace mrqp
