#include "random_qp.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace mrqp::testing {

namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
int uniformInt(std::mt19937& rng, int lo, int hi) {
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}
bool coin(std::mt19937& rng, double p) {
  return uniform(rng, 0.0, 1.0) < p;
}

MatrixXd gaussian(std::mt19937& rng, Index rows, Index cols) {
  std::normal_distribution<double> dist;
  MatrixXd m(rows, cols);
  for (Index j = 0; j < cols; ++j) {
    for (Index i = 0; i < rows; ++i) m(i, j) = dist(rng);
  }
  return m;
}

// Gram–Schmidt on Gaussian columns, each orthogonalized twice ("twice is enough").
MatrixXd randomOrthogonal(std::mt19937& rng, Index n) {
  MatrixXd q = gaussian(rng, n, n);
  for (Index j = 0; j < n; ++j) {
    for (int pass = 0; pass < 2; ++pass) {
      for (Index k = 0; k < j; ++k) q.col(j) -= q.col(k).dot(q.col(j)) * q.col(k);
    }
    q.col(j).normalize();
  }
  return q;
}

// Q diag(λ) Qᵀ with eigenvalues spread log-uniformly over [scale/cond, scale].
MatrixXd randomSpd(std::mt19937& rng, Index n, double cond) {
  const double scale = std::pow(10.0, uniform(rng, -0.5, 1.0));
  VectorXd lambda(n);
  for (Index i = 0; i < n; ++i) {
    const double t = n > 1 ? static_cast<double>(i) / static_cast<double>(n - 1) : 0.0;
    lambda[i] = scale * std::pow(cond, -t);
  }
  MatrixXd q = randomOrthogonal(rng, n);
  MatrixXd h = q * lambda.asDiagonal() * q.transpose();
  return 0.5 * (h + h.transpose());
}

// How a constraint side relates to the chosen optimum x*.
enum class Role {
  Inactive,   // strictly satisfied, zero multiplier
  Lower,      // lower side active, multiplier < 0
  Upper,      // upper side active, multiplier > 0
  Fixed,      // l == u, multiplier of either sign
  WeakLower,  // lower side active with zero multiplier (degenerate)
  WeakUpper,  // upper side active with zero multiplier (degenerate)
};

// Sets the two sides of a row (or bound) with value v at x* for the given role and returns
// its multiplier in the documented sign convention.
double placeSides(std::mt19937& rng, Role role, double v, double& lo, double& hi) {
  const double magnitude = std::pow(10.0, uniform(rng, -1.0, 1.0));
  auto gap = [&] { return coin(rng, 0.4) ? kInf : std::pow(10.0, uniform(rng, -1.5, 0.7)); };
  switch (role) {
    case Role::Inactive: {
      const bool free = coin(rng, 0.05);
      lo = free ? -kInf : v - gap();
      hi = free ? kInf : v + gap();
      if (!free && lo == -kInf && hi == kInf) lo = v - 0.5;
      return 0.0;
    }
    case Role::Lower:
    case Role::WeakLower:
      lo = v;
      hi = v + gap();
      return role == Role::Lower ? -magnitude : 0.0;
    case Role::Upper:
    case Role::WeakUpper:
      hi = v;
      lo = v - gap();
      return role == Role::Upper ? magnitude : 0.0;
    case Role::Fixed:
      lo = hi = v;
      return coin(rng, 0.5) ? magnitude : -magnitude;
  }
  return 0.0;
}

Role activeRole(std::mt19937& rng) {
  return coin(rng, 0.5) ? Role::Lower : Role::Upper;
}

// g from stationarity at the chosen primal-dual point.
void closeKkt(QpProblem& qp, const VectorXd& xs, const VectorXd& yEq, const VectorXd& yIneq,
              const VectorXd& yBound) {
  qp.g = -(qp.H * xs + qp.A.transpose() * yEq + qp.C.transpose() * yIneq + yBound);
}

// Scales rows of m by factors 10^[-1, 1] so the solver sees uneven row norms.
void scaleRows(std::mt19937& rng, MatrixXd& m) {
  for (Index i = 0; i < m.rows(); ++i) m.row(i) *= std::pow(10.0, uniform(rng, -1.0, 1.0));
}

}  // namespace

QpProblem randomFeasibleQp(std::mt19937& rng, const RandomQpOptions& options) {
  VectorXd optimum;
  return randomFeasibleQp(rng, options, optimum);
}

