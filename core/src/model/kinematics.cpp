#include <cassert>

#include "data_access.hpp"
#include "joint.hpp"
#include "mrqp/model/algorithms.hpp"

namespace mrqp {

using detail::DataAccess;

namespace detail {

// One forward pass computing placements, and twists / accelerations when asked.
// Order 0: placements; 1: + twists; 2: + accelerations (a may be the zero vector).
template <int Order>
void forwardPass(const Model& model, Data& data, const Eigen::VectorXd& q, const Eigen::VectorXd* v,
                 const Eigen::VectorXd* a) {
  auto& liMi = DataAccess::liMi(data);
  auto& oMi = DataAccess::oMi(data);
  auto& vel = DataAccess::v(data);
  auto& acc = DataAccess::a(data);
  const auto& bodies = model.bodies();
  const auto nb = bodies.size();
  oMi[0] = SE3();
  for (std::size_t i = 1; i < nb; ++i) {
    const Body& b = bodies[i];
    const auto p = static_cast<std::size_t>(b.parent);
    jointTransform(b, q.data() + b.idxQ, liMi[i]);
    if (b.parent == 0)
      oMi[i] = liMi[i];
    else
      oMi[i] = oMi[p] * liMi[i];
    if constexpr (Order >= 1) {
      const double* vj = v->data() + b.idxV;
      Vector6d& vi = vel[i];
      Vector6d Sqd;
      if (b.jointType == JointType::FreeFlyer) {
        Sqd = Eigen::Map<const Vector6d>(vj);
        vi = Sqd;  // the universe does not move
      } else {
        if (isPrismatic(b.jointType))
          Sqd << b.axis * vj[0], Eigen::Vector3d::Zero();
        else
          Sqd << Eigen::Vector3d::Zero(), b.axis * vj[0];
        vi = b.parent == 0 ? Sqd : Vector6d(liMi[i].actInvMotion(vel[p]) + Sqd);
      }
      if constexpr (Order >= 2) {
        const double* aj = a->data() + b.idxV;
        Vector6d& ai = acc[i];
        if (b.jointType == JointType::FreeFlyer) {
          ai = Eigen::Map<const Vector6d>(aj);
        } else {
          Vector6d Sqdd;
          if (isPrismatic(b.jointType))
            Sqdd << b.axis * aj[0], Eigen::Vector3d::Zero();
          else
            Sqdd << Eigen::Vector3d::Zero(), b.axis * aj[0];
          ai = b.parent == 0 ? Sqdd : Vector6d(liMi[i].actInvMotion(acc[p]) + Sqdd);
          ai += crossMotion(vi, Sqd);
        }
      }
    }
  }
}

template void forwardPass<0>(const Model&, Data&, const Eigen::VectorXd&, const Eigen::VectorXd*,
                             const Eigen::VectorXd*);
template void forwardPass<1>(const Model&, Data&, const Eigen::VectorXd&, const Eigen::VectorXd*,
                             const Eigen::VectorXd*);
template void forwardPass<2>(const Model&, Data&, const Eigen::VectorXd&, const Eigen::VectorXd*,
                             const Eigen::VectorXd*);

}  // namespace detail

void forwardKinematics(const Model& model, Data& data, const Eigen::VectorXd& q) {
  assert(q.size() == model.nq());
  detail::forwardPass<0>(model, data, q, nullptr, nullptr);
}

void forwardKinematics(const Model& model, Data& data, const Eigen::VectorXd& q,
                       const Eigen::VectorXd& v) {
  assert(q.size() == model.nq() && v.size() == model.nv());
  detail::forwardPass<1>(model, data, q, &v, nullptr);
}

void forwardKinematics(const Model& model, Data& data, const Eigen::VectorXd& q,
                       const Eigen::VectorXd& v, const Eigen::VectorXd& a) {
  assert(q.size() == model.nq() && v.size() == model.nv() && a.size() == model.nv());
  detail::forwardPass<2>(model, data, q, &v, &a);
}

void updateFramePlacements(const Model& model, Data& data) {
  auto& oMf = DataAccess::oMf(data);
  const auto& oMi = DataAccess::oMi(data);
  const auto& frames = model.frames();
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const Frame& fr = frames[f];
    if (fr.body == 0) continue;  // constant, set when Data was built
    oMf[f] = oMi[static_cast<std::size_t>(fr.body)] * fr.placement;
  }
}

const SE3& updateFramePlacement(const Model& model, Data& data, int frame) {
  auto& oMf = DataAccess::oMf(data);
  const Frame& fr = model.frame(frame);
  if (fr.body != 0)
    oMf[static_cast<std::size_t>(frame)] =
        DataAccess::oMi(data)[static_cast<std::size_t>(fr.body)] * fr.placement;
  return oMf[static_cast<std::size_t>(frame)];
}

