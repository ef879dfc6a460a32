#pragma once
/// @file
/// What the scenario tests share: a run of a config without snapshots, and a search of its
/// FSM timeline.

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "mrqp/run/runner.hpp"

namespace mrqp::testing {

/// Runs `config` with `--set` overrides `set`, without rendering snapshots.
inline RunSummary runWithoutSnapshots(const std::filesystem::path& config,
                                      const std::vector<std::string>& set) {
  auto s = loadScenario(config, set);
  RunOptions o;
  o.snapshots = false;
  return runScenario(*s, o);
}

/// Whether some FSM timeline entry of `r` contains `text`.
inline bool hasEvent(const RunSummary& r, const std::string& text) {
  return std::any_of(r.events.begin(), r.events.end(),
                     [&](const std::string& e) { return e.find(text) != std::string::npos; });
}

/// The box lift's transitions up to the single stance, the same on every robot: both grasps,
/// the lift-off, and the right foot lifted once the multi-robot CoM is over the left foot.
inline const std::vector<std::string>& boxLiftTransitionsToOneLeg() {
  static const std::vector<std::string> events{
      "make robot-object LeftHand/box:Left at 4.5 s: done",
      "make robot-object RightHand/box:Right at 4.5 s: done",
      "break object-environment box:Bottom/ground:Ground at 5 s: done",
      "break robot-environment RightFoot/ground at 9.5 s: pause, move the multi-robot CoM over "
      "{LeftFoot}",
      "break robot-environment RightFoot/ground:Ground at 9.5 s: done"};
  return events;
}

}  // namespace mrqp::testing
