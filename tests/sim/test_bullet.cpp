// The Bullet backend against mrqp's own dynamics and against physics: resting contact,
// energy, the Model→Bullet mapping (frames, axes, inertias, base twist), a humanoid holding
// a posture and falling when pushed, springs, friction, torques, and determinism.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "mrqp/error.hpp"
#include "mrqp/model/algorithms.hpp"
#include "mrqp/model/objects.hpp"
#include "mrqp/sim/simulator.hpp"
#include "spin_test.hpp"
#include "test_models.hpp"

namespace mrqp {
namespace {

constexpr double kG = 9.81;

Eigen::Matrix3d rot(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// Net contact force on `entity` (the reports give the force on A; B gets the opposite).
Eigen::Vector3d contactForceOn(const std::vector<ContactReport>& contacts, int entity) {
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (const ContactReport& c : contacts) {
    if (c.entityA == entity) f += c.force;
    if (c.entityB == entity) f -= c.force;
  }
  return f;
}

// RK4 step of the core's forward dynamics, tau = 0 (the reference the simulator must match).
void rk4Step(const Model& model, Data& data, Eigen::VectorXd& q, Eigen::VectorXd& v, double dt) {
  auto accel = [&](const Eigen::VectorXd& qq, const Eigen::VectorXd& vv) {
    return Eigen::VectorXd(forwardDynamics(model, data, qq, vv, Eigen::VectorXd::Zero(model.nv())));
  };
  const Eigen::VectorXd a1 = accel(q, v);
  const Eigen::VectorXd v1 = v;
  const Eigen::VectorXd q2 = integrate(model, q, Eigen::VectorXd(v1 * dt / 2));
  const Eigen::VectorXd v2 = v + a1 * dt / 2;
  const Eigen::VectorXd a2 = accel(q2, v2);
  const Eigen::VectorXd q3 = integrate(model, q, Eigen::VectorXd(v2 * dt / 2));
  const Eigen::VectorXd v3 = v + a2 * dt / 2;
  const Eigen::VectorXd a3 = accel(q3, v3);
  const Eigen::VectorXd q4 = integrate(model, q, Eigen::VectorXd(v3 * dt));
  const Eigen::VectorXd v4 = v + a3 * dt;
  const Eigen::VectorXd a4 = accel(q4, v4);
  q = integrate(model, q, Eigen::VectorXd((v1 + 2 * v2 + 2 * v3 + v4) * dt / 6));
  v += (a1 + 2 * a2 + 2 * a3 + a4) * dt / 6;
}

// An inertia with products of inertia: a box turned by `R` about its centre at `com`.
Inertia turnedBox(double mass, const Eigen::Vector3d& size, const Eigen::Matrix3d& R,
                  const Eigen::Vector3d& com) {
  const Eigen::Matrix3d Ic = Inertia::box(mass, size).inertiaAboutCom();
  return Inertia(mass, com, R * Ic * R.transpose());
}

// ---------------------------------------------------------------------------------------
// A free box dropped on the ground rests on its face; contacts carry its weight.
TEST(Bullet, FreeBoxRestsOnGroundCarryingItsWeight) {
  BoxParams params;
  params.size = Eigen::Vector3d(0.3, 0.2, 0.25);
  params.mass = 2.0;
  auto box = std::make_shared<const Model>(makeBox("box", params));
  auto sim = makeBulletSimulator({});
  Eigen::VectorXd q0 = box->neutralConfiguration();
  q0[2] = params.size.z() / 2 + 0.05;  // dropped from 5 cm
  const int e = sim->addEntity("box", box, q0, Eigen::VectorXd::Zero(6), {});
  for (int i = 0; i < 1500; ++i) sim->step();
  Eigen::VectorXd q, v;
  sim->state(e, q, v);
  EXPECT_NEAR(q[2], params.size.z() / 2, 1e-3);
  EXPECT_LT(v.norm(), 1e-2);
  const Eigen::Vector3d f = contactForceOn(sim->contacts(), e);
  EXPECT_NEAR(f.z(), params.mass * kG, 0.01 * params.mass * kG);
  EXPECT_LT(f.head<2>().norm(), 0.01 * params.mass * kG);
  // The moving body is A, the ground B (entity -1, link -1); normals point from B to A.
  ASSERT_GE(sim->contacts().size(), 4u);
  for (const ContactReport& c : sim->contacts()) {
    EXPECT_EQ(c.entityA, e);
    EXPECT_EQ(c.linkA, 1);
    EXPECT_EQ(c.entityB, -1);
    EXPECT_EQ(c.linkB, -1);
    EXPECT_NEAR(c.normal.z(), 1.0, 1e-9);
    EXPECT_NEAR(c.point.z(), 0.0, 1e-3);
  }
}

// ---------------------------------------------------------------------------------------
// The mapping of every joint kind, placement and inertia: one tiny step of Bullet from a
// random state changes the velocities by dt times the core's forward dynamics.
class BulletRandomTree : public ::testing::TestWithParam<bool> {};

TEST_P(BulletRandomTree, OneStepMatchesCoreForwardDynamics) {
  const bool floating = GetParam();
  std::mt19937 rng(floating ? 11 : 5);
  for (int trial = 0; trial < 4; ++trial) {
    auto model = std::make_shared<const Model>(testing::randomTree(rng, 9, floating));
    Eigen::VectorXd q0 = randomConfiguration(*model, rng);
    // Halfway to the joint limits, where Bullet would add limit impulses.
    for (int i = 1 + (floating ? 1 : 0); i < model->numBodies(); ++i) {
      const Body& body = model->body(i);
      const double lo = model->lowerPositionLimit()[body.idxQ];
      const double hi = model->upperPositionLimit()[body.idxQ];
      if (std::isfinite(lo) && std::isfinite(hi))
        q0[body.idxQ] = 0.5 * (lo + hi) + 0.5 * (q0[body.idxQ] - 0.5 * (lo + hi));
    }
    std::uniform_real_distribution<double> u(-1, 1);
    Eigen::VectorXd v0(model->nv());
    for (int i = 0; i < model->nv(); ++i) v0[i] = u(rng);
    SimOptions options;
    options.timeStep = 1e-6;
    options.ground = false;
    auto sim = makeBulletSimulator(options);
    const int e = sim->addEntity("tree", model, q0, v0, {});
    Eigen::VectorXd q, v;
    sim->state(e, q, v);
    // The state read back is the state set: q (up to the quaternion's sign) and v.
    Eigen::VectorXd dq(model->nv());
    difference(*model, q0, q, dq);  // insensitive to the quaternion's sign
    EXPECT_LT(dq.norm(), 1e-12);
    EXPECT_LT((v - v0).norm(), 1e-12);
    Data data(*model);
    const Eigen::VectorXd a =
        forwardDynamics(*model, data, q0, v0, Eigen::VectorXd::Zero(model->nv()));
    sim->step();
    sim->state(e, q, v);
    const Eigen::VectorXd aSim = (v - v0) / options.timeStep;
    // Exact for a fixed base; a floating base's twist is read in the moved body frame, O(dt).
    EXPECT_LT((aSim - a).norm(), (floating ? 1e-5 : 1e-9) * (1 + a.norm()))
        << "trial " << trial << "\ncore:   " << a.transpose() << "\nbullet: " << aSim.transpose();
  }
}

INSTANTIATE_TEST_SUITE_P(Bullet, BulletRandomTree, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& i) {
                           return std::string(i.param ? "Floating" : "Fixed");
                         });

// ---------------------------------------------------------------------------------------
// A passive 3-link pendulum with turned joint frames, an arbitrary axis and products of
// inertia: Bullet keeps its energy and follows the core's own dynamics.
Model tiltedPendulum() {
  ModelBuilder b("tilted_pendulum");
  b.setRoot("base", Inertia::zero(), false);
  JointSpec j0;
  j0.name = "j0";
  j0.kind = JointKind::Continuous;
  j0.axis = Eigen::Vector3d(0.2, 1.0, 0.1).normalized();
  j0.origin = SE3(rot(Eigen::Vector3d::UnitZ(), 0.4) * rot(Eigen::Vector3d::UnitX(), 0.2),
                  Eigen::Vector3d(0.0, 0.0, 3.0));
  b.addLink("l0", "base", j0,
            turnedBox(1.2, Eigen::Vector3d(0.06, 0.05, 1.0), rot(Eigen::Vector3d(1, 1, 0), 0.3),
                      Eigen::Vector3d(0.01, 0.0, -0.5)));
  JointSpec j1;
  j1.name = "j1";
  j1.kind = JointKind::Continuous;
  j1.axis = Eigen::Vector3d::UnitY();
  j1.origin = SE3(rot(Eigen::Vector3d::UnitY(), 0.3), Eigen::Vector3d(0.0, 0.03, -1.0));
  b.addLink("l1", "l0", j1,
            turnedBox(0.8, Eigen::Vector3d(0.05, 0.05, 0.9), rot(Eigen::Vector3d(0, 1, 1), 0.5),
                      Eigen::Vector3d(0.0, 0.01, -0.45)));
  JointSpec j2;
  j2.name = "j2";
  j2.kind = JointKind::Continuous;
  j2.axis = Eigen::Vector3d(1.0, 0.5, 0.0).normalized();
  j2.origin = SE3(rot(Eigen::Vector3d::UnitX(), -0.25), Eigen::Vector3d(0.02, 0.0, -0.9));
  b.addLink("l2", "l1", j2,
            turnedBox(0.5, Eigen::Vector3d(0.04, 0.04, 0.8), rot(Eigen::Vector3d(1, 0, 1), 0.7),
                      Eigen::Vector3d(0.0, 0.0, -0.4)));
  return b.build();
}

TEST(Bullet, PassivePendulumKeepsEnergyAndMatchesCoreDynamics) {
  auto model = std::make_shared<const Model>(tiltedPendulum());
  Eigen::VectorXd q0(3), v0 = Eigen::VectorXd::Zero(3);
  q0 << 0.35, 0.15, 0.1;
  SimOptions options;
  options.ground = false;
  auto sim = makeBulletSimulator(options);
  const int e = sim->addEntity("pendulum", model, q0, v0, {});
  Data data(*model);
  auto energy = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    return kineticEnergy(*model, data, q, v) + potentialEnergy(*model, data, q);
  };
  const double e0 = energy(q0, v0);
  // The energy swings between kinetic and potential: compare drifts with the swing.
  const double swing = e0 - potentialEnergy(*model, data, Eigen::VectorXd::Zero(3));
  ASSERT_GT(std::abs(swing), 1.0);
  Eigen::VectorXd qRef = q0, vRef = v0, q, v;
  double maxAngleError = 0, maxEnergyError = 0;
  for (int i = 1; i <= 5000; ++i) {
    sim->step();
    sim->state(e, q, v);
    if (i <= 500) {
      rk4Step(*model, data, qRef, vRef, options.timeStep);
      maxAngleError = std::max(maxAngleError, (q - qRef).cwiseAbs().maxCoeff());
    }
    maxEnergyError = std::max(maxEnergyError, std::abs(energy(q, v) - e0));
  }
  EXPECT_LT(maxAngleError, 1e-3);
  EXPECT_LT(maxEnergyError, 0.01 * std::abs(swing));
  RecordProperty("max_angle_error_0_5s", std::to_string(maxAngleError));
  RecordProperty("max_energy_error_5s", std::to_string(maxEnergyError / std::abs(swing)));
}

// ---------------------------------------------------------------------------------------
// A free rigid body in zero gravity with its COM away from its body origin: the reported
// body twist follows torque-free motion (core RK4), its COM velocity and angular momentum
// stay constant, and a body spinning about a principal axis through the origin keeps a
// constant body twist.
TEST(Bullet, FloatingBodyTwistFollowsTorqueFreeMotion) {
  ModelBuilder builder("spinner");
  builder.setRoot("spinner",
                  turnedBox(3.0, Eigen::Vector3d(0.4, 0.25, 0.1),
                            rot(Eigen::Vector3d(1, 2, 3), 0.6), Eigen::Vector3d(0.1, -0.05, 0.08)),
                  true);
  builder.setGravity(Eigen::Vector3d::Zero());
  auto model = std::make_shared<const Model>(builder.build());
  SimOptions options;
  options.ground = false;
  options.gravity.setZero();
  auto sim = makeBulletSimulator(options);
  Eigen::VectorXd q0 = model->neutralConfiguration();
  q0.head<3>() << 0.3, -0.2, 1.0;
  const Eigen::Quaterniond r0(rot(Eigen::Vector3d(0.3, -1, 0.2), 0.8));
  q0.segment<4>(3) << r0.x(), r0.y(), r0.z(), r0.w();
  Eigen::VectorXd v0(6);
  v0 << 0.4, -0.3, 0.2, 0.5, 1.5, -0.7;
  const int e = sim->addEntity("spinner", model, q0, v0, {});

  Data data(*model);
  auto comVelocityAndMomentum = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    forwardKinematics(*model, data, q, v);
    const SE3& M = data.bodyPlacement(1);
    const Inertia& I = model->body(1).inertia;
    const Vector6d h = I * v;  // momentum about the body origin, body axes
    const Vector6d hWorld = M.actForce(h);
    const Eigen::Vector3d vCom = M.rotation() * (v.head<3>() + v.tail<3>().cross(I.com()));
    return std::make_pair(vCom, Eigen::Vector3d(hWorld.tail<3>()));
  };
  const auto [vCom0, L0] = comVelocityAndMomentum(q0, v0);
  Eigen::VectorXd qRef = q0, vRef = v0, q, v;
  double maxTwistError = 0, maxComVelError = 0, maxMomentumError = 0;
  for (int i = 1; i <= 1000; ++i) {
    sim->step();
    sim->state(e, q, v);
    rk4Step(*model, data, qRef, vRef, options.timeStep);
    maxTwistError = std::max(maxTwistError, (v - vRef).norm());
    const auto [vCom, L] = comVelocityAndMomentum(q, v);
    maxComVelError = std::max(maxComVelError, (vCom - vCom0).norm());
    maxMomentumError = std::max(maxMomentumError, (L - L0).norm());
  }
  EXPECT_LT(maxComVelError, 1e-9);
  EXPECT_LT(maxMomentumError, 2e-4 * L0.norm());
  // Bullet's first-order integrator against RK4: measured 6e-4 over 1 s.
  EXPECT_LT(maxTwistError, 2e-3);
  EXPECT_LT((q.head<3>() - qRef.head<3>()).norm(), 3e-4);
  RecordProperty("max_twist_error", std::to_string(maxTwistError));

