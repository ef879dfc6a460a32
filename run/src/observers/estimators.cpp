// Estimators (YAML `estimators:`): each tick, after the physics stepped, every estimator gets
// what is sensed of its object — its pose and twist, the forces the robot's links apply on
// it, whether anything else touches it — and when its estimate moves, the object's entity
// takes it, so the next QP plans with it. In simulation the forces are the simulator's
// contact reports (what wrist force sensors would measure on a robot).

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "mrqp/control/estimator.hpp"
#include "observers.hpp"

namespace mrqp::observers {
namespace {

constexpr double kHistoryPeriod = 0.05;  // s

// One estimator and the two models it publishes in turn: the entity holds one, the other is
// rewritten (no allocation) and handed over.
struct Slot {
  InertiaEstimator* estimator = nullptr;
  std::shared_ptr<Model> models[2];
  int current = -1;  // which of models the entity holds (-1: its own)
  double nextSample = 0;
  std::vector<SensedForce> forces;  // this tick's, of every physics step
  bool supported = false;           // something else touched it during the tick
  RunSummary::Estimate summary;
};

class Estimators final : public RunObserver {
 public:
  void begin(Run& run) override {
    for (const auto& e : run.scenario().estimators()) {
      Slot s;
      s.estimator = e.get();
      const Entity& object = run.world().entity(e->object());
      for (auto& m : s.models) m = std::make_shared<Model>(object.model());
      s.forces.reserve(2048);
      s.summary.believedMassKg = object.mass();
      s.summary.history.reserve(static_cast<std::size_t>(run.duration() / kHistoryPeriod) + 2);
      slots_.push_back(std::move(s));
    }
    q_.resize(7);
    v_.resize(6);
  }

  void afterStep(Run& run) override {
    for (Slot& s : slots_) {
      gather(run, s);
      observe(run, s);
    }
  }

  void end(Run& run, RunSummary& summary) override {
    for (Slot& s : slots_) {
      s.summary.final = s.estimator->belief();
      summary.estimates[run.world().entity(s.estimator->object()).name()] = s.summary;
    }
  }

 private:
  void observe(Run& run, Slot& s) {
    const World& w = run.world();
    const int object = s.estimator->object(), robot = run.robot();
    const int simObject = run.simIndex(object);
    ObjectObservation o;
    o.time = run.endTime();
    run.sim().state(simObject, q_, v_);
    o.pose =
        SE3(Eigen::Quaterniond(q_.segment<4>(3)).normalized().toRotationMatrix(), q_.head<3>());
    o.twist = v_.head<6>();
    for (const Contact& k : w.contacts())
      o.held = o.held || (k.entityA == robot && k.entityB == object);
    o.plannedSupported = w.restsOnEnvironment(object);
    o.sensedSupported = s.supported;
    o.forces = s.forces;
    const double before = s.estimator->belief().inertia.mass();
    if (s.estimator->observe(o)) publish(run, s, before);
    if (o.held && o.time >= s.nextSample &&
        s.summary.history.size() < s.summary.history.capacity()) {
      const InertiaEstimate& b = s.estimator->belief();
      const Eigen::Vector3d& c = w.entity(object).model().body(1).inertia.com();
      s.summary.history.push_back(
          {o.time, w.entity(object).mass(), b.massStd, c.x(), c.y(), c.z()});
      s.nextSample = o.time + kHistoryPeriod;
    }
  }

  // The forces of the robot's links on the object over the tick, each report's already
  // divided by the tick's physics steps (Run::tickContacts): their sum is the tick's mean
  // wrench, which is what the tick's change of velocity answers.
  void gather(Run& run, Slot& s) {
    const int simObject = run.simIndex(s.estimator->object()), simRobot = run.simIndex(run.robot());
    s.forces.clear();
    s.supported = false;
    for (const ContactReport& r : run.tickContacts()) {
      if (r.entityA != simObject && r.entityB != simObject) continue;
      const bool objectIsA = r.entityA == simObject;
      if ((objectIsA ? r.entityB : r.entityA) != simRobot) {
        s.supported = true;
        continue;
      }
      if (s.forces.size() < s.forces.capacity())
        s.forces.push_back({objectIsA ? r.force : Eigen::Vector3d(-r.force), r.point});
    }
  }

  // The entity takes the estimate through the model it does not hold now.
  // The run's events say when the QP first takes an estimate and when the mass it plans
  // with jumps (a probe raises it by probe_share x probe_gain, 1.35x by default).
  void publish(Run& run, Slot& s, double before) {
    Entity& e = run.world().entity(s.estimator->object());
    const int next = s.current == 0 ? 1 : 0;
    std::shared_ptr<Model>& m = s.models[next];
    if (m.use_count() > 1) m = std::make_shared<Model>(e.model());  // someone kept it
    m->setBodyInertia(1, s.estimator->belief().inertia);
    e.setModel(m);
    s.current = next;
    const double after = s.estimator->belief().inertia.mass();
    if (s.summary.published++ == 0 || std::abs(after - before) > 0.25 * before)
      run.summary().events.push_back(
          fmt::format("t = {:.3f} s: {}: the QP now believes {} (was {:.3f} kg)", run.endTime(),
                      e.name(), s.estimator->describe(), before));
  }

  std::vector<Slot> slots_;
  Eigen::VectorXd q_, v_;
};

}  // namespace

std::unique_ptr<RunObserver> makeEstimators() {
  return std::make_unique<Estimators>();
}

}  // namespace mrqp::observers
