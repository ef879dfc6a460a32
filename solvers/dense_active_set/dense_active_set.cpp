#include "dense_active_set.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "mrqp/error.hpp"

namespace mrqp {

namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// A new constraint whose normal keeps less than this fraction of its (H⁻¹-metric) length
// outside the span of the active normals is treated as linearly dependent on them. Far above
// the rounding of exactly dependent rows (~1e-15), and small enough that skipping a nearly
// dependent row leaves it violated by much less than the feasibility tolerance.
constexpr double kDependencyTol = 1e-10;
// H counts as not positive definite when a Cholesky pivot falls below this fraction of the
// largest diagonal entry (a condition number beyond ~1e14 is numerically singular anyway).
constexpr double kPivotTol = 1e-14;
// Entries of the dual step below this fraction of its largest entry are rounding noise; they
// neither block a step nor take part in an infeasibility certificate.
constexpr double kStepNoise = 1e-12;
// The Schur-complement warm start only accepts active sets that are clearly independent;
// anything closer to dependence goes through the QR-based path, which decides it exactly.
constexpr double kSchurPivotTol = 1e-14;
// Warm start: multipliers below −1e-6 (relative) reject the guessed set at once; after
// refinement, ones above −1e-9 are rounding of a zero multiplier and are clamped.
constexpr double kWarmCoarseDualTol = 1e-6;
constexpr double kWarmDualTol = 1e-9;
// Below this average acceptance the Schur warm start is tried only every kMaxWarmSkips + 1
// solves; the previous active set still seeds the dual method.
constexpr double kMinWarmAcceptRate = 0.25;
constexpr int kMaxWarmSkips = 7;

// Constraint sides are numbered in one space: equality rows [0, me), then for every
// inequality row i the lower side me + 2i and the upper side me + 2i + 1, then for every
// variable j the lower bound me + 2mi + 2j and the upper bound me + 2mi + 2j + 1.
// Internally every side reads nᵀx ≥ b (or = b), with multiplier u in Hx + g = Σ u n.
enum SideKind : unsigned char {
  kAbsent = 0,      // infinite side, or the upper side of a row with l == u
  kInequality = 1,  // one side of a two-sided row or of a bound
  kEquality = 2,    // an equality row, a row with l == u, or a variable with xl == xu
};

// The two hot kernels get an AVX2/FMA clone chosen at load time, since the project builds
// for baseline x86-64 (SSE2) and these loops are most of a cold solve.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define MRQP_HOT_KERNEL __attribute__((target_clones("arch=x86-64-v3", "default"), noinline))
#else
#define MRQP_HOT_KERNEL
#endif

// a ← c·a + s·b, b ← c·b − s·a over n entries.
MRQP_HOT_KERNEL void rotatePair(double* __restrict a, double* __restrict b, Index n, double c,
                                double s) {
  for (Index i = 0; i < n; ++i) {
    const double ai = a[i];
    const double bi = b[i];
    a[i] = c * ai + s * bi;
    b[i] = c * bi - s * ai;
  }
}

// y(0:m) ← y(0:m) + A(0:m, 0:k) x(0:k), A column-major with leading dimension lda. Four
// columns per sweep so that y is loaded and stored once per four updates.
MRQP_HOT_KERNEL void addProduct(double* __restrict y, const double* __restrict a, Index lda,
                                Index m, Index k, const double* __restrict x) {
  Index j = 0;
  for (; j + 4 <= k; j += 4) {
    const double* a0 = a + j * lda;
    const double* a1 = a0 + lda;
    const double* a2 = a1 + lda;
    const double* a3 = a2 + lda;
    const double x0 = x[j], x1 = x[j + 1], x2 = x[j + 2], x3 = x[j + 3];
    for (Index i = 0; i < m; ++i) y[i] += a0[i] * x0 + a1[i] * x1 + a2[i] * x2 + a3[i] * x3;
  }
  for (; j < k; ++j) {
    const double* a0 = a + j * lda;
    const double x0 = x[j];
    for (Index i = 0; i < m; ++i) y[i] += a0[i] * x0;
  }
}

// y(j) ← A(0:m, j)ᵀ x(0:m) for j < k. The compiler does not reorder floating-point sums, so
// the reductions are written with explicit four-wide partial sums (GCC vector extension).
typedef double Vec4 __attribute__((vector_size(32)));
#define MRQP_LOAD4(dst, src) __builtin_memcpy(&(dst), (src), sizeof(Vec4))
MRQP_HOT_KERNEL void transposedProduct(double* __restrict y, const double* __restrict a, Index lda,
                                       Index m, Index k, const double* __restrict x) {
  Index j = 0;
  for (; j + 4 <= k; j += 4) {
    const double* a0 = a + j * lda;
    const double* a1 = a0 + lda;
    const double* a2 = a1 + lda;
    const double* a3 = a2 + lda;
    Vec4 s0 = {0.0, 0.0, 0.0, 0.0}, s1 = s0, s2 = s0, s3 = s0;
    Index i = 0;
    for (; i + 4 <= m; i += 4) {
      Vec4 xv, v0, v1, v2, v3;
      MRQP_LOAD4(xv, x + i);
      MRQP_LOAD4(v0, a0 + i);
      MRQP_LOAD4(v1, a1 + i);
      MRQP_LOAD4(v2, a2 + i);
      MRQP_LOAD4(v3, a3 + i);
      s0 += v0 * xv;
      s1 += v1 * xv;
      s2 += v2 * xv;
      s3 += v3 * xv;
    }
    double r0 = (s0[0] + s0[1]) + (s0[2] + s0[3]);
    double r1 = (s1[0] + s1[1]) + (s1[2] + s1[3]);
    double r2 = (s2[0] + s2[1]) + (s2[2] + s2[3]);
    double r3 = (s3[0] + s3[1]) + (s3[2] + s3[3]);
    for (; i < m; ++i) {
      r0 += a0[i] * x[i];
      r1 += a1[i] * x[i];
      r2 += a2[i] * x[i];
      r3 += a3[i] * x[i];
    }
    y[j] = r0;
    y[j + 1] = r1;
    y[j + 2] = r2;
    y[j + 3] = r3;
  }
  for (; j < k; ++j) {
    const double* a0 = a + j * lda;
    double r = 0.0;
    for (Index i = 0; i < m; ++i) r += a0[i] * x[i];
    y[j] = r;
  }
}
#undef MRQP_LOAD4

// b_r(from:to) −= Σ_t a[4r + t]·l_t(from:to) for four right-hand sides r and four columns t
// of L: the update after a 4×4 diagonal block of a forward substitution, 16 multiply-adds per
// row against 4 loads and 4 stores. Separate restrict pointers let the loop vectorize
// without aliasing checks.
MRQP_HOT_KERNEL void updateFourByFour(double* __restrict b0, double* __restrict b1,
                                      double* __restrict b2, double* __restrict b3,
                                      const double* __restrict l0, const double* __restrict l1,
                                      const double* __restrict l2, const double* __restrict l3,
                                      Index from, Index to, const double* __restrict a) {
  const double a00 = a[0], a01 = a[1], a02 = a[2], a03 = a[3];
  const double a10 = a[4], a11 = a[5], a12 = a[6], a13 = a[7];
  const double a20 = a[8], a21 = a[9], a22 = a[10], a23 = a[11];
  const double a30 = a[12], a31 = a[13], a32 = a[14], a33 = a[15];
  for (Index i = from; i < to; ++i) {
    const double m0 = l0[i], m1 = l1[i], m2 = l2[i], m3 = l3[i];
    b0[i] -= a00 * m0 + a01 * m1 + a02 * m2 + a03 * m3;
    b1[i] -= a10 * m0 + a11 * m1 + a12 * m2 + a13 * m3;
    b2[i] -= a20 * m0 + a21 * m1 + a22 * m2 + a23 * m3;
    b3[i] -= a30 * m0 + a31 * m1 + a32 * m2 + a33 * m3;
  }
}

// Solves L X = B in place for `cols` right-hand sides (B column-major, leading dimension
// ldb), L lower triangular n×n with the reciprocals of its diagonal in invDiag. Blocks of
// four right-hand sides and four columns of L keep the update loop compute-bound.
void forwardSubstitute(const double* l, Index ldl, Index n, const double* invDiag, double* b,
                       Index ldb, Index cols) {
  auto single = [&](double* x, Index k0) {
    for (Index k = k0; k < n; ++k) {
      const double* lk = l + k * ldl;
      const double xk = x[k] * invDiag[k];
      x[k] = xk;
      for (Index i = k + 1; i < n; ++i) x[i] -= xk * lk[i];
    }
  };
  Index c = 0;
  for (; c + 4 <= cols; c += 4) {
    double* bc[4] = {b + c * ldb, b + (c + 1) * ldb, b + (c + 2) * ldb, b + (c + 3) * ldb};
    Index k0 = 0;
    for (; k0 + 4 <= n; k0 += 4) {
      const double* l0 = l + k0 * ldl;
      const double* l1 = l0 + ldl;
      const double* l2 = l1 + ldl;
      const double* l3 = l2 + ldl;
      double a[16];
      for (int r = 0; r < 4; ++r) {
        double* x = bc[r];
        const double y0 = x[k0] * invDiag[k0];
        const double y1 = (x[k0 + 1] - y0 * l0[k0 + 1]) * invDiag[k0 + 1];
        const double y2 = (x[k0 + 2] - y0 * l0[k0 + 2] - y1 * l1[k0 + 2]) * invDiag[k0 + 2];
        const double y3 =
            (x[k0 + 3] - y0 * l0[k0 + 3] - y1 * l1[k0 + 3] - y2 * l2[k0 + 3]) * invDiag[k0 + 3];
        x[k0] = y0;
        x[k0 + 1] = y1;
        x[k0 + 2] = y2;
        x[k0 + 3] = y3;
        a[4 * r] = y0;
        a[4 * r + 1] = y1;
        a[4 * r + 2] = y2;
        a[4 * r + 3] = y3;
      }
      if (k0 + 4 < n) updateFourByFour(bc[0], bc[1], bc[2], bc[3], l0, l1, l2, l3, k0 + 4, n, a);
    }
    for (int r = 0; r < 4; ++r) single(bc[r], k0);
  }
  for (; c < cols; ++c) single(b + c * ldb, 0);
}

// In-place Cholesky A = L Lᵀ of the leading n×n block (lower triangle read and written; the
// strict upper triangle is left with garbage). Left-looking in panels of four columns: each
// earlier block of four columns updates the panel in one updateFourByFour sweep, then the
// panel is factored column by column. Stops at the first pivot that is not positive and
// returns its index, or n on success; `work` holds n entries.
Index choleskyInPlace(double* a, Index lda, Index n, double* work) {
  for (Index j0 = 0; j0 < n; j0 += 4) {
    const Index w = std::min<Index>(4, n - j0);
    if (w == 4) {
      double* p0 = a + j0 * lda;
      for (Index k0 = 0; k0 < j0; k0 += 4) {
        double coef[16];
        for (int c = 0; c < 4; ++c) {
          for (int t = 0; t < 4; ++t) coef[4 * c + t] = a[(k0 + t) * lda + j0 + c];
        }
        const double* l0 = a + k0 * lda;
        updateFourByFour(p0, p0 + lda, p0 + 2 * lda, p0 + 3 * lda, l0, l0 + lda, l0 + 2 * lda,
                         l0 + 3 * lda, j0, n, coef);
      }
    } else {
      for (Index c = 0; c < w; ++c) {
        const Index j = j0 + c;
        for (Index k = 0; k < j0; ++k) work[k] = -a[k * lda + j];
        addProduct(a + j * lda + j0, a + j0, lda, n - j0, j0, work);
      }
    }
    for (Index c = 0; c < w; ++c) {
      const Index j = j0 + c;
      double* cj = a + j * lda;
      for (Index t = j0; t < j; ++t) {
        const double ljt = a[t * lda + j];
        const double* ct = a + t * lda;
        for (Index i = j; i < n; ++i) cj[i] -= ljt * ct[i];
      }
      const double pivot = cj[j];
      if (!(pivot > 0.0)) return j;
      const double d = std::sqrt(pivot);
      cj[j] = d;
      const double inv = 1.0 / d;
      for (Index i = j + 1; i < n; ++i) cj[i] *= inv;
    }
  }
  return n;
}

// One vectorized pass: x·0 is 0 for finite x and NaN for ±inf and NaN.
template <class Derived>
bool allFinite(const Eigen::DenseBase<Derived>& m) {
  return m.size() == 0 || (m.derived().array() * 0.0).sum() == 0.0;
}
bool noNan(const VectorXd& v) {
  return !v.hasNaN();
}

}  // namespace

