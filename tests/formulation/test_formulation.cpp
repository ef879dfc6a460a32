// The multi-robot QP in closed loop on its own integrated state (no simulator), at 5 ms and
// 1 ms: standing, reaching, holding boxes, pushing a door; limits hold, nothing is NaN.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>

#include "mrqp/config/config.hpp"
#include "mrqp/control/support_polygon.hpp"
#include "mrqp/model/algorithms.hpp"
#include "mrqp/model/objects.hpp"
#include "scenes.hpp"

#include <fmt/format.h>

namespace mrqp {
namespace {

using testing::Scene;

// Worst violations seen over a run, checked after every tick.
struct LimitMonitor {
  double friction = 0, torque = 0, joint = 0, lambda = 0;
  bool nan = false;
  int failures = 0;
  std::string firstFailure;

  void check(Scene& s) {
    const auto& rep = s.qp->lastReport();
    if (rep.status != QpStatus::Optimal) {
      if (failures++ == 0) firstFailure = rep.failure;
      return;
    }
    const World& w = s.world;
    const Eigen::VectorXd& x = s.qp->solution().x;
    nan = nan || !x.allFinite();
    for (const VariableBlock& b : s.qp->layout().blocks()) {
      if (b.kind != VariableBlock::Kind::ContactForce) continue;
      lambda = std::max(lambda, -x.segment(b.offset, b.size).minCoeff());
      const Contact& c = w.contact(b.owner);
      if (c.kind == ContactKind::Grasp) continue;  // a closed gripper has no friction cone
      const ContactKinematics& k = w.contactKinematics(b.owner);
      const Eigen::Vector3d n = -k.frameA.rotation().col(2);
      const Matrix3Xd& f = s.qp->contactPointForces(b.owner);
      for (int p = 0; p < f.cols(); ++p) {
        const double fn = f.col(p).dot(n);
        const double ft = (f.col(p) - fn * n).norm();
        friction = std::max(friction, ft - c.friction * fn);
      }
    }
    for (int i = 0; i < w.numEntities(); ++i) {
      const Entity& e = w.entity(i);
      const Model& m = e.model();
      nan = nan || !e.q().allFinite() || !e.v().allFinite() || !e.tau().allFinite();
      for (int k : e.actuatedDofs())
        torque = std::max(torque, std::abs(e.tau()[k]) - m.effortLimit()[k]);
      for (int k = m.firstActuatedDof(); k < e.nv(); ++k) {
        const int iq = m.body(m.dofBody(k)).idxQ;
        joint = std::max({joint, m.lowerPositionLimit()[iq] - e.q()[iq],
                          e.q()[iq] - m.upperPositionLimit()[iq]});
      }
    }
  }
  void expectClean() const {
    EXPECT_EQ(failures, 0) << firstFailure;
    EXPECT_FALSE(nan);
    EXPECT_LE(lambda, 1e-9);
    EXPECT_LE(friction, 1e-9);
    EXPECT_LE(torque, 1e-9);
    EXPECT_LE(joint, 1e-9);
  }
};

// Ticks the controller and integrates its own state for `seconds`.
template <class Fn>
void run(Scene& s, double seconds, LimitMonitor& mon, Fn&& each) {
  const double dt = s.qp->options().dt;
  const int steps = static_cast<int>(std::lround(seconds / dt));
  for (int i = 0; i < steps; ++i) {
    s.qp->tick();
    mon.check(s);
    if (s.qp->lastReport().status != QpStatus::Optimal) return;
    each();
    s.qp->integrate(dt);
  }
}

Eigen::Vector3d robotCom(Scene& s) {
  Entity& r = s.world.entity(s.robot);
  return centerOfMass(r.model(), r.data(), r.q());
}

double supportMargin(Scene& s, const Eigen::Vector3d& com) {
  std::vector<Eigen::Vector2d> pts, hull;
  s.world.updateDynamics();
  supportPolygon(s.world, s.robot, pts, hull);
  return polygonMargin(hull, com.head<2>());
}

class Formulation : public ::testing::TestWithParam<double> {};

TEST_P(Formulation, DoubleSupportHoldsPostureForTenSeconds) {
  auto s = testing::standingScene(GetParam());
  const Eigen::Vector3d c0 = robotCom(*s);
  LimitMonitor mon;
  double drift = 0;
  run(*s, 10.0, mon, [&] { drift = std::max(drift, (robotCom(*s) - c0).norm()); });
  mon.expectClean();
  EXPECT_LT(drift, 1e-3);
  EXPECT_GT(supportMargin(*s, robotCom(*s)), 0.02);
}

TEST_P(Formulation, HandReachesTargetThirtyCentimetresAwayWithFeetFixed) {
  auto s = testing::standingScene(GetParam());
  Entity& r = s->world.entity(s->robot);
  const Model& m = r.model();
  forwardKinematics(m, r.data(), r.q());
  updateFramePlacements(m, r.data());
  const Eigen::Vector3d start = r.data().framePlacement(m.frameId("RightHand")).translation();
  const Eigen::Vector3d target = start + Eigen::Vector3d(0.22, 0.07, 0.20);
  ASSERT_NEAR((target - start).norm(), 0.30, 0.01);
  const SE3 lf0 = r.data().framePlacement(m.frameId("LeftFoot")),
            rf0 = r.data().framePlacement(m.frameId("RightFoot"));
  s->addTask(fmt::format(
      "type: transform\nname: reach\nentity: robot\nframe: RightHand\ncomponents: position\n"
      "weight: 100\nstiffness: 30\ntarget: {{xyz: [{}, {}, {}]}}\n",
      target.x(), target.y(), target.z()));
  LimitMonitor mon;
  double worstMargin = 1, footDrift = 0;
  run(*s, 3.0, mon, [&] {
    worstMargin = std::min(worstMargin, supportMargin(*s, robotCom(*s)));
    const Data& d = r.data();
    footDrift = std::max(
        {footDrift,
         (d.framePlacement(m.frameId("LeftFoot")).translation() - lf0.translation()).norm(),
         (d.framePlacement(m.frameId("RightFoot")).translation() - rf0.translation()).norm()});
  });
  mon.expectClean();
  s->world.updateDynamics();
  const Eigen::Vector3d reached = r.data().framePlacement(m.frameId("RightHand")).translation();
  EXPECT_LT((reached - target).norm(), 5e-3);
  EXPECT_GT(worstMargin, 0.0);
  EXPECT_LT(footDrift, 1e-4);
}

// A box resting on a table in front of the robot; the hands approach its sides with
// surface_transform tasks, grasp (two contacts), and the table contact is removed.
struct BoxHold {
  int box = -1, table = -1;
  double approachError = 0;
};

BoxHold graspBox(Scene& s, double mass, LimitMonitor& mon) {
  BoxHold h;
  BoxParams bp;
  bp.size = Eigen::Vector3d(0.22, 0.30, 0.22);
  bp.mass = mass;
  const Eigen::Vector3d centre(0.28, 0.0, 0.84);
  TableParams tp;
  tp.height = centre.z() - bp.size.z() / 2;
  tp.topSize = Eigen::Vector2d(0.3, 0.4);
  h.table = s.world.addEntity(
      Entity("table",
             std::make_shared<const Model>(
                 makeTable("table", tp)
                     .placedAt(SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.36, 0, 0)))),
             EntityKind::Environment));
  Entity box("box", std::make_shared<const Model>(makeBox("box", bp)), EntityKind::Object);
  Eigen::VectorXd qb = box.model().neutralConfiguration();
  qb.head<3>() = centre;
  box.setState(qb, Eigen::VectorXd::Zero(6));
  h.box = s.world.addEntity(std::move(box));
  s.world.addContact({"box", "Bottom", "table", "Top", 0.8, 0.0, ""});
  s.qp->setMode(s.qp->options().mode);  // the new object joins the QP per the mode
  for (const char* side : {"Left", "Right"})
    s.addTask(
        fmt::format("type: surface_transform\nname: approach_{0}\nentity: robot\nsurface: {0}Hand\n"
                    "target_entity: box\ntarget_surface: {0}\nweight: 3000\nstiffness: 25\n"
                    "dimensions: [1, 1, 1, 1, 1, 0.2]\n",
                    side));
  run(s, 3.0, mon, [] {});
  if (std::getenv("MRQP_DEBUG_APPROACH")) {
    for (const char* side : {"Left", "Right"})
      std::cerr << side << " error "
                << s.qp->findTask(fmt::format("approach_{}", side))->error().transpose() << "\n";
    const Entity& r = s.world.entity(s.robot);
    for (int k = 6; k < r.nv(); ++k) {
      const int iq = r.model().body(r.model().dofBody(k)).idxQ;
      std::cerr << r.model().dofName(k) << " " << r.q()[iq] << " ["
                << r.model().lowerPositionLimit()[iq] << ", " << r.model().upperPositionLimit()[iq]
                << "]\n";
    }
  }
  for (const char* side : {"Left", "Right"})
    h.approachError =
        std::max(h.approachError,
                 s.qp->findTask(fmt::format("approach_{}", side))->error().head<3>().norm());
  for (const char* side : {"Left", "Right"}) {
    s.world.addContact({"robot", fmt::format("{}Hand", side), "box", side, 0.8, 0.0, ""});
    s.qp->removeTask(fmt::format("approach_{}", side));
  }
  s.world.removeContact("Bottom/table");
  // Balance the robot with the box: the multi-robot CoM.
  s.qp->removeTask("com");
  s.addTask(
      "type: com\nentities: [robot, box]\nreference: support_polygon\nweight: 1000\nstiffness: "
      "20\n");
  return h;
}

