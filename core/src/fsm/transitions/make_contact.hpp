#pragma once
// Making a contact with a robot link: a foot put down on the floor, a hand on a table, a
// palm or a gripper on an object. Approach (aligned at the standoff), close in, then the
// contact is added and the link joins E1 (supports) or E3 (manipulating).

#include "approach.hpp"
#include "mrqp/tasks/surface_orientation_task.hpp"
#include "mrqp/tasks/transform_task.hpp"

namespace mrqp {

/// make robot-environment / make robot-object.
class MakeContactTransition final : public ApproachTransition {
 public:
  MakeContactTransition(const ContactEvent& event, int eventId)
      : ApproachTransition(event, eventId, TransitionKind::MakeContact) {}
  void start(FsmContext& ctx) override;
  void run(FsmContext& ctx) override;
  void teardown(FsmContext& ctx) override;

 private:
  void makeContact(FsmContext& ctx);
  void holdObject(FsmContext& ctx, int object);

  TaskHandle<SurfaceOrientationTask> align_;
  TaskHandle<TransformTask> hold_;
};

}  // namespace mrqp
