#pragma once
/// @file
/// The transform task's typed handle: the pose of a link frame or a surface of any entity
/// (end-effector tracking), with per-axis weights. Implemented by tasks/transform.cpp.

#include <optional>
#include <string>

#include "mrqp/model/spatial.hpp"
#include "mrqp/qp/task.hpp"

namespace mrqp {

/// Settings of a `transform` task.
struct TransformTaskConfig {
  std::string name = "transform";  ///< Unique name in the controller.
  std::string entity;              ///< Entity owning the frame.
  std::string frame;               ///< Link or surface name.
  double weight = 100, stiffness = 50;
  /// Per-axis weights [x y z rx ry rz] (world axes).
  Vector6d dimensions = Vector6d::Ones();
  /// Which part of the pose is driven (the others get weight 0).
  enum class Components { All, Position, Orientation } components = Components::All;
  std::optional<SE3> target;  ///< World pose to reach; absent: where the frame is at start().
};

/// A transform task in the controller; its target is set with setTargetPose().
class TransformTask : public Task {
 public:
  using Config = TransformTaskConfig;
  static constexpr const char* kType = "transform";
  using Task::Task;
};

}  // namespace mrqp
