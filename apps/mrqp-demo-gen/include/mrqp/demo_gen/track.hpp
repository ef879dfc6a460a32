#pragma once
/// @file
/// Keyframe tracks: how the scripted demonstrations move their goals over time.

#include <utility>
#include <vector>

#include <Eigen/Core>

namespace mrqp::demo_gen {

/// A keyframed vector signal: minimum-jerk blends between consecutive keys (zero velocity
/// and acceleration at each key), constant before the first key and after the last.
class Track {
 public:
  Track() = default;
  /// A track starting at `value` at time `t`.
  Track(double t, const Eigen::VectorXd& value) { key(t, value); }
  /// Adds a key; times must increase. Returns *this for chaining.
  Track& key(double t, const Eigen::VectorXd& value);
  /// Holds the last value until `t` (a key with the same value).
  Track& hold(double t);
  /// Value at `t`.
  Eigen::VectorXd at(double t) const;
  /// Time of the last key.
  double endTime() const;

 private:
  std::vector<std::pair<double, Eigen::VectorXd>> keys_;
};

/// The minimum-jerk profile 10s^3 - 15s^4 + 6s^5 of s in [0, 1] (clamped).
double minimumJerk(double s);

}  // namespace mrqp::demo_gen