QpProblem randomFeasibleQp(std::mt19937& rng, const RandomQpOptions& o, VectorXd& optimum) {
  const Index n = std::max(1, o.n);
  const Index baseEq = std::clamp<Index>(o.numEq, 0, n);
  const Index numRedundant = o.redundantEq && baseEq > 0 ? std::max<Index>(1, baseEq / 3) : 0;
  const Index me = baseEq + numRedundant;
  const Index baseIneq = std::max(0, o.numIneq);
  const Index numDuplicates = o.degenerate ? std::max<Index>(1, baseIneq / 10) : 0;
  const Index mi = baseIneq + (baseIneq > 0 ? numDuplicates : 0);

  QpProblem qp;
  qp.resize(n, me, mi);
  qp.H = randomSpd(rng, n, std::max(1.0, o.conditionNumber));
  VectorXd xs = gaussian(rng, n, 1);
  VectorXd yEq = VectorXd::Zero(me), yIneq = VectorXd::Zero(mi), yBound = VectorXd::Zero(n);

  // Equalities: independent random rows, then combinations of them with matching b.
  if (baseEq > 0) {
    MatrixXd a = gaussian(rng, baseEq, n);
    scaleRows(rng, a);
    qp.A.topRows(baseEq) = a;
    for (Index i = 0; i < baseEq; ++i) yEq[i] = uniform(rng, -3.0, 3.0);
    for (Index k = 0; k < numRedundant; ++k) {
      VectorXd w = gaussian(rng, baseEq, 1);
      if (coin(rng, 0.3)) {  // an exact duplicate, the commonest redundancy in practice
        w.setZero();
        w[uniformInt(rng, 0, static_cast<int>(baseEq) - 1)] = 1.0;
      }
      qp.A.row(baseEq + k) = w.transpose() * a;
    }
  }
  qp.b = qp.A * xs;

  // Budget of strongly active sides so that active normals stay independent.
  Index budget = n - baseEq;
  const Index wantActive = static_cast<Index>(std::lround(o.activeFraction * baseIneq));

  // Bounds: about a third of the variables are bounded.
  for (Index j = 0; j < n; ++j) {
    if (!coin(rng, 0.35)) continue;
    Role role = Role::Inactive;
    const double pick = uniform(rng, 0.0, 1.0);
    if (o.tightBounds && pick < 0.15 && budget > 0) {
      role = Role::Fixed;
    } else if (pick < 0.5 && budget > 0) {
      role = activeRole(rng);
    } else if (o.degenerate && pick < 0.6) {
      role = coin(rng, 0.5) ? Role::WeakLower : Role::WeakUpper;
    }
    if (role == Role::Fixed || role == Role::Lower || role == Role::Upper) --budget;
    double lo, hi;
    yBound[j] = placeSides(rng, role, xs[j], lo, hi);
    qp.xl[j] = lo;
    qp.xu[j] = hi;
  }

  // Inequalities.
  if (baseIneq > 0) {
    MatrixXd c = gaussian(rng, baseIneq, n);
    // Some rows touch only a few variables, as constraint Jacobians often do.
    for (Index i = 0; i < baseIneq; ++i) {
      if (coin(rng, 0.3)) {
        for (Index j = 0; j < n; ++j) {
          if (coin(rng, 0.7)) c(i, j) = 0.0;
        }
        c(i, uniformInt(rng, 0, static_cast<int>(n) - 1)) += 1.0;
      }
    }
    scaleRows(rng, c);
    qp.C.topRows(baseIneq) = c;
    VectorXd v = c * xs;
    Index activeLeft = wantActive;
    for (Index i = 0; i < baseIneq; ++i) {
      Role role = Role::Inactive;
      const Index rowsLeft = baseIneq - i;
      if (activeLeft > 0 && budget > 0 && uniform(rng, 0.0, 1.0) * rowsLeft < activeLeft) {
        role = o.tightBounds && coin(rng, 0.15) ? Role::Fixed : activeRole(rng);
        --activeLeft;
        --budget;
      } else if (o.degenerate && coin(rng, 0.15)) {
        role = coin(rng, 0.5) ? Role::WeakLower : Role::WeakUpper;
      }
      double lo, hi;
      yIneq[i] = placeSides(rng, role, v[i], lo, hi);
      qp.l[i] = lo;
      qp.u[i] = hi;
    }
    // Duplicates of rows (active ones preferred), possibly rescaled, with zero multiplier.
    for (Index k = 0; k < mi - baseIneq; ++k) {
      Index src = uniformInt(rng, 0, static_cast<int>(baseIneq) - 1);
      for (int tries = 0; tries < 10 && yIneq[src] == 0.0; ++tries) {
        src = uniformInt(rng, 0, static_cast<int>(baseIneq) - 1);
      }
      const double s = coin(rng, 0.5) ? 1.0 : uniform(rng, 0.5, 2.0);
      const Index dst = baseIneq + k;
      qp.C.row(dst) = s * qp.C.row(src);
      qp.l[dst] = s * qp.l[src];
      qp.u[dst] = s * qp.u[src];
      yIneq[dst] = 0.0;
    }
  }
  closeKkt(qp, xs, yEq, yIneq, yBound);
  optimum = xs;
  return qp;
}

