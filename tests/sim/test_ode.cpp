// The ODE backend against physics it must reproduce: resting contact, mrqp's own forward
// dynamics, a position-controlled humanoid standing and falling, a spring hinge,
// determinism, and the state conventions.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <vector>

#include "mrqp/error.hpp"
#include "mrqp/model/algorithms.hpp"
#include "mrqp/model/objects.hpp"
#include "mrqp/sim/simulator.hpp"
#include "spin_test.hpp"
#include "test_models.hpp"

namespace mrqp {
namespace {

using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr double kG = 9.81;

Vector3d summedContactForce(const Simulator& sim, int entity) {
  Vector3d f = Vector3d::Zero();
  for (const ContactReport& c : sim.contacts()) {
    if (c.entityA == entity) f += c.force;
    if (c.entityB == entity) f -= c.force;
  }
  return f;
}

double tiltDegrees(const VectorXd& q) {
  const Eigen::Quaterniond quat(q[6], q[3], q[4], q[5]);
  const Vector3d up = quat.normalized() * Vector3d::UnitZ();
  return std::acos(std::clamp(up.z(), -1.0, 1.0)) * 180 / std::numbers::pi;
}

// --- free box -------------------------------------------------------------------------------

TEST(Ode, FreeBoxRestsOnGroundAndContactsCarryItsWeight) {
  auto sim = makeOdeSimulator({});
  BoxParams params;
  params.size = Vector3d(0.4, 0.3, 0.2);
  params.mass = 3.0;
  auto box = std::make_shared<const Model>(makeBox("box", params));
  VectorXd q0(7);
  q0 << 0.1, -0.2, 0.15, 0, 0, 0, 1;  // dropped from 5 cm
  const int e = sim->addEntity("box", box, q0, VectorXd::Zero(6), {});
  for (int i = 0; i < 1500; ++i) sim->step();

  VectorXd q, v;
  sim->state(e, q, v);
  EXPECT_NEAR(q[2], 0.1, 2e-3);
  EXPECT_LT(v.norm(), 1e-3);
  const Vector3d f = summedContactForce(*sim, e);
  EXPECT_NEAR(f.z(), params.mass * kG, 0.02 * params.mass * kG);
  EXPECT_LT(f.head<2>().norm(), 1e-3 * params.mass * kG);
  ASSERT_FALSE(sim->contacts().empty());
  for (const ContactReport& c : sim->contacts()) {
    EXPECT_EQ(c.entityA, e);
    EXPECT_EQ(c.linkA, 1);
    EXPECT_EQ(c.entityB, -1);
    EXPECT_NEAR(c.normal.z(), 1.0, 1e-9);  // from the ground towards the box
    EXPECT_GT(c.force.z(), 0);             // the ground pushes the box up
    EXPECT_NEAR(c.point.z(), 0.0, 1e-3);
  }
}

TEST(Ode, BoxRestsOnStaticTable) {
  auto sim = makeOdeSimulator({});
  TableParams tp;
  auto table = std::make_shared<const Model>(makeTable("table", tp));
  SimEntityOptions fixed;
  fixed.isStatic = true;
  const int t = sim->addEntity("table", table, VectorXd::Zero(0), VectorXd::Zero(0), fixed);
  BoxParams bp;
  bp.size = Vector3d(0.2, 0.2, 0.2);
  bp.mass = 2.0;
  auto box = std::make_shared<const Model>(makeBox("box", bp));
  VectorXd q0(7);
  q0 << 0, 0, tp.height + 0.12, 0, 0, 0, 1;
  const int b = sim->addEntity("box", box, q0, VectorXd::Zero(6), {});
  for (int i = 0; i < 1000; ++i) sim->step();
  VectorXd q, v;
  sim->state(b, q, v);
  EXPECT_NEAR(q[2], tp.height + 0.1, 2e-3);
  ASSERT_FALSE(sim->contacts().empty());
  for (const ContactReport& c : sim->contacts()) {
    EXPECT_EQ(c.entityA, b);
    EXPECT_EQ(c.entityB, t);
  }
  EXPECT_NEAR(summedContactForce(*sim, b).z(), bp.mass * kG, 0.02 * bp.mass * kG);
}

// --- mesh colliders -----------------------------------------------------------------------------

TEST(Ode, MeshCollidesAsItsScaledBoundingBox) {
  // A box-shaped OBJ spanning z in [0.1, 0.5] in its own frame, scaled by 0.5 along z: its
  // bounding box spans [0.05, 0.25], so the body rests with its origin 5 cm below ground.
  const auto dir = std::filesystem::temp_directory_path() / "mrqp_test_ode";
  std::filesystem::create_directories(dir);
  const auto file = dir / "block.obj";
  {
    std::ofstream obj(file);
    for (double x : {-0.1, 0.1})
      for (double y : {-0.05, 0.05})
        for (double z : {0.1, 0.5}) obj << "v " << x << ' ' << y << ' ' << z << "\n";
    // Two triangles per face (vertex indices of the corners above, 1-based).
    obj << "f 1 2 4\nf 1 4 3\nf 5 7 8\nf 5 8 6\nf 1 5 6\nf 1 6 2\n"
           "f 3 4 8\nf 3 8 7\nf 1 3 7\nf 1 7 5\nf 2 6 8\nf 2 8 4\n";
  }
  ModelBuilder b("mesh_block");
  b.setRoot("block",
            Inertia(1.0, Vector3d(0, 0, 0.15),
                    Inertia::box(1.0, Vector3d(0.2, 0.1, 0.2)).inertiaAboutCom()),
            true);
  Geometry g;
  g.shape = Geometry::Shape::Mesh;
  g.link = "block";
  g.meshUri = g.meshFile = file.string();
  g.scale = Vector3d(1, 1, 0.5);
  b.addCollision(g);
  auto model = std::make_shared<const Model>(b.build());

  auto sim = makeOdeSimulator({});
  VectorXd q0(7);
  q0 << 0, 0, 0, 0, 0, 0, 1;
  const int e = sim->addEntity("block", model, q0, VectorXd::Zero(6), {});
  for (int i = 0; i < 800; ++i) sim->step();
  VectorXd q, v;
  sim->state(e, q, v);
  EXPECT_NEAR(q[2], -0.05, 2e-3);
  EXPECT_LT(tiltDegrees(q), 0.1);
  // The four corners of the box's bottom face, not a placeholder.
  ASSERT_EQ(sim->contacts().size(), 4u);
  for (const ContactReport& c : sim->contacts()) {
    EXPECT_NEAR(std::abs(c.point.x()), 0.1, 1e-3);
    EXPECT_NEAR(std::abs(c.point.y()), 0.05, 1e-3);
  }
  std::filesystem::remove_all(dir);
}

// --- state conventions ------------------------------------------------------------------------

// A free body whose centre of mass is far from its frame origin, with a full inertia: the
// ODE body sits at the COM, so every conversion is exercised.
Model offsetFreeBody() {
  ModelBuilder b("offset_body");
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Inertia box = Inertia::box(2.5, Vector3d(0.3, 0.2, 0.1));
  b.setRoot("body",
            Inertia(2.5, Vector3d(0.2, -0.1, 0.05), R * box.inertiaAboutCom() * R.transpose()),
            true);
  return b.build();
}

TEST(Ode, StateRoundTripsAndCentreOfMassMovesStraight) {
  SimOptions opt;
  opt.gravity.setZero();
  opt.ground = false;
  auto sim = makeOdeSimulator(opt);
  auto model = std::make_shared<const Model>(offsetFreeBody());
  VectorXd q0(7), v0(6);
  const Eigen::Quaterniond quat(Eigen::AngleAxisd(0.9, Vector3d(-1, 0.5, 2).normalized()));
  q0 << 0.3, -0.4, 1.2, quat.x(), quat.y(), quat.z(), quat.w();
  v0 << 0.5, -0.2, 0.3, 1.5, -2.0, 0.7;
  const int e = sim->addEntity("b", model, q0, v0, {});
  VectorXd q, v;
  sim->state(e, q, v);
  EXPECT_LT((q - q0).norm(), 1e-12);
  EXPECT_LT((v - v0).norm(), 1e-12);

  Data data(*model);
  const Vector3d c0 = centerOfMass(*model, data, q0, v0);
  const Vector3d vc0 = data.comVelocity();
  const int n = 500;
  for (int i = 0; i < n; ++i) sim->step();
  sim->state(e, q, v);
  const Vector3d c1 = centerOfMass(*model, data, q, v);
  EXPECT_LT((c1 - (c0 + vc0 * sim->time())).norm(), 1e-9);
  EXPECT_LT((data.comVelocity() - vc0).norm(), 1e-9);
  EXPECT_NEAR(q.segment<4>(3).norm(), 1.0, 1e-12);
}

// --- pendulum against mrqp's forward dynamics --------------------------------------------------

// Three links on a fixed base: the first joint has a rotated and shifted placement and an
// oblique axis, the masses sit off the joint axes with full inertia tensors.
Model threeLinkPendulum() {
  ModelBuilder b("pendulum3");
  b.setRoot("base", Inertia::zero(), false);
  auto link = [](double mass, const Vector3d& com, const Vector3d& size, double tilt) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(tilt, Vector3d(1, -1, 2).normalized()).toRotationMatrix();
    return Inertia(mass, com, R * Inertia::box(mass, size).inertiaAboutCom() * R.transpose());
  };
  JointSpec j1;
  j1.name = "j1";
  j1.kind = JointKind::Continuous;
  j1.axis = Vector3d(1, 2, 3).normalized();
  j1.origin = SE3::fromRpyXyz(Vector3d(0.3, -0.2, 0.5), Vector3d(0.05, 0.02, 1.5));
  b.addLink("l1", "base", j1,
            link(1.2, Vector3d(0.02, 0.01, -0.15), Vector3d(0.05, 0.06, 0.3), 0.4));
  JointSpec j2;
  j2.name = "j2";
  j2.kind = JointKind::Continuous;
  j2.axis = Vector3d::UnitY();
  j2.origin = SE3::fromRpyXyz(Vector3d(0, 0.1, 0), Vector3d(0, 0, -0.3));
  b.addLink("l2", "l1", j2,
            link(0.8, Vector3d(-0.01, 0.0, -0.12), Vector3d(0.04, 0.05, 0.25), -0.3));
  JointSpec j3;
  j3.name = "j3";
  j3.kind = JointKind::Continuous;
  j3.axis = Vector3d(0.2, 1, 0.1).normalized();
  j3.origin = SE3::fromRpyXyz(Vector3d::Zero(), Vector3d(0.01, 0, -0.25));
  b.addLink("l3", "l2", j3, link(0.5, Vector3d(0, 0.02, -0.1), Vector3d(0.03, 0.04, 0.2), 0.8));
  return b.build();
}

void rk4Step(const Model& model, Data& data, VectorXd& q, VectorXd& v, double h) {
  const VectorXd tau = VectorXd::Zero(model.nv());
  auto acc = [&](const VectorXd& qq, const VectorXd& vv) -> VectorXd {
    return forwardDynamics(model, data, qq, vv, tau);
  };
  const VectorXd k1q = v, k1v = acc(q, v);
  const VectorXd k2q = v + 0.5 * h * k1v, k2v = acc(q + 0.5 * h * k1q, v + 0.5 * h * k1v);
  const VectorXd k3q = v + 0.5 * h * k2v, k3v = acc(q + 0.5 * h * k2q, v + 0.5 * h * k2v);
  const VectorXd k4q = v + h * k3v, k4v = acc(q + h * k3q, v + h * k3v);
  q += h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
  v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
}

// Largest joint-angle gap between ODE and RK4 of mrqp's forward dynamics at the same step.
double dynamicsGap(const Model& chain, double h, double duration, const VectorXd& q0,
                   const VectorXd& v0) {
  SimOptions opt;
  opt.ground = false;
  opt.timeStep = h;
  auto sim = makeOdeSimulator(opt);
  auto model = std::make_shared<const Model>(chain);
  const int e = sim->addEntity("chain", model, q0, v0, {});
  Data data(*model);
  VectorXd qRef = q0, vRef = v0, q, v;
  double gap = 0;
  const int n = static_cast<int>(std::lround(duration / h));
  for (int i = 0; i < n; ++i) {
    sim->step();
    rk4Step(*model, data, qRef, vRef, h);
    sim->state(e, q, v);
    gap = std::max(gap, (q - qRef).cwiseAbs().maxCoeff());
  }
  return gap;
}

TEST(Ode, PassivePendulumMatchesCoreForwardDynamics) {
  // A swing of about 0.2 rad around the equilibrium (near (0.11, 0.09, -0.11)): ODE's
  // first-order integrator lags by about h/2 times the joint rate, so at 1 ms the motion
  // must stay moderate to be compared to 1e-3 rad.
  const Vector3d q0(0.3, 0.05, -0.1), v0(0, 0, 0.3);
  EXPECT_LT(dynamicsGap(threeLinkPendulum(), 1e-3, 0.5, q0, v0), 1e-3);
}

TEST(Ode, PendulumConvergesToCoreForwardDynamicsOnLargeSwings) {
  // Joint rates up to 7 rad/s: the gap is the integrator's and halves with the step; a
  // mapping error (axis, placement, inertia) would leave a gap that does not vanish.
  const Vector3d q0(0.4, -0.3, 0.6), v0(0.0, 0.5, -0.3);
  const double coarse = dynamicsGap(threeLinkPendulum(), 2e-4, 0.5, q0, v0);
  const double fine = dynamicsGap(threeLinkPendulum(), 1e-4, 0.5, q0, v0);
  EXPECT_LT(fine, 1e-3);
  EXPECT_NEAR(coarse / fine, 2.0, 0.3);
}

// A slider along an oblique axis carrying a pendulum: the prismatic mapping.
Model sliderPendulum() {
  ModelBuilder b("slider_pendulum");
  b.setRoot("base", Inertia::zero(), false);
  JointSpec slide;
  slide.name = "slide";
  slide.kind = JointKind::Prismatic;
  slide.axis = Vector3d(0.9, 0.3, -0.3).normalized();
  slide.origin = SE3::fromRpyXyz(Vector3d(0.1, 0.2, -0.4), Vector3d(0, 0, 1.0));
  b.addLink("cart", "base", slide,
            Inertia(2.0, Vector3d(0.03, -0.02, 0.01),
                    Inertia::box(2.0, Vector3d(0.2, 0.1, 0.1)).inertiaAboutCom()));
  JointSpec swing;
  swing.name = "swing";
  swing.kind = JointKind::Continuous;
  swing.axis = Vector3d(0.1, 1, 0.2).normalized();
  swing.origin = SE3::fromRpyXyz(Vector3d::Zero(), Vector3d(0.05, 0, -0.05));
  b.addLink("bob", "cart", swing,
            Inertia(0.7, Vector3d(0, 0, -0.25),
                    Inertia::box(0.7, Vector3d(0.03, 0.03, 0.5)).inertiaAboutCom()));
  return b.build();
}

TEST(Ode, SliderPendulumMatchesCoreForwardDynamics) {
  const Eigen::Vector2d q0(0.1, 0.3), v0(0.2, 0.0);
  EXPECT_LT(dynamicsGap(sliderPendulum(), 1e-3, 0.3, q0, v0), 1e-3);
  // As for hinges, the remaining gap is the integrator's: it halves with the step.
  const double coarse = dynamicsGap(sliderPendulum(), 2e-4, 0.5, q0, v0);
  const double fine = dynamicsGap(sliderPendulum(), 1e-4, 0.5, q0, v0);
  EXPECT_NEAR(coarse / fine, 2.0, 0.3);
}

TEST(Ode, PassivePendulumKeepsItsEnergy) {
  SimOptions opt;
  opt.ground = false;
  auto sim = makeOdeSimulator(opt);
  auto model = std::make_shared<const Model>(threeLinkPendulum());
  VectorXd q0(3), v0(3);
  q0 << 1.3, 0.3, 0.3;  // dropped from 1.3 rad on the first joint: all three links swing
  v0 << 0.0, 0.0, 0.0;
  const int e = sim->addEntity("pendulum", model, q0, v0, {});
  Data data(*model);
  auto energy = [&](const VectorXd& qq, const VectorXd& vv) {
    return kineticEnergy(*model, data, qq, vv) + potentialEnergy(*model, data, qq);
  };
  const double e0 = energy(q0, v0);
  double maxDrift = 0, maxKinetic = 0;
  VectorXd q, v;
  for (int i = 0; i < 5000; ++i) {
    sim->step();
    sim->state(e, q, v);
    maxDrift = std::max(maxDrift, std::abs(energy(q, v) - e0));
    maxKinetic = std::max(maxKinetic, kineticEnergy(*model, data, q, v));
  }
  // Relative to the energy that swings between potential and kinetic: the absolute total
  // depends on where the potential's zero is.
  EXPECT_GT(maxKinetic, 0.8);
  EXPECT_LT(maxDrift, 0.02 * maxKinetic) << "drift " << maxDrift << " J of " << maxKinetic << " J";
}

// --- humanoid ----------------------------------------------------------------------------------

struct Standing {
  std::shared_ptr<const Model> model;
  VectorXd q0;
  int nj = 0;
};

// Half-sitting with the soles on z = 0.
Standing halfSittingOnGround() {
  Standing s;
  s.model = std::make_shared<const Model>(testing::loadHumanoid());
  const Model& m = *s.model;
  s.q0 = m.postureConfiguration("half_sitting");
  Data data(m);
  forwardKinematics(m, data, s.q0);
  updateFramePlacements(m, data);
  const double left =
      data.framePlacement(m.surface(m.surfaceId("LeftFoot")).frame).translation().z();
  const double right =
      data.framePlacement(m.surface(m.surfaceId("RightFoot")).frame).translation().z();
  EXPECT_NEAR(left, right, 1e-9);
  s.q0[2] -= left;
  s.nj = m.nv() - 6;
  return s;
}

int addStandingRobot(Simulator& sim, const Standing& s) {
  SimEntityOptions o;
  o.control = JointControl::Position;
  const int e = sim.addEntity("robot", s.model, s.q0, VectorXd::Zero(s.model->nv()), o);
  sim.setJointTargets(e, s.q0.tail(s.nj), VectorXd::Zero(s.nj));
  return e;
}

TEST(Ode, PositionControlledHumanoidStandsAtHalfSitting) {
  const Standing s = halfSittingOnGround();
  auto sim = makeOdeSimulator({});
  const int e = addStandingRobot(*sim, s);
  VectorXd q, v;
  double worstHeight = 0, worstTilt = 0;
  for (int i = 0; i < 3000; ++i) {
    sim->step();
    sim->state(e, q, v);
    worstHeight = std::max(worstHeight, std::abs(q[2] - s.q0[2]));
    worstTilt = std::max(worstTilt, tiltDegrees(q));
  }
  EXPECT_LT(worstHeight, 0.01);
  EXPECT_LT(worstTilt, 2.0);
  const double weight = s.model->totalMass() * kG;
  EXPECT_NEAR(summedContactForce(*sim, e).z(), weight, 0.03 * weight);
  // The servo holds the posture and its torques stay within the effort limits.
  EXPECT_LT((q.tail(s.nj) - s.q0.tail(s.nj)).cwiseAbs().maxCoeff(), 0.02);
  const VectorXd tau = sim->appliedTorques(e);
  ASSERT_EQ(tau.size(), s.nj);
  for (int j = 0; j < s.nj; ++j) {
    EXPECT_LE(std::abs(tau[j]), s.model->effortLimit()[6 + j] * (1 + 1e-9))
        << s.model->dofName(6 + j);
  }
  // The knees carry the body: they must be the ones working.
  const int knee = s.model->body(s.model->jointId("R_KNEE_P")).idxV - 6;
  EXPECT_GT(std::abs(tau[knee]), 5.0);

  // Joints with no contact below them (arms, neck, chest) hold exactly their subtree's
  // weight: the applied torques must be mrqp's gravity torques at the simulated state.
  const Model& m = *s.model;
  std::vector<bool> supports(static_cast<std::size_t>(m.numBodies()), false);
  for (const ContactReport& c : sim->contacts()) {
    ASSERT_EQ(c.entityA, e);
    for (int b = c.linkA; b > 0; b = m.body(b).parent) supports[static_cast<std::size_t>(b)] = true;
  }
  Data data(m);
  const VectorXd gravity = computeGeneralizedGravity(m, data, q);
  int checked = 0;
  for (int i = 2; i < m.numBodies(); ++i) {
    if (supports[static_cast<std::size_t>(i)]) continue;
    const int iv = m.body(i).idxV;
    EXPECT_NEAR(tau[iv - 6], gravity[iv], 0.01 * std::abs(gravity[iv]) + 1e-3) << m.dofName(iv);
    ++checked;
  }
  EXPECT_GE(checked, 16);
}

TEST(Ode, PushedHumanoidFalls) {
  const Standing s = halfSittingOnGround();
  auto sim = makeOdeSimulator({});
  const int e = addStandingRobot(*sim, s);
  VectorXd q, v;
  for (int i = 0; i < 200; ++i) sim->step();
  Vector6d push = Vector6d::Zero();
  push[0] = 500;  // N, forward, on the pelvis
  sim->setExternalWrench(e, 1, push);
  for (int i = 0; i < 300; ++i) sim->step();
  sim->setExternalWrench(e, 1, Vector6d::Zero());
  for (int i = 0; i < 1500; ++i) sim->step();
  sim->state(e, q, v);
  EXPECT_LT(q[2], s.q0[2] - 0.2) << "base height " << q[2];
  EXPECT_GT(q[0], s.q0[0] + 0.1);  // it went the way it was pushed
}

// --- spring hinge --------------------------------------------------------------------------------

TEST(Ode, SpringHingeReturnsToRestLikeCoreDynamics) {
  SimOptions opt;
  opt.ground = false;
  auto sim = makeOdeSimulator(opt);
  auto door = std::make_shared<const Model>(makeDoor("door", {}));
  SimEntityOptions o;
  o.control = JointControl::Passive;
  const double k = 20, d = 6, rest = 0.6;
  o.springStiffness = VectorXd::Constant(1, k);
  o.springDamping = VectorXd::Constant(1, d);
  o.springRest = VectorXd::Constant(1, rest);
  VectorXd q0 = VectorXd::Constant(1, 1.4);
  const int e = sim->addEntity("door", door, q0, VectorXd::Zero(1), o);

  // Reference: the same spring and damper (plus the model's own damping) in mrqp's dynamics.
  Data data(*door);
  const double damping = d + door->damping()[0];
  VectorXd qRef = q0, vRef = VectorXd::Zero(1), q, v;
  double minQ = 10, maxError = 0;
  const double h = sim->timeStep();
  for (int i = 0; i < 6000; ++i) {
    sim->step();
    sim->state(e, q, v);
    minQ = std::min(minQ, q[0]);
    if (i < 1000) {
      // One slow DoF: symplectic Euler at a tenth of the step is accurate enough here.
      for (int sub = 0; sub < 10; ++sub) {
        const VectorXd tau = VectorXd::Constant(1, -k * (qRef[0] - rest) - damping * vRef[0]);
        const VectorXd a = forwardDynamics(*door, data, qRef, vRef, tau);
        vRef += h / 10 * a;
        qRef += h / 10 * vRef;
      }
      maxError = std::max(maxError, std::abs(q[0] - qRef[0]));
      if (i == 200) {
        const double expected = -k * (q[0] - rest) - damping * v[0];
        EXPECT_NEAR(sim->appliedTorques(e)[0], expected, 0.02 * std::abs(expected) + 1e-3);
      }
    }
  }
  EXPECT_LT(maxError, 5e-3);
  EXPECT_LT(minQ, rest);  // underdamped: it swings through the rest position
  EXPECT_NEAR(q[0], rest, 5e-3);
  EXPECT_LT(std::abs(v[0]), 1e-2);
}

// --- friction ---------------------------------------------------------------------------------

// As in Bullet: a ball spinning on the ground has no torsional friction at its one contact
// point; a contact patch of radius a brakes it at (2/3) mu a m g over (2/5) m r^2.
TEST(Ode, ContactPatchRadiusBrakesASpinningBallAtTheTorsionalFrictionLimit) {
  const double a = 0.02;
  const testing::SpinResult r =
      testing::spinBallOnTheGround([](const SimOptions& o) { return makeOdeSimulator(o); }, a);
  EXPECT_GT(r.rateWithoutPatch, 9.9);
  const double expected = testing::expectedSpinDeceleration(a);
  EXPECT_NEAR(r.deceleration, expected, 0.05 * expected);
}

// --- torque control ---------------------------------------------------------------------------

TEST(Ode, CommandedTorquesSaturateAtTheEffortLimit) {
  // One link on a vertical hinge, without gravity: the saturated torque alone drives it.
  ModelBuilder b("arm");
  b.setRoot("base", Inertia::zero(), false);
  JointSpec j;
  j.name = "hinge";
  j.kind = JointKind::Revolute;
  j.axis = Vector3d::UnitZ();
  j.lower = -3;
  j.upper = 3;
  j.effort = 5;
  b.addLink("arm", "base", j,
            Inertia(2.0, Vector3d(0.2, 0, 0),
                    Inertia::box(2.0, Vector3d(0.4, 0.05, 0.05)).inertiaAboutCom()));
  auto model = std::make_shared<const Model>(b.build());
  SimOptions opt;
  opt.ground = false;
  opt.gravity.setZero();
  auto sim = makeOdeSimulator(opt);
  SimEntityOptions o;
  o.control = JointControl::Torque;
  const int e = sim->addEntity("arm", model, VectorXd::Zero(1), VectorXd::Zero(1), o);
  sim->setJointTorques(e, VectorXd::Constant(1, 1e6));
  for (int i = 0; i < 100; ++i) sim->step();
  EXPECT_DOUBLE_EQ(sim->appliedTorques(e)[0], 5.0);
  Data data(*model);
  const double expected = forwardDynamics(*model, data, VectorXd::Zero(1), VectorXd::Zero(1),
                                          VectorXd::Constant(1, 5.0))[0] *
                          sim->time();
  VectorXd q, v;
  sim->state(e, q, v);
  EXPECT_NEAR(v[0], expected, 1e-3 * expected);  // the hinge drifts a little while spinning
  sim->setJointTorques(e, VectorXd::Constant(1, -2.0));
  sim->step();
  EXPECT_DOUBLE_EQ(sim->appliedTorques(e)[0], -2.0);
}

// --- determinism
// ----------------------------------------------------------------------------------

struct Snapshot {
  VectorXd qRobot, vRobot, qBox, vBox;
  std::vector<ContactReport> contacts;
};

Snapshot runScene(const Standing& s) {
  auto sim = makeOdeSimulator({});
  const int robot = addStandingRobot(*sim, s);
  BoxParams bp;
  bp.mass = 3;
  auto box = std::make_shared<const Model>(makeBox("box", bp));
  VectorXd qb(7);
  qb << 0.8, 0.05, 0.4, 0.1, 0.05, 0, 1;
  qb.segment<4>(3).normalize();
  const int b = sim->addEntity("box", box, qb, VectorXd::Zero(6), {});
  Vector6d push = Vector6d::Zero();
  push[1] = 150;
  for (int i = 0; i < 400; ++i) {
    if (i == 100) sim->setExternalWrench(robot, 1, push);
    if (i == 200) sim->setExternalWrench(robot, 1, Vector6d::Zero());
    sim->step();
  }
  Snapshot out;
  sim->state(robot, out.qRobot, out.vRobot);
  sim->state(b, out.qBox, out.vBox);
  out.contacts = sim->contacts();
  return out;
}

TEST(Ode, IdenticalRunsGiveBitIdenticalStates) {
  const Standing s = halfSittingOnGround();
  const Snapshot a = runScene(s);
  const Snapshot b = runScene(s);
  EXPECT_TRUE(a.qRobot == b.qRobot);
  EXPECT_TRUE(a.vRobot == b.vRobot);
  EXPECT_TRUE(a.qBox == b.qBox);
  EXPECT_TRUE(a.vBox == b.vBox);
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t k = 0; k < a.contacts.size(); ++k) {
    EXPECT_TRUE(a.contacts[k].force == b.contacts[k].force);
    EXPECT_TRUE(a.contacts[k].point == b.contacts[k].point);
  }
  // The scene did something: the box fell onto the ground.
  EXPECT_LT(a.qBox[2], 0.2);
}

