#pragma once
// What making a contact and setting an object down share: a surface-transform task brings
// the moving surface to a standoff in front of its target, aligned, then closes in along
// the normal; progress is judged from the task's error in the target's frame.

#include <Eigen/Core>

#include "mrqp/control/task_handle.hpp"
#include "mrqp/fsm/fsm_context.hpp"
#include "mrqp/fsm/transition.hpp"
#include "mrqp/tasks/surface_transform_task.hpp"

namespace mrqp {

/// Base of the transitions that add a contact.
class ApproachTransition : public Transition {
 public:
  using Transition::Transition;
  void teardown(FsmContext& ctx) override;

 protected:
  /// Where the moving surface is against its target after the last update.
  struct Progress {
    double gap = 0;    ///< Along the target's normal (m).
    double slide = 0;  ///< Offset within the surface beyond what placement allows (m).
    double angle = 0;  ///< Tilt between the normals (rad).
    double slideTolerance = 0;
  };

  /// Starts approaching with `task` (its offset is set to the standoff unless there is none)
  /// and pauses the demonstration with an Approach record.
  void beginApproach(FsmContext& ctx, TaskHandle<SurfaceTransformTask> task, bool onEnvironment);
  /// Reads the progress; false before the task has an error to read.
  bool measure(const FsmContext& ctx, Progress& p) const;
  /// The standoff stage: once aligned at the standoff, closes in (a Close record); fails
  /// after the timeout. Returns false once closing (the caller judges the contact).
  bool standoffStage(FsmContext& ctx, const Progress& p);
  /// Notes the least gap so far and when it was reached.
  void noteProgress(const FsmContext& ctx, double gap);
  /// Whether the surface is in place to make the contact, with the gap judged by `gapOk`.
  static bool inPlace(const FsmContext& ctx, const Progress& p, bool gapOk) {
    return gapOk && p.slide < p.slideTolerance && p.angle < ctx.options.approach.angleTolerance;
  }
  /// Fails the run when the closing stage timed out; true when it did.
  bool timedOut(FsmContext& ctx, const Progress& p) const;
  /// Whether the event sets an object down by its centre (FsmApproachOptions::placement).
  bool placedByCentre(const FsmContext& ctx) const;
  /// How far (m) an in-plane offset is from placing the moving surface on the target's
  /// rectangle (the rule of `approach.placement`); 0 when in place.
  double placementExcess(const FsmContext& ctx, const Eigen::Vector2d& offset) const;
  /// Where the moving surface is on the target surface from the world's current state:
  /// in-plane offset (in the target's frame) and gap.
  std::pair<Eigen::Vector2d, double> placementNow(const FsmContext& ctx) const;

  TaskHandle<SurfaceTransformTask> approach_;
  bool closing_ = false;
  double bestGap_ = 0, lastProgress_ = 0;  // least gap while closing, and when it was reached

 private:
  bool onEnvironment_ = false;  // onto an environment surface: in-plane position free
  bool approaching_ = false;    // the CoM task is weighted for an approach
};

}  // namespace mrqp
