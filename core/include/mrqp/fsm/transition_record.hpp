#pragma once
/// @file
/// What the retargeting state machine reports at each step of a transition: a structured
/// record that telemetry (LCM `transition_t`), summary.json and the tests read. The prose
/// line it carries is for display only.

#include <string>
#include <vector>

namespace mrqp {

/// Which transition a record belongs to.
enum class TransitionKind {
  Start,         ///< The state machine started (the initial partition).
  MakeContact,   ///< A robot link onto the environment or an object (a foot down, a grasp).
  BreakContact,  ///< A robot link off the environment or an object (a foot up, a release).
  SetDown,       ///< An object onto the environment (a box set on a table).
  LiftOff,       ///< An object off the environment (a box lifted off the floor).
  Finish,        ///< The demonstration was played to its end.
};
/// "start", "make-contact", "break-contact", "set-down", "lift-off", "finish".
const char* toString(TransitionKind kind);

/// The step of a transition a record reports.
enum class TransitionPhase {
  Started,   ///< The Start record (the Finish record is Done).
  Approach,  ///< Make / set-down: the demonstration pauses, the surface approaches its standoff.
  Close,     ///< Make / set-down: aligned at the standoff, closing in along the normal.
  Contact,   ///< Make / set-down: the contact is made before the gap closed (touch, settled).
  ShiftCom,  ///< Break / lift-off: the CoM is brought over the remaining supports.
  Unload,    ///< Break: a sprung object is eased back before it is let go of.
  Release,   ///< Break / lift-off: the contact is let go of.
  Retreat,   ///< Break / lift-off: the released surface moves away along the normal.
  Note,      ///< Something measured on the way (an object re-estimated).
  Done,      ///< The transition ended; the demonstration resumes.
  Failed,    ///< The transition could not complete; the run stops.
};
/// "started", "approach", "close", "contact", "shift-com", "unload", "release", "retreat",
/// "note", "done", "failed".
const char* toString(TransitionPhase phase);

/// One step of one transition.
struct TransitionRecord {
  double time = 0;      ///< Controller time (s).
  double demoTime = 0;  ///< Demonstration time (s), paused during a transition.
  int eventId = -1;     ///< Index of the event in the contact-event file; -1: none.
  TransitionKind kind = TransitionKind::Start;
  TransitionPhase phase = TransitionPhase::Started;
  std::string pair;  ///< "robot-environment", "robot-object", "object-environment" or "".
  /// The contact, first surface / second entity:surface, e.g. "LeftHand/box:Left".
  std::string contact;
  double eventTime = 0;  ///< When the event happens in the demonstration (s).
  /// Why: "due" (the event's time came), "aligned", "touch", "touch-short", "settled",
  /// "capture-point-inside", "spring-loaded", "statics" (a joint near its limit at rest),
  /// "re-estimated", "unloading" (a removal drives the load down first), "unload-cut-short"
  /// and "load-ramp-ended" (the QP failed meanwhile: done at once), "cannot-lift" (an object
  /// whose lift-off the QP could not unload: not lifted, the run stops), "timeout", "no-support",
  /// "unknown-entity", "ambiguous-surface", "no-such-contact", "released", "live-timeout",
  /// "completed".
  std::string reason;
  std::vector<std::string> supports;  ///< The robot's supports concerned (E1 afterwards).
  std::string subject;  ///< What `value` is about: a joint, an object, "robot" or "multi-robot".
  double value = 0;     ///< The figure behind the reason (see `unit`).
  std::string unit;     ///< "N m", "N", "mm", "s" or "".
  std::string text;     ///< The prose line, for display only.

  /// The event part of the prose: "make robot-object LeftHand/box:Left at 4.5 s".
  std::string eventText() const;
};

}  // namespace mrqp
