#include <cmath>
#include <numbers>

#include "mrqp/model/algorithms.hpp"

namespace mrqp {
namespace {

SE3 basePlacement(const double* q) {
  Eigen::Quaterniond quat(q[6], q[3], q[4], q[5]);
  quat.normalize();
  return SE3(quat.toRotationMatrix(), Eigen::Vector3d(q[0], q[1], q[2]));
}

}  // namespace

void integrate(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
               Eigen::VectorXd& qOut) {
  if (qOut.size() != model.nq()) qOut.resize(model.nq());
  for (const Body& b : model.bodies()) {
    if (b.jointType == JointType::Universe) continue;
    if (b.jointType == JointType::FreeFlyer) {
      // The base twist is in the body frame, so the increment composes on the right.
      const SE3 M = basePlacement(q.data() + b.idxQ) * exp6(v.segment<6>(b.idxV));
      Eigen::Quaterniond quat(M.rotation());
      quat.normalize();
      qOut.segment<3>(b.idxQ) = M.translation();
      qOut.segment<4>(b.idxQ + 3) = quat.coeffs();
    } else {
      qOut[b.idxQ] = q[b.idxQ] + v[b.idxV];
    }
  }
}

Eigen::VectorXd integrate(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  Eigen::VectorXd out(model.nq());
  integrate(model, q, v, out);
  return out;
}

void difference(const Model& model, const Eigen::VectorXd& q0, const Eigen::VectorXd& q1,
                Eigen::VectorXd& vOut) {
  if (vOut.size() != model.nv()) vOut.resize(model.nv());
  for (const Body& b : model.bodies()) {
    if (b.jointType == JointType::Universe) continue;
    if (b.jointType == JointType::FreeFlyer) {
      const SE3 M0 = basePlacement(q0.data() + b.idxQ), M1 = basePlacement(q1.data() + b.idxQ);
      vOut.segment<6>(b.idxV) = log6(M0.inverse() * M1);
    } else {
      vOut[b.idxV] = q1[b.idxQ] - q0[b.idxQ];
    }
  }
}

void normalize(const Model& model, Eigen::VectorXd& q) {
  for (const Body& b : model.bodies())
    if (b.jointType == JointType::FreeFlyer) q.segment<4>(b.idxQ + 3).normalize();
}

Eigen::VectorXd randomConfiguration(const Model& model, std::mt19937& rng) {
  Eigen::VectorXd q = model.neutralConfiguration();
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const auto& lo = model.lowerPositionLimit();
  const auto& hi = model.upperPositionLimit();
  for (const Body& b : model.bodies()) {
    if (b.jointType == JointType::Universe) continue;
    if (b.jointType == JointType::FreeFlyer) {
      for (int k = 0; k < 3; ++k) q[b.idxQ + k] = unit(rng);
      Eigen::Vector4d quat(gauss(rng), gauss(rng), gauss(rng), gauss(rng));
      q.segment<4>(b.idxQ + 3) = quat.normalized();
    } else {
      // A range wider than a turn (infinite, or +-1e16 as some URDFs write "unlimited") is
      // sampled over one turn around 0 (or from its nearer end): huge angles are the same
      // postures, and finite differences at 1e16 rad are noise.
      double l = lo[b.idxQ], h = hi[b.idxQ];
      if (!(h - l <= 2 * std::numbers::pi)) {
        const double l0 = std::max(l, -std::numbers::pi), h0 = std::min(h, std::numbers::pi);
        if (l0 < h0) {
          l = l0;
          h = h0;
        } else if (std::isfinite(l)) {
          h = l + 2 * std::numbers::pi;
        } else {
          l = h - 2 * std::numbers::pi;
        }
      }
      q[b.idxQ] = l + (h - l) * (0.5 + 0.5 * unit(rng));
    }
  }
  return q;
}

}  // namespace mrqp
