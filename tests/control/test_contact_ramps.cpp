// Contact transitions as ramps (issue 17): a contact's generator weights bounded by a value
// that moves linearly over world time (World::rampContactWeights), the least normal force
// likewise (rampContactMinNormalForce); the joint-limit damper, whose velocity bound is
// continuous in the joint's position (it stepped down at the interaction distance); and the
// torque_rate task, which makes a jump of the optimum move the torques over several ticks.

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <iostream>

#include "mrqp/control/world.hpp"
#include "mrqp/fsm/task_fades.hpp"
#include "mrqp/tasks/com_task.hpp"
#include "scenes.hpp"

namespace mrqp {
namespace {

constexpr double kDt = 0.005;

// The planned normal force on contact `c` (N, along the surface's inward normal).
double normalForce(const testing::Scene& s, int c) {
  const Eigen::Vector3d n = -s.world.contactKinematics(c).frameA.rotation().col(2);
  return n.dot(s.qp->contactWrench(c).head<3>());
}

double largestWeight(const testing::Scene& s, int c) {
  const VariableBlock& f = s.qp->layout().block(*s.qp->layout().forceBlock(c));
  return s.qp->solution().x.segment(f.offset, f.size).maxCoeff();
}

TEST(ContactRamps, AFootsLoadGrowsInAlongItsBoundAndIsFreeAfterIt) {
  auto s = testing::standingScene(kDt);
  const int left = *s->world.findContact("LeftFoot/ground");
  const int right = *s->world.findContact("RightFoot/ground");
  ASSERT_EQ(s->qp->tick().status, QpStatus::Optimal);
  const double weight = s->world.entity(s->robot).mass() * 9.81;
  const int ng = s->world.contact(left).numGenerators();
  const double cap = weight / ng, duration = 0.1;
  s->world.rampContactWeights(left, 0.0, cap, duration, true);
  double previous = 0;
  for (int k = 0; k * kDt < duration + 1e-9; ++k) {
    const TickReport& r = s->qp->tick();
    ASSERT_EQ(r.status, QpStatus::Optimal) << r.failure;
    const double bound = cap * std::min(1.0, k * kDt / duration);
    if (k * kDt < duration - 1e-9) {
      EXPECT_NEAR(s->world.contact(left).maxGeneratorWeight, bound, 1e-9) << "tick " << k;
      EXPECT_LE(largestWeight(*s, left), bound + 1e-7) << "tick " << k;
    }
    // Each tick adds at most what the bound grew by, on every generator.
    const double f = normalForce(*s, left);
    EXPECT_LE(f - previous, ng * cap * kDt / duration + 1e-6) << "tick " << k;
    previous = f;
    s->qp->integrate(kDt);
  }
  EXPECT_TRUE(std::isinf(s->world.contact(left).maxGeneratorWeight));
  EXPECT_FALSE(s->world.contactRamping(left));
  // Free again: the two soles share the weight as at the start.
  for (int k = 0; k < 60; ++k) {
    ASSERT_EQ(s->qp->tick().status, QpStatus::Optimal);
    s->qp->integrate(kDt);
  }
  EXPECT_NEAR(normalForce(*s, left) / (normalForce(*s, left) + normalForce(*s, right)), 0.5, 0.1);
}

TEST(ContactRamps, AnUnloadedFootCarriesNothingAtTheEndOfItsRamp) {
  auto s = testing::standingScene(kDt);
  const int left = *s->world.findContact("LeftFoot/ground");
  const int right = *s->world.findContact("RightFoot/ground");
  ASSERT_EQ(s->qp->tick().status, QpStatus::Optimal);
  const double from = largestWeight(*s, left), duration = 0.1;
  ASSERT_GT(normalForce(*s, left), 100.0);
  s->world.rampContactWeights(left, from, 0.0, duration, false);
  for (int k = 0; k * kDt < duration + 1e-9; ++k) {
    const TickReport& r = s->qp->tick();
    ASSERT_EQ(r.status, QpStatus::Optimal) << r.failure;
    EXPECT_LE(largestWeight(*s, left), from * (1 - k * kDt / duration) + 1e-7) << "tick " << k;
    s->qp->integrate(kDt);
  }
  ASSERT_EQ(s->qp->tick().status, QpStatus::Optimal);
  EXPECT_EQ(s->world.contact(left).maxGeneratorWeight, 0.0);
  EXPECT_LT(std::abs(normalForce(*s, left)), 1e-6);
  // The other sole has the weight (and what accelerates the CoM).
  EXPECT_GT(normalForce(*s, right), 0.8 * s->world.entity(s->robot).mass() * 9.81);
  // Removing the contact now changes no force.
  s->world.removeContact(left);
  ASSERT_EQ(s->qp->tick().status, QpStatus::Optimal);
}

TEST(ContactRamps, ALeastForceGrowsInWithItsRow) {
  auto s = testing::standingScene(kDt);
  const int left = *s->world.findContact("LeftFoot/ground");
  ASSERT_EQ(s->qp->tick().status, QpStatus::Optimal);
  const unsigned long version = s->world.topologyVersion();
  s->world.rampContactMinNormalForce(left, 300.0, 0.05);
  EXPECT_NE(s->world.topologyVersion(), version);  // the least-force row appears
  for (int k = 0; k <= 10; ++k) {
    ASSERT_EQ(s->qp->tick().status, QpStatus::Optimal);
    EXPECT_NEAR(s->world.contact(left).minNormalForce, 300.0 * std::min(1.0, k * kDt / 0.05), 1e-9);
    EXPECT_GE(normalForce(*s, left), s->world.contact(left).minNormalForce - 1e-6);
    s->qp->integrate(kDt);
  }
  EXPECT_THROW(s->world.rampContactWeights(left, 1.0, -1.0, 0.1, false), Error);
  EXPECT_THROW(s->world.rampContactMinNormalForce(left, 10.0, -0.1), Error);
}

// When the QP fails during a ramp the state machine ends the loading ramps at once
// (RetargetingFsm::relax): only those, not an unloading one.
TEST(ContactRamps, EndingTheLoadRampsLiftsTheirCapsAndLeavesTheUnloadingOnes) {
  auto s = testing::standingScene(kDt);
  const int left = *s->world.findContact("LeftFoot/ground");
  const int right = *s->world.findContact("RightFoot/ground");
  ASSERT_EQ(s->qp->tick().status, QpStatus::Optimal);
  s->world.rampContactWeights(left, 0.0, 50.0, 0.2, true);
  s->world.rampContactWeights(right, 50.0, 0.0, 0.2, false);
  EXPECT_EQ(s->world.endLoadRamps(), std::vector<std::string>{"LeftFoot/ground"});
  EXPECT_TRUE(std::isinf(s->world.contact(left).maxGeneratorWeight));
  EXPECT_FALSE(s->world.contactRamping(left));
  EXPECT_TRUE(s->world.contactRamping(right));
  EXPECT_TRUE(s->world.endLoadRamps().empty());
}

// A task faded in and then out before its fade-in ended falls from where it was (the fade-in
// no longer pushes it up), and is removed at the end of the fade-out.
TEST(TaskFades, AFadeOutTakesOverFromTheFadeInUnderWayAndRemovesTheTask) {
  auto s = testing::standingScene(kDt);
  TaskFades fades;
  ComTaskConfig config;
  config.name = "faded";
  config.entities = {"robot"};
  TaskHandle<ComTask> task = addTask<ComTask>(*s->qp, s->registry, config);
  const ComTask* t = task.get();
  fades.fadeIn(*task, 10.0, 0.0, 0.2);
  fades.update(*s->qp, 0.1);
  EXPECT_NEAR(t->weight(), 5.0, 1e-12);
  // Handed over to be faded out: the weight falls from 5 to 0 over 0.1 s, then it goes.
  fades.fadeOut(std::move(task), 0.1, 0.1);
  fades.update(*s->qp, 0.15);
  EXPECT_NEAR(t->weight(), 2.5, 1e-12);
  EXPECT_NE(s->qp->findTask("faded"), nullptr);
  fades.update(*s->qp, 0.2);
  EXPECT_EQ(s->qp->findTask("faded"), nullptr);
  EXPECT_FALSE(fades.active());
}

// A knee swung at 1.5 rad/s towards its limit: the acceleration bound the damper sets moves
// continuously as the joint crosses the interaction distance (it used to step by
// (1.5 - damping) / dt = 200 rad/s^2 there, capped by max_deceleration).
TEST(JointLimitDamper, ItsBoundIsContinuousAcrossTheInteractionDistance) {
  auto s = testing::standingScene(kDt);
  ASSERT_EQ(s->qp->tick().status, QpStatus::Optimal);
  Entity& robot = s->world.entity(s->robot);
  const Model& m = robot.model();
  const Body& knee = m.body(m.jointId("R_KNEE_P"));
  const int dof = knee.idxV, iq = knee.idxQ;
  const double qmax = m.upperPositionLimit()[iq];
  const Constraint* limits = s->qp->findConstraint("joint_limits");
  ASSERT_NE(limits, nullptr);
  double previous = NAN, largestJump = 0;
  for (double d = 0.2; d > 0.02; d -= 1e-3) {
    Eigen::VectorXd q = robot.q(), v = robot.v();
    q[iq] = qmax - d;
    v[dof] = 1.5;
    robot.setState(q, v);
    const_cast<Constraint*>(limits)->update();
    const double hi = limits->rowSets()[0].upper()[dof];
    if (!std::isnan(previous)) largestJump = std::max(largestJump, std::abs(hi - previous));
    previous = hi;
  }
  // 1 mm of joint travel changes the bound by slope x 1 mm / dt ~ 1.1 rad/s^2.
  EXPECT_LT(largestJump, 2.0);
}

// The CoM reference stepped 4 cm sideways: the first tick's largest torque change, and the
// CoM 1.5 s later, with and without torque_rate.
struct StepResponse {
  double firstStep = 0, comError = 0;
};

StepResponse comStep(double torqueRateWeight) {
  auto s = testing::standingScene(kDt);
  if (torqueRateWeight > 0)
    s->addTask(fmt::format("type: torque_rate\nentity: robot\nweight: {}\n", torqueRateWeight));
  auto* com = dynamic_cast<ComTask*>(s->qp->findTask("com"));
  for (int k = 0; k < 20; ++k) {
    EXPECT_EQ(s->qp->tick().status, QpStatus::Optimal);
    s->qp->integrate(kDt);
  }
  s->world.updateDynamics();
  Eigen::Vector3d start;
  s->world.combinedCom({s->robot}, start);
  const Eigen::Vector3d target = start + Eigen::Vector3d(0, 0.04, 0);
  com->setReference(target);
  StepResponse r;
  const Entity& robot = s->world.entity(s->robot);
  for (int k = 0; k < 300; ++k) {
    const Eigen::VectorXd before = robot.tau();
    EXPECT_EQ(s->qp->tick().status, QpStatus::Optimal);
    if (k == 0) r.firstStep = (robot.tau() - before).cwiseAbs().maxCoeff();
    s->qp->integrate(kDt);
  }
  s->world.updateDynamics();
  Eigen::Vector3d c;
  s->world.combinedCom({s->robot}, c);
  r.comError = (c - target).head<2>().norm();
  return r;
}

TEST(TorqueRate, ATargetStepMovesTheTorquesOverTicksAndStillGetsThere) {
  const StepResponse free = comStep(0), smooth = comStep(10.0);
  std::cout << "first tick's torque step: " << free.firstStep << " N m free, " << smooth.firstStep
            << " N m with torque_rate; CoM error after 1.5 s: " << 1000 * free.comError << " / "
            << 1000 * smooth.comError << " mm\n";
  EXPECT_GT(free.firstStep, 2.0);
  EXPECT_LT(smooth.firstStep, 0.5 * free.firstStep);
  EXPECT_LT(smooth.comError, 0.01);
}

}  // namespace
}  // namespace mrqp