double verticalGroundForce(Scene& s) {
  double fz = 0;
  for (int c = 0; c < static_cast<int>(s.world.contacts().size()); ++c)
    if (s.world.contact(c).entityB == s.ground) fz += s.qp->contactWrench(c).z();
  return fz;
}

TEST_P(Formulation, HoldingAThreeKilogramBoxBalancesForces) {
  auto s = testing::standingScene(GetParam());
  LimitMonitor mon;
  const BoxHold h = graspBox(*s, 3.0, mon);
  EXPECT_LT(h.approachError, 2e-3);
  run(*s, 2.0, mon, [] {});
  mon.expectClean();
  // Quasi-static: the ground carries robot and box.
  const double g = 9.81, total = (s->world.entity(s->robot).mass() + 3.0) * g;
  EXPECT_NEAR(verticalGroundForce(*s), total, 1e-3 * total);
  // Hands and box exchange equal and opposite forces: the box's own equation of motion
  // holds with exactly the negated hand forces, and the robot's with the positive ones.
  const Entity& box = s->world.entity(h.box);
  Eigen::VectorXd residual = box.data().massMatrix() * box.qdd() + box.data().nonLinearEffects();
  for (int c = 0; c < static_cast<int>(s->world.contacts().size()); ++c) {
    const Contact& ct = s->world.contact(c);
    if (ct.entityB != h.box) continue;
    const ContactKinematics& k = s->world.contactKinematics(c);
    residual += k.JB.transpose() * s->qp->contactWrench(c);
  }
  EXPECT_LE(residual.norm(), 1e-9 * (1 + box.data().nonLinearEffects().norm()));
  EXPECT_LE(box.tau().norm(), 1e-9 * (1 + box.data().nonLinearEffects().norm()));
}