struct DenseActiveSetSolver::Workspace {
  Options options;
  Stats stats;

  // Sizes the workspace is allocated for (-1: none yet).
  Index n = -1, me = -1, mi = -1;
  Index numSides = 0;
  const QpProblem* qp = nullptr;
  double tol = 1e-9;
  int maxIterations = 0;
  int iterations = 0;

  MatrixXd L;        // H = L Lᵀ, lower triangle (the upper one is stale)
  VectorXd invDiag;  // 1 / L(i, i)
  MatrixXd J;        // L⁻ᵀQ: first q columns span the active normals, rest the null space
  MatrixXd R;        // upper triangular q×q with J(:,0:q)ᵀ N = R
  MatrixXd B;        // Schur path: L⁻¹N
  MatrixXd S;        // Schur path: Cholesky of BᵀB (lower)
  MatrixXd N;        // Schur path: the general active rows, as columns

  VectorXd x, d, z, r, w, v, np, cx, ax, rowNorm;
  VectorXd u, bAct, du, rp, rd, dx, h, tmp;
  VectorXd yEq, yIneq, yBound;
  VectorXd scanLo, scanHi, scanXl, scanXu;  // inactive inequality sides, ±inf elsewhere

  int q = 0;                             // active constraints
  std::vector<int> active;               // side ids of the active constraints, [0, q)
  std::vector<unsigned char> kind;       // SideKind per side
  std::vector<unsigned char> isActive;   // per side
  std::vector<unsigned char> redundant;  // per side: equality-type, dependent on the others
  std::vector<int> warm;                 // inequality sides active at the last optimum
  int numWarm = 0;
  bool haveWarm = false;
  // Exponential average of how often the Schur warm start was accepted, and the number of
  // solves it has been skipped for since: when the active set changes at nearly every call,
  // the attempt is mostly wasted work and is only made now and then.
  double warmAcceptRate = 1.0;
  int warmSkips = 0;
  std::vector<int> guesses;  // copy of the warm set handed to the dual method
  // Sides found violated only by rounding while their normal depends on the active ones with
  // a consistent right-hand side (e.g. one row split into two parallel ones meeting at a
  // point): hidden from the scan until the active set shrinks or the final check.
  std::vector<int> implied;
  int numImplied = 0;
  std::vector<int> starts;  // Schur path: first nonzero of each general row
  struct GatherEntry {
    int column, row;
    double sign;
  };
  std::vector<GatherEntry> gatherA, gatherC;  // Schur path: where each column of N comes from
  int numGuesses = 0;

