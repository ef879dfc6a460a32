#include "mrqp/qp/qp_problem.hpp"

#include <algorithm>
#include <cmath>

namespace mrqp {

void QpProblem::resize(Eigen::Index n, Eigen::Index me, Eigen::Index mi) {
  H.setZero(n, n);
  g.setZero(n);
  A.setZero(me, n);
  b.setZero(me);
  C.setZero(mi, n);
  l.setConstant(mi, -kInf);
  u.setConstant(mi, kInf);
  xl.setConstant(n, -kInf);
  xu.setConstant(n, kInf);
}

const char* toString(QpStatus status) {
  switch (status) {
    case QpStatus::Optimal:
      return "optimal";
    case QpStatus::Infeasible:
      return "infeasible";
    case QpStatus::MaxIterations:
      return "max-iterations";
    case QpStatus::NotConvex:
      return "not-convex";
    case QpStatus::NumericalFailure:
      return "numerical-failure";
    case QpStatus::InvalidInput:
      return "invalid-input";
    case QpStatus::Inaccurate:
      return "inaccurate";
  }
  return "unknown";
}

double KktResiduals::max() const {
  return std::max(
      {stationarity, primalEquality, primalInequality, dualSign, complementarity, dualityGap});
}

namespace {

// Violation and complementarity of one two-sided row value `v` with multiplier `y`.
// Violation and complementarity of one two-sided row value `v` with multiplier `y`; adds
// the row's share of the duality gap, y · (side − v), to `gap`.
void sideResiduals(double v, double lo, double hi, double y, double scale, KktResiduals& r,
                   double& gap) {
  double viol = std::max({0.0, lo - v, v - hi});
  r.primalInequality = std::max(r.primalInequality, viol / scale);
  if (y > 0) {
    if (hi == kInf) {
      r.dualSign = std::max(r.dualSign, y);
    } else {
      r.complementarity = std::max(r.complementarity, y * std::abs(hi - v) / scale);
      gap += y * (hi - v);
    }
  } else if (y < 0) {
    if (lo == -kInf) {
      r.dualSign = std::max(r.dualSign, -y);
    } else {
      r.complementarity = std::max(r.complementarity, -y * std::abs(v - lo) / scale);
      gap += y * (lo - v);
    }
  }
}

}  // namespace

KktResiduals kktResiduals(const QpProblem& qp, const QpSolution& s) {
  KktResiduals r;
  double gap = 0.0;
  const Eigen::VectorXd& x = s.x;
  Eigen::VectorXd Hx = qp.H * x;
  Eigen::VectorXd grad = Hx + qp.g;
  double scaleStat = 1.0 + std::max(Hx.lpNorm<Eigen::Infinity>(), qp.g.lpNorm<Eigen::Infinity>());
  if (qp.A.rows() > 0) {
    Eigen::VectorXd t = qp.A.transpose() * s.yEq;
    scaleStat = std::max(scaleStat, 1.0 + t.lpNorm<Eigen::Infinity>());
    grad += t;
    Eigen::VectorXd ax = qp.A * x;
    double scale = 1.0 + std::max(ax.lpNorm<Eigen::Infinity>(), qp.b.lpNorm<Eigen::Infinity>());
    r.primalEquality = (ax - qp.b).lpNorm<Eigen::Infinity>() / scale;
  }
  if (qp.C.rows() > 0) {
    Eigen::VectorXd t = qp.C.transpose() * s.yIneq;
    scaleStat = std::max(scaleStat, 1.0 + t.lpNorm<Eigen::Infinity>());
    grad += t;
    Eigen::VectorXd cx = qp.C * x;
    for (Eigen::Index i = 0; i < cx.size(); ++i) {
      double scale = 1.0 + std::abs(cx[i]);
      if (std::isfinite(qp.l[i])) scale = std::max(scale, 1.0 + std::abs(qp.l[i]));
      if (std::isfinite(qp.u[i])) scale = std::max(scale, 1.0 + std::abs(qp.u[i]));
      sideResiduals(cx[i], qp.l[i], qp.u[i], s.yIneq[i], scale, r, gap);
    }
  }
  if (s.yBound.size() == x.size()) {
    grad += s.yBound;
    scaleStat = std::max(scaleStat, 1.0 + s.yBound.lpNorm<Eigen::Infinity>());
  }
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    double scale = 1.0 + std::abs(x[i]);
    if (std::isfinite(qp.xl[i])) scale = std::max(scale, 1.0 + std::abs(qp.xl[i]));
    if (std::isfinite(qp.xu[i])) scale = std::max(scale, 1.0 + std::abs(qp.xu[i]));
    double y = s.yBound.size() == x.size() ? s.yBound[i] : 0.0;
    sideResiduals(x[i], qp.xl[i], qp.xu[i], y, scale, r, gap);
  }
  r.stationarity = grad.lpNorm<Eigen::Infinity>() / scaleStat;
  const double objective = 0.5 * x.dot(Hx) + qp.g.dot(x);
  r.dualityGap = std::abs(gap) / (1.0 + std::abs(objective));
  return r;
}

}  // namespace mrqp
