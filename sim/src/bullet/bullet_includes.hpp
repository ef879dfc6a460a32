#pragma once
// Private to the Bullet backend: Bullet's headers, with their own warnings silenced (they
// trip -Wextra and -Wpedantic) so that ours stay visible. Double precision is a must: the
// library is the *-float64 build and every btScalar must be a double to match its ABI.

#ifndef BT_USE_DOUBLE_PRECISION
#error "the Bullet backend needs BT_USE_DOUBLE_PRECISION (pkg-config bullet-float64)"
#endif

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wall"
#pragma GCC diagnostic ignored "-Wextra"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wunused-variable"
#pragma GCC diagnostic ignored "-Wunused-but-set-variable"
#pragma GCC diagnostic ignored "-Wclass-memaccess"
#pragma GCC diagnostic ignored "-Wdeprecated-copy"
#pragma GCC diagnostic ignored "-Woverloaded-virtual"
#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>
#pragma GCC diagnostic pop

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mrqp/model/spatial.hpp"

namespace mrqp::bullet {

inline btVector3 toBt(const Eigen::Vector3d& v) {
  return btVector3(v.x(), v.y(), v.z());
}
inline Eigen::Vector3d toEigen(const btVector3& v) {
  return Eigen::Vector3d(v.x(), v.y(), v.z());
}

inline btMatrix3x3 toBt(const Eigen::Matrix3d& R) {
  return btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1),
                     R(2, 2));
}
inline Eigen::Matrix3d toEigen(const btMatrix3x3& m) {
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = m[r][c];
  return R;
}

/// Rotation as a Bullet quaternion (same (x, y, z, w) meaning as Eigen's).
inline btQuaternion toBtQuaternion(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}

inline btTransform toBt(const SE3& m) {
  return btTransform(toBt(m.rotation()), toBt(m.translation()));
}
inline SE3 toSE3(const btTransform& t) {
  return SE3(toEigen(t.getBasis()), toEigen(t.getOrigin()));
}

}  // namespace mrqp::bullet