QpProblem randomInfeasibleQp(std::mt19937& rng, int n) {
  RandomQpOptions o;
  o.n = std::max(2, n);
  o.numEq = uniformInt(rng, 0, std::max(1, o.n / 4));
  o.numIneq = uniformInt(rng, o.n / 2, 2 * o.n);
  o.activeFraction = uniform(rng, 0.0, 0.4);
  o.conditionNumber = std::pow(10.0, uniform(rng, 0.0, 4.0));
  QpProblem qp = randomFeasibleQp(rng, o);
  const Index nn = qp.numVariables();
  const double delta = std::pow(10.0, uniform(rng, -2.0, 0.0));  // clearly beyond tolerance
  VectorXd x0 = gaussian(rng, nn, 1);

  auto appendIneq = [&](const VectorXd& row, double lo, double hi) {
    const Index i = qp.C.rows();
    qp.C.conservativeResize(i + 1, nn);
    qp.l.conservativeResize(i + 1);
    qp.u.conservativeResize(i + 1);
    qp.C.row(i) = row.transpose();
    qp.l[i] = lo;
    qp.u[i] = hi;
  };
  auto appendEq = [&](const VectorXd& row, double rhs) {
    const Index i = qp.A.rows();
    qp.A.conservativeResize(i + 1, nn);
    qp.b.conservativeResize(i + 1);
    qp.A.row(i) = row.transpose();
    qp.b[i] = rhs;
  };

  switch (uniformInt(rng, 0, 5)) {
    case 0: {  // the same row bounded from both sides by disjoint intervals
      VectorXd c = gaussian(rng, nn, 1);
      const double v = c.dot(x0);
      const double s = uniform(rng, 0.5, 2.0);
      appendIneq(c, v, kInf);
      appendIneq(s * c, -kInf, s * (v - delta));
      break;
    }
    case 1: {  // an equality contradicting a combination of two others
      VectorXd a1 = gaussian(rng, nn, 1), a2 = gaussian(rng, nn, 1);
      const double b1 = a1.dot(x0), b2 = a2.dot(x0);
      appendEq(a1, b1);
      appendEq(a2, b2);
      const double s1 = uniform(rng, -2.0, 2.0), s2 = uniform(rng, -2.0, 2.0);
      appendEq(s1 * a1 + s2 * a2, s1 * b1 + s2 * b2 + delta);
      break;
    }
    case 2: {  // k rows whose positive combination is zero while their sides sum positive
      const int k = uniformInt(rng, 2, std::min(6, static_cast<int>(nn) + 1));
      MatrixXd rows = gaussian(rng, nn, k - 1);
      VectorXd lambda(k);
      for (int i = 0; i < k; ++i) lambda[i] = uniform(rng, 0.2, 2.0);
      VectorXd last = -(rows * lambda.head(k - 1)) / lambda[k - 1];
      // Sides: rowᵢᵀx ≥ bᵢ with Σ λᵢ bᵢ = delta > 0 while Σ λᵢ rowᵢ = 0.
      VectorXd b(k);
      for (int i = 0; i < k - 1; ++i) b[i] = rows.col(i).dot(x0) - uniform(rng, 0.0, 1.0);
      b[k - 1] = (delta - lambda.head(k - 1).dot(b.head(k - 1))) / lambda[k - 1];
      for (int i = 0; i < k; ++i) {
        VectorXd row = i < k - 1 ? VectorXd(rows.col(i)) : last;
        if (coin(rng, 0.5)) {
          appendIneq(row, b[i], coin(rng, 0.5) ? kInf : b[i] + 10.0);
        } else {  // the same constraint written as an upper side of the negated row
          appendIneq(-row, coin(rng, 0.5) ? -kInf : -b[i] - 10.0, -b[i]);
        }
      }
      break;
    }
    case 3: {  // non-negative variables whose positive combination must be negative
      const int k = uniformInt(rng, 1, std::min(5, static_cast<int>(nn)));
      VectorXd row = VectorXd::Zero(nn);
      for (int t = 0; t < k; ++t) {
        const Index j = uniformInt(rng, 0, static_cast<int>(nn) - 1);
        qp.xl[j] = std::min(qp.xl[j] == -kInf ? 0.0 : qp.xl[j], qp.xu[j]);
        qp.xl[j] = std::max(qp.xl[j], -1.0);
        if (qp.xu[j] < qp.xl[j]) qp.xu[j] = qp.xl[j];
        row[j] += uniform(rng, 0.5, 2.0);
      }
      double minValue = 0.0;  // smallest value of the row over the box
      for (Index j = 0; j < nn; ++j) {
        if (row[j] > 0.0) minValue += row[j] * qp.xl[j];
      }
      appendIneq(row, -kInf, minValue - delta);
      break;
    }
    case 4: {  // a fixed variable against an equality on it
      const Index j = uniformInt(rng, 0, static_cast<int>(nn) - 1);
      const double value = uniform(rng, -1.0, 1.0);
      qp.xl[j] = qp.xu[j] = value;
      VectorXd row = VectorXd::Zero(nn);
      const double s = uniform(rng, 0.5, 2.0);
      row[j] = s;
      appendEq(row, s * (value + delta));
      break;
    }
    default: {  // an equality against an inequality on the same row
      VectorXd a = gaussian(rng, nn, 1);
      const double v = a.dot(x0);
      appendEq(a, v);
      const double s = uniform(rng, 0.5, 2.0);
      if (coin(rng, 0.5)) {
        appendIneq(s * a, s * (v + delta), kInf);
      } else {
        appendIneq(-s * a, -kInf, -s * (v + delta));
      }
      break;
    }
  }
  return qp;
}