  // Spin about a principal axis through the origin, moving along it: a constant screw.
  ModelBuilder sym("top");
  sym.setRoot("top", Inertia::cylinder(2.0, 0.1, 0.3), true);
  auto top = std::make_shared<const Model>(sym.build());
  Eigen::VectorXd w0(6);
  w0 << 0, 0, 0.3, 0, 0, 4.0;
  const int t = sim->addEntity("top", top, q0, w0, {});
  for (int i = 0; i < 1000; ++i) sim->step();
  sim->state(t, q, v);
  EXPECT_LT((v - w0).norm(), 1e-9);
}

// ---------------------------------------------------------------------------------------
// The project's humanoid, position-controlled at half_sitting, soles on the ground.
struct Humanoid {
  std::shared_ptr<const Model> model;
  Eigen::VectorXd q0;
  double mass = 0;
};

Humanoid standingHumanoid() {
  Humanoid h;
  h.model = std::make_shared<const Model>(testing::loadHumanoid());
  const Model& m = *h.model;
  h.q0 = m.postureConfiguration("half_sitting");
  Data data(m);
  forwardKinematics(m, data, h.q0);
  updateFramePlacements(m, data);
  const double left =
      data.framePlacement(m.surface(m.surfaceId("LeftFoot")).frame).translation().z();
  const double right =
      data.framePlacement(m.surface(m.surfaceId("RightFoot")).frame).translation().z();
  h.q0[2] -= 0.5 * (left + right);
  h.mass = m.totalMass();
  return h;
}

