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
      s.set("task_error/" + task->name(), "m", taskError(*task));
    for (int e : objects_) object(run, e, s);
  }

  void end(Run& run, RunSummary& summary) override {
    (void)run;
    summary.series.finish();
  }

 private:
  static void torques(Run& run, RunSeries& s) {
    const Model& m = run.robotModel();
    const Eigen::VectorXd tau = run.sim().appliedTorques(run.simIndex(run.robot()));
    const int first = m.firstActuatedDof();
    for (Eigen::Index j = 0; j < tau.size() && first + j < m.nv(); ++j) {
      const int dof = first + static_cast<int>(j);
      const double limit = m.effortLimit()[dof];
      if (limit > 0) s.set("torque/" + m.dofName(dof), "of limit", std::abs(tau[j]) / limit);
    }
  }

  static void contacts(Run& run, RunSeries& s) {
    const World& w = run.world();
    const std::vector<ContactReport> reports = run.sim().contacts();
    for (int ci = 0; ci < static_cast<int>(w.contacts().size()); ++ci) {
      const Contact& c = w.contact(ci);
      if (c.entityA != run.robot()) continue;
      s.set("force_planned/" + c.name, "N", plannedNormalForce(run, ci));
      s.set("force_sensed/" + c.name, "N", sensedNormalForce(run, ci, reports));
    }
  }

  // The simulated object, and the controller's (integrated to the tick's end) while the QP
  // plans it: a box the single-robot baseline leaves out is still seen falling.
  void object(Run& run, int entity, RunSeries& s) {
    const Entity& e = run.world().entity(entity);
    if (!run.simState().read(entity, q_, v_)) return;
    const Model& m = e.model();
    const std::string prefix = "/" + e.name() + "/";
    const auto set = [&](const std::string& name, const char* unit, int index) {
      s.set("object_sensed" + prefix + name, unit, q_[index]);
      if (e.inQp()) s.set("object_planned" + prefix + name, unit, e.q()[index]);
    };
    if (m.hasFloatingBase()) set("height", "m", 2);
    for (const Body& body : m.bodies())
      if (body.nq == 1) set(body.jointName, isRevolute(body.jointType) ? "rad" : "m", body.idxQ);
  }

  double next_ = 0;
  std::vector<int> objects_;
  Eigen::VectorXd q_, v_;
};

}  // namespace

std::unique_ptr<RunObserver> makeReportSeries() {
  return std::make_unique<ReportSeries>();
}

}  // namespace mrqp::observers
