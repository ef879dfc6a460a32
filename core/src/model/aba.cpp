// Featherstone's articulated-body algorithm in body-frame coordinates (as Pinocchio's local
// convention): O(nv) forward dynamics without forming or factorizing the mass matrix.

#include <Eigen/Cholesky>
#include <cassert>

#include "data_access.hpp"
#include "joint.hpp"
#include "mrqp/model/algorithms.hpp"

namespace mrqp {

using detail::DataAccess;

namespace {

// The entry of the joint's motion subspace S that is 1 when S is a unit column (joints along
// a frame axis: [e; 0] prismatic, [0; e] revolute), or -1 for a general axis. It lets the
// passes read a column or an entry instead of multiplying by S.
int unitSubspaceIndex(JointType t) {
  switch (t) {
    case JointType::PrismaticX:
      return 0;
    case JointType::PrismaticY:
      return 1;
    case JointType::PrismaticZ:
      return 2;
    case JointType::RevoluteX:
      return 3;
    case JointType::RevoluteY:
      return 4;
    case JointType::RevoluteZ:
      return 5;
    default:
      return -1;
  }
}

// The 6×6 matrix of a body's spatial inertia, written into `out` without temporaries.
void inertiaMatrix(const Inertia& Y, Matrix6d& out) {
  const double m = Y.mass();
  const Eigen::Vector3d mc = m * Y.com();
  const Eigen::Matrix3d mcx = skew(mc);
  out.topLeftCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
  out.topRightCorner<3, 3>() = -mcx;
  out.bottomLeftCorner<3, 3>() = mcx;
  // Ic − m [c]² = Ic + m (|c|² 1 − c cᵀ)
  out.bottomRightCorner<3, 3>() = Y.inertiaAboutCom();
  out.bottomRightCorner<3, 3>().noalias() -= mc * Y.com().transpose();
  out.bottomRightCorner<3, 3>().diagonal().array() += mc.dot(Y.com());
}

// out += X* I X⁻¹: the child's articulated inertia I (its coordinates) in its parent's, for
// m = parentMchild. Rotating the blocks of I = [A B; Bᵀ C] and then moving the reference
// point by p costs a fraction of two 6×6 products.
void addInertiaInParent(const SE3& m, const Matrix6d& I, Matrix6d& out) {
  const Eigen::Matrix3d& R = m.rotation();
  Eigen::Matrix3d A, B, C, tmp;
  tmp.noalias() = R * I.topLeftCorner<3, 3>();
  A.noalias() = tmp * R.transpose();
  tmp.noalias() = R * I.topRightCorner<3, 3>();
  B.noalias() = tmp * R.transpose();
  tmp.noalias() = R * I.bottomRightCorner<3, 3>();
  C.noalias() = tmp * R.transpose();
  // With P = [p]: B' = B − A P and C' = C + P B − Bᵀ P − P A P = C + P B' + (P B)ᵀ.
  const Eigen::Matrix3d P = skew(m.translation());
  tmp.noalias() = P * B;
  C += tmp.transpose();
  B.noalias() -= A * P;
  C.noalias() += P * B;
  out.topLeftCorner<3, 3>() += A;
  out.topRightCorner<3, 3>() += B;
  out.bottomLeftCorner<3, 3>() += B.transpose();
  out.bottomRightCorner<3, 3>() += C;
}

// Pass 1, root to leaves: placements, twists, c = v × S q̇, and each body's own inertia and
// bias force v ×* I v as the start of its articulated ones.
void abaKinematicsPass(const Model& model, Data& data, const Eigen::VectorXd& q,
                       const Eigen::VectorXd& v) {
  auto& liMi = DataAccess::liMi(data);
  auto& oMi = DataAccess::oMi(data);
  auto& vel = DataAccess::v(data);
  auto& c = DataAccess::abaC(data);
  auto& Ia = DataAccess::abaIa(data);
  auto& pA = DataAccess::abaPa(data);
  const auto& bodies = model.bodies();
  oMi[0] = SE3();
  for (std::size_t i = 1; i < bodies.size(); ++i) {
    const Body& b = bodies[i];
    const auto p = static_cast<std::size_t>(b.parent);
    detail::jointTransform(b, q.data() + b.idxQ, liMi[i]);
    oMi[i] = b.parent == 0 ? liMi[i] : oMi[p] * liMi[i];
    Vector6d& vi = vel[i];
    if (b.jointType == JointType::FreeFlyer) {
      assert(b.parent == 0);  // the root's twist is its velocity (as in forwardKinematics)
      vi = Eigen::Map<const Vector6d>(v.data() + b.idxV);
      c[i].setZero();  // v × v = 0
    } else {
      detail::jointTwist(b, liMi[i], b.parent == 0 ? nullptr : &vel[p], v[b.idxV], vi, c[i]);
    }
    inertiaMatrix(b.inertia, Ia[i]);
    pA[i] = crossForce(vi, b.inertia * vi);
  }
}

// Pass 2 for a 1-DoF joint: U = Ia S, D⁻¹, u = τ − Sᵀ pA, then what the parent feels through
// the joint: Ia − U D⁻¹ Uᵀ and pA + Ia^a c + U D⁻¹ u.
void abaJointBackward(const Body& b, const SE3& liMi, Data& data, const Eigen::VectorXd& tau,
                      std::size_t i) {
  Matrix6d& Ia = DataAccess::abaIa(data)[i];
  Vector6d& pa = DataAccess::abaPa(data)[i];
  Vector6d& U = DataAccess::abaU(data)[i];
  double& Dinv = DataAccess::abaDinv(data)[b.idxV];
  double& u = DataAccess::abaUtau(data)[b.idxV];
  const int k = unitSubspaceIndex(b.jointType);
  if (k >= 0) {
    U = Ia.col(k);
    Dinv = 1.0 / U[k];
    u = tau[b.idxV] - pa[k];
  } else {
    const Vector6d S = detail::motionSubspace(b);
    U.noalias() = Ia * S;
    Dinv = 1.0 / S.dot(U);
    u = tau[b.idxV] - S.dot(pa);
  }
  if (b.parent == 0) return;  // the universe does not move: nothing to hand down
  const auto p = static_cast<std::size_t>(b.parent);
  Ia.noalias() -= (Dinv * U) * U.transpose();
  pa.noalias() += Ia * DataAccess::abaC(data)[i];
  pa += (Dinv * u) * U;
  addInertiaInParent(liMi, Ia, DataAccess::abaIa(data)[p]);
  DataAccess::abaPa(data)[p] += liMi.actForce(pa);
}

// Pass 2, leaves to root: articulated inertias and bias forces.
void abaInertiaPass(const Model& model, Data& data, const Eigen::VectorXd& tau) {
  const auto& liMi = DataAccess::liMi(data);
  auto& u = DataAccess::abaUtau(data);
  const auto& bodies = model.bodies();
  for (std::size_t i = bodies.size() - 1; i >= 1; --i) {
    const Body& b = bodies[i];
    if (b.jointType == JointType::FreeFlyer)  // the root: D = Ia, solved in pass 3
      u.segment<6>(b.idxV) = tau.segment<6>(b.idxV) - DataAccess::abaPa(data)[i];
    else
      abaJointBackward(b, liMi[i], data, tau, i);
  }
}

// Pass 3, root to leaves: spatial accelerations (gravity included, as an upward acceleration
// of the universe) and joint accelerations q̈ = D⁻¹ (u − Uᵀ a).
void abaAccelerationPass(const Model& model, Data& data) {
  const auto& liMi = DataAccess::liMi(data);
  const auto& c = DataAccess::abaC(data);
  const auto& U = DataAccess::abaU(data);
  const auto& Dinv = DataAccess::abaDinv(data);
  const auto& u = DataAccess::abaUtau(data);
  auto& acc = DataAccess::ag(data);
  auto& qdd = DataAccess::qdd(data);
  const auto& bodies = model.bodies();
  Vector6d a0;
  a0 << -model.gravity(), Eigen::Vector3d::Zero();
  for (std::size_t i = 1; i < bodies.size(); ++i) {
    const Body& b = bodies[i];
    Vector6d& ai = acc[i];
    ai = liMi[i].actInvMotion(b.parent == 0 ? a0 : acc[static_cast<std::size_t>(b.parent)]);
    if (b.jointType == JointType::FreeFlyer) {
      // S = 1 and U = D = Ia: a_i + q̈ = Ia⁻¹ (τ − pA), the root's acceleration.
      const Eigen::LLT<Matrix6d> llt(DataAccess::abaIa(data)[i]);
      const Vector6d aRoot = llt.solve(u.segment<6>(b.idxV));
      qdd.segment<6>(b.idxV) = aRoot - ai;
      ai = aRoot;
      continue;
    }
    ai += c[i];
    const double qddi = Dinv[b.idxV] * (u[b.idxV] - U[i].dot(ai));
    qdd[b.idxV] = qddi;
    const int k = unitSubspaceIndex(b.jointType);
    if (k >= 0)
      ai[k] += qddi;
    else if (isPrismatic(b.jointType))
      ai.head<3>() += b.axis * qddi;
    else
      ai.tail<3>() += b.axis * qddi;
  }
}

}  // namespace

const Eigen::VectorXd& aba(const Model& model, Data& data, const Eigen::VectorXd& q,
                           const Eigen::VectorXd& v, const Eigen::VectorXd& tau) {
  assert(q.size() == model.nq() && v.size() == model.nv() && tau.size() == model.nv());
  abaKinematicsPass(model, data, q, v);
  abaInertiaPass(model, data, tau);
  abaAccelerationPass(model, data);
  return data.qdd();
}

}  // namespace mrqp
