#pragma once
/// @file
/// The surface-transform task's typed handle: bring a surface of one entity onto a target
/// surface of another (normals opposed, distance to zero or to an offset along the
/// target's normal), the paper's contact-approach task. Implemented by
/// tasks/surface_transform.cpp.

#include <string>

#include "mrqp/model/spatial.hpp"
#include "mrqp/qp/task.hpp"

namespace mrqp {

/// Settings of a `surface_transform` task.
struct SurfaceTransformTaskConfig {
  std::string name = "surface_transform";  ///< Unique name in the controller.
  std::string entity;                      ///< Entity owning the moving surface.
  std::string surface;                     ///< Its surface.
  std::string targetEntity;                ///< Entity owning the target surface.
  std::string targetSurface;               ///< The target surface.
  double weight = 100, stiffness = 30;
  double offset = 0;  ///< Stop this far along the target's normal (m).
  /// Weights [x y z rx ry rz] in the target frame (z: the approach direction).
  Vector6d dimensions = Vector6d::Ones();
  /// Half-extents [x y] around the target's centre where x and y are not driven (m).
  Eigen::Vector2d region = Eigen::Vector2d::Zero();
};

/// A surface-transform task in the controller. Its error is in the target frame: z the gap
/// along the normal, x y the offset within the surface, rx ry the tilt between the normals.
class SurfaceTransformTask : public Task {
 public:
  using Config = SurfaceTransformTaskConfig;
  static constexpr const char* kType = "surface_transform";
  using Task::Task;

  /// Moves the stopping point along the target's normal (m; 0: touching).
  virtual void setOffset(double offset) = 0;
};

}  // namespace mrqp
