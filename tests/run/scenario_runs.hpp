#pragma once
/// @file
/// What the scenario tests share: a run of a config without snapshots, and a search of its
/// state machine's transition records.

#include <algorithm>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mrqp/run/run.hpp"

namespace mrqp::testing {

/// Runs `config` with `--set` overrides `set`, without rendering snapshots.
inline RunSummary runWithoutSnapshots(const std::filesystem::path& config,
                                      const std::vector<std::string>& set) {
  auto s = loadScenario(config, set);
  RunOptions o;
  o.snapshots = false;
  return runScenario(*s, o);
}

/// A transition record a test expects: the event ("make robot-object LeftHand/box:Left at
/// 4.5 s", TransitionRecord::eventText), and, when given, its phase, reason, supports and
/// subject.
struct ExpectedTransition {
  std::string event;
  std::optional<TransitionPhase> phase;
  std::string reason;
  std::vector<std::string> supports;
  std::string subject;
};

/// Whether one of `r`'s transition records matches `e`.
inline bool hasTransition(const RunSummary& r, const ExpectedTransition& e) {
  return std::any_of(r.transitions.begin(), r.transitions.end(), [&](const TransitionRecord& t) {
    return t.eventText() == e.event && (!e.phase || t.phase == *e.phase) &&
           (e.reason.empty() || t.reason == e.reason) &&
           (e.supports.empty() || t.supports == e.supports) &&
           (e.subject.empty() || t.subject == e.subject);
  });
}

/// What a failed hasTransition prints: the expectation and every record of the run.
inline std::string describeMissing(const RunSummary& r, const ExpectedTransition& e) {
  std::string out = "missing transition: " + e.event +
                    (e.phase ? std::string(" ") + toString(*e.phase) : std::string()) + " " +
                    e.reason + "\nrecords:\n";
  for (const TransitionRecord& t : r.transitions)
    out += "  " + t.eventText() + " [" + toString(t.phase) + ", " + t.reason + "] " + t.text + "\n";
  return out;
}

/// The box lift's transitions up to the single stance, the same on every robot: both grasps,
/// the lift-off, and the right foot lifted once the multi-robot CoM is over the left foot.
inline const std::vector<ExpectedTransition>& boxLiftTransitionsToOneLeg() {
  using P = TransitionPhase;
  static const std::vector<ExpectedTransition> events{
      {"make robot-object LeftHand/box:Left at 4.5 s", P::Done},
      {"make robot-object RightHand/box:Right at 4.5 s", P::Done},
      {"break object-environment box:Bottom/ground:Ground at 5 s", P::Done},
      {"break robot-environment RightFoot/ground:Ground at 9.5 s",
       P::ShiftCom,
       "due",
       {"LeftFoot"},
       "multi-robot"},
      {"break robot-environment RightFoot/ground:Ground at 9.5 s", P::Done}};
  return events;
}

}  // namespace mrqp::testing