  QpSolution* sol = nullptr;

  // ---- side helpers ----
  Index rowOf(int id) const {
    if (id < me) return id;
    if (id < me + 2 * mi) return (id - me) / 2;
    return (id - me - 2 * mi) / 2;
  }
  bool upperSide(int id) const { return id >= me && ((id - me) & 1) != 0; }
  double sign(int id) const { return upperSide(id) ? -1.0 : 1.0; }
  double rhs(int id) const {
    if (id < me) return qp->b[id];
    Index i = rowOf(id);
    if (id < me + 2 * mi) return upperSide(id) ? -qp->u[i] : qp->l[i];
    return upperSide(id) ? -qp->xu[i] : qp->xl[i];
  }
  // nᵀy for side id.
  double normalDot(int id, const VectorXd& y) const {
    if (id < me) return qp->A.row(id).dot(y);
    Index i = rowOf(id);
    if (id < me + 2 * mi) return sign(id) * qp->C.row(i).dot(y);
    return sign(id) * y[i];
  }
  // Scale of a side's violation, as kktResiduals uses it.
  double sideScale(int id, double value) const {
    return 1.0 + std::max(std::abs(value), std::abs(rhs(id)));
  }

  // Hides (shows) an inequality side from the violation scan.
  void hideSide(int id, bool hide) {
    if (kind[id] != kInequality) return;
    const Index i = rowOf(id);
    const bool up = upperSide(id);
    if (id < me + 2 * mi) {
      (up ? scanHi[i] : scanLo[i]) =
          hide ? (up ? kInfinity : -kInfinity) : (up ? qp->u[i] : qp->l[i]);
    } else {
      (up ? scanXu[i] : scanXl[i]) =
          hide ? (up ? kInfinity : -kInfinity) : (up ? qp->xu[i] : qp->xl[i]);
    }
  }
  // Flags side id (in)active; active sides are hidden from the violation scan.
  void markActive(int id, bool on) {
    isActive[id] = on ? 1 : 0;
    hideSide(id, on);
  }
  // Shows again the sides set aside as implied by the active set (see runDual).
  void restoreImplied() {
    for (int k = 0; k < numImplied; ++k) {
      if (!isActive[implied[k]]) hideSide(implied[k], false);
    }
    numImplied = 0;
  }
  // Marks every side inactive.
  void clearActive() {
    std::fill(isActive.begin(), isActive.end(), 0);
    classify();
  }
  void allocate(Index nn, Index nme, Index nmi);
  bool validate(const QpProblem& p) const;
  void classify();
  QpStatus factorH();
  void computeJ();
  void computeD(int id);
  void addColumn(int id, double multiplier);
  void dropColumn(int k, bool rotateD);
  void activeSolve(const VectorXd& gvec, const VectorXd& bvec, VectorXd& xout, VectorXd& uout);
  void multipliersToY(const VectorXd& mult);
  void kktResidualsActive();
  bool selectViolated(int& p, double& sp);
  QpStatus addRequired(int id);
  QpStatus runDual(bool useGuesses);
  void collectGuesses();
  bool tryWarm();
  void refineDual();
  void makeDualFeasible(int numEqActive);
  void reportConflict(int p, int numR);
  void writeSolution(QpStatus status);
};

void DenseActiveSetSolver::Workspace::allocate(Index nn, Index nme, Index nmi) {
  n = nn;
  me = nme;
  mi = nmi;
  numSides = me + 2 * mi + 2 * n;
  L.resize(n, n);
  invDiag.setZero(n);
  J.resize(n, n);
  R.resize(n, n);
  B.resize(n, n);
  S.resize(n, n);
  N.resize(n, n);
  for (VectorXd* vec : {&x, &d, &z, &w, &v, &np, &rd, &dx, &h, &tmp}) vec->setZero(n);
  // Per active constraint: at most n independent ones, plus one spare.
  for (VectorXd* vec : {&r, &u, &bAct, &du, &rp}) vec->setZero(n + 1);
  cx.setZero(mi);
  ax.setZero(me);
  rowNorm.setZero(mi);
  yEq.setZero(me);
  yIneq.setZero(mi);
  yBound.setZero(n);
  scanLo.setZero(mi);
  scanHi.setZero(mi);
  scanXl.setZero(n);
  scanXu.setZero(n);
  active.assign(static_cast<std::size_t>(n + 1), -1);
  kind.assign(static_cast<std::size_t>(numSides), kAbsent);
  isActive.assign(static_cast<std::size_t>(numSides), 0);
  redundant.assign(static_cast<std::size_t>(numSides), 0);
  warm.assign(static_cast<std::size_t>(n + 1), -1);
  guesses.assign(static_cast<std::size_t>(n + 1), -1);
  starts.assign(static_cast<std::size_t>(n + 1), 0);
  implied.assign(static_cast<std::size_t>(numSides), -1);
  numImplied = 0;
  gatherA.assign(static_cast<std::size_t>(n + 1), {0, 0, 0.0});
  gatherC.assign(static_cast<std::size_t>(n + 1), {0, 0, 0.0});
  numWarm = 0;
  haveWarm = false;
  warmAcceptRate = 1.0;
  warmSkips = 0;
  q = 0;
}

