// Progress: a line every simulated second (time, base height, CoM margin, median solve
// time of the last 200 ticks, QP failures) on the run's log.

#include <fmt/format.h>

#include <algorithm>
#include <ostream>

#include "mrqp/control/support_polygon.hpp"
#include "observers.hpp"

namespace mrqp::observers {
namespace {

class Progress final : public RunObserver {
 public:
  void afterStep(Run& run) override {
    const double time = run.endTime();
    if (!run.log() || time - last_ < 1.0 - 1e-9) return;
    last_ = time;
    const std::vector<double>& solves = run.solveTimes();
    recent_.assign(solves.end() - std::min<std::size_t>(solves.size(), 200), solves.end());
    std::sort(recent_.begin(), recent_.end());
    const double p50 =
        recent_.empty() ? 0.0 : recent_[static_cast<std::size_t>(0.5 * double(recent_.size() - 1))];
    const std::vector<Eigen::Vector2d>& hull = run.supportHull();
    const int failures = run.summary().qpFailures;
    *run.log() << fmt::format(
        "  t = {:5.2f} / {:.2f} s   base {:.3f} m   CoM margin {:6.1f} mm   solve p50 {:5.0f} "
        "us{}\n",
        time, run.duration(), run.robotModel().hasFloatingBase() ? run.simQ()[2] : 0.0,
        hull.empty() ? 0.0 : 1000 * polygonMargin(hull, run.simCom().head<2>()), 1e6 * p50,
        failures ? fmt::format("   QP failures {}", failures) : "");
    run.log()->flush();
  }

 private:
  double last_ = -1;
  std::vector<double> recent_;
};

}  // namespace

std::unique_ptr<RunObserver> makeProgress() {
  return std::make_unique<Progress>();
}

}  // namespace mrqp::observers
