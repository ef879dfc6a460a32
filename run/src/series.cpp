#include "mrqp/run/series.hpp"

#include <limits>

namespace mrqp {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

void RunSeries::sample(double t) {
  time.push_back(t);
}

void RunSeries::set(std::string_view name, std::string_view unit, double value) {
  if (time.empty()) return;
  auto it = signals.find(name);
  if (it == signals.end()) {
    it = signals.emplace(std::string(name), Signal{std::string(unit), {}}).first;
    it->second.values.reserve(time.capacity());  // as many samples as the run reserved
  }
  std::vector<double>& v = it->second.values;
  // A signal that appears late (a contact made at 4 s) is NaN before; set twice in one sample,
  // the last value wins.
  if (v.size() == time.size()) {
    v.back() = value;
    return;
  }
  v.resize(time.size() - 1, kNaN);
  v.push_back(value);
}

void RunSeries::finish() {
  for (auto& [name, s] : signals) s.values.resize(time.size(), kNaN);
}

const RunSeries::Signal* RunSeries::find(std::string_view name) const {
  auto it = signals.find(name);
  return it == signals.end() ? nullptr : &it->second;
}

}  // namespace mrqp