// Holds an 8 kg box for 2 s; returns the distance of the robot+box CoM from the centre of
// the support polygon (the multi-robot CoM task's reference) and its margin.
struct HeavyHold {
  double comError = 0, margin = 0;
};
HeavyHold holdHeavyBox(double dt, ControllerMode mode) {
  auto s = testing::standingScene(dt);
  LimitMonitor mon;
  const BoxHold h = graspBox(*s, 8.0, mon);
  Entity& box = s->world.entity(h.box);
  Entity& robot = s->world.entity(s->robot);
  const int palm = robot.model().frameId("LeftHand");
  s->world.updateDynamics();
  auto boxPose = [&] {
    return SE3(
        Eigen::Quaterniond(box.q()[6], box.q()[3], box.q()[4], box.q()[5]).toRotationMatrix(),
        box.q().head<3>());
  };
  const SE3 palmToBox = robot.data().framePlacement(palm).inverse() * boxPose();
  s->qp->setMode(mode);
  run(*s, 2.0, mon, [] {});
  mon.expectClean();
  s->world.updateDynamics();
  // Out of the QP, the box is carried by the palm holding it: it keeps its grasp pose.
  const SE3 rel = robot.data().framePlacement(palm).inverse() * boxPose();
  EXPECT_LT((rel.translation() - palmToBox.translation()).norm(), 1e-3);
  EXPECT_LT(log3(rel.rotation() * palmToBox.rotation().transpose()).norm(), 1e-3);
  Eigen::Vector3d com;
  s->world.combinedCom({s->robot, h.box}, com);
  std::vector<Eigen::Vector2d> pts, hull;
  supportPolygon(s->world, s->robot, pts, hull);
  HeavyHold out;
  const Eigen::Vector2d centre = polygonCentroid(hull);
  // The CoM task latched the robot+box CoM at the grasp; compare with the support centre,
  // which is where both started (the robot stood centred).
  out.comError = (com.head<2>() - centre).norm();
  out.margin = polygonMargin(hull, com.head<2>());
  return out;
}

