#pragma once
/// @file
/// The relative pose of a surface of one entity with respect to a target surface of
/// another, as task rows: what the contact-approach tasks (surface_orientation,
/// surface_transform) of the paper are made of.

#include <Eigen/Core>
#include <string>

#include "mrqp/config/schema.hpp"
#include "mrqp/control/world.hpp"
#include "mrqp/qp/task.hpp"

namespace mrqp {

/// Rows of the 6D error between surface A (entity A) and the target frame T of surface B:
/// T sits `offset` along B's outward normal and is turned half a turn about B's x axis, so
/// that reaching it puts A's outward normal against B's. Rows, errors and dimension weights
/// are in T's axes: [x y z rx ry rz], z being the approach direction.
class SurfaceRelation {
 public:
  SurfaceRelation(const World& world, int entityA, int surfaceA, int entityB, int surfaceB);
  /// The same by names; throws Error naming what is unknown (`task` names the task).
  SurfaceRelation(const World& world, const std::string& task, const std::string& entityA,
                  const std::string& surfaceA, const std::string& entityB,
                  const std::string& surfaceB);

  /// Distance along B's normal at which A should stop (0: touching).
  void setOffset(double offset) { offset_ = offset; }
  double offset() const { return offset_; }

  /// Adds A's block (and B's when B is in the QP) to `rows` (already reset to 6 rows).
  void layoutChanged(const VariableLayout& layout, TaskRows& rows);
  /// Fills rows.jacobian, rows.bias, and the error and error speed (size 6). No allocation.
  void update(TaskRows& rows, Eigen::VectorXd& error, Eigen::VectorXd& speed);

  /// The target frame after the last update.
  const SE3& target() const { return target_; }

 private:
  const World& world_;
  int entityA_, surfaceA_, entityB_, surfaceB_;
  int slotA_ = -1, slotB_ = -1;
  double offset_ = 0;
  SE3 target_;
  Matrix6Xd JA_, JB_;
};

/// Checks the YAML keys naming the two surfaces of a surface task (entity, surface,
/// target_entity, target_surface) against the world, naming the file and line of a bad one.
void checkSurfacePair(const ConfigNode& node, const World& world);

/// Declares the two surfaces of a surface task's config C (members entity, surface,
/// targetEntity, targetSurface) in its binding.
template <class C>
Binding<C>& surfacePairFields(Binding<C>& b) {
  return b
      .field("entity", &C::entity,
             {.doc = "entity owning the moving surface (the robot)",
              .required = true,
              .format = "entity"})
      .field("surface", &C::surface,
             {.doc = "its surface (e.g. LeftHand)", .required = true, .format = "surface"})
      .field("target_entity", &C::targetEntity,
             {.doc = "entity owning the target surface", .required = true, .format = "entity"})
      .field("target_surface", &C::targetSurface,
             {.doc = "the target surface (e.g. Left of a box)",
              .required = true,
              .format = "surface"});
}

}  // namespace mrqp
