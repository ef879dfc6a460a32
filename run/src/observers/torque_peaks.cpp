// Peak torques: the largest torque each robot joint applied in the simulator, over the run and
// over the ticks in which a robot surface holds an object or an articulated one (a door's
// handle): the effort of the manipulation, without the approach's. And the largest step of a
// joint torque the QP plans from one tick to the next (summary.json max_torque_step).

#include <algorithm>
#include <cmath>

#include "mrqp/sim/simulator.hpp"
#include "observers.hpp"

namespace mrqp::observers {
namespace {

bool grasping(const World& w, int robot) {
  for (const Contact& c : w.contacts())
    if (c.entityA == robot && (w.entity(c.entityB).kind() == EntityKind::Object ||
                               w.entity(c.entityB).kind() == EntityKind::Articulated))
      return true;
  return false;
}

std::vector<TorquePeak> sorted(const Model& m, const std::vector<double>& peaks) {
  const int first = m.firstActuatedDof();
  std::vector<TorquePeak> out;
  for (std::size_t j = 0; j < peaks.size(); ++j)
    out.push_back({m.dofName(first + static_cast<int>(j)), peaks[j],
                   m.effortLimit()[first + static_cast<int>(j)]});
  std::sort(out.begin(), out.end(), [](const TorquePeak& a, const TorquePeak& b) {
    return a.peak / a.limit > b.peak / b.limit;
  });
  return out;
}

class TorquePeaks final : public RunObserver {
 public:
  void begin(Run& run) override {
    const Model& m = run.robotModel();
    peak_.assign(static_cast<std::size_t>(m.nv() - m.firstActuatedDof()), 0.0);
    holding_ = peak_;
    previous_.setZero(m.nv() - m.firstActuatedDof());
  }

  // The QP's torques, tick to tick (only between ticks that both solved: a failed tick has
  // none).
  void afterSolve(Run& run) override {
    const Entity& r = run.world().entity(run.robot());
    const int first = r.model().firstActuatedDof(), n = r.nv() - first;
    if (!run.solved() || r.tau().size() != r.nv()) {
      havePrevious_ = false;
      return;
    }
    if (havePrevious_)
      for (int j = 0; j < n; ++j) {
        const double step = std::abs(r.tau()[first + j] - previous_[j]);
        if (step > step_.nm) step_ = {r.model().dofName(first + j), step, run.time()};
      }
    previous_ = r.tau().tail(n);
    havePrevious_ = true;
  }

  void afterStep(Run& run) override {
    const Eigen::VectorXd applied = run.sim().appliedTorques(run.simIndex(run.robot()));
    const std::size_t n = std::min(peak_.size(), static_cast<std::size_t>(applied.size()));
    for (std::size_t j = 0; j < n; ++j)
      peak_[j] = std::max(peak_[j], std::abs(applied[static_cast<Eigen::Index>(j)]));
    if (!grasping(run.world(), run.robot())) return;
    for (std::size_t j = 0; j < n; ++j)
      holding_[j] = std::max(holding_[j], std::abs(applied[static_cast<Eigen::Index>(j)]));
  }

  void end(Run& run, RunSummary& summary) override {
    summary.torques = sorted(run.robotModel(), peak_);
    summary.torquesHolding = sorted(run.robotModel(), holding_);
    summary.maxTorqueStep = step_;
  }

 private:
  std::vector<double> peak_, holding_;
  Eigen::VectorXd previous_;
  bool havePrevious_ = false;
  RunSummary::TorqueStep step_;
};

}  // namespace

std::unique_ptr<RunObserver> makeTorquePeaks() {
  return std::make_unique<TorquePeaks>();
}

}  // namespace mrqp::observers
