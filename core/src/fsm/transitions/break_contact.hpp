#pragma once
// Breaking a contact: a foot lifted, a hand let go of a box or a door, a box lifted off the
// floor. The CoM (the robot's own when a hand lets go, the multi-robot one otherwise) is
// first brought over the remaining supports (and a sprung object eased back), then the
// contact is removed and the released surface retreats along the normal before it tracks
// the human again.

#include <optional>

#include "mrqp/control/task_handle.hpp"
#include "mrqp/fsm/fsm_context.hpp"
#include "mrqp/fsm/transition.hpp"
#include "mrqp/tasks/posture_task.hpp"
#include "mrqp/tasks/surface_transform_task.hpp"
#include "mrqp/tasks/transform_task.hpp"

namespace mrqp {

/// break robot-environment / break robot-object / break object-environment (lift-off).
class BreakContactTransition final : public Transition {
 public:
  BreakContactTransition(const ContactEvent& event, int eventId);
  void start(FsmContext& ctx) override;
  void run(FsmContext& ctx) override;
  void teardown(FsmContext& ctx) override;
  bool relax(FsmContext& ctx) override;

 private:
  void shiftCom(FsmContext& ctx);
  // Says so when holding the current posture at rest on `supports` alone would take a joint
  // near or past its effort limit (staticTorques): a removal the robot may not bear.
  void checkStatics(FsmContext& ctx, const std::vector<std::string>& supports);
  // The contact the event removes, in the world now (nullopt when absent).
  std::optional<int> findContact(const FsmContext& ctx) const;
  // Drives the contact's load to zero over removal.unload_time, then release() removes it
  // (at once when there is nothing to unload: no time, or forces the QP does not plan).
  void unloadContact(FsmContext& ctx);
  // The other hand on the object, alone once this one lets go: its anchor, a grip depth
  // inside the object, comes back out over the unload time rather than in one tick.
  void easePartnerAnchor(FsmContext& ctx);
  // A lift-off whose unloading the QP cannot finish: the object is too heavy to hold; the
  // transition fails (reason cannot-lift) with the object still on its support.
  void refuseLift(FsmContext& ctx, int contact);
  void release(FsmContext& ctx);
  void beginRetreat(FsmContext& ctx);
  void letGoOfObject(FsmContext& ctx, int object);
  void retreat(FsmContext& ctx);
  // What the event moves off its surface: the robot's link, or the object.
  const std::string& moving() const;

  TaskHandle<PostureTask> unload_;
  TaskHandle<SurfaceTransformTask> retreat_;
  TaskHandle<TransformTask> hold_;
  std::vector<Eigen::Vector2d> hull_;
  Eigen::VectorXd tau_;
  bool unloading_ = false;  // between unloadContact() and release()
  int partner_ = -1;        // the hand left on the object while unloading, or -1
  double unloadStart_ = 0;  // world time the unloading began
  double anchorEased_ = 0;  // how much of the grip depth its anchor has come back (m)
};

}  // namespace mrqp
