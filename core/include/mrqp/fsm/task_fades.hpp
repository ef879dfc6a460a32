#pragma once
/// @file
/// Task weights ramped over time at contact transitions: a task a transition ends (an
/// approach once the contact is made) fades out before it is removed, and a task it starts
/// (tracking, a retreat) fades in, so that the QP's optimum, and the torques, move over a
/// duration instead of in one tick (TSID and mc_rtc ramp contacts and tasks the same way).

#include <vector>

#include "mrqp/control/task_handle.hpp"
#include "mrqp/qp/task.hpp"

namespace mrqp {

/// The tasks whose weights are being ramped. update() once per tick; no allocation then
/// (the list only grows at contact events).
class TaskFades {
 public:
  /// Keeps `task` in the controller while its weight falls to zero over `duration` from
  /// `now`, then removes it. A zero duration removes it at once.
  void fadeOut(TaskHandle<Task> task, double now, double duration);
  /// Ramps `task`'s weight from zero to `weight` over `duration` from `now`. The task stays
  /// its owner's: when the owner removes it first, the ramp is dropped.
  void fadeIn(Task& task, double weight, double now, double duration);
  /// Sets every ramped weight for time `now`; removes the tasks faded out.
  void update(const MultiRobotQp& qp, double now);
  /// Whether any ramp is under way.
  bool active() const { return !fades_.empty(); }

 private:
  // A new ramp of a task replaces its fade-in under way (a fade-out while it fades in, or a
  // new task where a removed one was, the one thing the pointer cannot tell apart).
  void supersede(const Task* task);

  struct Fade {
    TaskHandle<Task> owned;  // fade-outs: removed at the end
    Task* task = nullptr;
    double from = 0, to = 0, start = 0, duration = 0;
  };
  std::vector<Fade> fades_;
};

}  // namespace mrqp