TEST_P(Formulation, EightKilogramBoxNeedsTheMultiRobotCom) {
  const HeavyHold multi = holdHeavyBox(GetParam(), ControllerMode::MultiRobot);
  const HeavyHold single = holdHeavyBox(GetParam(), ControllerMode::SingleRobot);
  RecordProperty("multi_robot_com_error_m", std::to_string(multi.comError));
  RecordProperty("single_robot_com_error_m", std::to_string(single.comError));
  std::cout << "robot+box CoM from the support centre: multi-robot " << multi.comError * 1000
            << " mm (margin " << multi.margin * 1000 << " mm), single-robot "
            << single.comError * 1000 << " mm (margin " << single.margin * 1000 << " mm)\n";
  EXPECT_GT(multi.margin, 0.05);
  EXPECT_LT(multi.comError, 0.01);
  // Single-robot mode balances the robot alone: the box's 8 kg pull the true CoM forward.
  EXPECT_GT(single.comError, 0.03);
  EXPECT_LT(single.margin, multi.margin - 0.02);
}

// Opens a door whose hinge has stiffness k: the gripper approaches the handle, grasps it,
// and a posture task on the door's hinge asks for 0.25 rad. Returns the robot's summed ankle
// pitch torque magnitude at the end, and the door angle.
std::pair<double, double> openDoor(double dt, double k) {
  auto s = testing::standingScene(dt);
  LimitMonitor mon;
  DoorParams dp;
  dp.handleHeight = 0.85;
  Model door = makeDoor("door", dp)
                   .placedAt(SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.45, -0.94, 0)));
  Entity d("door", std::make_shared<const Model>(std::move(door)), EntityKind::Articulated);
  d.setSprings({{0, k, 1.0, 0.0}});
  const int di = s->world.addEntity(std::move(d));
  s->qp->setMode(ControllerMode::MultiRobot);
  s->addTask(
      "type: surface_transform\nname: approach\nentity: robot\nsurface: RightGripper\n"
      "target_entity: door\ntarget_surface: Handle\nweight: 3000\nstiffness: 25\n"
      "dimensions: [1, 1, 1, 1, 1, 0.1]\n");
  run(*s, 3.0, mon, [] {});
  EXPECT_LT(s->qp->findTask("approach")->error().head<3>().norm(), 3e-3) << "k = " << k;
  s->world.addContact({"robot", "RightGripper", "door", "Handle", 1.0, 0.0, ""});
  s->qp->removeTask("approach");
  s->addTask(
      "type: posture\nname: open\nentity: door\njoints: {door_hinge: 0.25}\nweight: "
      "300\nstiffness: 9\n");
  int tick = 0;
  run(*s, 4.0, mon, [&] {
    if (std::getenv("MRQP_DEBUG_DOOR") && tick++ % 100 == 0)
      std::cerr << "t " << s->world.time() << " door q " << s->world.entity(di).q()[0] << " qdd "
                << s->world.entity(di).qdd()[0] << " task err "
                << s->qp->findTask("open")->error().transpose() << " desired "
                << s->qp->findTask("open")->rows().desired().transpose() << " layout "
                << s->qp->layout().size() << "\n";
  });
  mon.expectClean();
  const Entity& r = s->world.entity(s->robot);
  if (std::getenv("MRQP_DEBUG_DOOR"))
    for (int k = 6; k < r.nv(); ++k) {
      const int iq = r.model().body(r.model().dofBody(k)).idxQ;
      std::cerr << r.model().dofName(k) << " " << r.q()[iq] << " ["
                << r.model().lowerPositionLimit()[iq] << ", " << r.model().upperPositionLimit()[iq]
                << "] tau " << r.tau()[k] << "\n";
    }
  const double ankle = std::abs(r.tau()[r.model().body(r.model().jointId("R_ANKLE_P")).idxV]) +
                       std::abs(r.tau()[r.model().body(r.model().jointId("L_ANKLE_P")).idxV]);
  return {ankle, s->world.entity(di).q()[0]};
}

