#include "mrqp/control/surface_relation.hpp"

#include <fmt/format.h>

#include "mrqp/control/context.hpp"
#include "mrqp/error.hpp"
#include "mrqp/model/algorithms.hpp"

namespace mrqp {
namespace {

int surfaceOf(const World& world, const std::string& task, int entity, const std::string& name) {
  if (auto s = world.entity(entity).model().findSurface(name)) return *s;
  throw Error(fmt::format("task '{}': entity '{}' has no surface '{}'", task,
                          world.entity(entity).name(), name));
}

}  // namespace

SurfaceRelation::SurfaceRelation(const World& world, const std::string& task,
                                 const std::string& entityA, const std::string& surfaceA,
                                 const std::string& entityB, const std::string& surfaceB)
    : SurfaceRelation(
          world, world.entityId(entityA), surfaceOf(world, task, world.entityId(entityA), surfaceA),
          world.entityId(entityB), surfaceOf(world, task, world.entityId(entityB), surfaceB)) {}

void checkSurfacePair(const ConfigNode& node, const World& world) {
  configSurface(node, world, configEntity(node, world));
  configSurface(node, world, configEntity(node, world, "target_entity"), "target_surface");
}

SurfaceRelation::SurfaceRelation(const World& world, int entityA, int surfaceA, int entityB,
                                 int surfaceB)
    : world_(world),
      entityA_(entityA),
      surfaceA_(surfaceA),
      entityB_(entityB),
      surfaceB_(surfaceB) {
  JA_.setZero(6, world.entity(entityA).nv());
  JB_.setZero(6, world.entity(entityB).nv());
}

void SurfaceRelation::layoutChanged(const VariableLayout& layout, TaskRows& rows) {
  auto a = layout.accelerationBlock(entityA_);
  if (!a)
    throw Error(
        fmt::format("surface task: entity '{}' is not in the QP", world_.entity(entityA_).name()));
  slotA_ = rows.addBlock(layout, *a);
  auto b = layout.accelerationBlock(entityB_);
  slotB_ = b ? rows.addBlock(layout, *b) : -1;
}

void SurfaceRelation::update(TaskRows& rows, Eigen::VectorXd& error, Eigen::VectorXd& speed) {
  const Entity& A = world_.entity(entityA_);
  const Entity& B = world_.entity(entityB_);
  const int fa = A.model().surface(surfaceA_).frame;
  const int fb = B.model().surface(surfaceB_).frame;
  const SE3& oMa = A.data().framePlacement(fa);
  const SE3& oMb = B.data().framePlacement(fb);
  Eigen::Matrix3d flip = Eigen::Matrix3d::Identity();
  flip(1, 1) = flip(2, 2) = -1;
  target_ = SE3(oMb.rotation() * flip, oMb.translation() + offset_ * oMb.rotation().col(2));
  const Eigen::Matrix3d Rt = target_.rotation().transpose();
  const int bodyB = B.model().frame(fb).body;
  const Eigen::Vector3d p = oMa.translation();

  frameJacobian(A.model(), A.data(), fa, ReferenceFrame::LocalWorldAligned, JA_);
  Vector6d bias =
      frameClassicalAcceleration(A.model(), A.data(), fa, ReferenceFrame::LocalWorldAligned);
  Vector6d vel = frameVelocity(A.model(), A.data(), fa, ReferenceFrame::LocalWorldAligned);
  if (B.nv() > 0) {
    bias -= pointClassicalAcceleration(B.model(), B.data(), bodyB, p);
    vel -= pointVelocity(B.model(), B.data(), bodyB, p);
  }
  Eigen::MatrixXd& Ja = rows.jacobian(slotA_);
  Ja.topRows<3>().noalias() = Rt * JA_.topRows<3>();
  Ja.bottomRows<3>().noalias() = Rt * JA_.bottomRows<3>();
  if (slotB_ >= 0) {
    pointJacobian(B.model(), B.data(), bodyB, p, JB_);
    Eigen::MatrixXd& Jb = rows.jacobian(slotB_);
    Jb.topRows<3>().noalias() = -Rt * JB_.topRows<3>();
    Jb.bottomRows<3>().noalias() = -Rt * JB_.bottomRows<3>();
  }
  rows.bias().head<3>() = Rt * bias.head<3>();
  rows.bias().tail<3>() = Rt * bias.tail<3>();
  error.head<3>() = Rt * (oMa.translation() - target_.translation());
  error.tail<3>() = Rt * log3(oMa.rotation() * target_.rotation().transpose());
  speed.head<3>() = Rt * vel.head<3>();
  speed.tail<3>() = Rt * vel.tail<3>();
}

}  // namespace mrqp
