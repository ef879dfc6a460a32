// Grasps: a robot surface planned on an object the robot alone carries must hold in the
// simulator too. How far each grasp slipped on the object, from where it was when the
// object left the environment (largest translation, when, and rotation); a surface 0.1 m
// off the object is a drop and stops the run.

#include <fmt/format.h>

#include <map>

#include "mrqp/model/algorithms.hpp"
#include "mrqp/sim/simulator.hpp"
#include "observers.hpp"

namespace mrqp::observers {
namespace {

class Grasps final : public RunObserver {
 public:
  void begin(Run& run) override {
    objectData_.resize(static_cast<std::size_t>(run.world().numEntities()));
  }

  void afterStep(Run& run) override {
    const World& w = run.world();
    for (const Contact& c : w.contacts()) {
      if (run.stopped() || c.entityA != run.robot() ||
          w.entity(c.entityB).kind() != EntityKind::Object)
        continue;
      // Only objects the robot alone carries can be dropped (not one resting on a table).
      if (!w.restsOnEnvironment(c.entityB)) check(run, c);
    }
  }

 private:
  void check(Run& run, const Contact& c) {
    run.sim().state(run.simIndex(c.entityB), q_, v_);
    const Model& om = run.world().entity(c.entityB).model();
    const Model& rm = run.robotModel();
    auto& odp = objectData_[static_cast<std::size_t>(c.entityB)];
    if (!odp) odp = std::make_unique<Data>(om);  // once per object, not per tick
    forwardKinematics(om, *odp, q_);
    forwardKinematics(rm, run.simData(), run.simQ());
    const SE3 onObject = updateFramePlacement(om, *odp, om.surface(c.surfaceB).frame);
    const SE3 held = updateFramePlacement(rm, run.simData(), rm.surface(c.surfaceA).frame);
    const double gap = (onObject.translation() - held.translation()).norm();
    const SE3 rel = onObject.inverse() * held;
    const SE3& start = start_.try_emplace(c.name, rel).first->second;
    RunSummary::GraspSlip& slip = run.summary().graspSlip[c.name];
    const double moved = (rel.translation() - start.translation()).norm();
    if (moved > slip.translation) {
      slip.translation = moved;
      slip.time = run.endTime();
    }
    slip.rotation =
        std::max(slip.rotation, log3(rel.rotation() * start.rotation().transpose()).norm());
    if (gap > 0.1)
      run.stop(
          fmt::format("dropped {} at t = {:.2f} s: its surface {} is {:.2f} m from the "
                      "robot's {}",
                      run.world().entity(c.entityB).name(), run.endTime(),
                      om.surface(c.surfaceB).name, gap, rm.surface(c.surfaceA).name));
  }

  std::vector<std::unique_ptr<Data>> objectData_;
  std::map<std::string, SE3> start_;  // a grasp's surface on the object at lift-off
  Eigen::VectorXd q_, v_;
};

}  // namespace

std::unique_ptr<RunObserver> makeGrasps() {
  return std::make_unique<Grasps>();
}

}  // namespace mrqp::observers