SimEntityOptions positionControlled() {
  SimEntityOptions o;
  o.control = JointControl::Position;
  return o;
}

double tiltDegrees(const Eigen::VectorXd& q) {
  const Eigen::Quaterniond r(q[6], q[3], q[4], q[5]);
  const Eigen::Vector3d z = r.normalized().toRotationMatrix().col(2);
  return std::acos(std::clamp(z.z(), -1.0, 1.0)) * 180 / std::numbers::pi;
}

TEST(Bullet, HumanoidHoldsHalfSittingUnderGravity) {
  const Humanoid h = standingHumanoid();
  auto sim = makeBulletSimulator({});
  const int e = sim->addEntity("robot", h.model, h.q0, Eigen::VectorXd::Zero(h.model->nv()),
                               positionControlled());
  const Eigen::VectorXd target = h.q0.tail(h.model->nv() - 6);
  sim->setJointTargets(e, target, Eigen::VectorXd::Zero(target.size()));
  Eigen::VectorXd q, v;
  double maxJointError = 0;
  for (int i = 0; i < 3000; ++i) {
    sim->step();
    sim->state(e, q, v);
    if (i >= 500)
      maxJointError =
          std::max(maxJointError, (q.tail(target.size()) - target).cwiseAbs().maxCoeff());
  }
  EXPECT_NEAR(q[2], h.q0[2], 0.01);
  EXPECT_LT(tiltDegrees(q), 2.0);
  EXPECT_LT(maxJointError, 1e-3);
  const Eigen::Vector3d f = contactForceOn(sim->contacts(), e);
  EXPECT_NEAR(f.z(), h.mass * kG, 0.02 * h.mass * kG);
  // Only the feet touch the ground, and the reports name their bodies.
  const int leftFoot = *h.model->findBodyOfLink("l_sole");
  const int rightFoot = *h.model->findBodyOfLink("r_sole");
  int left = 0, right = 0;
  for (const ContactReport& c : sim->contacts()) {
    EXPECT_EQ(c.entityA, e);
    EXPECT_EQ(c.entityB, -1);
    EXPECT_TRUE(c.linkA == leftFoot || c.linkA == rightFoot) << h.model->body(c.linkA).name;
    left += c.linkA == leftFoot;
    right += c.linkA == rightFoot;
  }
  EXPECT_GE(left, 3);
  EXPECT_GE(right, 3);
  // The servos carry the posture within their limits: torques are reported and bounded.
  const Eigen::VectorXd tau = sim->appliedTorques(e);
  ASSERT_EQ(tau.size(), target.size());
  EXPECT_GT(tau.cwiseAbs().maxCoeff(), 1.0);
  EXPECT_TRUE(
      ((tau.cwiseAbs() - h.model->effortLimit().tail(target.size())).array() <= 1e-9).all());
  RecordProperty("max_joint_error", std::to_string(maxJointError));
}

