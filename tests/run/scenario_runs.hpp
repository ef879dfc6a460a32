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

}  // namespace mrqp::testing
