#pragma once
/// @file
/// The posture task's typed handle: a joint-space target with per-joint weights (the
/// paper's low-weight rest posture, or any joint target such as a door's hinge angle).
/// Implemented by tasks/posture.cpp.

#include <map>
#include <string>

#include "mrqp/qp/task.hpp"

namespace mrqp {

/// Settings of a `posture` task.
struct PostureTaskConfig {
  std::string name = "posture";  ///< Unique name in the controller.
  std::string entity;            ///< Entity whose joints are driven.
  /// Named posture of the entity's model (e.g. half_sitting), or "current": the joints
  /// where they are at start().
  std::string posture = "current";
  std::map<std::string, double> joints;        ///< Joint -> target (rad or m), over `posture`.
  std::map<std::string, double> jointWeights;  ///< Joint -> weight (others 1).
  double weight = 1, stiffness = 10;
};

/// A posture task in the controller; setTarget() takes one value per actuated joint.
class PostureTask : public Task {
 public:
  using Config = PostureTaskConfig;
  static constexpr const char* kType = "posture";
  using Task::Task;
};

}  // namespace mrqp