TEST(Bullet, HumanoidPushedHardFalls) {
  const Humanoid h = standingHumanoid();
  auto sim = makeBulletSimulator({});
  const int e = sim->addEntity("robot", h.model, h.q0, Eigen::VectorXd::Zero(h.model->nv()),
                               positionControlled());
  Vector6d push = Vector6d::Zero();
  push[0] = 400;  // N along +x on the pelvis
  Eigen::VectorXd q, v;
  for (int i = 0; i < 3000; ++i) {
    if (i == 300) sim->setExternalWrench(e, 1, push);
    if (i == 600) sim->setExternalWrench(e, 1, Vector6d::Zero());
    sim->step();
  }
  sim->state(e, q, v);
  EXPECT_LT(q[2], h.q0[2] - 0.2);
}

// ---------------------------------------------------------------------------------------
// A spring-loaded door returns to its rest angle; the spring torque is reported.
TEST(Bullet, PassiveSpringHingeReturnsToRest) {
  auto door = std::make_shared<const Model>(makeDoor("door", {}));
  auto sim = makeBulletSimulator({});
  SimEntityOptions o;
  o.control = JointControl::Passive;
  o.springStiffness = Eigen::VectorXd::Constant(1, 20.0);
  o.springDamping = Eigen::VectorXd::Constant(1, 5.0);
  o.springRest = Eigen::VectorXd::Constant(1, 0.5);
  const int e =
      sim->addEntity("door", door, Eigen::VectorXd::Constant(1, 1.2), Eigen::VectorXd::Zero(1), o);
  sim->step();
  EXPECT_NEAR(sim->appliedTorques(e)[0], -20.0 * 0.7, 0.05 * 14.0);
  Eigen::VectorXd q, v;
  for (int i = 0; i < 6000; ++i) sim->step();
  sim->state(e, q, v);
  EXPECT_NEAR(q[0], 0.5, 5e-3);
  EXPECT_NEAR(v[0], 0.0, 1e-2);
  EXPECT_NEAR(sim->appliedTorques(e)[0], -20.0 * (q[0] - 0.5) - 5.0 * v[0], 1e-2);
}

