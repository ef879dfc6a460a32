#pragma once
// Private to the model algorithms: per-joint transforms and motion subspaces.

#include <Eigen/Geometry>
#include <cmath>

#include "mrqp/model/model.hpp"

namespace mrqp::detail {

/// Sets `out` = placement · jointMotion(q) for a 1-DoF joint or the free flyer.
inline void jointTransform(const Body& b, const double* q, SE3& out) {
  const Eigen::Matrix3d& Rp = b.jointPlacement.rotation();
  Eigen::Matrix3d& R = out.rotation();
  switch (b.jointType) {
    case JointType::FreeFlyer: {
      Eigen::Quaterniond quat(q[6], q[3], q[4], q[5]);
      quat.normalize();
      R = quat.toRotationMatrix();
      out.translation() = Eigen::Vector3d(q[0], q[1], q[2]);
      return;
    }
    case JointType::RevoluteX: {
      const double c = std::cos(q[0]), s = std::sin(q[0]);
      R.col(0) = Rp.col(0);
      R.col(1) = c * Rp.col(1) + s * Rp.col(2);
      R.col(2) = c * Rp.col(2) - s * Rp.col(1);
      break;
    }
    case JointType::RevoluteY: {
      const double c = std::cos(q[0]), s = std::sin(q[0]);
      R.col(0) = c * Rp.col(0) - s * Rp.col(2);
      R.col(1) = Rp.col(1);
      R.col(2) = s * Rp.col(0) + c * Rp.col(2);
      break;
    }
    case JointType::RevoluteZ: {
      const double c = std::cos(q[0]), s = std::sin(q[0]);
      R.col(0) = c * Rp.col(0) + s * Rp.col(1);
      R.col(1) = c * Rp.col(1) - s * Rp.col(0);
      R.col(2) = Rp.col(2);
      break;
    }
    case JointType::Revolute: {
      R.noalias() = Rp * Eigen::AngleAxisd(q[0], b.axis).toRotationMatrix();
      break;
    }
    case JointType::PrismaticX:
    case JointType::PrismaticY:
    case JointType::PrismaticZ:
    case JointType::Prismatic: {
      R = Rp;
      out.translation().noalias() = b.jointPlacement.translation() + Rp * (b.axis * q[0]);
      return;
    }
    case JointType::Universe:
      out = SE3();
      return;
  }
  out.translation() = b.jointPlacement.translation();
}

/// Motion subspace S of a 1-DoF joint in the body frame: [axis; 0] prismatic, [0; axis] revolute.
inline Vector6d motionSubspace(const Body& b) {
  Vector6d S = Vector6d::Zero();
  if (isPrismatic(b.jointType))
    S.head<3>() = b.axis;
  else
    S.tail<3>() = b.axis;
  return S;
}

/// The twist of a 1-DoF body from its parent's (`vParent`, null for the universe):
/// `vi = ⁱXₚ vₚ + S q̇`, and its velocity-product acceleration `c = vi × S q̇` (what RNEA
/// and ABA both add to the body's acceleration; vi's own S q̇ part crosses to zero).
inline void jointTwist(const Body& b, const SE3& liMi, const Vector6d* vParent, double qd,
                       Vector6d& vi, Vector6d& c) {
  if (vParent)
    vi = liMi.actInvMotion(*vParent);
  else
    vi.setZero();
  const Eigen::Vector3d sq = b.axis * qd;
  if (isPrismatic(b.jointType)) {
    c << vi.tail<3>().cross(sq), Eigen::Vector3d::Zero();
    vi.head<3>() += sq;
  } else {
    c << vi.head<3>().cross(sq), vi.tail<3>().cross(sq);
    vi.tail<3>() += sq;
  }
}

}  // namespace mrqp::detail