bool DenseActiveSetSolver::Workspace::validate(const QpProblem& p) const {
  const Index nn = p.H.rows();
  if (p.H.cols() != nn || p.g.size() != nn || p.xl.size() != nn || p.xu.size() != nn) {
    return false;
  }
  const Index nme = p.A.rows();
  if ((p.A.cols() != nn && !(nme == 0 && p.A.cols() == 0)) || p.b.size() != nme) return false;
  const Index nmi = p.C.rows();
  if ((p.C.cols() != nn && !(nmi == 0 && p.C.cols() == 0)) || p.l.size() != nmi ||
      p.u.size() != nmi) {
    return false;
  }
  if (!allFinite(p.H) || !allFinite(p.g) || !allFinite(p.A) || !allFinite(p.b) || !allFinite(p.C)) {
    return false;
  }
  if (!noNan(p.l) || !noNan(p.u) || !noNan(p.xl) || !noNan(p.xu)) return false;
  for (Index i = 0; i < nmi; ++i) {
    if (p.l[i] > p.u[i] || p.l[i] == kInfinity || p.u[i] == -kInfinity) return false;
  }
  for (Index j = 0; j < nn; ++j) {
    if (p.xl[j] > p.xu[j] || p.xl[j] == kInfinity || p.xu[j] == -kInfinity) return false;
  }
  // H must be symmetric up to assembly rounding; the factorization reads its lower half.
  const double hmax = nn > 0 ? p.H.cwiseAbs().maxCoeff() : 0.0;
  const double symTol = 1e-9 * (1.0 + hmax);
  for (Index j = 0; j < nn; ++j) {
    for (Index i = j + 1; i < nn; ++i) {
      if (std::abs(p.H(i, j) - p.H(j, i)) > symTol) return false;
    }
  }
  return true;
}

void DenseActiveSetSolver::Workspace::classify() {
  for (Index i = 0; i < me; ++i) kind[i] = kEquality;
  auto sides = [&](Index lo, double l, double uu, double& scanL, double& scanU) {
    if (l == uu) {
      kind[lo] = kEquality;
      kind[lo + 1] = kAbsent;
      scanL = -kInfinity;
      scanU = kInfinity;
    } else {
      kind[lo] = std::isfinite(l) ? kInequality : kAbsent;
      kind[lo + 1] = std::isfinite(uu) ? kInequality : kAbsent;
      scanL = l;
      scanU = uu;
    }
  };
  for (Index i = 0; i < mi; ++i) sides(me + 2 * i, qp->l[i], qp->u[i], scanLo[i], scanHi[i]);
  for (Index j = 0; j < n; ++j) {
    sides(me + 2 * mi + 2 * j, qp->xl[j], qp->xu[j], scanXl[j], scanXu[j]);
  }
}

QpStatus DenseActiveSetSolver::Workspace::factorH() {
  L = qp->H;
  if (choleskyInPlace(L.data(), n, n, tmp.data()) < n) return QpStatus::NotConvex;
  const double hdiag = n > 0 ? qp->H.diagonal().maxCoeff() : 0.0;
  for (Index i = 0; i < n; ++i) {
    const double piv = L(i, i);
    if (!(piv * piv > kPivotTol * hdiag)) return QpStatus::NotConvex;
    invDiag[i] = 1.0 / piv;
  }
  return QpStatus::Optimal;
}

void DenseActiveSetSolver::Workspace::computeJ() {
  // J = L⁻ᵀ: solve L X = I by blocked forward substitution (column c of X is zero above row
  // c, so each block of columns starts at its diagonal), then transpose.
  B.setIdentity();
  for (Index c = 0; c < n; c += 4) {
    const Index cols = std::min<Index>(4, n - c);
    forwardSubstitute(L.data() + c * n + c, n, n - c, invDiag.data() + c, B.data() + c * n + c, n,
                      cols);
  }
  J = B.transpose();
}

void DenseActiveSetSolver::Workspace::computeD(int id) {
  if (id >= me + 2 * mi) {
    // A bound's normal is ±e_j, so Jᵀn is a row of J.
    const Index j = rowOf(id);
    d.head(n) = sign(id) * J.row(j).transpose();
    return;
  }
  if (id < me) {
    np.head(n) = qp->A.row(id).transpose();
  } else {
    np.head(n) = sign(id) * qp->C.row(rowOf(id)).transpose();
  }
  // Constraint rows are often zero outside a few variable blocks (forces, one robot), and
  // only the rows of J under the nonzero span of n contribute to Jᵀn.
  Index first = 0, last = n - 1;
  while (first < n && np[first] == 0.0) ++first;
  while (last > first && np[last] == 0.0) --last;
  if (first == n) {
    d.head(n).setZero();
    return;
  }
  transposedProduct(d.data(), J.data() + first, n, last - first + 1, n, np.data() + first);
}

void DenseActiveSetSolver::Workspace::addColumn(int id, double multiplier) {
  // Rotate d(q:n) onto its first entry from the bottom up, carrying J along, so that only
  // column q of J sees the new normal; d(0:q+1) becomes the new column of R.
  double* dd = d.data();
  for (Index j = n - 1; j > q; --j) {
    const double b = dd[j];
    if (b == 0.0) continue;  // an exact zero needs no rotation
    const double a = dd[j - 1];
    const double hyp = std::sqrt(a * a + b * b);
    const double inv = 1.0 / hyp;
    dd[j - 1] = hyp;
    dd[j] = 0.0;
    rotatePair(J.col(j - 1).data(), J.col(j).data(), n, a * inv, b * inv);
  }
  R.col(q).head(q + 1) = d.head(q + 1);
  active[q] = id;
  bAct[q] = rhs(id);
  u[q] = multiplier;
  markActive(id, true);
  ++q;
}