// ---------------------------------------------------------------------------------------
// Friction: a pushed box sticks with the product rule and slides with a pair override.
TEST(Bullet, PairFrictionOverridesTheProductRule) {
  BoxParams params;
  params.mass = 2.0;
  auto box = std::make_shared<const Model>(makeBox("box", params));
  Eigen::VectorXd q0 = box->neutralConfiguration();
  q0[2] = params.size.z() / 2;
  Vector6d push = Vector6d::Zero();
  push[0] = 5.0;  // N; the product rule gives mu = 0.64, i.e. 12.6 N of friction available
  auto run = [&](bool override) {
    auto sim = makeBulletSimulator({});
    const int e = sim->addEntity("box", box, q0, Eigen::VectorXd::Zero(6), {});
    if (override) sim->setPairFriction(e, -1, 0.1);
    for (int i = 0; i < 200; ++i) sim->step();  // settle
    sim->setExternalWrench(e, 1, push);
    for (int i = 0; i < 1000; ++i) sim->step();
    Eigen::VectorXd q, v;
    sim->state(e, q, v);
    return q[0];
  };
  EXPECT_NEAR(run(false), 0.0, 1e-3);
  // Sliding: a = (5 - 0.1 m g) / m, x = a t² / 2 over 1 s.
  const double a = (5.0 - 0.1 * params.mass * kG) / params.mass;
  EXPECT_NEAR(run(true), 0.5 * a, 0.1 * 0.5 * a);
}

