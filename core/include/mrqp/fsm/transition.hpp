#pragma once
/// @file
/// A transition: what the state machine does for one contact event, with one lifecycle
/// (in the spirit of mc_rtc's FSM states): start() when the event is due and the
/// demonstration pauses, run() every tick until done(), teardown() once it is over. Each
/// step is reported as a TransitionRecord. The kinds: make a contact (approach, close),
/// set an object down (approach, close, touch), break a contact or lift an object off
/// (shift the CoM, unload, release, retreat).

#include <memory>
#include <string>

#include "mrqp/fsm/transition_record.hpp"
#include "mrqp/mocap/contact_events.hpp"

namespace mrqp {

class FsmContext;

/// One contact event being carried out.
class Transition {
 public:
  Transition(const ContactEvent& event, int eventId, TransitionKind kind);
  virtual ~Transition();
  Transition(const Transition&) = delete;
  Transition& operator=(const Transition&) = delete;

  /// Sets up the transition's tasks (the event is due). May complete it at once (done()),
  /// or fail (ctx.failed()).
  virtual void start(FsmContext& ctx) = 0;
  /// One tick: watches progress and moves through the phases; sets done() at the end and
  /// fails the context when a phase times out.
  virtual void run(FsmContext& ctx) = 0;
  /// Removes what the transition still holds; called once, after done() or on abort.
  virtual void teardown(FsmContext& ctx);
  /// The QP of this tick failed: gives way where the transition is only being gentle (ends
  /// a gradual step at once) and returns true when the QP should be solved again.
  virtual bool relax(FsmContext& ctx);

  bool done() const { return done_; }
  /// The event, with the surfaces start() resolved (an entity's only surface).
  const ContactEvent& event() const { return event_; }
  int eventId() const { return eventId_; }
  TransitionKind kind() const { return kind_; }
  TransitionPhase phase() const { return phase_; }
  /// For telemetry: "adding LeftHand/box:Left", "removing RightFoot/ground", ...
  const std::string& state() const { return state_; }

 protected:
  /// A record of this transition in `phase` with `reason` and prose `text` (the event's
  /// description and a colon are put in front of it: the event as the file gives it when
  /// `asGiven`, as resolved otherwise).
  TransitionRecord record(TransitionPhase phase, std::string reason, const std::string& text,
                          bool asGiven = false) const;
  /// Moves to `phase`, reporting it.
  void enter(FsmContext& ctx, TransitionPhase phase, std::string reason, const std::string& text,
             bool asGiven = false);
  /// Fails the run in the current phase with `reason` and `text`.
  void fail(FsmContext& ctx, std::string reason, const std::string& text) const;
  /// The same, the message naming the event's file and line instead of the event.
  void failAt(FsmContext& ctx, std::string reason, const std::string& text) const;
  /// Ends the transition ("done after ... s").
  void finish(FsmContext& ctx);
  /// Resolves the second entity and its surface when the event leaves it implicit (an
  /// entity with one surface); fails and returns false when it cannot.
  bool resolve(FsmContext& ctx);
  /// Seconds since start() or the last restart of the clock.
  double elapsed(const FsmContext& ctx) const;
  void restartClock(const FsmContext& ctx);

  ContactEvent event_;
  /// The event as the file gives it: earlier prose says it so ("... RightFoot/ground ...").
  const ContactEvent original_;
  std::string state_;
  TransitionPhase phase_ = TransitionPhase::Started;

 private:
  int eventId_;
  TransitionKind kind_;
  bool done_ = false;
  double started_ = 0;
};

/// The transition that carries out `event` (number `eventId` of its file).
std::unique_ptr<Transition> makeTransition(const ContactEvent& event, int eventId);

}  // namespace mrqp