namespace {

// Smooth scalar a + b·sin(2π k / period + phase), the shape of every slowly varying quantity
// in a WBC sequence.
struct Wave {
  double offset = 0.0, amplitude = 1.0, period = 1000.0, phase = 0.0;
  double at(int k) const {
    return offset + amplitude * std::sin(2.0 * std::numbers::pi * k / period + phase);
  }
};

// A wave whose positive part is "active" for about `activeFraction` of rows on average;
// offsets near ±amplitude make it cross zero rarely.
Wave activityWave(std::mt19937& rng, double activeFraction) {
  Wave w;
  w.amplitude = uniform(rng, 0.5, 3.0);
  // Rows of the first kind are active ~92% of the time, the others ~8%; mix them so that
  // the expected active fraction is the requested one.
  const double mostlyActive = std::clamp((activeFraction - 0.083) / 0.834, 0.0, 1.0);
  const double rho = coin(rng, mostlyActive) ? uniform(rng, 0.3, 2.5) : uniform(rng, -2.5, -0.3);
  w.offset = rho * w.amplitude;
  w.period = uniform(rng, 400.0, 3000.0);
  w.phase = uniform(rng, 0.0, 2.0 * std::numbers::pi);
  return w;
}

// Product of a few small random plane rotations, applied to drift a basis step by step.
void driftRotation(std::mt19937& rng, MatrixXd& rot, double angle) {
  const Index m = rot.cols();
  if (m < 2) return;
  for (int t = 0; t < 3; ++t) {
    const Index a = uniformInt(rng, 0, static_cast<int>(m) - 1);
    Index b = uniformInt(rng, 0, static_cast<int>(m) - 2);
    if (b >= a) ++b;
    const double th = uniform(rng, -angle, angle);
    const double c = std::cos(th), s = std::sin(th);
    VectorXd ca = rot.col(a);
    rot.col(a) = c * ca + s * rot.col(b);
    rot.col(b) = c * rot.col(b) - s * ca;
  }
}

// Right-multiplies the first `nj` columns of m by rot.
MatrixXd rotateJointColumns(const MatrixXd& m, const MatrixXd& rot, Index nj) {
  MatrixXd out = m;
  out.leftCols(nj) = m.leftCols(nj) * rot;
  return out;
}

}  // namespace

