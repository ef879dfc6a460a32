#include "mrqp/fsm/transition.hpp"

#include <fmt/format.h>

#include "mrqp/fsm/fsm_context.hpp"
#include "transitions/break_contact.hpp"
#include "transitions/make_contact.hpp"
#include "transitions/set_down.hpp"

namespace mrqp {

const char* toString(TransitionKind kind) {
  switch (kind) {
    case TransitionKind::Start:
      return "start";
    case TransitionKind::MakeContact:
      return "make-contact";
    case TransitionKind::BreakContact:
      return "break-contact";
    case TransitionKind::SetDown:
      return "set-down";
    case TransitionKind::LiftOff:
      return "lift-off";
    case TransitionKind::Finish:
      return "finish";
  }
  return "?";
}

const char* toString(TransitionPhase phase) {
  switch (phase) {
    case TransitionPhase::Started:
      return "started";
    case TransitionPhase::Approach:
      return "approach";
    case TransitionPhase::Close:
      return "close";
    case TransitionPhase::Contact:
      return "contact";
    case TransitionPhase::ShiftCom:
      return "shift-com";
    case TransitionPhase::Unload:
      return "unload";
    case TransitionPhase::Release:
      return "release";
    case TransitionPhase::Retreat:
      return "retreat";
    case TransitionPhase::Note:
      return "note";
    case TransitionPhase::Done:
      return "done";
    case TransitionPhase::Failed:
      return "failed";
  }
  return "?";
}

std::string TransitionRecord::eventText() const {
  const bool make = kind == TransitionKind::MakeContact || kind == TransitionKind::SetDown;
  return fmt::format("{} {} {} at {} s", make ? "make" : "break", pair, contact, eventTime);
}

Transition::Transition(const ContactEvent& event, int eventId, TransitionKind kind)
    : event_(event), original_(event), eventId_(eventId), kind_(kind) {}

Transition::~Transition() = default;

void Transition::teardown(FsmContext&) {}

bool Transition::relax(FsmContext&) {
  return false;
}

TransitionRecord Transition::record(TransitionPhase phase, std::string reason,
                                    const std::string& text, bool asGiven) const {
  TransitionRecord r;
  r.eventId = eventId_;
  r.kind = kind_;
  r.phase = phase;
  r.pair = toString(event_.pair);
  // "first/second:surface", as ContactEvent::describe() writes the contact.
  const std::string described = event_.describe();
  const std::size_t begin = described.find(' ', described.find(' ') + 1) + 1;
  r.contact = described.substr(begin, described.rfind(" at ") - begin);
  r.eventTime = event_.time;
  r.reason = std::move(reason);
  r.text = fmt::format("{}: {}", (asGiven ? original_ : event_).describe(), text);
  return r;
}

void Transition::enter(FsmContext& ctx, TransitionPhase phase, std::string reason,
                       const std::string& text, bool asGiven) {
  phase_ = phase;
  ctx.record(record(phase, std::move(reason), text, asGiven));
}

void Transition::fail(FsmContext& ctx, std::string reason, const std::string& text) const {
  ctx.fail(record(phase_, std::move(reason), text));
}

void Transition::finish(FsmContext& ctx) {
  done_ = true;
  enter(ctx, TransitionPhase::Done, "completed",
        fmt::format("done after {:.2f} s", ctx.time - started_));
}

double Transition::elapsed(const FsmContext& ctx) const {
  return ctx.time - started_;
}

void Transition::restartClock(const FsmContext& ctx) {
  started_ = ctx.time;
}

bool Transition::resolve(FsmContext& ctx) {
  restartClock(ctx);
  const std::string second = ctx.entityOf(event_, true);
  const int secondId = ctx.world.findEntity(second).value_or(-1);
  if (secondId < 0) {
    failAt(
        ctx, "unknown-entity",
        fmt::format("contact event names entity '{}', which the scenario does not have", second));
    return false;
  }
  if (!event_.secondSurface().empty()) return true;
  const Model& sm = ctx.world.entity(secondId).model();
  if (sm.surfaces().size() != 1) {
    failAt(ctx, "ambiguous-surface",
           fmt::format("entity '{}' has several surfaces: name one", second));
    return false;
  }
  const std::string& only = sm.surface(0).name;
  if (event_.pair == ContactPair::ObjectEnvironment) event_.environmentSurface = only;
  if (event_.pair == ContactPair::RobotEnvironment) event_.surface = only;
  return true;
}

void Transition::failAt(FsmContext& ctx, std::string reason, const std::string& text) const {
  TransitionRecord r = record(phase_, std::move(reason), text);
  r.text = fmt::format("{}: {}", event_.location, text);
  ctx.fail(std::move(r));
}

std::unique_ptr<Transition> makeTransition(const ContactEvent& event, int eventId) {
  if (event.isMake()) {
    if (event.pair == ContactPair::ObjectEnvironment)
      return std::make_unique<SetDownTransition>(event, eventId);
    return std::make_unique<MakeContactTransition>(event, eventId);
  }
  return std::make_unique<BreakContactTransition>(event, eventId);
}

}  // namespace mrqp
