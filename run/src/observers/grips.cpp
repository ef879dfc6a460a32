// Closed grippers in the simulator (sim.grip): each grasp contact of the robot on a simulated
// object couples the gripper's body and the object's body with a spring-damper at the grip
// point, latched when the contact appears and let go when it is removed. Applied before every
// physics step, since the hand it pulls on is light. An opt-in weld for users who want one.

#include <map>

#include "mrqp/model/algorithms.hpp"
#include "mrqp/sim/simulator.hpp"
#include "observers.hpp"

namespace mrqp::observers {
namespace {

class Grips final : public RunObserver {
 public:
  void beforePhysicsStep(Run& run) override {
    const GripSettings& set = run.scenario().sim().grip;
    if (set.stiffness <= 0 && set.angularStiffness <= 0) return;
    release(run);
    robotKnown_ = false;
    const World& w = run.world();
    for (const Contact& c : w.contacts()) {
      if (c.entityA != run.robot() || c.kind != ContactKind::Grasp ||
          w.entity(c.entityB).kind() == EntityKind::Environment)
        continue;
      if (run.simIndex(c.entityB) >= 0) hold(run, c);
    }
  }

 private:
  struct Grip {
    int bodyA = 0, bodyB = 0, simB = -1;
    Eigen::Vector3d pointA, pointB;  // the grip point in each body's frame
    Eigen::Matrix3d rotationAB;      // B's body in A's
  };

  // Grips whose contact is gone let go.
  void release(Run& run) {
    const int simRobot = run.simIndex(run.robot());
    for (auto it = grips_.begin(); it != grips_.end();) {
      if (run.world().findContact(it->first)) {
        ++it;
        continue;
      }
      run.sim().setExternalWrench(it->second.simB, it->second.bodyB, Vector6d::Zero());
      run.sim().setExternalWrench(simRobot, it->second.bodyA, Vector6d::Zero());
      it = grips_.erase(it);
    }
  }

  void hold(Run& run, const Contact& c) {
    const GripSettings& set = run.scenario().sim().grip;
    Simulator& sim = run.sim();
    const int simRobot = run.simIndex(run.robot()), simB = run.simIndex(c.entityB);
    const Model& rm = run.robotModel();
    if (!robotKnown_) {
      sim.state(simRobot, qa_, va_);
      if (!da_) da_ = std::make_unique<Data>(rm);
      forwardKinematics(rm, *da_, qa_, va_);
      robotKnown_ = true;
    }
    const Model& bm = run.world().entity(c.entityB).model();
    sim.state(simB, qb_, vb_);
    Data db(bm);
    forwardKinematics(bm, db, qb_, vb_);
    const int frame = rm.surface(c.surfaceA).frame;
    const int bodyA = rm.frame(frame).body;
    const SE3& oA = da_->bodyPlacement(bodyA);
    const SE3& oB = db.bodyPlacement(c.bodyB);
    auto [it, fresh] = grips_.try_emplace(c.name);
    Grip& g = it->second;
    if (fresh) {
      const Eigen::Vector3d p = (oA * rm.frame(frame).placement).translation();
      g = {bodyA,
           c.bodyB,
           simB,
           oA.actInvPoint(p),
           oB.actInvPoint(p),
           oA.rotation().transpose() * oB.rotation()};
    }
    const Eigen::Vector3d pa = oA.actPoint(g.pointA), pb = oB.actPoint(g.pointB);
    const Vector6d va = pointVelocity(rm, *da_, bodyA, pa);
    const Vector6d vb = pointVelocity(bm, db, c.bodyB, pb);
    // On B: back to where A holds it; A gets the opposite.
    const Eigen::Vector3d f =
        -set.stiffness * (pb - pa) - set.damping * (vb.head<3>() - va.head<3>());
    const Eigen::Vector3d m =
        -set.angularStiffness * log3(oB.rotation() * (oA.rotation() * g.rotationAB).transpose()) -
        set.angularDamping * (vb.tail<3>() - va.tail<3>());
    Vector6d wb, wa;
    wb << f, m + (pb - oB.translation()).cross(f);
    wa << -f, -m - (pa - oA.translation()).cross(f);
    sim.setExternalWrench(simB, c.bodyB, wb);
    sim.setExternalWrench(simRobot, bodyA, wa);
  }

  std::map<std::string, Grip> grips_;
  std::unique_ptr<Data> da_;
  bool robotKnown_ = false;
  Eigen::VectorXd qa_, va_, qb_, vb_;
};

}  // namespace

std::unique_ptr<RunObserver> makeGrips() {
  return std::make_unique<Grips>();
}

}  // namespace mrqp::observers