// ---------------------------------------------------------------------------------------
// A ball spinning on the ground touches it at one point, which resists no twist; with a
// contact patch of radius a the twist meets (2/3) mu a m g, so the spin decelerates at
// that over the ball's inertia (2/5) m r^2.
TEST(Bullet, ContactPatchRadiusBrakesASpinningBallAtTheTorsionalFrictionLimit) {
  const double a = 0.02;
  const testing::SpinResult r =
      testing::spinBallOnTheGround([](const SimOptions& o) { return makeBulletSimulator(o); }, a);
  EXPECT_GT(r.rateWithoutPatch, 9.9);
  const double expected = testing::expectedSpinDeceleration(a);
  EXPECT_NEAR(r.deceleration, expected, 0.05 * expected);
}

// ---------------------------------------------------------------------------------------
// Torque control: torques act as commanded and saturate at the effort limit.
TEST(Bullet, TorqueControlAppliesClampedTorques) {
  ModelBuilder b("wheel");
  b.setRoot("base", Inertia::zero(), false);
  JointSpec j;
  j.name = "spin";
  j.kind = JointKind::Continuous;
  j.axis = Eigen::Vector3d::UnitZ();
  j.effort = 2.0;
  b.addLink("disc", "base", j, Inertia::cylinder(1.0, 0.2, 0.05));
  auto model = std::make_shared<const Model>(b.build());
  SimOptions options;
  options.ground = false;
  auto sim = makeBulletSimulator(options);
  SimEntityOptions o;
  o.control = JointControl::Torque;
  const int e =
      sim->addEntity("wheel", model, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1), o);
  sim->setJointTorques(e, Eigen::VectorXd::Constant(1, 5.0));  // clamped to 2 N·m
  for (int i = 0; i < 1000; ++i) sim->step();
  Eigen::VectorXd q, v;
  sim->state(e, q, v);
  const double inertia = model->body(1).inertia.inertiaAboutCom()(2, 2);
  EXPECT_NEAR(v[0], 2.0 / inertia * 1.0, 1e-6 * 2.0 / inertia);
  EXPECT_DOUBLE_EQ(sim->appliedTorques(e)[0], 2.0);
}

// ---------------------------------------------------------------------------------------
// Position servo: holds a horizontal arm against gravity within its effort limit, adds the
// feed-forward torque to what it reports, and gives up at the limit.
std::shared_ptr<const Model> horizontalArm(double effort) {
  ModelBuilder b("arm");
  b.setRoot("base", Inertia::zero(), false);
  JointSpec j;
  j.name = "shoulder";
  j.kind = JointKind::Revolute;
  j.axis = Eigen::Vector3d::UnitY();
  j.lower = -3;
  j.upper = 3;
  j.effort = effort;
  j.origin = SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 1));
  // 1 kg, 0.5 m out along +x: gravity pulls it down with 4.9 N·m about +y.
  b.addLink("arm", "base", j,
            Inertia(1.0, Eigen::Vector3d(0.5, 0, 0),
                    Inertia::box(1.0, Eigen::Vector3d(1.0, 0.05, 0.05)).inertiaAboutCom()));
  return std::make_shared<const Model>(b.build());
}