TEST_P(Formulation, PushingAStifferDoorTakesMoreAnkleTorque) {
  std::vector<double> torques;
  for (double k : {0.0, 10.0, 100.0}) {
    const auto [ankle, angle] = openDoor(GetParam(), k);
    std::cout << "door k = " << k << ": angle " << angle << " rad, ankle pitch torque " << ankle
              << " N m\n";
    EXPECT_NEAR(angle, 0.25, 0.02) << "k = " << k;
    torques.push_back(ankle);
  }
  EXPECT_LT(torques[0], torques[1]);
  EXPECT_LT(torques[1], torques[2]);
}

INSTANTIATE_TEST_SUITE_P(Periods, Formulation, ::testing::Values(0.005, 0.001),
                         [](const auto& info) {
                           return info.param == 0.005 ? std::string("5ms") : std::string("1ms");
                         });

// The controller's multi-entity QPs (two humanoids, one holding a box, the other leaning its
// hands on a table: the shapes bench_tick's BM_MultiRobotSolve times): the dense and the
// sparse solver both meet the KKT conditions on every tick's QP, and agree on the solution.
TEST(MultiRobotQp, DenseAndSparseSolversAgreeOnTheControllersOwnQps) {
  auto s = testing::multiRobotScene(2, 1, true);
  EXPECT_EQ(s->qp->layout().size(), 0);  // built at the first tick
  auto sparse = s->registry.createSolver(ConfigNode::loadString("type: sparse\n", "<test>"));
  QpSolution other;
  double worstDense = 0, worstSparse = 0, worstGap = 0;
  for (int k = 0; k < 40; ++k) {
    const TickReport& r = s->qp->tick();
    ASSERT_EQ(r.status, QpStatus::Optimal) << r.failure;
    const QpProblem& qp = s->qp->assembler().problem();
    worstDense = std::max(worstDense, kktResiduals(qp, s->qp->solution()).max());
    sparse->solve(qp, other);
    ASSERT_EQ(other.status, QpStatus::Optimal) << "tick " << k;
    worstSparse = std::max(worstSparse, kktResiduals(qp, other).max());
    worstGap = std::max(worstGap, (other.x - s->qp->solution().x).lpNorm<Eigen::Infinity>() /
                                      (1 + s->qp->solution().x.lpNorm<Eigen::Infinity>()));
    s->qp->integrate(0.005);
  }
  std::cout << "worst KKT dense " << worstDense << ", sparse " << worstSparse << ", gap "
            << worstGap << "\n";
  // 2 x (38 + 2 feet x 16) + 6 + 2 hands x 16 on the box + 2 hands x 16 on the table.
  EXPECT_EQ(s->qp->layout().size(), 2 * 70 + 6 + 32 + 32);
  EXPECT_LT(worstDense, 1e-8);
  EXPECT_LT(worstSparse, 1e-6);
  EXPECT_LT(worstGap, 1e-5);
}

