// The demonstration's report: per-phase tracking of the free and manipulating links, the free
// excursion of the links that left a support (the paper's Fig. 7), and a demonstration that
// did not finish within the run's time fails it.

#include <fmt/format.h>

#include <cmath>

#include "mrqp/fsm/retargeting_fsm.hpp"
#include "observers.hpp"

namespace mrqp::observers {
namespace {

class Demonstration final : public RunObserver {
 public:
  void end(Run& run, RunSummary& summary) override {
    const RetargetingFsm* fsm = run.fsm();
    if (!fsm) return;
    for (const FsmPhase& p : fsm->phases()) {
      RunSummary::Phase ph{p.name, p.start, p.end, {}};
      for (const auto& l : p.tracking)
        ph.tracking.push_back({l.surface, {std::sqrt(l.rms / std::max(1, l.samples)), l.max}});
      summary.phases.push_back(ph);
    }
    for (const std::string& s : fsm->map().tracked()) {
      const auto ex = fsm->freeExcursionX(s);
      if (ex.first != 0 || ex.second != 0) summary.freeExcursionX[s] = ex;
    }
    if (!run.stopped() && !fsm->finished())
      run.stop(fmt::format(
          "the demonstration did not finish within {} s (demo time {:.2f} of {:.2f} s, {})",
          run.duration(), fsm->demoTime(), fsm->demoDuration(), fsm->state()));
  }
};

}  // namespace

std::unique_ptr<RunObserver> makeDemonstration() {
  return std::make_unique<Demonstration>();
}

}  // namespace mrqp::observers
