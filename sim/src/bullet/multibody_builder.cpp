#include "multibody_builder.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>

#include "mrqp/error.hpp"

namespace mrqp::bullet {

PrincipalInertia principalInertia(const Inertia& inertia) {
  PrincipalInertia out;
  out.mass = std::max(inertia.mass(), kMinLinkMass);
  const Eigen::Matrix3d& Ic = inertia.inertiaAboutCom();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d moments = Ic.diagonal();
  const Eigen::Matrix3d offDiagonal = Ic - Eigen::Matrix3d(Ic.diagonal().asDiagonal());
  if (offDiagonal.cwiseAbs().maxCoeff() > 1e-12 * std::max(1.0, Ic.cwiseAbs().maxCoeff())) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (Ic + Ic.transpose()));
    R = eig.eigenvectors();
    moments = eig.eigenvalues();
    if (R.determinant() < 0) R.col(2) = -R.col(2);  // a proper rotation, not a reflection
  }
  out.moments = moments.cwiseMax(kMinLinkMoment);
  out.frame = SE3(R, inertia.com());
  return out;
}

BodyMap mapBodies(const Model& model) {
  BodyMap map;
  const int nb = model.numBodies();
  map.floating = model.hasFloatingBase();
  map.linkOfBody.assign(static_cast<std::size_t>(nb), -1);
  map.bodyToLink.assign(static_cast<std::size_t>(nb), SE3());
  const int first = map.floating ? 2 : 1;
  if (map.floating) {
    if (nb < 2 || model.body(1).jointType != JointType::FreeFlyer)
      throw ModelError(fmt::format("model '{}': a floating base must be body 1", model.name()));
    map.linkOfBody[0] = BodyMap::kWorld;
    map.bodyToLink[1] = principalInertia(model.body(1).inertia).frame;
  }
  // A fixed base stays at the world origin with its world axes: it never moves, so its
  // inertia does not matter and body 0's frame is the model's world.
  for (int i = first; i < nb; ++i) {
    const Body& b = model.body(i);
    if (b.parent < first - 1)
      throw ModelError(fmt::format(
          "model '{}': body '{}' hangs from the world beside the floating base; Bullet needs "
          "one tree",
          model.name(), b.name));
    if (!isRevolute(b.jointType) && !isPrismatic(b.jointType))
      throw ModelError(fmt::format("model '{}': joint '{}' is neither revolute nor prismatic",
                                   model.name(), b.jointName));
    map.linkOfBody[static_cast<std::size_t>(i)] = i - first;
    map.bodyOfLink.push_back(i);
    map.bodyToLink[static_cast<std::size_t>(i)] = principalInertia(b.inertia).frame;
  }
  return map;
}

std::unique_ptr<btMultiBody> buildMultiBody(const Model& model, const BodyMap& map) {
  const int numLinks = static_cast<int>(map.bodyOfLink.size());
  btScalar baseMass = 0;
  btVector3 baseInertia(0, 0, 0);
  if (map.floating) {
    const PrincipalInertia base = principalInertia(model.body(1).inertia);
    baseMass = base.mass;
    baseInertia = toBt(base.moments);
  }
  auto mb = std::make_unique<btMultiBody>(numLinks, baseMass, baseInertia, !map.floating,
                                          /*canSleep=*/false);
  for (int link = 0; link < numLinks; ++link) {
    const int i = map.bodyOfLink[static_cast<std::size_t>(link)];
    const Body& b = model.body(i);
    const PrincipalInertia pi = principalInertia(b.inertia);
    const SE3& parentLink = map.bodyToLink[static_cast<std::size_t>(b.parent)];
    const SE3& childLink = map.bodyToLink[static_cast<std::size_t>(i)];
    const SE3& joint = b.jointPlacement;
    // Child link in parent link at q = 0:  parentLink⁻¹ · joint · childLink.
    const Eigen::Matrix3d R0 =
        parentLink.rotation().transpose() * joint.rotation() * childLink.rotation();
    // The pivot is the joint origin (= the child body origin): from the parent COM in
    // parent link axes, and to the child COM in child link axes.
    const Eigen::Vector3d parentComToPivot =
        parentLink.rotation().transpose() * (joint.translation() - parentLink.translation());
    const Eigen::Vector3d pivotToCom = childLink.rotation().transpose() * childLink.translation();
    // The axis is the same in the joint frame and the body frame (the joint moves about or
    // along it); Bullet wants it in the link frame.
    const Eigen::Vector3d axis = (childLink.rotation().transpose() * b.axis).normalized();
    // Bullet's rotParentToThis maps parent-link coordinates to this link's: R0ᵀ.
    const btQuaternion parentToThis = toBtQuaternion(R0.transpose());
    const int parent = map.linkOfBody[static_cast<std::size_t>(b.parent)];
    if (isRevolute(b.jointType))
      mb->setupRevolute(link, pi.mass, toBt(pi.moments), parent, parentToThis, toBt(axis),
                        toBt(parentComToPivot), toBt(pivotToCom), true);
    else
      mb->setupPrismatic(link, pi.mass, toBt(pi.moments), parent, parentToThis, toBt(axis),
                         toBt(parentComToPivot), toBt(pivotToCom), true);
  }
  mb->finalizeMultiDof();
  // Bullet defaults to 0.04 linear and angular damping of every link and to sleeping: both
  // would hide or distort the dynamics a controller is tested against.
  mb->setLinearDamping(0);
  mb->setAngularDamping(0);
  mb->setUseGyroTerm(true);
  mb->setCanSleep(false);
  mb->setHasSelfCollision(false);
  // Bullet clamps every generalized velocity to this (default 100) after each impulse.
  mb->setMaxCoordinateVelocity(1e4);
  return mb;
}

}  // namespace mrqp::bullet