// ODE reports a broken invariant (here: a body spun so fast that its attitude cannot be
// normalized after the step) through its debug handler, which would abort the process: the
// step throws a named Error instead, the simulator refuses to step again, and it is
// destroyed without tripping ODE's checks. A second simulator then works as usual.
TEST(Ode, ADivergedStepThrowsANamedErrorAndTheProcessCarriesOn) {
  {
    auto sim = makeOdeSimulator({});
    BoxParams params;
    auto box = std::make_shared<const Model>(makeBox("box", params));
    VectorXd q0(7), v0(6);
    q0 << 0, 0, 1.0, 0, 0, 0, 1;
    v0 << 0, 0, 0, 1e308, 1e308, 1e308;
    sim->addEntity("box", box, q0, v0, {});
    try {
      for (int i = 0; i < 10; ++i) sim->step();
      ADD_FAILURE() << "no error from a diverged step";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("ODE internal error"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("diverged"), std::string::npos) << e.what();
    }
    EXPECT_THROW(sim->step(), Error);
  }
  auto sim = makeOdeSimulator({});
  auto box = std::make_shared<const Model>(makeBox("box", {}));
  VectorXd q0(7);
  q0 << 0, 0, 1.0, 0, 0, 0, 1;
  const int e = sim->addEntity("box", box, q0, VectorXd::Zero(6), {});
  for (int i = 0; i < 100; ++i) sim->step();
  VectorXd q, v;
  sim->state(e, q, v);
  EXPECT_TRUE(q.allFinite());
  EXPECT_LT(q[2], 1.0);  // falling
}

}  // namespace
}  // namespace mrqp
