// Object tracking: how far the controller's plan of each object is from the sensed one. The
// plan is taken once the QP's accelerations are integrated (where the controller expects the
// object at the end of the tick) and compared with the simulator's state once the physics
// stepped. In closed loop (controller.object_state: sensed) this is one tick's prediction
// error; in open loop (planned) it is the drift the plan accumulates.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>

#include "mrqp/run/state_source.hpp"
#include "observers.hpp"

namespace mrqp::observers {
namespace {

class ObjectTracking final : public RunObserver {
 public:
  void begin(Run& run) override {
    const World& w = run.world();
    for (int e = 0; e < w.numEntities(); ++e)
      if (e != run.robot() && w.entity(e).nv() > 0 && run.simIndex(e) >= 0)
        objects_.push_back({e, w.entity(e).q(), {}});
  }

  void beforePhysicsStep(Run& run) override {
    if (run.tick() == capturedTick_) return;
    capturedTick_ = run.tick();
    for (Tracked& t : objects_) {
      const Entity& e = run.world().entity(t.entity);
      t.planned = e.q();
      t.planning = e.inQp();
    }
  }

  void afterStep(Run& run) override {
    for (Tracked& t : objects_) {
      if (!t.planning || !run.simState().read(t.entity, q_, v_)) continue;
      const Entity& e = run.world().entity(t.entity);
      RunSummary::ObjectTracking& s = t.stats;
      s.seconds += run.dt();
      int first = 0;
      if (e.model().hasFloatingBase()) {
        const double dp = (q_.head<3>() - t.planned.head<3>()).norm();
        const Eigen::Quaterniond a(t.planned[6], t.planned[3], t.planned[4], t.planned[5]);
        const Eigen::Quaterniond b(q_[6], q_[3], q_[4], q_[5]);
        s.maxPositionError = std::max(s.maxPositionError, dp);
        s.maxAngleError = std::max(s.maxAngleError, a.angularDistance(b));
        first = 7;
      }
      for (int i = first; i < e.nq(); ++i) {
        const double d = std::abs(q_[i] - t.planned[i]);
        if (d > s.maxJointError) {
          s.maxJointError = d;
          s.maxJointErrorTime = run.endTime();
        }
      }
    }
  }

  void end(Run& run, RunSummary& summary) override {
    for (const Tracked& t : objects_)
      if (t.stats.seconds > 0)
        summary.objectTracking[run.world().entity(t.entity).name()] = t.stats;
  }

 private:
  struct Tracked {
    int entity;
    Eigen::VectorXd planned;
    RunSummary::ObjectTracking stats;
    bool planning = false;
  };

  std::vector<Tracked> objects_;
  int capturedTick_ = -1;
  Eigen::VectorXd q_, v_;
};

}  // namespace

std::unique_ptr<RunObserver> makeObjectTracking() {
  return std::make_unique<ObjectTracking>();
}

}  // namespace mrqp::observers
