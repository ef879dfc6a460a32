#pragma once
/// @file
/// Signals sampled over a run for its report (report.html): joint torques against their
/// limits, planned and sensed contact forces, the CoM's support margin, task errors, the plan
/// of each object against the simulated one. Kept in memory, not in summary.json (a
/// telemetry log carries every tick; this is what the report draws).

#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace mrqp {

/// Time series sampled at the same instants (run/src/observers/series.cpp).
struct RunSeries {
  /// One signal: a value per entry of `time`, NaN where the signal did not exist (a contact
  /// not yet made, an object not yet planned).
  struct Signal {
    std::string unit;
    std::vector<double> values;
  };
  double period = 0;         ///< Sampling period (s).
  std::vector<double> time;  ///< Simulated time of each sample (s).
  /// By name: "torque/<joint>", "force_planned/<contact>", "force_sensed/<contact>",
  /// "support_margin", "task_error/<task>", "object_planned/<object>/<coordinate>",
  /// "object_sensed/<object>/<coordinate>".
  std::map<std::string, Signal, std::less<>> signals;

  /// Starts a sample at time `t`.
  void sample(double t);
  /// Sets signal `name` at the current sample (created on first use, NaN before).
  void set(std::string_view name, std::string_view unit, double value);
  /// Pads every signal to the length of `time` (NaN), so that all have one value per sample.
  void finish();
  /// The signal `name`, or null.
  const Signal* find(std::string_view name) const;
};

}  // namespace mrqp