void computeJointJacobians(const Model& model, Data& data) {
  Matrix6Xd& J = DataAccess::J(data);
  const auto& oMi = DataAccess::oMi(data);
  const auto& bodies = model.bodies();
  for (std::size_t i = 1; i < bodies.size(); ++i) {
    const Body& b = bodies[i];
    const SE3& M = oMi[i];
    if (b.jointType == JointType::FreeFlyer) {
      // Columns of the adjoint of oMi: the world twist of each unit body twist.
      const Eigen::Matrix3d& R = M.rotation();
      const Eigen::Vector3d& p = M.translation();
      for (int k = 0; k < 3; ++k) {
        J.col(b.idxV + k).head<3>() = R.col(k);
        J.col(b.idxV + k).tail<3>().setZero();
        J.col(b.idxV + 3 + k).tail<3>() = R.col(k);
        J.col(b.idxV + 3 + k).head<3>() = p.cross(R.col(k));
      }
    } else {
      const Eigen::Vector3d axisW = M.rotation() * b.axis;
      auto col = J.col(b.idxV);
      if (isPrismatic(b.jointType)) {
        col.head<3>() = axisW;
        col.tail<3>().setZero();
      } else {
        col.head<3>() = M.translation().cross(axisW);
        col.tail<3>() = axisW;
      }
    }
  }
}

void computeJointJacobians(const Model& model, Data& data, const Eigen::VectorXd& q) {
  forwardKinematics(model, data, q);
  computeJointJacobians(model, data);
}

void frameJacobian(const Model& model, const Data& data, int frame, ReferenceFrame rf,
                   Eigen::Ref<Matrix6Xd> J) {
  assert(J.cols() == model.nv());
  const Frame& fr = model.frame(frame);
  const SE3 oMf = data.bodyPlacement(fr.body) * fr.placement;
  const Eigen::Vector3d& p = oMf.translation();
  const Matrix6Xd& Jw = data.jointJacobians();
  J.setZero();
  const auto& support = model.supportDofs(fr.body);
  if (rf == ReferenceFrame::LocalWorldAligned) {
    for (int k : support) {
      // Velocity of the frame's origin point: v_o + w × p.
      J.col(k).head<3>() = Jw.col(k).head<3>() + Jw.col(k).tail<3>().cross(p);
      J.col(k).tail<3>() = Jw.col(k).tail<3>();
    }
  } else {
    const Eigen::Matrix3d Rt = oMf.rotation().transpose();
    for (int k : support) {
      J.col(k).head<3>().noalias() = Rt * (Jw.col(k).head<3>() + Jw.col(k).tail<3>().cross(p));
      J.col(k).tail<3>().noalias() = Rt * Jw.col(k).tail<3>();
    }
  }
}

void pointJacobian(const Model& model, const Data& data, int body, const Eigen::Vector3d& p,
                   Eigen::Ref<Matrix6Xd> J) {
  assert(J.cols() == model.nv());
  const Matrix6Xd& Jw = data.jointJacobians();
  J.setZero();
  for (int k : model.supportDofs(body)) {
    J.col(k).head<3>() = Jw.col(k).head<3>() + Jw.col(k).tail<3>().cross(p);
    J.col(k).tail<3>() = Jw.col(k).tail<3>();
  }
}

namespace {
// Body twist and spatial acceleration in world axes at the world origin.
void worldMotion(const Data& data, int body, Vector6d* v, Vector6d* a) {
  const SE3& M = data.bodyPlacement(body);
  if (v) *v = M.actMotion(data.bodyVelocity(body));
  if (a) *a = M.actMotion(data.bodyAcceleration(body));
}
}  // namespace

Vector6d pointVelocity(const Model&, const Data& data, int body, const Eigen::Vector3d& p) {
  Vector6d out = Vector6d::Zero();
  if (body == 0) return out;
  Vector6d v;
  worldMotion(data, body, &v, nullptr);
  out.head<3>() = v.head<3>() + v.tail<3>().cross(p);
  out.tail<3>() = v.tail<3>();
  return out;
}

Vector6d pointClassicalAcceleration(const Model&, const Data& data, int body,
                                    const Eigen::Vector3d& p) {
  Vector6d out = Vector6d::Zero();
  if (body == 0) return out;
  Vector6d v, a;
  worldMotion(data, body, &v, &a);
  const Eigen::Vector3d vp = v.head<3>() + v.tail<3>().cross(p);
  out.head<3>() = a.head<3>() + a.tail<3>().cross(p) + v.tail<3>().cross(vp);
  out.tail<3>() = a.tail<3>();
  return out;
}

Vector6d frameVelocity(const Model& model, const Data& data, int frame, ReferenceFrame rf) {
  const Frame& fr = model.frame(frame);
  Vector6d vf = fr.placement.actInvMotion(data.bodyVelocity(fr.body));
  if (rf == ReferenceFrame::Local) return vf;
  const Eigen::Matrix3d R = data.bodyPlacement(fr.body).rotation() * fr.placement.rotation();
  Vector6d out;
  out << R * vf.head<3>(), R * vf.tail<3>();
  return out;
}

Vector6d frameClassicalAcceleration(const Model& model, const Data& data, int frame,
                                    ReferenceFrame rf) {
  const Frame& fr = model.frame(frame);
  const Vector6d vf = fr.placement.actInvMotion(data.bodyVelocity(fr.body));
  Vector6d af = fr.placement.actInvMotion(data.bodyAcceleration(fr.body));
  // Spatial to classical: the acceleration of the material point at the frame origin.
  af.head<3>() += vf.tail<3>().cross(vf.head<3>());
  if (rf == ReferenceFrame::Local) return af;
  const Eigen::Matrix3d R = data.bodyPlacement(fr.body).rotation() * fr.placement.rotation();
  Vector6d out;
  out << R * af.head<3>(), R * af.tail<3>();
  return out;
}

}  // namespace mrqp
