// Goals (YAML `goals:`), judged at the end on the simulated state: a frame reached, an
// object not dropped, an object on a surface or lifted above one (and held there), an
// articulated object opened (the largest angle it reached: a door on a spring closes again
// once let go).

#include <algorithm>
#include <cmath>
#include <limits>

#include "mrqp/model/algorithms.hpp"
#include "mrqp/sim/simulator.hpp"
#include "observers.hpp"

namespace mrqp::observers {
namespace {

class Goals final : public RunObserver {
 public:
  void begin(Run& run) override {
    const std::vector<Goal>& goals = run.scenario().goals();
    openedJoint_.assign(goals.size(), -1);
    openedMax_.assign(goals.size(), -std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < goals.size(); ++i)
      if (goals[i].kind == Goal::Kind::Opened) {
        const Model& om = run.world().entity(run.world().entityId(goals[i].entity)).model();
        openedJoint_[i] = om.body(*om.findJoint(goals[i].joint)).idxQ;
      }
  }

  void afterStep(Run& run) override {
    for (std::size_t i = 0; i < openedJoint_.size(); ++i) {
      if (openedJoint_[i] < 0) continue;
      run.sim().state(run.simIndex(run.world().entityId(run.scenario().goals()[i].entity)), q_, v_);
      openedMax_[i] = std::max(openedMax_[i], q_[openedJoint_[i]]);
    }
  }

  void end(Run& run, RunSummary& summary) override {
    const std::vector<Goal>& goals = run.scenario().goals();
    for (std::size_t i = 0; i < goals.size(); ++i) summary.goals.push_back(judge(run, goals[i], i));
  }

 private:
  RunSummary::GoalResult judge(Run& run, const Goal& g, std::size_t i) {
    RunSummary::GoalResult gr{g.text, false, 0};
    World& w = run.world();
    const int e = w.entityId(g.entity);
    Eigen::VectorXd qe, ve;
    run.sim().state(run.simIndex(e), qe, ve);
    switch (g.kind) {
      case Goal::Kind::Reach: {
        const Model& m = w.entity(e).model();
        Data d(m);
        forwardKinematics(m, d, qe);
        gr.value = (updateFramePlacement(m, d, m.frameId(g.frame)).translation() - g.target).norm();
        gr.met = gr.value <= g.tolerance;
        break;
      }
      case Goal::Kind::Holding:
        gr.value = distanceToRobot(run.robotModel(), run.simData(), run.simQ(), qe.head<3>());
        gr.met = (!run.stopped() || run.summary().reason.find("dropped") == std::string::npos) &&
                 gr.value <= g.tolerance;
        break;
      case Goal::Kind::Opened:
        gr.value = std::isfinite(openedMax_[i]) ? openedMax_[i] : qe[openedJoint_[i]];
        gr.met = gr.value >= g.angle;
        break;
      case Goal::Kind::ObjectOn:
      case Goal::Kind::Lifted:
        onSurface(run, g, qe, ve, gr);
        break;
    }
    return gr;
  }

  // Where the object's Bottom ends in the frame of the goal's surface, in the simulator.
  void onSurface(Run& run, const Goal& g, const Eigen::VectorXd& qe, const Eigen::VectorXd& ve,
                 RunSummary::GoalResult& gr) {
    World& w = run.world();
    const int se = w.entityId(g.surfaceEntity);
    const Model& sm = w.entity(se).model();
    Eigen::VectorXd qsurf, vsurf;
    if (run.simIndex(se) >= 0)
      run.sim().state(run.simIndex(se), qsurf, vsurf);
    else
      qsurf = w.entity(se).q();
    Data d(sm);
    forwardKinematics(sm, d, qsurf);
    const Surface& ts = sm.surface(sm.surfaceId(g.surface));
    const SE3 top = updateFramePlacement(sm, d, ts.frame);
    const Model& om = w.entity(w.entityId(g.entity)).model();
    Data od(om);
    forwardKinematics(om, od, qe);
    gr.position = top.actInvPoint(updateFramePlacement(om, od, om.frameId("Bottom")).translation());
    if (g.kind == Goal::Kind::ObjectOn) {
      gr.value = std::abs(gr.position.z());
      gr.met = gr.value <= g.tolerance && std::abs(gr.position.x()) <= ts.size.x() / 2 &&
               std::abs(gr.position.y()) <= ts.size.y() / 2 && ve.head<3>().norm() < 0.1;
      return;
    }
    // Lifted: height above the surface's plane (anywhere over it or not: a bag brought back
    // over the table's edge is still lifted off it), and held in the gripper when one is named.
    gr.value = gr.position.z();
    gr.met = gr.value >= g.height;
    if (g.gripper.empty()) return;
    const Model& rm = run.robotModel();
    forwardKinematics(rm, run.simData(), run.simQ());
    const double gap =
        (updateFramePlacement(om, od, om.surface(om.surfaceId(g.grip)).frame).translation() -
         updateFramePlacement(rm, run.simData(), rm.surface(rm.surfaceId(g.gripper)).frame)
             .translation())
            .norm();
    gr.met = gr.met && gap <= g.tolerance;
  }

  std::vector<int> openedJoint_;
  std::vector<double> openedMax_;
  Eigen::VectorXd q_, v_;
};

}  // namespace

std::unique_ptr<RunObserver> makeGoals() {
  return std::make_unique<Goals>();
}

}  // namespace mrqp::observers