std::vector<QpProblem> wbcSequence(std::mt19937& rng, int n, int numEq, int numIneq, int numActive,
                                   int steps) {
  const Index nv = std::max(3, n);
  const Index nf = nv / 3;  // contact-force-like variables, ≥ 0
  const Index nj = nv - nf;
  const Index me = std::clamp<Index>(numEq, 0, nv / 2);
  const Index mi = std::max(0, numIneq);
  const double activeFraction =
      mi > 0 ? std::clamp(static_cast<double>(numActive) / static_cast<double>(mi), 0.0, 1.0) : 0.0;

  // Task Jacobians stacked: the cost is ½|T x − target|² plus a small regularization.
  const Index nt = nv + nv / 2;
  MatrixXd t0 = gaussian(rng, nt, nv);
  MatrixXd a0 = gaussian(rng, me, nv);
  // Constraint rows: the first part act on forces only (friction-pyramid-like, one-sided),
  // the rest are dense "Jacobian" rows on the joints (limit-like, two-sided).
  MatrixXd c0 = MatrixXd::Zero(mi, nv);
  const Index numForceRows = std::min<Index>(mi / 3, 2 * nf);
  std::vector<bool> twoSided(static_cast<std::size_t>(mi), false);
  for (Index i = 0; i < mi; ++i) {
    if (i < numForceRows && nf >= 3) {
      const Index base = nj + (i % std::max<Index>(1, nf / 3)) * 3;
      for (Index k = 0; k < 3 && base + k < nv; ++k) c0(i, base + k) = uniform(rng, -1.0, 1.0);
      c0(i, std::min(base + 2, nv - 1)) += 1.0;
    } else {
      c0.row(i).head(nj) = gaussian(rng, 1, nj);
      twoSided[static_cast<std::size_t>(i)] = coin(rng, 0.6);
    }
  }
  std::vector<Wave> rowWave, forceWave, jointWave, eqWave;
  std::vector<bool> upper;
  std::vector<double> otherGap;
  for (Index i = 0; i < mi; ++i) {
    rowWave.push_back(activityWave(rng, activeFraction));
    upper.push_back(coin(rng, 0.5));
    otherGap.push_back(twoSided[static_cast<std::size_t>(i)] ? uniform(rng, 0.2, 2.0) : kInf);
  }
  for (Index j = 0; j < nf; ++j) forceWave.push_back(activityWave(rng, 0.35));
  for (Index j = 0; j < nj; ++j) {
    jointWave.push_back(Wave{uniform(rng, -1.0, 1.0), uniform(rng, 0.1, 0.5),
                             uniform(rng, 300.0, 2000.0), uniform(rng, 0.0, 6.3)});
  }
  for (Index i = 0; i < me; ++i) {
    eqWave.push_back(Wave{uniform(rng, -2.0, 2.0), uniform(rng, 0.2, 1.0),
                          uniform(rng, 300.0, 2000.0), uniform(rng, 0.0, 6.3)});
  }
  const double reg = 1e-2;
  MatrixXd taskRot = MatrixXd::Identity(nj, nj), rowRot = MatrixXd::Identity(nj, nj);

  std::vector<QpProblem> seq;
  seq.reserve(static_cast<std::size_t>(std::max(0, steps)));
  for (int k = 0; k < steps; ++k) {
    driftRotation(rng, taskRot, 2e-3);
    driftRotation(rng, rowRot, 2e-3);
    QpProblem qp;
    qp.resize(nv, me, mi);
    MatrixXd t = rotateJointColumns(t0, taskRot, nj);
    qp.H = t.transpose() * t / static_cast<double>(nt);
    qp.H.diagonal().array() += reg;
    qp.H = 0.5 * (qp.H + qp.H.transpose()).eval();
    qp.A = rotateJointColumns(a0, rowRot, nj);
    qp.C = rotateJointColumns(c0, rowRot, nj);

    VectorXd xs(nv), yEq(me), yIneq = VectorXd::Zero(mi), yBound = VectorXd::Zero(nv);
    for (Index j = 0; j < nj; ++j) xs[j] = jointWave[static_cast<std::size_t>(j)].at(k);
    for (Index j = 0; j < nf; ++j) {
      // Positive wave: force at zero with a pushing multiplier; negative: force off the bound.
      const double phi = forceWave[static_cast<std::size_t>(j)].at(k);
      const Index v = nj + j;
      xs[v] = phi > 0.0 ? 0.0 : -phi;
      yBound[v] = phi > 0.0 ? -phi : 0.0;
      qp.xl[v] = 0.0;
    }
    for (Index i = 0; i < me; ++i) yEq[i] = eqWave[static_cast<std::size_t>(i)].at(k);
    qp.b = qp.A * xs;
    VectorXd cx = qp.C * xs;
    for (Index i = 0; i < mi; ++i) {
      const auto s = static_cast<std::size_t>(i);
      const double phi = rowWave[s].at(k);
      // The designated side sits at distance max(0, −φ) from x*, with multiplier max(0, φ).
      const double gap = phi > 0.0 ? 0.0 : -phi * 0.3;
      const double mult = phi > 0.0 ? phi : 0.0;
      // The other side, when present, stays strictly away from x*.
      if (upper[s]) {
        qp.u[i] = cx[i] + gap;
        qp.l[i] = cx[i] - otherGap[s];
        yIneq[i] = mult;
      } else {
        qp.l[i] = cx[i] - gap;
        qp.u[i] = cx[i] + otherGap[s];
        yIneq[i] = -mult;
      }
    }
    closeKkt(qp, xs, yEq, yIneq, yBound);
    seq.push_back(std::move(qp));
  }
  return seq;
}

