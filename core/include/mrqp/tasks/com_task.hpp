#pragma once
/// @file
/// The CoM task's typed handle: the centre of mass of one entity, or the combined CoM of
/// several (the robot and the box it carries: the paper's multi-robot CoM). The plugin
/// (tasks/com.cpp) implements it; core creates it with PluginRegistry::create<ComTask>.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "mrqp/qp/task.hpp"

namespace mrqp {

/// Settings of a `com` task (YAML keys in docs/plugins.md; defaults are the YAML's).
struct ComTaskConfig {
  std::string name = "com";           ///< Unique name in the controller.
  std::vector<std::string> entities;  ///< Entities whose combined CoM is driven.
  /// Entity whose support polygon is the `SupportPolygon` reference (empty: the first).
  std::string supportEntity;
  double weight = 1000, stiffness = 20;
  double horizontalWeight = 1, verticalWeight = 1;  ///< Weights of x y and of z.
  /// Where the CoM goes until setReference() is called: where it is at start(), the centre
  /// of the support polygon h(E1), or `point`.
  enum class Reference { Current, SupportPolygon, Point } reference = Reference::Current;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< `Point` reference (m, world).
  std::optional<double> height;  ///< CoM height for `Current` and `SupportPolygon` (m).
};

/// A CoM task in the controller.
class ComTask : public Task {
 public:
  using Config = ComTaskConfig;
  static constexpr const char* kType = "com";
  using Task::Task;

  /// Tracks `position` with its rate and acceleration from now on (m, world).
  virtual void setReference(const Eigen::Vector3d& position,
                            const Eigen::Vector3d& velocity = Eigen::Vector3d::Zero(),
                            const Eigen::Vector3d& acceleration = Eigen::Vector3d::Zero()) = 0;
};

}  // namespace mrqp
