#include "mrqp/demo_gen/track.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "mrqp/error.hpp"

namespace mrqp::demo_gen {

double minimumJerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10 + s * (-15 + 6 * s));
}

Track& Track::key(double t, const Eigen::VectorXd& value) {
  if (!keys_.empty() && !(t > keys_.back().first))
    throw Error(
        fmt::format("Track: key at t = {} s does not come after {} s", t, keys_.back().first));
  if (!keys_.empty() && value.size() != keys_.back().second.size())
    throw Error("Track: keys must have the same size");
  keys_.emplace_back(t, value);
  return *this;
}

Track& Track::hold(double t) {
  if (keys_.empty()) throw Error("Track: hold() needs a first key");
  if (t > keys_.back().first) key(t, Eigen::VectorXd(keys_.back().second));
  return *this;
}

Eigen::VectorXd Track::at(double t) const {
  if (keys_.empty()) throw Error("Track: no keys");
  if (t <= keys_.front().first) return keys_.front().second;
  if (t >= keys_.back().first) return keys_.back().second;
  const auto it = std::upper_bound(keys_.begin(), keys_.end(), t,
                                   [](double v, const auto& k) { return v < k.first; });
  const auto& [t1, v1] = *it;
  const auto& [t0, v0] = *(it - 1);
  const double s = minimumJerk((t - t0) / (t1 - t0));
  return v0 + s * (v1 - v0);
}

double Track::endTime() const {
  return keys_.empty() ? 0.0 : keys_.back().first;
}

}  // namespace mrqp::demo_gen
