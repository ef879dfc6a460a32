#include <Eigen/Cholesky>
#include <cassert>

#include "data_access.hpp"
#include "joint.hpp"
#include "mrqp/model/algorithms.hpp"

namespace mrqp {

using detail::DataAccess;

namespace detail {
template <int Order>
void forwardPass(const Model& model, Data& data, const Eigen::VectorXd& q, const Eigen::VectorXd* v,
                 const Eigen::VectorXd* a);
}  // namespace detail

namespace {

// Recursive Newton–Euler into `tau`. With `withVelocity` false, v is taken as zero.
template <bool withVelocity>
void rneaPass(const Model& model, Data& data, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
              const Eigen::VectorXd& a, Eigen::VectorXd& tau) {
  auto& liMi = DataAccess::liMi(data);
  auto& oMi = DataAccess::oMi(data);
  auto& vel = DataAccess::v(data);
  auto& acc = DataAccess::ag(data);
  auto& f = DataAccess::f(data);
  const auto& bodies = model.bodies();
  const auto nb = bodies.size();
  // Gravity enters as an upward acceleration of the universe.
  Vector6d a0;
  a0 << -model.gravity(), Eigen::Vector3d::Zero();
  for (std::size_t i = 1; i < nb; ++i) {
    const Body& b = bodies[i];
    const auto p = static_cast<std::size_t>(b.parent);
    detail::jointTransform(b, q.data() + b.idxQ, liMi[i]);
    oMi[i] = b.parent == 0 ? liMi[i] : oMi[p] * liMi[i];
    const double* aj = a.data() + b.idxV;
    Vector6d& vi = vel[i];
    Vector6d& ai = acc[i];
    const Vector6d& aParent = b.parent == 0 ? a0 : acc[p];
    if (b.jointType == JointType::FreeFlyer) {
      if constexpr (withVelocity) vi = Eigen::Map<const Vector6d>(v.data() + b.idxV);
      ai = liMi[i].actInvMotion(aParent) + Eigen::Map<const Vector6d>(aj);
    } else {
      const bool prism = isPrismatic(b.jointType);
      ai = liMi[i].actInvMotion(aParent);
      if (prism)
        ai.head<3>() += b.axis * aj[0];
      else
        ai.tail<3>() += b.axis * aj[0];
      if constexpr (withVelocity) {
        Vector6d c;
        detail::jointTwist(b, liMi[i], b.parent == 0 ? nullptr : &vel[p], v[b.idxV], vi, c);
        ai += c;  // a += v_i × (S q̇)
      }
    }
    const Inertia& I = b.inertia;
    f[i] = I * ai;
    if constexpr (withVelocity) f[i] += crossForce(vi, I * vi);
  }
  for (std::size_t i = nb - 1; i >= 1; --i) {
    const Body& b = bodies[i];
    if (b.jointType == JointType::FreeFlyer) {
      tau.segment<6>(b.idxV) = f[i];
    } else if (isPrismatic(b.jointType)) {
      tau[b.idxV] = b.axis.dot(f[i].head<3>());
    } else {
      tau[b.idxV] = b.axis.dot(f[i].tail<3>());
    }
    if (b.parent > 0) f[static_cast<std::size_t>(b.parent)] += liMi[i].actForce(f[i]);
  }
}

// World-frame composite inertias (mass, first moment, inertia about the world origin) of
// every body's own links, from the current placements.
void worldInertias(const Model& model, Data& data) {
  auto& m = DataAccess::worldMass(data);
  auto& h = DataAccess::worldH(data);
  auto& I = DataAccess::worldI(data);
  const auto& oMi = DataAccess::oMi(data);
  const auto& bodies = model.bodies();
  for (std::size_t i = 1; i < bodies.size(); ++i) {
    const Inertia& Y = bodies[i].inertia;
    const Eigen::Matrix3d& R = oMi[i].rotation();
    const Eigen::Vector3d c = oMi[i].actPoint(Y.com());
    m[i] = Y.mass();
    h[i] = Y.mass() * c;
    // I_origin = R Ic Rᵀ + m (|c|² 1 − c cᵀ)
    I[i].noalias() = R * Y.inertiaAboutCom() * R.transpose();
    I[i] += Y.mass() * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  }
}

// M from the world motion subspaces (Data::jointJacobians) and the world inertias.
void crbaWorld(const Model& model, Data& data) {
  auto& m = DataAccess::worldMass(data);
  auto& h = DataAccess::worldH(data);
  auto& I = DataAccess::worldI(data);
  const Matrix6Xd& J = DataAccess::J(data);
  Eigen::MatrixXd& M = DataAccess::M(data);
  const auto& bodies = model.bodies();
  for (std::size_t i = bodies.size() - 1; i >= 1; --i) {
    const Body& b = bodies[i];
    const auto& support = model.supportDofs(static_cast<int>(i));
    for (int k = b.idxV; k < b.idxV + b.nv; ++k) {
      // Momentum of the composite body moving with the unit twist of column k.
      const Eigen::Vector3d vk = J.col(k).head<3>(), wk = J.col(k).tail<3>();
      Vector6d F;
      F.head<3>() = m[i] * vk - h[i].cross(wk);
      F.tail<3>().noalias() = I[i] * wk;
      F.tail<3>() += h[i].cross(vk);
      for (int j : support) {
        if (j > k) break;
        const double Mjk = J.col(j).dot(F);
        M(j, k) = Mjk;
        M(k, j) = Mjk;
      }
    }
    if (b.parent > 0) {
      const auto p = static_cast<std::size_t>(b.parent);
      m[p] += m[i];
      h[p] += h[i];
      I[p] += I[i];
    }
  }
}

}  // namespace

const Eigen::VectorXd& rnea(const Model& model, Data& data, const Eigen::VectorXd& q,
                            const Eigen::VectorXd& v, const Eigen::VectorXd& a) {
  assert(q.size() == model.nq() && v.size() == model.nv() && a.size() == model.nv());
  rneaPass<true>(model, data, q, v, a, DataAccess::tau(data));
  return data.tau();
}

const Eigen::VectorXd& nonLinearEffects(const Model& model, Data& data, const Eigen::VectorXd& q,
                                        const Eigen::VectorXd& v) {
  rneaPass<true>(model, data, q, v, DataAccess::zeroV(data), DataAccess::nle(data));
  return data.nonLinearEffects();
}

const Eigen::VectorXd& computeGeneralizedGravity(const Model& model, Data& data,
                                                 const Eigen::VectorXd& q) {
  const Eigen::VectorXd& z = DataAccess::zeroV(data);
  rneaPass<false>(model, data, q, z, z, DataAccess::g(data));
  return data.gravityTorques();
}

Eigen::VectorXd staticTorques(const Model& model, Data& data, const Eigen::VectorXd& q,
                              const std::vector<int>& frames) {
  Eigen::VectorXd tau = computeGeneralizedGravity(model, data, q);
  if (!model.hasFloatingBase() || frames.empty()) {
    if (model.hasFloatingBase()) tau.head<6>().setZero();
    return tau;
  }
  computeJointJacobians(model, data, q);
  const int k = static_cast<int>(frames.size());
  Eigen::MatrixXd J(6 * k, model.nv());
  for (int i = 0; i < k; ++i) {
    updateFramePlacement(model, data, frames[static_cast<std::size_t>(i)]);
    frameJacobian(model, data, frames[static_cast<std::size_t>(i)],
                  ReferenceFrame::LocalWorldAligned, J.middleRows<6>(6 * i));
  }
  // The base rows G_b = J_bᵀ f: least-norm f = J_b (J_bᵀ J_b)⁻¹ G_b (one support suffices to
  // make J_bᵀ J_b invertible).
  const Eigen::MatrixXd Jb = J.leftCols<6>();
  const Eigen::VectorXd f = Jb * (Jb.transpose() * Jb).ldlt().solve(tau.head<6>());
  tau.noalias() -= J.transpose() * f;
  tau.head<6>().setZero();
  return tau;
}

const Eigen::MatrixXd& crba(const Model& model, Data& data, const Eigen::VectorXd& q) {
  assert(q.size() == model.nq());
  computeJointJacobians(model, data, q);
  worldInertias(model, data);
  crbaWorld(model, data);
  return data.massMatrix();
}

const Eigen::VectorXd& forwardDynamics(const Model& model, Data& data, const Eigen::VectorXd& q,
                                       const Eigen::VectorXd& v, const Eigen::VectorXd& tau) {
  return aba(model, data, q, v, tau);
}

const Eigen::VectorXd& forwardDynamicsCrba(const Model& model, Data& data, const Eigen::VectorXd& q,
                                           const Eigen::VectorXd& v, const Eigen::VectorXd& tau) {
  assert(tau.size() == model.nv());
  nonLinearEffects(model, data, q, v);
  crba(model, data, q);
  auto& rhs = DataAccess::rhs(data);
  rhs = tau - data.nonLinearEffects();
  auto& llt = DataAccess::llt(data);
  llt.compute(data.massMatrix());
  auto& qdd = DataAccess::qdd(data);
  qdd = rhs;
  llt.solveInPlace(qdd);
  return qdd;
}

namespace {

// CoM, and its velocity / acceleration, from the current kinematics.
template <int Order>
void comFromKinematics(const Model& model, Data& data) {
  const auto& bodies = model.bodies();
  const auto& oMi = DataAccess::oMi(data);
  const auto& vel = DataAccess::v(data);
  const auto& acc = DataAccess::a(data);
  Eigen::Vector3d mc = bodies[0].inertia.mass() * bodies[0].inertia.com();
  Eigen::Vector3d mv = Eigen::Vector3d::Zero(), ma = Eigen::Vector3d::Zero();
  for (std::size_t i = 1; i < bodies.size(); ++i) {
    const Inertia& Y = bodies[i].inertia;
    const double mi = Y.mass();
    mc += mi * oMi[i].actPoint(Y.com());
    if constexpr (Order >= 1) {
      const Vector6d& vi = vel[i];
      const Eigen::Vector3d vc = vi.head<3>() + vi.tail<3>().cross(Y.com());
      mv += mi * (oMi[i].rotation() * vc);
      if constexpr (Order >= 2) {
        const Vector6d& ai = acc[i];
        const Eigen::Vector3d ac =
            ai.head<3>() + ai.tail<3>().cross(Y.com()) + vi.tail<3>().cross(vc);
        ma += mi * (oMi[i].rotation() * ac);
      }
    }
  }
  const double M = model.totalMass();
  DataAccess::com(data) = mc / M;
  if constexpr (Order >= 1) DataAccess::vcom(data) = mv / M;
  if constexpr (Order >= 2) DataAccess::acom(data) = ma / M;
}

// CoM Jacobian from the world motion subspaces and the current placements.
void comJacobianFromKinematics(const Model& model, Data& data) {
  const auto& bodies = model.bodies();
  const auto& oMi = DataAccess::oMi(data);
  auto& ms = DataAccess::subtreeMass(data);
  auto& mc = DataAccess::subtreeMc(data);
  const Matrix6Xd& J = DataAccess::J(data);
  Matrix3Xd& Jc = DataAccess::Jcom(data);
  for (std::size_t i = 1; i < bodies.size(); ++i) {
    ms[i] = bodies[i].inertia.mass();
    mc[i] = ms[i] * oMi[i].actPoint(bodies[i].inertia.com());
  }
  const double invM = 1.0 / model.totalMass();
  for (std::size_t i = bodies.size() - 1; i >= 1; --i) {
    const Body& b = bodies[i];
    for (int k = b.idxV; k < b.idxV + b.nv; ++k)
      Jc.col(k) = (ms[i] * J.col(k).head<3>() + J.col(k).tail<3>().cross(mc[i])) * invM;
    if (b.parent > 0) {
      ms[static_cast<std::size_t>(b.parent)] += ms[i];
      mc[static_cast<std::size_t>(b.parent)] += mc[i];
    }
  }
}

}  // namespace

const Eigen::Vector3d& centerOfMass(const Model& model, Data& data, const Eigen::VectorXd& q) {
  forwardKinematics(model, data, q);
  comFromKinematics<0>(model, data);
  return data.com();
}

const Eigen::Vector3d& centerOfMass(const Model& model, Data& data, const Eigen::VectorXd& q,
                                    const Eigen::VectorXd& v) {
  forwardKinematics(model, data, q, v);
  comFromKinematics<1>(model, data);
  return data.com();
}

const Eigen::Vector3d& centerOfMass(const Model& model, Data& data, const Eigen::VectorXd& q,
                                    const Eigen::VectorXd& v, const Eigen::VectorXd& a) {
  forwardKinematics(model, data, q, v, a);
  comFromKinematics<2>(model, data);
  return data.com();
}

const Matrix3Xd& jacobianCenterOfMass(const Model& model, Data& data, const Eigen::VectorXd& q) {
  computeJointJacobians(model, data, q);
  comFromKinematics<0>(model, data);
  comJacobianFromKinematics(model, data);
  return data.comJacobian();
}

void computeAllTerms(const Model& model, Data& data, const Eigen::VectorXd& q,
                     const Eigen::VectorXd& v) {
  const Eigen::VectorXd& z = DataAccess::zeroV(data);
  // RNEA with a = 0 also leaves placements and twists; the bias accelerations come from a
  // forward pass without gravity.
  rneaPass<true>(model, data, q, v, z, DataAccess::nle(data));
  detail::forwardPass<2>(model, data, q, &v, &z);
  updateFramePlacements(model, data);
  computeJointJacobians(model, data);
  worldInertias(model, data);
  crbaWorld(model, data);
  comFromKinematics<2>(model, data);
  comJacobianFromKinematics(model, data);
}

double kineticEnergy(const Model& model, Data& data, const Eigen::VectorXd& q,
                     const Eigen::VectorXd& v) {
  crba(model, data, q);
  return 0.5 * v.dot(data.massMatrix().selfadjointView<Eigen::Upper>() * v);
}

double potentialEnergy(const Model& model, Data& data, const Eigen::VectorXd& q) {
  centerOfMass(model, data, q);
  return -model.totalMass() * model.gravity().dot(data.com());
}

}  // namespace mrqp