void DenseActiveSetSolver::Workspace::dropColumn(int k, bool rotateD) {
  markActive(active[k], false);
  restoreImplied();  // with fewer active sides they may no longer be implied
  // Removing column k leaves R upper Hessenberg from column k on; Givens rotations on
  // neighbouring rows restore it, and the same rotations on J keep JᵀN = R.
  for (int c = k; c < q - 1; ++c) {
    R.col(c).head(c + 2) = R.col(c + 1).head(c + 2);
    active[c] = active[c + 1];
    bAct[c] = bAct[c + 1];
    u[c] = u[c + 1];
  }
  const int last = q - 1;
  for (int c = k; c < last; ++c) {
    const double a = R(c, c), b = R(c + 1, c);
    if (b == 0.0) continue;
    const double hyp = std::sqrt(a * a + b * b);
    const double cs = a / hyp, sn = b / hyp;
    R(c, c) = hyp;
    R(c + 1, c) = 0.0;
    for (int cc = c + 1; cc < last; ++cc) {
      const double r0 = R(c, cc), r1 = R(c + 1, cc);
      R(c, cc) = cs * r0 + sn * r1;
      R(c + 1, cc) = cs * r1 - sn * r0;
    }
    rotatePair(J.col(c).data(), J.col(c + 1).data(), n, cs, sn);
    if (rotateD) {
      const double d0 = d[c], d1 = d[c + 1];
      d[c] = cs * d0 + sn * d1;
      d[c + 1] = cs * d1 - sn * d0;
    }
  }
  q = last;
}

// Solves the KKT system of the active set, H x − N u = −gvec, Nᵀx = bvec, through J and R:
// with x = J v, Nᵀx = Rᵀ v(0:q) and the rest of v minimizes ½|v|² + gᵀJ v.
void DenseActiveSetSolver::Workspace::activeSolve(const VectorXd& gvec, const VectorXd& bvec,
                                                  VectorXd& xout, VectorXd& uout) {
  const Index nz = n - q;
  transposedProduct(w.data(), J.data(), n, n, n, gvec.data());
  v.head(q) = bvec.head(q);
  R.topLeftCorner(q, q).transpose().triangularView<Eigen::Lower>().solveInPlace(v.head(q));
  v.segment(q, nz) = -w.segment(q, nz);
  xout.head(n).setZero();
  addProduct(xout.data(), J.data(), n, n, n, v.data());
  uout.head(q) = v.head(q) + w.head(q);
  R.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(uout.head(q));
}

void DenseActiveSetSolver::Workspace::multipliersToY(const VectorXd& mult) {
  yEq.setZero();
  yIneq.setZero();
  yBound.setZero();
  for (int k = 0; k < q; ++k) {
    const int id = active[k];
    // GI reads Hx + g = Σ u n with n = ±row; OSQP reads Hx + g + Σ y row = 0.
    const double y = -sign(id) * mult[k];
    const Index i = rowOf(id);
    if (id < me) {
      yEq[i] += y;
    } else if (id < me + 2 * mi) {
      yIneq[i] += y;
    } else {
      yBound[i] += y;
    }
  }
}

// rd = Hx + g − N u (stationarity) and rp = b − Nᵀx over the active set, from x and u.
void DenseActiveSetSolver::Workspace::kktResidualsActive() {
  multipliersToY(u);
  rd.head(n).noalias() = qp->H * x.head(n);
  rd.head(n) += qp->g;
  if (me > 0) rd.head(n).noalias() += qp->A.transpose() * yEq;
  if (mi > 0) rd.head(n).noalias() += qp->C.transpose() * yIneq;
  rd.head(n) += yBound;
  if (me > 0) ax.noalias() = qp->A * x.head(n);
  if (mi > 0) cx.noalias() = qp->C * x.head(n);
  for (int k = 0; k < q; ++k) {
    const int id = active[k];
    const Index i = rowOf(id);
    double value;
    if (id < me) {
      value = ax[i];
    } else if (id < me + 2 * mi) {
      value = sign(id) * cx[i];
    } else {
      value = sign(id) * x[i];
    }
    rp[k] = bAct[k] - value;
  }
}

bool DenseActiveSetSolver::Workspace::selectViolated(int& p, double& sp) {
  if (mi > 0) {
    cx.setZero();
    addProduct(cx.data(), qp->C.data(), mi, mi, n, x.data());
  }
  double best = 0.0;
  p = -1;
  sp = 0.0;
  // Called only when the side is past its bound; `excess` is how far, > 0.
  auto consider = [&](int id, double excess, double bound, double value, double norm) {
    if (isActive[id] || excess <= tol * (1.0 + std::max(std::abs(value), std::abs(bound)))) {
      return;
    }
    // Rank by distance to the hyperplane so that row scaling does not bias the choice.
    const double score = norm > 0.0 ? excess / norm : kInfinity;
    if (score > best) {
      best = score;
      p = id;
      sp = -excess;
    }
  };
  // The scan bounds hold ±inf for sides that are absent or equality-type, so satisfied
  // sides cost one comparison each.
  const double* lo = scanLo.data();
  const double* hi = scanHi.data();
  for (Index i = 0; i < mi; ++i) {
    const double v = cx[i];
    if (v < lo[i]) {
      consider(static_cast<int>(me + 2 * i), lo[i] - v, lo[i], v, rowNorm[i]);
    } else if (v > hi[i]) {
      consider(static_cast<int>(me + 2 * i + 1), v - hi[i], hi[i], v, rowNorm[i]);
    }
  }
  const int base = static_cast<int>(me + 2 * mi);
  for (Index j = 0; j < n; ++j) {
    const double v = x[j];
    if (v < scanXl[j]) {
      consider(base + 2 * static_cast<int>(j), scanXl[j] - v, scanXl[j], v, 1.0);
    } else if (v > scanXu[j]) {
      consider(base + 2 * static_cast<int>(j) + 1, v - scanXu[j], scanXu[j], v, 1.0);
    }
  }
  return p >= 0;
}

void DenseActiveSetSolver::Workspace::reportConflict(int p, int numR) {
  // The violated side plus every active side its normal depends on: with those alone,
  // nᵀx ≥ b of the violated side cannot hold.
  auto push = [&](int id) {
    QpRowRef ref;
    const Index i = rowOf(id);
    if (id < me) {
      ref = {QpRowRef::Kind::Equality, i, false};
    } else if (id < me + 2 * mi) {
      ref = {QpRowRef::Kind::Inequality, i, upperSide(id)};
    } else {
      ref = {QpRowRef::Kind::Bound, i, upperSide(id)};
    }
    sol->conflict.push_back(ref);
  };
  push(p);
  const double rmax = numR > 0 ? r.head(numR).cwiseAbs().maxCoeff() : 0.0;
  for (int k = 0; k < numR; ++k) {
    if (std::abs(r[k]) > kStepNoise * rmax) push(active[k]);
  }
}

