// Contact loads: for each robot contact, the normal force the QP planned and the one the
// simulator measured between that surface's link and the other entity, over the run and over
// the ticks in which the robot holds an object (a support the QP plans but leaves unloaded is
// no support at all).

#include <algorithm>
#include <cmath>
#include <map>

#include "mrqp/sim/simulator.hpp"
#include "observers.hpp"

namespace mrqp::observers {

Eigen::Vector3d sensedContactForce(Run& run, int contact,
                                   const std::vector<ContactReport>& reports) {
  const Contact& c = run.world().contact(contact);
  const Model& ma = run.world().entity(c.entityA).model();
  const int body = ma.frame(ma.surface(c.surfaceA).frame).body;
  const int simA = run.simIndex(c.entityA), simB = run.simIndex(c.entityB);
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  // A report's force is on its own A; the ground is entity -1 in both indexings.
  for (const ContactReport& r : reports)
    if (r.entityA == simA && r.linkA == body && r.entityB == simB)
      force += r.force;
    else if (r.entityB == simA && r.linkB == body && r.entityA == simB)
      force -= r.force;
  return force;
}

double plannedNormalForce(Run& run, int contact) {
  // The force on the robot along its surface's inward normal (−z of the surface frame).
  if (!run.solved()) return 0.0;
  return -run.qp().contactWrench(contact).head<3>().dot(
      run.world().contactKinematics(contact).frameA.rotation().col(2));
}

double sensedNormalForce(Run& run, int contact, const std::vector<ContactReport>& reports) {
  const Contact& c = run.world().contact(contact);
  const Model& ma = run.world().entity(c.entityA).model();
  const int body = ma.frame(ma.surface(c.surfaceA).frame).body;
  const int simA = run.simIndex(c.entityA), simB = run.simIndex(c.entityB);
  double measured = 0;
  for (const ContactReport& r : reports)
    if ((r.entityA == simA && r.linkA == body && r.entityB == simB) ||
        (r.entityB == simA && r.linkB == body && r.entityA == simB))
      measured += std::abs(r.force.dot(r.normal));
  return measured;
}

namespace {

class ContactLoads final : public RunObserver {
 public:
  // The peak is over every physics step: a landing's impact lasts less than a tick.
  void afterPhysicsStep(Run& run) override {
    const World& w = run.world();
    stepPeaks_.resize(w.contacts().size(), 0.0);
    for (int ci = 0; ci < static_cast<int>(w.contacts().size()); ++ci)
      if (w.contact(ci).entityA == run.robot())
        stepPeaks_[static_cast<std::size_t>(ci)] =
            std::max(stepPeaks_[static_cast<std::size_t>(ci)],
                     sensedNormalForce(run, ci, run.stepContacts()));
  }

  // The means are of the tick's mean force (Run::tickContacts).
  void afterStep(Run& run) override {
    const World& w = run.world();
    const int robot = run.robot();
    bool holding = false;
    for (const Contact& c : w.contacts())
      holding = holding || (c.entityA == robot && w.entity(c.entityB).kind() == EntityKind::Object);
    stepPeaks_.resize(w.contacts().size(), 0.0);
    for (int ci = 0; ci < static_cast<int>(w.contacts().size()); ++ci) {
      const Contact& c = w.contact(ci);
      if (c.entityA != robot) continue;
      Sums& l = loads_[c.name];
      add(l, plannedNormalForce(run, ci), sensedNormalForce(run, ci, run.tickContacts()), holding);
      l.simMax = std::max(l.simMax, stepPeaks_[static_cast<std::size_t>(ci)]);
    }
    std::fill(stepPeaks_.begin(), stepPeaks_.end(), 0.0);
  }

  void end(Run& run, RunSummary& summary) override {
    const double dt = run.dt();
    for (const auto& [name, l] : loads_) {
      RunSummary::ContactLoad& cl = summary.contactLoads[name];
      cl.seconds = l.ticks * dt;
      cl.plannedMean = l.planned / std::max(1, l.ticks);
      cl.plannedMax = l.plannedMax;
      cl.simMean = l.sim / std::max(1, l.ticks);
      cl.simMax = l.simMax;
      cl.heldSeconds = l.heldTicks * dt;
      cl.plannedMeanHeld = l.plannedHeld / std::max(1, l.heldTicks);
      cl.simMeanHeld = l.simHeld / std::max(1, l.heldTicks);
      cl.errorMeanHeld = l.errorHeld / std::max(1, l.heldTicks);
    }
  }

 private:
  struct Sums {
    int ticks = 0, heldTicks = 0;
    double planned = 0, plannedMax = 0, sim = 0, simMax = 0, plannedHeld = 0, simHeld = 0,
           errorHeld = 0;
  };

  static void add(Sums& l, double planned, double measured, bool holding) {
    ++l.ticks;
    l.planned += planned;
    l.plannedMax = std::max(l.plannedMax, planned);
    l.sim += measured;
    l.simMax = std::max(l.simMax, measured);
    if (!holding) return;
    ++l.heldTicks;
    l.plannedHeld += planned;
    l.simHeld += measured;
    l.errorHeld += std::abs(planned - measured);
  }

  std::map<std::string, Sums> loads_;
  std::vector<double> stepPeaks_;  // per world contact, over this tick's physics steps
};

}  // namespace

std::unique_ptr<RunObserver> makeContactLoads() {
  return std::make_unique<ContactLoads>();
}

}  // namespace mrqp::observers