TEST(Bullet, PositionServoRespectsEffortAndAddsFeedForward) {
  const double gravityTorque = 1.0 * kG * 0.5;
  SimOptions options;
  options.ground = false;
  auto settle = [&](double effort, double feedForward, double& q, double& tau) {
    auto sim = makeBulletSimulator(options);
    auto arm = horizontalArm(effort);
    const int e = sim->addEntity("arm", arm, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1),
                                 positionControlled());
    sim->setJointTargets(e, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1));
    sim->setJointTorques(e, Eigen::VectorXd::Constant(1, feedForward));
    for (int i = 0; i < 1000; ++i) sim->step();
    Eigen::VectorXd qs, vs;
    sim->state(e, qs, vs);
    q = qs[0];
    tau = sim->appliedTorques(e)[0];
  };
  double q = 0, tau = 0;
  // A positive rotation about +y lowers the +x arm: holding it takes -4.9 N·m.
  settle(20.0, 0.0, q, tau);
  EXPECT_NEAR(tau, -gravityTorque, 1e-3 * gravityTorque);
  EXPECT_LT(std::abs(q), 1e-3);
  EXPECT_GT(q, 0);  // sagging a little, the way gravity pulls
  // With gravity compensation as feed-forward the servo has nothing left to do.
  double qFF = 0, tauFF = 0;
  settle(20.0, -gravityTorque, qFF, tauFF);
  EXPECT_NEAR(tauFF, -gravityTorque, 1e-3 * gravityTorque);
  EXPECT_LT(std::abs(qFF), 1e-6);
  // At 2 N·m the servo saturates and the arm falls, the total torque clamped at the limit.
  settle(2.0, 0.0, q, tau);
  EXPECT_GT(q, 0.5);
  EXPECT_NEAR(std::abs(tau), 2.0, 1e-9);
  // Feed-forward beyond the limit is clamped too.
  settle(2.0, -10.0, q, tau);
  EXPECT_NEAR(tau, -2.0, 1e-9);
}

// ---------------------------------------------------------------------------------------
// A mesh collider is the mesh's (scaled) bounding box, read with assimp.
TEST(Bullet, MeshCollidesAsItsBoundingBox) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "mrqp_test_bullet_block.obj";
  {
    // A 0.2 x 0.1 x 0.3 block whose centre is 5 cm off the mesh origin along x.
    std::ofstream obj(file);
    for (double x : {-0.05, 0.15})
      for (double y : {-0.05, 0.05})
        for (double z : {-0.15, 0.15}) obj << "v " << x << ' ' << y << ' ' << z << '\n';
    obj << "f 1 2 4 3\nf 5 7 8 6\nf 1 5 6 2\nf 3 4 8 7\nf 1 3 7 5\nf 2 6 8 4\n";
  }
  ModelBuilder b("block");
  b.setRoot("block", Inertia::box(1.0, Eigen::Vector3d(0.2, 0.1, 0.3)), true);
  Geometry g;
  g.shape = Geometry::Shape::Mesh;
  g.link = "block";
  g.meshFile = file.string();
  g.scale = Eigen::Vector3d(1, 1, 0.5);
  b.addCollision(g);
  auto model = std::make_shared<const Model>(b.build());
  auto sim = makeBulletSimulator({});
  Eigen::VectorXd q0 = model->neutralConfiguration();
  q0[2] = 0.1;
  const int e = sim->addEntity("block", model, q0, Eigen::VectorXd::Zero(6), {});
  for (int i = 0; i < 1000; ++i) sim->step();
  Eigen::VectorXd q, v;
  sim->state(e, q, v);
  EXPECT_NEAR(q[2], 0.075, 1e-3);  // half of 0.3 scaled by 0.5
  EXPECT_LT(tiltDegrees(q), 0.1);
  double xMin = 1e9, xMax = -1e9;
  for (const ContactReport& c : sim->contacts()) {
    xMin = std::min(xMin, c.point.x());
    xMax = std::max(xMax, c.point.x());
  }
  EXPECT_NEAR(xMin, -0.05, 2e-3);
  EXPECT_NEAR(xMax, 0.15, 2e-3);
  std::filesystem::remove(file);
}

