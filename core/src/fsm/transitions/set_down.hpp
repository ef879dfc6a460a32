#pragma once
// Setting an object down on the environment (a box on a table): the object's surface
// approaches the target surface as a robot link would, placed as `approach.placement` says;
// the contact is made once in place, or when the simulator senses the touch where the
// object really is (re-estimated), or when the object settled just short of the tolerance.

#include "approach.hpp"

namespace mrqp {

/// make object-environment.
class SetDownTransition final : public ApproachTransition {
 public:
  SetDownTransition(const ContactEvent& event, int eventId)
      : ApproachTransition(event, eventId, TransitionKind::SetDown) {}
  void start(FsmContext& ctx) override;
  void run(FsmContext& ctx) override;

 private:
  void reestimate(FsmContext& ctx, bool report);
  // A touch sensed while closing: made when the object is where it should be, judged on
  // its re-estimated pose; true when the contact was made.
  bool judgeTouch(FsmContext& ctx, double force);
  void makeContact(FsmContext& ctx);

  double nextTouchCheck_ = 0;      // a touch short of its place is judged again from then (s)
  bool touchShortLogged_ = false;  // said once
};

}  // namespace mrqp