// A contact change in the controller's own QPs: one palm of robot1 lets go of its box in the
// two-robot, two-box scene. The new layout is a cold start for the sparse solver; from its
// default first rho (0.01) ADMM crawled until rho adapted (2180 iterations, 58 ms, before it
// polished). It now starts from the rho its last converged run ended with (1.85 here).
TEST(MultiRobotQp, TheSparseSolverMeetsAContactChangeWithTheRhoItLearned) {
  auto s = testing::multiRobotScene(2, 2, false, "sparse");
  for (int k = 0; k < 30; ++k) {
    const TickReport& r = s->qp->tick();
    ASSERT_EQ(r.status, QpStatus::Optimal) << r.failure;
    s->qp->integrate(0.005);
  }
  s->world.removeContact("robot1.RightHand");
  const TickReport& r = s->qp->tick();
  ASSERT_EQ(r.status, QpStatus::Optimal) << r.failure;
  EXPECT_TRUE(r.layoutRebuilt);
  // Measured: 10 ADMM iterations.
  EXPECT_LT(r.iterations, 100);
  EXPECT_LT(kktResiduals(s->qp->assembler().problem(), s->qp->solution()).max(), 1e-6);
}

// Two humanoids carrying one 6 kg box by its ends (issue 20's co-carry, one multi-robot QP
// over both robots, the box and the ground): every tick solves in both solvers, the four
// hands hold the box up against gravity and its acceleration (Newton on the box), and the
// load is shared between the robots (symmetric: about half each).
TEST(MultiRobotQp, TwoHumanoidsShareTheWeightOfTheBoxTheyCarry) {
  auto s = testing::coCarryScene();
  testing::SwayingHands sway(*s, 2);
  auto sparse = s->registry.createSolver(ConfigNode::loadString("type: sparse\n", "<test>"));
  QpSolution other;
  const int box = s->world.entityId("box");
  const double weight = s->world.entity(box).mass() * 9.81;
  double share = 0;  // robot0's mean share of what the hands hold up
  for (int k = 0; k < 40; ++k) {
    sway.apply(0.005 * k);
    const TickReport& r = s->qp->tick();
    ASSERT_EQ(r.status, QpStatus::Optimal) << r.failure;
    sparse->solve(s->qp->assembler().problem(), other);
    ASSERT_EQ(other.status, QpStatus::Optimal) << "tick " << k;
    EXPECT_LT((other.x - s->qp->solution().x).lpNorm<Eigen::Infinity>() /
                  (1 + s->qp->solution().x.lpNorm<Eigen::Infinity>()),
              1e-5);
    double up[2] = {0, 0};
    for (int c = 0; c < static_cast<int>(s->world.contacts().size()); ++c) {
      const Contact& contact = s->world.contact(c);
      if (contact.entityB != box) continue;
      // contactWrench is on the hand (A); the box gets the opposite.
      up[contact.entityA == s->robot ? 0 : 1] -= s->qp->contactWrench(c)[2];
    }
    // Newton on the box (its frame origin is its CoM): the hands' vertical force is its
    // weight plus its mass times its planned vertical acceleration (world frame:
    // R (dv + w x v) from the body twist's derivative).
    const Entity& b = s->world.entity(box);
    const Eigen::Vector3d a = Eigen::Quaterniond(b.q().segment<4>(3)).toRotationMatrix() *
                              (b.qdd().head<3>() + b.v().tail<3>().cross(b.v().head<3>()));
    EXPECT_NEAR(up[0] + up[1], weight + b.mass() * a.z(), 1e-6 * weight) << "tick " << k;
    share += up[0] / (up[0] + up[1]) / 40;
    EXPECT_GT(std::min(up[0], up[1]), 0.2 * weight) << "tick " << k;
    s->qp->integrate(0.005);
  }
  std::cout << "robot0 carries " << share << " of the box\n";
  EXPECT_GT(share, 0.3);
  EXPECT_LT(share, 0.7);
  // 2 x (38 + 2 feet x 16) + 6 + 4 hands x 16 on the box.
  EXPECT_EQ(s->qp->layout().size(), 2 * 70 + 6 + 64);
}

}  // namespace
}  // namespace mrqp
