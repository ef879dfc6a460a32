// Pushes (YAML `disturbances:`): a wrench on a body from its start time for its duration.

#include <fmt/format.h>

#include <cmath>

#include "mrqp/sim/simulator.hpp"
#include "observers.hpp"

namespace mrqp::observers {
namespace {

class Pushes final : public RunObserver {
 public:
  void beforeTick(Run& run) override {
    const double t = run.time(), dt = run.dt();
    World& w = run.world();
    for (const Disturbance& d : run.scenario().disturbances()) {
      const int e = w.entityId(d.entity);
      const int body = *w.entity(e).model().findBodyOfLink(d.body);
      if (std::abs(t - d.time) < 0.5 * dt) {
        Vector6d wrench;
        wrench << d.force, d.moment;
        run.sim().setExternalWrench(run.simIndex(e), body, wrench);
        run.summary().events.push_back(
            fmt::format("t = {:.2f} s: push of {:.0f} N on {}/{} for {} s", t, d.force.norm(),
                        d.entity, d.body, d.duration));
      }
      if (std::abs(t - (d.time + d.duration)) < 0.5 * dt)
        run.sim().setExternalWrench(run.simIndex(e), body, Vector6d::Zero());
    }
  }
};

}  // namespace

std::unique_ptr<RunObserver> makePushes() {
  return std::make_unique<Pushes>();
}

}  // namespace mrqp::observers
