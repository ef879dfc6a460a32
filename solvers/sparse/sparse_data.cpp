#include "sparse_data.hpp"

#include <algorithm>
#include <cmath>

namespace mrqp::sparse_detail {

void symmetricMultiply(const Csc& upper, const std::vector<double>& values, const double* x,
                       double* out) {
  std::fill(out, out + upper.cols, 0.0);
  const int* rowIdx = upper.rowIdx.data();
  const double* val = values.data();
  for (int j = 0; j < upper.cols; ++j) {
    const double xj = x[j];
    int p = upper.colPtr[j];
    int end = upper.colPtr[j + 1];
    // Rows increase within a column, so a diagonal entry is the last one: the loop over
    // the strict upper part needs no test per entry.
    double acc = 0.0;
    if (end > p && rowIdx[end - 1] == j) acc = val[--end] * xj;
    double acc2 = 0.0;
    for (; p + 1 < end; p += 2) {
      const int i0 = rowIdx[p], i1 = rowIdx[p + 1];
      const double v0 = val[p], v1 = val[p + 1];
      out[i0] += v0 * xj;
      out[i1] += v1 * xj;
      acc += v0 * x[i0];
      acc2 += v1 * x[i1];
    }
    if (p < end) {
      out[rowIdx[p]] += val[p] * xj;
      acc += val[p] * x[rowIdx[p]];
    }
    out[j] += acc + acc2;
  }
}

void multiply(const Csc& k, const std::vector<double>& values, const double* x, double* out) {
  std::fill(out, out + k.rows, 0.0);
  for (int j = 0; j < k.cols; ++j) {
    double xj = x[j];
    if (xj == 0.0) continue;
    for (int p = k.colPtr[j]; p < k.colPtr[j + 1]; ++p) out[k.rowIdx[p]] += values[p] * xj;
  }
}

void multiplyTransposed(const Csc& k, const std::vector<double>& values, const double* y,
                        double* out) {
  for (int j = 0; j < k.cols; ++j) {
    double acc = 0.0;
    for (int p = k.colPtr[j]; p < k.colPtr[j + 1]; ++p) acc += values[p] * y[k.rowIdx[p]];
    out[j] = acc;
  }
}

namespace {

enum class Fill : std::uint8_t { Ok, Mismatch, Invalid };

// Writes one matrix column by column, either appending to a pattern being rebuilt or into a
// cached pattern whose entries absent from the new data become explicit zeros.
class ColumnWriter {
 public:
  ColumnWriter(Csc& m, bool rebuild) : m_(m), rebuild_(rebuild) {}

  void begin(int j) {
    if (!rebuild_) {
      pos_ = m_.colPtr[j];
      end_ = m_.colPtr[j + 1];
    }
  }
  // Rows must come in increasing order.
  void add(int row, double v) {
    if (rebuild_) {
      m_.rowIdx.push_back(row);
      m_.values.push_back(v);
      return;
    }
    while (pos_ < end_ && m_.rowIdx[pos_] < row) m_.values[pos_++] = 0.0;
    if (pos_ < end_ && m_.rowIdx[pos_] == row)
      m_.values[pos_++] = v;
    else
      ok_ = false;
  }
  void end(int j) {
    if (rebuild_) {
      m_.colPtr[j + 1] = static_cast<int>(m_.rowIdx.size());
    } else {
      while (pos_ < end_) m_.values[pos_++] = 0.0;
    }
  }
  bool ok() const { return ok_; }