QpProblem blockSparseQp(std::mt19937& rng, int entities, int perEntity) {
  const Index ne = std::max(1, entities);
  const Index p = std::max(3, perEntity);
  const Index nv = ne * p;
  const Index eqPer = std::max<Index>(1, p / 10);
  const Index ineqPer = std::max<Index>(1, p / 2);
  const Index couplingPer = 6;
  const Index me = ne * eqPer;
  const Index mi = ne * ineqPer + (ne - 1) * couplingPer;

  QpProblem qp;
  qp.resize(nv, me, mi);
  for (Index e = 0; e < ne; ++e) {
    qp.H.block(e * p, e * p, p, p) = randomSpd(rng, p, 1e2);
    qp.A.block(e * eqPer, e * p, eqPer, p) = gaussian(rng, eqPer, p);
    qp.C.block(e * ineqPer, e * p, ineqPer, p) = gaussian(rng, ineqPer, p);
  }
  // Coupling rows touch a few variables of two neighbouring entities (contact-like).
  for (Index e = 0; e + 1 < ne; ++e) {
    for (Index k = 0; k < couplingPer; ++k) {
      const Index row = ne * ineqPer + e * couplingPer + k;
      for (Index side = 0; side < 2; ++side) {
        const Index base = (e + side) * p;
        for (int t = 0; t < 4; ++t)
          qp.C(row, base + uniformInt(rng, 0, static_cast<int>(p) - 1)) = uniform(rng, -1.0, 1.0);
      }
    }
  }
  VectorXd xs = gaussian(rng, nv, 1);
  VectorXd yEq = VectorXd::Zero(me), yIneq = VectorXd::Zero(mi), yBound = VectorXd::Zero(nv);
  for (Index i = 0; i < me; ++i) yEq[i] = uniform(rng, -2.0, 2.0);
  // Forces at the end of each block are ≥ 0, about a third of them at zero.
  for (Index e = 0; e < ne; ++e) {
    for (Index j = e * p + 2 * p / 3; j < (e + 1) * p; ++j) {
      qp.xl[j] = 0.0;
      if (coin(rng, 0.3)) {
        xs[j] = 0.0;
        yBound[j] = -uniform(rng, 0.1, 3.0);
      } else {
        xs[j] = std::abs(xs[j]) + 0.05;
      }
    }
  }
  qp.b = qp.A * xs;
  VectorXd cx = qp.C * xs;
  for (Index i = 0; i < mi; ++i) {
    const Role role = coin(rng, 0.25) ? activeRole(rng) : Role::Inactive;
    double lo, hi;
    yIneq[i] = placeSides(rng, role, cx[i], lo, hi);
    qp.l[i] = lo;
    qp.u[i] = hi;
  }
  closeKkt(qp, xs, yEq, yIneq, yBound);
  return qp;
}

}  // namespace mrqp::testing