// ---------------------------------------------------------------------------------------
// Same inputs, same states, bit for bit: a standing humanoid, a box dropped beside it and a
// spring door.
TEST(Bullet, IdenticalRunsGiveBitIdenticalStates) {
  auto run = []() {
    const Humanoid h = standingHumanoid();
    auto sim = makeBulletSimulator({});
    const int robot = sim->addEntity("robot", h.model, h.q0, Eigen::VectorXd::Zero(h.model->nv()),
                                     positionControlled());
    BoxParams bp;
    bp.mass = 3.0;
    auto box = std::make_shared<const Model>(makeBox("box", bp));
    Eigen::VectorXd qb = box->neutralConfiguration();
    qb.head<3>() << 0.6, 0.1, 0.4;
    Eigen::VectorXd vb = Eigen::VectorXd::Zero(6);
    vb[5] = 1.0;
    const int boxId = sim->addEntity("box", box, qb, vb, {});
    auto door = std::make_shared<const Model>(makeDoor("door", {}));
    SimEntityOptions d;
    d.springStiffness = Eigen::VectorXd::Constant(1, 10.0);
    d.springDamping = Eigen::VectorXd::Constant(1, 1.0);
    d.springRest = Eigen::VectorXd::Constant(1, 0.2);
    const int doorId = sim->addEntity("door", door, Eigen::VectorXd::Constant(1, 1.0),
                                      Eigen::VectorXd::Zero(1), d);
    Eigen::VectorXd out;
    for (int i = 0; i < 600; ++i) sim->step();
    for (int id : {robot, boxId, doorId}) {
      Eigen::VectorXd q, v;
      sim->state(id, q, v);
      const auto n = out.size();
      out.conservativeResize(n + q.size() + v.size());
      out.segment(n, q.size()) = q;
      out.segment(n + q.size(), v.size()) = v;
    }
    return out;
  };
  const Eigen::VectorXd a = run(), b = run();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(0,
            std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())));
}

// ---------------------------------------------------------------------------------------
// Static entities never move and others rest on them; bad calls are errors, not crashes.
TEST(Bullet, StaticTableCarriesABoxAndBadCallsThrow) {
  auto sim = makeBulletSimulator({});
  auto table = std::make_shared<const Model>(makeTable("table", {}));
  SimEntityOptions s;
  s.isStatic = true;
  const int t = sim->addEntity("table", table, Eigen::VectorXd(), Eigen::VectorXd(), s);
  BoxParams bp;
  bp.mass = 1.0;
  auto box = std::make_shared<const Model>(makeBox("box", bp));
  Eigen::VectorXd qb = box->neutralConfiguration();
  qb[2] = 0.75 + bp.size.z() / 2 + 0.02;
  const int b = sim->addEntity("box", box, qb, Eigen::VectorXd::Zero(6), {});
  for (int i = 0; i < 1000; ++i) sim->step();
  Eigen::VectorXd q, v;
  sim->state(b, q, v);
  EXPECT_NEAR(q[2], 0.75 + bp.size.z() / 2, 1e-3);
  EXPECT_NEAR(contactForceOn(sim->contacts(), b).z(), bp.mass * kG, 0.01 * bp.mass * kG);
  bool touchesTable = false;
  for (const ContactReport& c : sim->contacts()) touchesTable |= (c.entityA == t || c.entityB == t);
  EXPECT_TRUE(touchesTable);
  // A static free box stays where it was put, even in mid-air.
  SimEntityOptions frozen;
  frozen.isStatic = true;
  Eigen::VectorXd qs = qb;
  qs.head<3>() << 2.0, 0.0, 1.0;
  const int s2 = sim->addEntity("floating_static", box, qs, Eigen::VectorXd::Zero(6), frozen);
  for (int i = 0; i < 100; ++i) sim->step();
  sim->state(s2, q, v);
  EXPECT_EQ(q, qs);
  EXPECT_EQ(v, Eigen::VectorXd::Zero(6));
  EXPECT_THROW(sim->state(7, q, v), Error);
  EXPECT_THROW(sim->setJointTargets(b, Eigen::VectorXd::Zero(3), Eigen::VectorXd()), Error);
  EXPECT_THROW(sim->addEntity("bad", box, Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(6), {}),
               Error);
  EXPECT_EQ(sim->backend(), "bullet");
  EXPECT_DOUBLE_EQ(sim->time(), 1100 * sim->timeStep());
}

}  // namespace
}  // namespace mrqp
