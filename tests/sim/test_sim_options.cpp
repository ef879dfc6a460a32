// Bad simulator options: both backends refuse each one with the same error type and the same
// message (one shared check, checkSimOptions / checkSimEntity / checkPairFriction), so a
// scenario's error does not depend on sim.backend.

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "mrqp/error.hpp"
#include "mrqp/sim/simulator.hpp"
#include "test_models.hpp"

namespace mrqp {
namespace {

using Eigen::VectorXd;
using MakeBackend = std::unique_ptr<Simulator> (*)(const SimOptions&);

// The ConfigError message `action` throws on `backend`, or a line saying what it did instead.
std::string configErrorOf(MakeBackend backend, const std::function<void(MakeBackend)>& action) {
  try {
    action(backend);
  } catch (const ConfigError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("not a ConfigError: ") + e.what();
  }
  return "no error";
}

// Runs `action` on Bullet and ODE: each must throw ConfigError, both with the same message,
// which must name `field`.
void expectSameError(const std::function<void(MakeBackend)>& action, const std::string& field) {
  const std::string bullet = configErrorOf(&makeBulletSimulator, action);
  const std::string ode = configErrorOf(&makeOdeSimulator, action);
  EXPECT_EQ(bullet, ode);
  EXPECT_NE(bullet.find(field), std::string::npos) << bullet;
  EXPECT_EQ(bullet.find("not a ConfigError"), std::string::npos) << bullet;
  EXPECT_NE(bullet, "no error");
}

// Adds `pendulumChain(2)` (two joints, fixed base) with `options` and sizes of q0 and v0.
void addChain(MakeBackend backend, const SimEntityOptions& options, Eigen::Index nq = 2,
              Eigen::Index nv = 2) {
  auto sim = backend({});
  auto chain = std::make_shared<const Model>(testing::pendulumChain(2));
  sim->addEntity("chain", chain, VectorXd::Zero(nq), VectorXd::Zero(nv), options);
}

TEST(SimOptions, BadTimeStepIsTheSameErrorInBothBackends) {
  for (double dt : {0.0, -1e-3, std::numeric_limits<double>::infinity()}) {
    SCOPED_TRACE(dt);
    SimOptions o;
    o.timeStep = dt;
    expectSameError([&](MakeBackend make) { make(o); }, "timeStep");
  }
  EXPECT_EQ(configErrorOf(&makeOdeSimulator,
                          [](MakeBackend make) {
                            SimOptions o;
                            o.timeStep = 0;
                            make(o);
                          }),
            "simulator options: timeStep must be a positive number of seconds (got 0)");
}

TEST(SimOptions, NegativeFrictionAndPatchRadiusAreTheSameErrorInBothBackends) {
  SimOptions ground;
  ground.groundFriction = -0.5;
  expectSameError([&](MakeBackend make) { make(ground); }, "groundFriction");
  SimOptions patch;
  patch.contactPatchRadius = -0.01;
  expectSameError([&](MakeBackend make) { make(patch); }, "contactPatchRadius");
}

TEST(SimOptions, BadEntityArgumentsAreTheSameErrorInBothBackends) {
  expectSameError(
      [](MakeBackend make) { make({})->addEntity("ghost", nullptr, VectorXd(), VectorXd(), {}); },
      "'ghost' has no model");
  expectSameError([](MakeBackend make) { addChain(make, {}, 3, 2); }, "q0 has size 3");
  expectSameError([](MakeBackend make) { addChain(make, {}, 2, 5); }, "v0 has size 5");
  SimEntityOptions kp;
  kp.control = JointControl::Position;
  kp.kp = VectorXd::Ones(3);
  expectSameError([&](MakeBackend make) { addChain(make, kp); }, "kp has size 3");
  SimEntityOptions spring;
  spring.springRest = VectorXd::Ones(1);
  expectSameError([&](MakeBackend make) { addChain(make, spring); }, "springRest has size 1");
  SimEntityOptions friction;
  friction.friction = -1;
  expectSameError([&](MakeBackend make) { addChain(make, friction); }, "friction must be >= 0");
  EXPECT_EQ(configErrorOf(&makeBulletSimulator, [&](MakeBackend make) { addChain(make, kp); }),
            "simulator: entity 'chain': kp has size 3, expected 0 or 2 (one per joint)");
}

TEST(SimOptions, EmptyInitialVelocityMeansAtRestInBothBackends) {
  for (MakeBackend make : {&makeBulletSimulator, &makeOdeSimulator}) {
    auto sim = make({});
    auto chain = std::make_shared<const Model>(testing::pendulumChain(2));
    const int e = sim->addEntity("chain", chain, VectorXd::Zero(2), VectorXd(), {});
    VectorXd q, v;
    sim->state(e, q, v);
    EXPECT_EQ(v, VectorXd::Zero(2)) << sim->backend();
  }
}

TEST(SimOptions, NegativePairFrictionIsTheSameErrorInBothBackends) {
  expectSameError(
      [](MakeBackend make) {
        auto sim = make({});
        auto ball = std::make_shared<const Model>(testing::ball(1.0, 0.1));
        VectorXd q0(7);
        q0 << 0, 0, 0.1, 0, 0, 0, 1;
        const int e = sim->addEntity("ball", ball, q0, VectorXd::Zero(6), {});
        sim->setPairFriction(e, -1, -0.2);
      },
      "friction between entities 0 and -1 must be >= 0 (got -0.2)");
}

}  // namespace
}  // namespace mrqp