// Adds an equality-type side to the factorization, or decides that it is redundant
// (dependent and consistent) or contradicts the active equalities (dependent, inconsistent).
QpStatus DenseActiveSetSolver::Workspace::addRequired(int id) {
  computeD(id);
  const Index nz = n - q;
  const double d2 = d.segment(q, nz).norm();
  const double dn = d.head(n).norm();
  if (d2 > kDependencyTol * dn) {
    addColumn(id, 0.0);
    return QpStatus::Optimal;
  }
  // n = N r on the active set, so the side's value there is rᵀb.
  r.head(q) = d.head(q);
  R.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(r.head(q));
  const double predicted = r.head(q).dot(bAct.head(q));
  const double b = rhs(id);
  if (std::abs(predicted - b) <= tol * (1.0 + std::max(std::abs(b), std::abs(predicted)))) {
    redundant[id] = 1;
    return QpStatus::Optimal;
  }
  reportConflict(id, q);
  return QpStatus::Infeasible;
}

// Sets (x, u) to the minimum on the active set as equalities, then drops the inequality side
// with the most negative multiplier and re-solves until none is left: a valid starting point
// of the dual method from any active set whose first numEqActive sides are equality-type.
void DenseActiveSetSolver::Workspace::makeDualFeasible(int numEqActive) {
  for (;;) {
    activeSolve(qp->g, bAct, x, u);
    int worst = -1;
    double worstU = 0.0;
    const double umax = q > 0 ? u.head(q).cwiseAbs().maxCoeff() : 0.0;
    for (int k = numEqActive; k < q; ++k) {
      if (u[k] < worstU && u[k] < -kStepNoise * umax) {
        worstU = u[k];
        worst = k;
      }
    }
    if (worst < 0) break;
    dropColumn(worst, false);
    ++iterations;
  }
  for (int k = numEqActive; k < q; ++k) u[k] = std::max(u[k], 0.0);
}

// One step of iterative refinement of (x, u) on the current active set.
void DenseActiveSetSolver::Workspace::refineDual() {
  kktResidualsActive();
  activeSolve(rd, rp, dx, du);
  x.head(n) += dx.head(n);
  u.head(q) += du.head(q);
}

QpStatus DenseActiveSetSolver::Workspace::runDual(bool useGuesses) {
  computeJ();
  q = 0;
  numImplied = 0;
  clearActive();
  std::fill(redundant.begin(), redundant.end(), 0);
  // Row norms of C, summed column by column to read C in storage order.
  rowNorm.setZero();
  for (Index j = 0; j < n && mi > 0; ++j) rowNorm += qp->C.col(j).cwiseAbs2();
  rowNorm = rowNorm.cwiseSqrt();

  // Equality-type sides first: they stay active throughout and never limit a dual step.
  for (int id = 0; id < numSides; ++id) {
    if (kind[id] != kEquality) continue;
    QpStatus st = addRequired(id);
    if (st != QpStatus::Optimal) return st;
  }
  const int numEqActive = q;
  if (useGuesses) {
    for (int k = 0; k < numGuesses; ++k) {
      const int id = guesses[k];
      if (kind[id] != kInequality || isActive[id] || q >= n) continue;
      computeD(id);
      const double d2 = d.segment(q, n - q).norm();
      if (d2 > kDependencyTol * d.head(n).norm()) addColumn(id, 0.0);
    }
  }
  makeDualFeasible(numEqActive);

  for (;;) {
    int p;
    double sp;
    if (!selectViolated(p, sp)) {
      refineDual();
      for (int k = 0; k < q; ++k) {
        if (kind[active[k]] == kInequality) u[k] = std::max(u[k], 0.0);
      }
      if (!x.head(n).allFinite()) return QpStatus::NumericalFailure;
      restoreImplied();  // the final check covers every side
      if (!selectViolated(p, sp)) return QpStatus::Optimal;
    }
    if (iterations >= maxIterations) return QpStatus::MaxIterations;

    computeD(p);
    double up = 0.0;  // multiplier of p, grows with every step
    for (;;) {
      const Index nz = n - q;
      z.head(n).setZero();
      if (nz > 0) addProduct(z.data(), J.col(q).data(), n, n, nz, d.data() + q);
      r.head(q) = d.head(q);
      R.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(r.head(q));

      // Largest dual step keeping the active inequality multipliers non-negative.
      const double rmax = q > 0 ? r.head(q).cwiseAbs().maxCoeff() : 0.0;
      double t1 = kInfinity;
      int k = -1;
      for (int j = 0; j < q; ++j) {
        if (r[j] > kStepNoise * rmax && kind[active[j]] == kInequality) {
          const double ratio = u[j] / r[j];
          if (ratio < t1) {
            t1 = ratio;
            k = j;
          }
        }
      }
      // Step that makes p active; nᵀz = |d(q:n)|².
      const double d2sq = d.segment(q, nz).squaredNorm();
      const double dnsq = d2sq + d.head(q).squaredNorm();
      const bool primal = d2sq > kDependencyTol * kDependencyTol * dnsq;
      const double t2 = primal ? -sp / d2sq : kInfinity;

      if (!primal && k < 0) {
        // p depends on the active sides, none of which may give way. On the active set p's
        // value is rᵀb; if that satisfies p to the tolerance, p is implied and its violation
        // was rounding of x, else the constraints are infeasible.
        const double value = r.head(q).dot(bAct.head(q));
        const double bp = rhs(p);
        if (bp - value > tol * (1.0 + std::max(std::abs(bp), std::abs(value)))) {
          reportConflict(p, q);
          return QpStatus::Infeasible;
        }
        ++iterations;
        implied[numImplied++] = p;
        hideSide(p, true);
        // Dual steps taken towards p leave its multiplier in the state; start over from the
        // current active set instead.
        if (up > 0.0) makeDualFeasible(numEqActive);
        break;
      }
      const double t = std::min(t1, t2);
      ++iterations;
      u.head(q) -= t * r.head(q);
      up += t;
      if (primal) x.head(n) += t * z.head(n);
      if (primal && t2 <= t1) {
        addColumn(p, up);
        break;
      }
      u[k] = 0.0;
      dropColumn(k, true);
      if (primal) sp = normalDot(p, x) - rhs(p);
      if (iterations >= maxIterations) return QpStatus::MaxIterations;
    }
  }
}

// The warm inequality sides that still exist (a side may have become an equality or vanished).
void DenseActiveSetSolver::Workspace::collectGuesses() {
  numGuesses = 0;
  for (int k = 0; k < numWarm; ++k) {
    if (kind[warm[k]] == kInequality) guesses[numGuesses++] = warm[k];
  }
}

