#pragma once
/// @file
/// The state machine's balance: the CoM task on the multi-robot CoM (the robot and the
/// objects it carries) and its reference, the centre of the support polygon h(E1) or the
/// human's CoM through normalized offsets (eqs. 31–33), or where a removal needs it.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "mrqp/control/task_handle.hpp"
#include "mrqp/mocap/human_motion.hpp"
#include "mrqp/tasks/com_task.hpp"

namespace mrqp {

class FsmContext;

/// The CoM task and its reference.
class Balance {
 public:
  /// (Re)creates the CoM task over ctx.comEntities(robotOnly): at a change of the carried
  /// objects or of the weighting. While a contact is being added (`approaching`) the CoM
  /// height is left to the approach (holding it would fight lowering a box onto a table).
  void rebuild(FsmContext& ctx, bool approaching);
  /// Moves the reference towards its target for this tick and sets the task's target.
  void update(FsmContext& ctx, double dt, const HumanFrame& frame);

  /// The balance CoM is the robot's own (letting go of an object) rather than the
  /// multi-robot one.
  bool robotOnly = false;
  /// A removal's target for x y (the centre of the remaining supports), instead of h(E1).
  std::optional<Eigen::Vector2d> override;
  /// The filtered CoM reference (world).
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();
  /// Measured CoM error (simulated minus planned, x y), compensated by `com.feedback`.
  Eigen::Vector2d measuredError = Eigen::Vector2d::Zero();

 private:
  Eigen::Vector2d humanOffsetTarget(FsmContext& ctx, const HumanFrame& frame);

  TaskHandle<ComTask> task_;
  std::vector<int> entities_;  // the task's entities
  bool approaching_ = false;   // and whether it was made for an approach
  std::vector<Eigen::Vector2d> hull_;
};

}  // namespace mrqp
