// Falls: the simulated robot leaving the motion the controller plans — its base lower than
// planned (squats are planned) or tilted away from the planned attitude — stops the run (the
// thresholds are `checks:`). Also measures the CoM's least margin inside the support polygon,
// the largest tilt and the largest distance of the simulated base from the planned one.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "mrqp/control/support_polygon.hpp"
#include "observers.hpp"

namespace mrqp::observers {
namespace {

double tiltOf(const Eigen::VectorXd& q) {
  const Eigen::Quaterniond quat(q[6], q[3], q[4], q[5]);
  return std::acos(std::clamp(quat.normalized().toRotationMatrix()(2, 2), -1.0, 1.0));
}

class Falls final : public RunObserver {
 public:
  void begin(Run& run) override {
    run.summary().minSupportMargin = std::numeric_limits<double>::infinity();
  }

  void afterStep(Run& run) override {
    RunSummary& sum = run.summary();
    const std::vector<Eigen::Vector2d>& hull = run.supportHull();
    if (!hull.empty())
      sum.minSupportMargin =
          std::min(sum.minSupportMargin, polygonMargin(hull, run.simCom().head<2>()));
    if (!run.robotModel().hasFloatingBase()) return;
    const Eigen::VectorXd& qs = run.simQ();
    const Eigen::VectorXd& planned = run.world().entity(run.robot()).q();
    const Eigen::Quaterniond qsim(qs[6], qs[3], qs[4], qs[5]),
        qplan(planned[6], planned[3], planned[4], planned[5]);
    const double tiltError = qsim.angularDistance(qplan);
    sum.maxTilt = std::max(sum.maxTilt, tiltOf(qs));
    sum.maxBaseError = std::max(sum.maxBaseError, (qs.head<3>() - planned.head<3>()).norm());
    const Scenario& sc = run.scenario();
    if (qs[2] < planned[2] - sc.fallDrop() || tiltError > sc.fallTilt())
      run.stop(fmt::format("fell at t = {:.2f} s: base height {:.3f} m (planned {:.3f} m), "
                           "attitude {:.1f} deg from the planned one",
                           run.endTime(), qs[2], planned[2], tiltError * 180 / std::numbers::pi),
               true);
  }

  void end(Run& run, RunSummary& summary) override {
    summary.baseHeightEnd = run.robotModel().hasFloatingBase() ? run.simQ()[2] : 0;
  }
};

}  // namespace

std::unique_ptr<RunObserver> makeFalls() {
  return std::make_unique<Falls>();
}

}  // namespace mrqp::observers