bool DenseActiveSetSolver::Workspace::tryWarm() {
  // Equality-type sides plus the warm inequality sides still present.
  q = 0;
  clearActive();
  // Equality-type sides found redundant last time would make the Schur complement singular;
  // they are checked for consistency after the solve instead. General rows go first so that
  // one blocked triangular solve handles them; bounds, whose L⁻¹e_j is zero above row j,
  // follow with their own short solves.
  const int firstBound = static_cast<int>(me + 2 * mi);
  bool fits = true;
  auto push = [&](int id) {
    if (q >= n) {
      fits = false;
      return;
    }
    active[q] = id;
    bAct[q] = rhs(id);
    ++q;
  };
  for (int id = 0; id < firstBound; ++id) {
    if (kind[id] == kEquality && !redundant[id]) push(id);
  }
  for (int k = 0; k < numGuesses; ++k) {
    if (guesses[k] < firstBound) push(guesses[k]);
  }
  const int numGeneral = q;
  for (int id = firstBound; id < numSides; ++id) {
    if (kind[id] == kEquality && !redundant[id]) push(id);
  }
  for (int k = 0; k < numGuesses; ++k) {
    if (guesses[k] >= firstBound) push(guesses[k]);
  }
  if (!fits) return false;

  // L⁻¹n is zero above the first nonzero of n, so sorting the general rows by their first
  // nonzero lets each block of the triangular solve start at its own diagonal offset (rows
  // acting on the last variables, such as contact forces, cost little).
  for (int k = 0; k < numGeneral; ++k) {
    const int id = active[k];
    Index first = 0;
    if (id < me) {
      while (first < n && qp->A(id, first) == 0.0) ++first;
    } else {
      const Index i = rowOf(id);
      while (first < n && qp->C(i, first) == 0.0) ++first;
    }
    starts[k] = static_cast<int>(first);
  }
  for (int k = 1; k < numGeneral; ++k) {
    const int id = active[k], st = starts[k];
    const double b = bAct[k];
    int t = k;
    for (; t > 0 && starts[t - 1] > st; --t) {
      active[t] = active[t - 1];
      starts[t] = starts[t - 1];
      bAct[t] = bAct[t - 1];
    }
    active[t] = id;
    starts[t] = st;
    bAct[t] = b;
  }
  // Gather the general rows column by column of A and C, touching each cache line once; the
  // source row and sign of every column are looked up once, not per entry.
  int numFromA = 0, numFromC = 0;
  for (int k = 0; k < numGeneral; ++k) {
    const int id = active[k];
    if (id < me) {
      gatherA[numFromA++] = {k, static_cast<int>(id), 1.0};
    } else {
      gatherC[numFromC++] = {k, static_cast<int>(rowOf(id)), sign(id)};
    }
  }
  for (Index j = 0; j < n; ++j) {
    double* nj = N.data() + j;
    if (numFromA > 0) {
      const double* aj = qp->A.col(j).data();
      for (int t = 0; t < numFromA; ++t) nj[gatherA[t].column * n] = aj[gatherA[t].row];
    }
    if (numFromC > 0) {
      const double* cj = qp->C.col(j).data();
      for (int t = 0; t < numFromC; ++t) {
        nj[gatherC[t].column * n] = gatherC[t].sign * cj[gatherC[t].row];
      }
    }
  }
  B.leftCols(numGeneral) = N.leftCols(numGeneral);
  for (int c = 0; c < numGeneral; c += 4) {
    const Index s0 = std::min<Index>(starts[c], n - 1);
    const Index cols = std::min(4, numGeneral - c);
    forwardSubstitute(L.data() + s0 * n + s0, n, n - s0, invDiag.data() + s0, B.data() + c * n + s0,
                      n, cols);
  }
  for (int k = numGeneral; k < q; ++k) {
    const int id = active[k];
    const Index j = rowOf(id);
    auto col = B.col(k);
    col.setZero();
    col[j] = sign(id);
    forwardSubstitute(L.data() + j * n + j, n, n - j, invDiag.data() + j, col.data() + j, n, 1);
    starts[k] = static_cast<int>(j);
  }

  auto Bq = B.leftCols(q);
  auto Sq = S.topLeftCorner(q, q);
  // S = BᵀB (lower triangle), then its Cholesky factor in place. A pivot that loses nearly
  // all of its diagonal means (near) dependence, which the QR-based path decides exactly.
  // Column j of B is zero above starts[j], which shortens every product with it.
  for (int j = 0; j < q; ++j) {
    const Index f = starts[j];
    transposedProduct(S.col(j).data() + j, B.col(j).data() + f, n, n - f, q - j,
                      B.col(j).data() + f);
    v[j] = S(j, j);
  }
  const Index ok = choleskyInPlace(S.data(), n, q, tmp.data());
  if (ok < q) return false;
  for (int j = 0; j < q; ++j) {
    if (!(S(j, j) * S(j, j) > kSchurPivotTol * v[j])) {
      return false;
    }
  }
  // Solve for (x, u): S u = b + Bᵀ L⁻¹ g, x = L⁻ᵀ (B u − L⁻¹ g).
  auto schurSolve = [&](const VectorXd& gvec, const VectorXd& bvec, VectorXd& xout,
                        VectorXd& uout) {
    h.head(n) = gvec.head(n);
    L.triangularView<Eigen::Lower>().solveInPlace(h.head(n));
    uout.head(q) = bvec.head(q);
    uout.head(q).noalias() += Bq.transpose() * h.head(n);
    Sq.triangularView<Eigen::Lower>().solveInPlace(uout.head(q));
    Sq.triangularView<Eigen::Lower>().transpose().solveInPlace(uout.head(q));
    xout.head(n) = -h.head(n);
    xout.head(n).noalias() += Bq * uout.head(q);
    L.triangularView<Eigen::Lower>().transpose().solveInPlace(xout.head(n));
  };
  schurSolve(qp->g, bAct, x, u);
  if (!x.head(n).allFinite()) return false;
  // A clearly negative multiplier rejects the set before any further work.
  double umax = q > 0 ? u.head(q).cwiseAbs().maxCoeff() : 0.0;
  for (int k = 0; k < q; ++k) {
    if (kind[active[k]] == kInequality && u[k] < -kWarmCoarseDualTol * (1.0 + umax)) {
      return false;
    }
  }
  for (int k = 0; k < q; ++k) markActive(active[k], true);
  // Whether (x, u) is optimal: multipliers non-negative up to rounding, the equality rows
  // left out as redundant still satisfied, and no other side violated.
  auto holds = [&] {
    const double largest = q > 0 ? u.head(q).cwiseAbs().maxCoeff() : 0.0;
    for (int k = 0; k < q; ++k) {
      if (kind[active[k]] == kInequality && u[k] < -kWarmDualTol * (1.0 + largest)) return false;
    }
    for (int id = 0; id < numSides; ++id) {
      if (kind[id] != kEquality || !redundant[id]) continue;
      const double value = normalDot(id, x);
      if (std::abs(value - rhs(id)) > tol * sideScale(id, value)) return false;
    }
    int p;
    double sp;
    return !selectViolated(p, sp);
  };
  // The Schur complement squares the conditioning of the active set, so refine with the same
  // factors before judging feasibility at the tolerance; a second round settles the cases at
  // the edge of it.
  // Residuals over the active set from the gathered rows (N) rather than all of A and C.
  auto residuals = [&] {
    rd.head(n).noalias() = qp->H * x.head(n);
    rd.head(n) += qp->g;
    rd.head(n).noalias() -= N.leftCols(numGeneral) * u.head(numGeneral);
    rp.head(numGeneral).noalias() = N.leftCols(numGeneral).transpose() * x.head(n);
    rp.head(numGeneral) = bAct.head(numGeneral) - rp.head(numGeneral);
    for (int k = numGeneral; k < q; ++k) {
      const int id = active[k];
      const Index j = rowOf(id);
      rd[j] -= sign(id) * u[k];
      rp[k] = bAct[k] - sign(id) * x[j];
    }
  };
  for (int round = 0; round < 2; ++round) {
    residuals();
    schurSolve(rd, rp, dx, du);
    x.head(n) += dx.head(n);
    u.head(q) += du.head(q);
    if (holds()) {
      for (int k = 0; k < q; ++k) {
        if (kind[active[k]] == kInequality) u[k] = std::max(u[k], 0.0);
      }
      return true;
    }
  }
  return false;
}

