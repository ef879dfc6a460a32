#pragma once
/// @file
/// The surface-orientation task's typed handle: make a surface's normal opposed to a
/// target surface's, leaving position and the rotation about the normal free (the paper's
/// surface-vector task before a contact is added). Implemented by
/// tasks/surface_orientation.cpp.

#include <string>

#include "mrqp/qp/task.hpp"

namespace mrqp {

/// Settings of a `surface_orientation` task.
struct SurfaceOrientationTaskConfig {
  std::string name = "surface_orientation";  ///< Unique name in the controller.
  std::string entity;                        ///< Entity owning the moving surface.
  std::string surface;                       ///< Its surface.
  std::string targetEntity;                  ///< Entity owning the target surface.
  std::string targetSurface;                 ///< The target surface.
  double weight = 100, stiffness = 30;
};

/// A surface-orientation task in the controller.
class SurfaceOrientationTask : public Task {
 public:
  using Config = SurfaceOrientationTaskConfig;
  static constexpr const char* kType = "surface_orientation";
  using Task::Task;
};

}  // namespace mrqp
