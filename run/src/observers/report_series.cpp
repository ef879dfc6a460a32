// Report series: the signals report.html draws, sampled every `report.period` of simulated
// time into RunSummary::series — each joint's applied torque as a fraction of its limit, each
// robot contact's planned and simulated normal force, the CoM's support margin, every task's
// error, and each simulated object against the controller's plan of it (a door's hinge angle,
// a box's height).

#include <cmath>

#include "mrqp/control/support_polygon.hpp"
#include "mrqp/run/state_source.hpp"
#include "observers.hpp"

namespace mrqp::observers {
namespace {

class ReportSeries final : public RunObserver {
 public:
  void begin(Run& run) override {
    RunSeries& s = run.summary().series;
    s.period = run.scenario().report().period;
    const double samples = run.scenario().duration() / std::max(s.period, run.dt()) + 2;
    s.time.reserve(static_cast<std::size_t>(std::min(samples, 1e6)));
    const World& w = run.world();
    for (int e = 0; e < w.numEntities(); ++e)
      if (e != run.robot() && w.entity(e).nv() > 0 && run.simIndex(e) >= 0) objects_.push_back(e);
  }

  void afterStep(Run& run) override {
    if (run.endTime() + 1e-9 < next_) return;
    RunSeries& s = run.summary().series;
    next_ = run.endTime() + s.period;
    s.sample(run.endTime());
    torques(run, s);
    contacts(run, s);
    if (!run.supportHull().empty())
      s.set("support_margin", "m", polygonMargin(run.supportHull(), run.simCom().head<2>()));
    for (const auto& task : run.qp().tasks())
      set(s, "task_error/", task->name(), "m", taskError(*task));
    for (int e : objects_) object(run, e, s);
  }

  void end(Run& run, RunSummary& summary) override {
    (void)run;
    summary.series.finish();
  }

 private:
  // Signal `prefix` + `name`, the key built in a buffer kept between samples: the run's
  // loop builds no string per signal and sample once the buffer has grown.
  void set(RunSeries& s, std::string_view prefix, std::string_view name, std::string_view unit,
           double value) {
    key_.assign(prefix);
    key_ += name;
    s.set(key_, unit, value);
  }

  void torques(Run& run, RunSeries& s) {
    const Model& m = run.robotModel();
    const Eigen::VectorXd tau = run.sim().appliedTorques(run.simIndex(run.robot()));
    const int first = m.firstActuatedDof();
    for (Eigen::Index j = 0; j < tau.size() && first + j < m.nv(); ++j) {
      const int dof = first + static_cast<int>(j);
      const double limit = m.effortLimit()[dof];
      if (limit > 0) set(s, "torque/", m.dofName(dof), "of limit", std::abs(tau[j]) / limit);
    }
  }

  void contacts(Run& run, RunSeries& s) {
    const World& w = run.world();
    for (int ci = 0; ci < static_cast<int>(w.contacts().size()); ++ci) {
      const Contact& c = w.contact(ci);
      if (c.entityA != run.robot()) continue;
      set(s, "force_planned/", c.name, "N", plannedNormalForce(run, ci));
      set(s, "force_sensed/", c.name, "N", sensedNormalForce(run, ci, run.tickContacts()));
    }
  }

  // The simulated object, and the controller's (integrated to the tick's end) while the QP
  // plans it: a box the single-robot baseline leaves out is still seen falling.
  void object(Run& run, int entity, RunSeries& s) {
    const Entity& e = run.world().entity(entity);
    if (!run.simState().read(entity, q_, v_)) return;
    const Model& m = e.model();
    const auto both = [&](std::string_view coordinate, const char* unit, int index) {
      for (const bool sensed : {true, false}) {
        if (!sensed && !e.inQp()) continue;
        key_.assign(sensed ? "object_sensed/" : "object_planned/");
        key_ += e.name();
        key_ += '/';
        key_ += coordinate;
        s.set(key_, unit, sensed ? q_[index] : e.q()[index]);
      }
    };
    if (m.hasFloatingBase()) both("height", "m", 2);
    for (const Body& body : m.bodies())
      if (body.nq == 1) both(body.jointName, isRevolute(body.jointType) ? "rad" : "m", body.idxQ);
  }

  std::string key_;
  double next_ = 0;
  std::vector<int> objects_;
  Eigen::VectorXd q_, v_;
};

}  // namespace

std::unique_ptr<RunObserver> makeReportSeries() {
  return std::make_unique<ReportSeries>();
}

}  // namespace mrqp::observers