void DenseActiveSetSolver::Workspace::writeSolution(QpStatus status) {
  QpSolution& s = *sol;
  s.status = status;
  s.iterations = iterations;
  multipliersToY(u);
  if (status == QpStatus::Optimal) {
    // Active bounds hold to rounding already; put them exactly on the bound.
    for (int k = 0; k < q; ++k) {
      const int id = active[k];
      if (id >= me + 2 * mi) x[rowOf(id)] = sign(id) * bAct[k];
    }
  }
  s.x = x.head(n);
  s.yEq = yEq;
  s.yIneq = yIneq;
  s.yBound = yBound;
  tmp.head(n).noalias() = qp->H * x.head(n);
  s.objective = 0.5 * x.head(n).dot(tmp.head(n)) + qp->g.dot(x.head(n));
  stats.activeSetSize = q;
  if (status == QpStatus::Optimal && options.warmStart) {
    numWarm = 0;
    for (int k = 0; k < q; ++k) {
      if (kind[active[k]] == kInequality) warm[numWarm++] = active[k];
    }
    haveWarm = true;
  }
}

DenseActiveSetSolver::DenseActiveSetSolver() : DenseActiveSetSolver(Options{}) {}

DenseActiveSetSolver::DenseActiveSetSolver(const Options& options)
    : ws_(std::make_unique<Workspace>()) {
  if (options.maxIterations < 0) {
    throw Error("dense-active-set: max_iterations must be >= 0, got " +
                std::to_string(options.maxIterations));
  }
  if (!(options.feasibilityTolerance > 0.0) || !std::isfinite(options.feasibilityTolerance)) {
    throw Error("dense-active-set: feasibility_tolerance must be a positive number, got " +
                std::to_string(options.feasibilityTolerance));
  }
  ws_->options = options;
}

DenseActiveSetSolver::~DenseActiveSetSolver() = default;

std::string DenseActiveSetSolver::typeName() const {
  return "dense-active-set";
}

const DenseActiveSetSolver::Options& DenseActiveSetSolver::options() const {
  return ws_->options;
}

const DenseActiveSetSolver::Stats& DenseActiveSetSolver::lastStats() const {
  return ws_->stats;
}

void DenseActiveSetSolver::reset() {
  ws_->haveWarm = false;
  ws_->numWarm = 0;
  ws_->warmAcceptRate = 1.0;
  ws_->warmSkips = 0;
}

void DenseActiveSetSolver::solve(const QpProblem& qp, QpSolution& solution) {
  Workspace& ws = *ws_;
  ws.stats = Stats{};
  solution.iterations = 0;
  solution.conflict.clear();
  solution.objective = 0.0;
  try {
    if (!ws.validate(qp)) {
      solution.status = QpStatus::InvalidInput;
      return;
    }
    const Index n = qp.H.rows(), me = qp.A.rows(), mi = qp.C.rows();
    if (n != ws.n || me != ws.me || mi != ws.mi) ws.allocate(n, me, mi);
    // Sized once per size; conflict holds at most every active side plus the violated one.
    solution.x.resize(n);
    solution.yEq.resize(me);
    solution.yIneq.resize(mi);
    solution.yBound.resize(n);
    if (solution.conflict.capacity() < static_cast<std::size_t>(n + 2)) {
      solution.conflict.reserve(static_cast<std::size_t>(n + 2));
    }
    ws.qp = &qp;
    ws.sol = &solution;
    ws.tol = ws.options.feasibilityTolerance;
    ws.maxIterations = ws.options.maxIterations > 0 ? ws.options.maxIterations
                                                    : static_cast<int>(10 * (n + me + mi));
    ws.iterations = 0;
    ws.q = 0;
    ws.u.setZero();
    ws.x.setZero();
    ws.classify();

    QpStatus status = ws.factorH();
    if (status != QpStatus::Optimal) {
      ws.writeSolution(status);
      return;
    }
    const bool warm = ws.options.warmStart && ws.haveWarm;
    ws.stats.warmAttempted = warm;
    if (warm) {
      ws.collectGuesses();
      if (ws.warmAcceptRate >= kMinWarmAcceptRate || ws.warmSkips >= kMaxWarmSkips) {
        ws.warmSkips = 0;
        const bool accepted = ws.tryWarm();
        ws.warmAcceptRate = 0.8 * ws.warmAcceptRate + (accepted ? 0.2 : 0.0);
        if (accepted) {
          ws.stats.warmAccepted = true;
          ws.writeSolution(QpStatus::Optimal);
          return;
        }
      } else {
        ++ws.warmSkips;
      }
    }
    status = ws.runDual(warm);
    if (status == QpStatus::Infeasible) ws.q = 0;  // x and u mean nothing there
    ws.writeSolution(status);
  } catch (...) {
    // Only allocation can throw here; report it rather than unwinding into a control loop.
    solution.status = QpStatus::NumericalFailure;
  }
}

}  // namespace mrqp