 private:
  Csc& m_;
  bool rebuild_;
  bool ok_ = true;
  int pos_ = 0;
  int end_ = 0;
};

void startRebuild(Csc& m, int rows, int cols) {
  m.rows = rows;
  m.cols = cols;
  m.colPtr.assign(cols + 1, 0);
  m.rowIdx.clear();
  m.values.clear();
}

// Calls f(i, v) for the nonzero entries v = x[i], i < len, in order. Runs of zeros (most of
// a block-sparse column) are skipped eight at a time by a test the compiler vectorizes; NaN
// compares unequal to zero, so it always reaches f.
template <class F>
bool forNonzeros(const double* x, int len, F&& f) {
  constexpr int kChunk = 8;
  int i = 0;
  for (; i + kChunk <= len; i += kChunk) {
    bool any = false;
    for (int k = 0; k < kChunk; ++k) any |= x[i + k] != 0.0;
    if (!any) continue;
    for (int k = 0; k < kChunk; ++k) {
      if (x[i + k] != 0.0 && !f(i + k, x[i + k])) return false;
    }
  }
  for (; i < len; ++i) {
    if (x[i] != 0.0 && !f(i, x[i])) return false;
  }
  return true;
}

bool hasBound(const QpProblem& qp, int j) {
  return std::isfinite(qp.xl[j]) || std::isfinite(qp.xu[j]);
}

// A range lo ≤ v ≤ hi is well-formed when neither side is NaN, lo ≤ hi, and neither side
// is the infinity that no value can meet.
bool validRange(double lo, double hi) {
  return !std::isnan(lo) && !std::isnan(hi) && lo <= hi && lo != kInf && hi != -kInf;
}

Fill fillData(const QpProblem& qp, bool rebuild, SparseQpData& d) {
  const int n = d.n;
  const int me = d.me;
  const int mi = d.mi;
  if (rebuild) {
    d.boundRow.assign(n, -1);
    int m = me + mi;
    for (int j = 0; j < n; ++j) {
      if (hasBound(qp, j)) d.boundRow[j] = m++;
    }
    d.m = m;
    d.origin.resize(m);
    d.kind.resize(m);
    for (int r = 0; r < me; ++r) {
      d.origin[r] = r;
      d.kind[r] = RowKind::Equality;
    }
    for (int r = 0; r < mi; ++r) {
      d.origin[me + r] = r;
      d.kind[me + r] = RowKind::Inequality;
    }
    for (int j = 0; j < n; ++j) {
      if (d.boundRow[j] >= 0) {
        d.origin[d.boundRow[j]] = j;
        d.kind[d.boundRow[j]] = RowKind::Bound;
      }
    }
    startRebuild(d.P, n, n);
    startRebuild(d.K, d.m, n);
  } else {
    for (int j = 0; j < n; ++j) {
      if (hasBound(qp, j) != (d.boundRow[j] >= 0)) return Fill::Mismatch;
    }
  }

  // H must be symmetric (to 1e-9 relative) and finite. The check compares the triangles
  // in tiles, so that the transposed reads stay in cache; the pattern and values are then
  // read from the upper triangle alone, column by column.
  const double* h = qp.H.data();
  const auto ld = static_cast<std::ptrdiff_t>(n);
  double asym = 0.0;
  double hmax = 0.0;
  constexpr int kTile = 32;
  for (int jb = 0; jb < n; jb += kTile) {
    const int je = std::min(n, jb + kTile);
    for (int ib = 0; ib <= jb; ib += kTile) {
      for (int j = jb; j < je; ++j) {
        const int ie = std::min(ib + kTile, j + 1);
        for (int i = ib; i < ie; ++i) {
          double a = h[i + j * ld];
          double b = h[j + i * ld];
          if (!std::isfinite(a) || !std::isfinite(b)) return Fill::Invalid;
          asym = std::max(asym, std::abs(a - b));
          hmax = std::max(hmax, std::abs(a));
        }
      }
    }
  }
  if (asym > 1e-9 * hmax) return Fill::Invalid;
  ColumnWriter pw(d.P, rebuild);
  for (int j = 0; j < n; ++j) {
    pw.begin(j);
    forNonzeros(h + j * ld, j + 1, [&](int i, double v) {
      pw.add(i, v);
      return true;
    });
    pw.end(j);
    if (!pw.ok()) return Fill::Mismatch;
  }

  const double* a = qp.A.data();
  const double* c = qp.C.data();
  ColumnWriter kw(d.K, rebuild);
  for (int j = 0; j < n; ++j) {
    kw.begin(j);
    auto addK = [&](int offset) {
      return [&kw, offset](int r, double v) {
        if (!std::isfinite(v)) return false;
        kw.add(offset + r, v);
        return true;
      };
    };
    if (!forNonzeros(a + static_cast<std::ptrdiff_t>(j) * me, me, addK(0)) ||
        !forNonzeros(c + static_cast<std::ptrdiff_t>(j) * mi, mi, addK(me))) {
      return Fill::Invalid;
    }
    if (d.boundRow[j] >= 0) kw.add(d.boundRow[j], 1.0);
    kw.end(j);
    if (!kw.ok()) return Fill::Mismatch;
  }
  return Fill::Ok;
}

// OSQP's guard on Ruiz factors: rows or columns that are (nearly) empty are left alone, and
// no factor exceeds 1e4, so that one tiny or huge entry cannot dominate the scaling.
// Number of entries of the union of the patterns of `a` and `b` (same shape).
int unionSize(const Csc& a, const Csc& b) {
  int count = 0;
  for (int j = 0; j < a.cols; ++j) {
    int p = a.colPtr[j], pe = a.colPtr[j + 1];
    int q = b.colPtr[j], qe = b.colPtr[j + 1];
    while (p < pe && q < qe) {
      int ra = a.rowIdx[p], rb = b.rowIdx[q];
      p += ra <= rb;
      q += rb <= ra;
      ++count;
    }
    count += (pe - p) + (qe - q);
  }
  return count;
}

// a = pattern union of a and b, keeping the values of a (entries only in b become zeros).
void unite(Csc& a, const Csc& b, Csc& out) {
  out.rows = a.rows;
  out.cols = a.cols;
  out.colPtr.assign(a.cols + 1, 0);
  out.rowIdx.clear();
  out.values.clear();
  for (int j = 0; j < a.cols; ++j) {
    int p = a.colPtr[j], pe = a.colPtr[j + 1];
    int q = b.colPtr[j], qe = b.colPtr[j + 1];
    while (p < pe || q < qe) {
      int ra = p < pe ? a.rowIdx[p] : a.rows;
      int rb = q < qe ? b.rowIdx[q] : a.rows;
      if (ra <= rb) {
        out.rowIdx.push_back(ra);
        out.values.push_back(a.values[p++]);
        q += rb == ra;
      } else {
        out.rowIdx.push_back(rb);
        out.values.push_back(0.0);
        ++q;
      }
    }
    out.colPtr[j + 1] = static_cast<int>(out.rowIdx.size());
  }
  std::swap(a, out);
}

double limitNorm(double v) {
  if (v < 1e-4) return 1.0;
  return std::min(v, 1e4);
}

}  // namespace

SparseQpData::Load SparseQpData::load(const QpProblem& qp) {
  const Eigen::Index nq = qp.H.rows();
  const Eigen::Index meq = qp.A.rows();
  const Eigen::Index miq = qp.C.rows();
  if (qp.H.cols() != nq || qp.g.size() != nq || qp.xl.size() != nq || qp.xu.size() != nq ||
      qp.b.size() != meq || qp.l.size() != miq || qp.u.size() != miq ||
      (meq > 0 && qp.A.cols() != nq) || (miq > 0 && qp.C.cols() != nq)) {
    return Load::Invalid;
  }
  if (!qp.g.allFinite() || !qp.b.allFinite()) return Load::Invalid;
  for (Eigen::Index i = 0; i < miq; ++i) {
    if (!validRange(qp.l[i], qp.u[i])) return Load::Invalid;
  }
  for (Eigen::Index j = 0; j < nq; ++j) {
    if (!validRange(qp.xl[j], qp.xu[j])) return Load::Invalid;
  }

  Load result = Load::SamePattern;
  bool sameSizes = !P.colPtr.empty() && n == nq && me == meq && mi == miq;
  Fill f = Fill::Mismatch;
  if (sameSizes) f = fillData(qp, false, *this);
  if (f == Fill::Mismatch) {
    // The cached pattern, to be united with the new one when that costs little: patterns
    // that alternate (contacts that come and go) then settle on their union after a few
    // solves instead of being analyzed anew every time.
    if (sameSizes) {
      std::swap(oldP_, P);
      std::swap(oldK_, K);
      oldBoundRow_ = boundRow;
    }
    n = static_cast<int>(nq);
    me = static_cast<int>(meq);
    mi = static_cast<int>(miq);
    f = fillData(qp, true, *this);
    result = Load::NewPattern;
    if (f == Fill::Ok && sameSizes && boundRow == oldBoundRow_) {
      const int newEntries = P.nnz() + K.nnz();
      const int unitedEntries = unionSize(P, oldP_) + unionSize(K, oldK_);
      if (unitedEntries - newEntries <= kUnionSlack * newEntries + 16) {
        unite(P, oldP_, scratch_);
        unite(K, oldK_, scratch_);
      }
    }
    if (f == Fill::Ok) buildRows();
  }
  if (f == Fill::Invalid) {
    clear();
    return Load::Invalid;
  }

  q = qp.g;
  lo.resize(m);
  hi.resize(m);
  for (int r = 0; r < m; ++r) {
    int o = origin[r];
    switch (kind[r]) {
      case RowKind::Equality:
        lo[r] = hi[r] = qp.b[o];
        break;
      case RowKind::Inequality:
        lo[r] = qp.l[o];
        hi[r] = qp.u[o];
        break;
      case RowKind::Bound:
        lo[r] = qp.xl[o];
        hi[r] = qp.xu[o];
        break;
    }
  }
  return result;
}

void SparseQpData::buildRows() {
  rowPtr.assign(m + 1, 0);
  for (int p = 0; p < K.nnz(); ++p) ++rowPtr[K.rowIdx[p] + 1];
  for (int r = 0; r < m; ++r) rowPtr[r + 1] += rowPtr[r];
  rowCol.resize(K.nnz());
  rowSrc.resize(K.nnz());
  std::vector<int> next(rowPtr.begin(), rowPtr.end() - 1);
  for (int j = 0; j < n; ++j) {
    for (int p = K.colPtr[j]; p < K.colPtr[j + 1]; ++p) {
      int q = next[K.rowIdx[p]]++;
      rowCol[q] = j;
      rowSrc[q] = p;
    }
  }
}

void SparseQpData::clear() {
  n = me = mi = m = 0;
  P = Csc{};
  K = Csc{};
  origin.clear();
  kind.clear();
  boundRow.clear();
}

void SparseQpData::equilibrate(int iterations) {
  pScaled = P.values;
  kScaled = K.values;
  qScaled = q;
  D.setOnes(n);
  E.setOnes(m);
  c = 1.0;
  // Column norms of P and K and row norms of K, of the current scaled values. Each Ruiz
  // pass rescales and measures the next norms in the same sweep; the cost factor of a pass
  // is applied to P lazily in the next sweep.
  Eigen::VectorXd& colP = wx_;
  Eigen::VectorXd& colK = wx2_;
  Eigen::VectorXd& dt = wx3_;
  Eigen::VectorXd& rowK = wm_;
  Eigen::VectorXd& et = wm2_;
  auto sweep = [&](bool rescale, double pFactor) {
    colP.setZero(n);
    colK.setZero(n);
    rowK.setZero(m);
    // The norms of column j accumulate in registers: a running maximum in memory would
    // chain every entry to the previous one through a store and a load.
    for (int j = 0; j < n; ++j) {
      const double fj = rescale ? dt[j] * pFactor : 1.0;
      double pj = 0.0;
      for (int p = P.colPtr[j]; p < P.colPtr[j + 1]; ++p) {
        int i = P.rowIdx[p];
        double v = pScaled[p];
        if (rescale) pScaled[p] = v = v * dt[i] * fj;
        double a = std::abs(v);
        pj = std::max(pj, a);
        colP[i] = std::max(colP[i], a);
      }
      colP[j] = std::max(colP[j], pj);
      const double gj = rescale ? dt[j] : 1.0;
      double kj = 0.0;
      for (int p = K.colPtr[j]; p < K.colPtr[j + 1]; ++p) {
        int r = K.rowIdx[p];
        double v = kScaled[p];
        if (rescale) kScaled[p] = v = v * et[r] * gj;
        double a = std::abs(v);
        kj = std::max(kj, a);
        rowK[r] = std::max(rowK[r], a);
      }
      colK[j] = kj;
    }
  };
  if (iterations > 0) sweep(false, 1.0);
  double pending = 1.0;
  for (int it = 0; it < iterations; ++it) {
    dt.resize(n);
    et.resize(m);
    for (int j = 0; j < n; ++j) dt[j] = 1.0 / std::sqrt(limitNorm(std::max(colP[j], colK[j])));
    for (int r = 0; r < m; ++r) et[r] = 1.0 / std::sqrt(limitNorm(rowK[r]));
    sweep(true, pending);
    qScaled.array() *= dt.array();
    D.array() *= dt.array();
    E.array() *= et.array();
    // Cost scaling balances the Hessian against the linear term.
    double meanP = n > 0 ? colP.mean() : 0.0;
    double normQ = n > 0 ? qScaled.lpNorm<Eigen::Infinity>() : 0.0;
    pending = 1.0 / limitNorm(std::max(meanP, normQ));
    colP *= pending;
    qScaled *= pending;
    c *= pending;
  }
  if (pending != 1.0) {
    for (double& v : pScaled) v *= pending;
  }
  loScaled = E.cwiseProduct(lo);
  hiScaled = E.cwiseProduct(hi);
}

void SparseQpData::rescale() {
  pScaled.resize(P.values.size());
  kScaled.resize(K.values.size());
  for (int j = 0; j < n; ++j) {
    for (int p = P.colPtr[j]; p < P.colPtr[j + 1]; ++p) {
      pScaled[p] = c * D[P.rowIdx[p]] * D[j] * P.values[p];
    }
    for (int p = K.colPtr[j]; p < K.colPtr[j + 1]; ++p) {
      kScaled[p] = E[K.rowIdx[p]] * D[j] * K.values[p];
    }
  }
  qScaled = c * D.cwiseProduct(q);
  loScaled = E.cwiseProduct(lo);
  hiScaled = E.cwiseProduct(hi);
}

KktResiduals SparseQpData::residuals(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  KktResiduals r;
  Eigen::VectorXd& hx = wx_;
  Eigen::VectorXd& aty = wx2_;
  Eigen::VectorXd& cty = wx3_;
  Eigen::VectorXd& kx = wm_;
  hx.resize(n);
  aty.setZero(n);
  cty.setZero(n);
  kx.setZero(m);
  symmetricMultiply(P, P.values, x.data(), hx.data());
  double normYb = 0.0;
  for (int j = 0; j < n; ++j) {
    double xj = x[j];
    for (int p = K.colPtr[j]; p < K.colPtr[j + 1]; ++p) {
      int row = K.rowIdx[p];
      double v = K.values[p];
      kx[row] += v * xj;
      switch (kind[row]) {
        case RowKind::Equality:
          aty[j] += v * y[row];
          break;
        case RowKind::Inequality:
          cty[j] += v * y[row];
          break;
        case RowKind::Bound:
          normYb = std::max(normYb, std::abs(y[row]));
          break;
      }
    }
  }
  auto inf = [](const Eigen::VectorXd& v) { return v.size() ? v.lpNorm<Eigen::Infinity>() : 0.0; };
  double scaleStat = 1.0 + std::max(inf(hx), inf(q));
  if (me > 0) scaleStat = std::max(scaleStat, 1.0 + inf(aty));
  if (mi > 0) scaleStat = std::max(scaleStat, 1.0 + inf(cty));
  scaleStat = std::max(scaleStat, 1.0 + normYb);
  double stat = 0.0;
  for (int j = 0; j < n; ++j) {
    double yb = boundRow[j] >= 0 ? y[boundRow[j]] : 0.0;
    stat = std::max(stat, std::abs(hx[j] + q[j] + aty[j] + cty[j] + yb));
  }
  r.stationarity = stat / scaleStat;

  if (me > 0) {
    double normAx = kx.head(me).lpNorm<Eigen::Infinity>();
    double normB = lo.head(me).lpNorm<Eigen::Infinity>();
    r.primalEquality =
        (kx.head(me) - lo.head(me)).lpNorm<Eigen::Infinity>() / (1.0 + std::max(normAx, normB));
  }
  double gap = 0.0;  // Σ y · (side − value): the duality gap, with stationarity
  for (int row = me; row < m; ++row) {
    double v = kx[row];
    double l = lo[row];
    double u = hi[row];
    double scale = 1.0 + std::abs(v);
    if (std::isfinite(l)) scale = std::max(scale, 1.0 + std::abs(l));
    if (std::isfinite(u)) scale = std::max(scale, 1.0 + std::abs(u));
    double viol = std::max({0.0, l - v, v - u});
    r.primalInequality = std::max(r.primalInequality, viol / scale);
    double yr = y[row];
    if (yr > 0) {
      if (u == kInf) {
        r.dualSign = std::max(r.dualSign, yr);
      } else {
        r.complementarity = std::max(r.complementarity, yr * std::abs(u - v) / scale);
        gap += yr * (u - v);
      }
    } else if (yr < 0) {
      if (l == -kInf) {
        r.dualSign = std::max(r.dualSign, -yr);
      } else {
        r.complementarity = std::max(r.complementarity, -yr * std::abs(v - l) / scale);
        gap += yr * (l - v);
      }
    }
  }
  r.dualityGap = std::abs(gap) / (1.0 + std::abs(0.5 * x.dot(hx) + q.dot(x)));
  return r;
}

double SparseQpData::objective(const Eigen::VectorXd& x) {
  wx_.resize(n);
  symmetricMultiply(P, P.values, x.data(), wx_.data());
  return 0.5 * x.dot(wx_) + q.dot(x);
}

QpRowRef SparseQpData::rowRef(int r, bool upper) const {
  QpRowRef ref{};
  switch (kind[r]) {
    case RowKind::Equality:
      ref.kind = QpRowRef::Kind::Equality;
      break;
    case RowKind::Inequality:
      ref.kind = QpRowRef::Kind::Inequality;
      break;
    case RowKind::Bound:
      ref.kind = QpRowRef::Kind::Bound;
      break;
  }
  ref.index = origin[r];
  ref.upper = upper;
  return ref;
}

}  // namespace mrqp::sparse_detail
