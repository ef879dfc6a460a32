// The object_inertia estimator on exact data: a box tumbling with changing linear and angular
// accelerations, the hands' wrench computed from its Newton-Euler equations with known
// inertial parameters. The ten parameters (mass, CoM, rotational inertia) are recovered;
// without rotation the inertia is not excited and stays the prior's, scaled with the mass.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "allocation_counter.hpp"
#include "mrqp/control/estimator.hpp"
#include "mrqp/control/world.hpp"
#include "mrqp/error.hpp"
#include "mrqp/model/objects.hpp"
#include "mrqp/plugin/registry.hpp"

namespace mrqp {
namespace {

PluginRegistry& registry() {
  static PluginRegistry r;
  static const bool loaded = (r.load("estimators"), true);
  (void)loaded;
  return r;
}

struct Fixture {
  World world;
  std::unique_ptr<InertiaEstimator> estimator;

  explicit Fixture(double believedMass, const std::string& extra = "") {
    BoxParams p;
    p.size = Eigen::Vector3d(0.3, 0.2, 0.25);
    p.mass = believedMass;
    world.addEntity(
        Entity("box", std::make_shared<const Model>(makeBox("box", p)), EntityKind::Object));
    estimator = registry().createEstimator(
        ConfigNode::loadString("type: object_inertia\nobject: box\n" + extra, "est.yaml"),
        EstimatorContext{&world, 0.005});
  }
};

// Feeds `ticks` observations of a body of inertia `truth` moving with the given world-frame
// angular and linear accelerations (functions of time). Returns the last publication.
template <class Alpha, class Accel>
void feed(InertiaEstimator& est, const Inertia& truth, int ticks, Alpha alpha, Accel accel) {
  const double dt = 0.005;
  const Eigen::Vector3d g(0, 0, -9.81);
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p(0.4, 0, 0.8), v = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
  std::vector<SensedForce> forces(3);
  for (int k = 0; k < ticks; ++k) {
    const double t = k * dt;
    const Eigen::Vector3d dw = k ? alpha(t) : Eigen::Vector3d::Zero();
    const Eigen::Vector3d a = k ? accel(t) : Eigen::Vector3d::Zero();
    w += dw * dt;
    v += a * dt;
    R = exp3(w * dt) * R;
    p += v * dt;
    // Newton-Euler about the frame origin, world axes, with the accelerations the estimator
    // will difference out of the twists.
    const Eigen::Vector3d c = R * truth.com();
    const Eigen::Matrix3d Io = R * truth.inertiaAboutOrigin() * R.transpose();
    const double m = truth.mass();
    const Eigen::Vector3d f = m * (a - g) + m * (dw.cross(c) + w.cross(w.cross(c)));
    const Eigen::Vector3d tau = Io * dw + w.cross(Io * w) + (m * c).cross(a - g);
    // As three forces: f at the origin, and a couple of two opposite forces giving tau.
    const Eigen::Vector3d arm =
        (tau.norm() > 0 ? tau.normalized() : Eigen::Vector3d::UnitZ()).unitOrthogonal() * 0.1;
    const Eigen::Vector3d pushing = tau.cross(arm) / (2 * arm.squaredNorm());
    forces[0] = {f, p};
    forces[1] = {pushing, p + arm};
    forces[2] = {-pushing, p - arm};
    ObjectObservation o;
    o.time = t;
    o.pose = SE3(R, p);
    o.twist << R.transpose() * v, R.transpose() * w;
    o.forces = forces;
    o.held = true;
    est.observe(o);
  }
}

TEST(ObjectInertiaEstimator, RecoversAllTenParametersFromATumblingBox) {
  Fixture fx(0.35, "torque_std: 0.05\n");
  Eigen::Matrix3d Ic;
  Ic << 0.09, 0.01, -0.005, 0.01, 0.12, 0.002, -0.005, 0.002, 0.07;
  const Inertia truth(6.0, Eigen::Vector3d(0.03, -0.02, 0.05), Ic);
  feed(
      *fx.estimator, truth, 600,
      [](double t) {
        return Eigen::Vector3d(2 * std::sin(3 * t), 1.5 * std::cos(2 * t), std::sin(5 * t + 1));
      },
      [](double t) {
        return Eigen::Vector3d(std::sin(4 * t), std::cos(3 * t), 0.5 * std::sin(t));
      });
  const InertiaEstimate& b = fx.estimator->belief();
  EXPECT_NEAR(b.inertia.mass(), 6.0, 1e-3);
  EXPECT_LT((b.inertia.com() - truth.com()).norm(), 1e-3) << b.inertia.com().transpose();
  EXPECT_TRUE(b.inertiaEstimated);
  EXPECT_LT((b.inertia.inertiaAboutCom() - Ic).norm(), 2e-3) << b.inertia.inertiaAboutCom();
  EXPECT_EQ(b.samples, 599);
}

TEST(ObjectInertiaEstimator, WithoutRotationTheInertiaIsThePriorsScaledWithTheMass) {
  Fixture fx(0.5);
  const Inertia prior = fx.world.entity(0).model().body(1).inertia;
  const Inertia truth(4.0, Eigen::Vector3d(0, 0.04, 0), prior.inertiaAboutCom() * 8);
  feed(
      *fx.estimator, truth, 300, [](double) { return Eigen::Vector3d::Zero(); },
      [](double t) { return Eigen::Vector3d(0, 0, 0.3 * std::sin(2 * t)); });
  const InertiaEstimate& b = fx.estimator->belief();
  EXPECT_NEAR(b.inertia.mass(), 4.0, 1e-3);
  EXPECT_NEAR(b.inertia.com().y(), 0.04, 1e-3);
  EXPECT_FALSE(b.inertiaEstimated);
  EXPECT_LT(
      (b.inertia.inertiaAboutCom() - prior.inertiaAboutCom() * (b.inertia.mass() / 0.5)).norm(),
      1e-9);
  // The uncertainty shrinks with the data.
  EXPECT_LT(b.massStd, 0.05);
}

TEST(ObjectInertiaEstimator, NothingIsLearntWhileNotHeldOrResting) {
  Fixture fx(0.35);
  ObjectObservation o;
  std::vector<SensedForce> forces{{Eigen::Vector3d(0, 0, 50), Eigen::Vector3d(0.4, 0, 0.8)}};
  o.forces = forces;
  o.pose = SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.4, 0, 0.8));
  for (int k = 0; k < 100; ++k) {
    o.time = k * 0.005;
    o.held = k % 2 == 0;
    o.plannedSupported = true;  // the plan still rests it on the floor
    o.sensedSupported = true;
    EXPECT_FALSE(fx.estimator->observe(o));
  }
  EXPECT_EQ(fx.estimator->belief().samples, 0);
  EXPECT_DOUBLE_EQ(fx.estimator->belief().inertia.mass(), 0.35);
}

// Resting observations with the hands carrying `up` newtons, one every 5 ms from t = 0; the
// times at which the estimator asked the QP to take a new mass.
std::vector<double> restingLift(InertiaEstimator& est, double up, int ticks) {
  ObjectObservation o;
  std::vector<SensedForce> forces{{Eigen::Vector3d(0, 0, up), Eigen::Vector3d(0.4, 0, 0.8)}};
  o.forces = forces;
  o.pose = SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.4, 0, 0.8));
  o.held = true;
  o.sensedSupported = true;
  std::vector<double> published;
  for (int k = 0; k < ticks; ++k) {
    o.time = k * 0.005;
    if (est.observe(o)) published.push_back(o.time);
  }
  return published;
}

TEST(ObjectInertiaEstimator, APlannedLiftThatLeavesTheObjectRestingRaisesTheMass) {
  Fixture fx(0.35, "probe_gain: 1.5\nprobe_period: 0.05\n");
  // The hands carry 20 N up and the 0.35 kg object stays resting for 0.05 s: it weighs more
  // than 2.04 kg. Then its belief (3.06 kg) is more than they carry: no second probe.
  const std::vector<double> t = restingLift(*fx.estimator, 20, 40);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR(t[0], 0.055, 1e-9);  // the first observation only starts the differences
  EXPECT_NEAR(fx.estimator->belief().inertia.mass(), 1.5 * 20 / 9.81, 1e-9);
}

TEST(ObjectInertiaEstimator, HandsTakingUpTheWeightOfALightObjectDoNotProbe) {
  // 8 kg believed, the hands carrying 60 N of its 78 N while it is still resting: they are
  // taking its weight up, which says nothing against the belief.
  Fixture fx(8.0);
  EXPECT_TRUE(restingLift(*fx.estimator, 60, 100).empty());
  EXPECT_DOUBLE_EQ(fx.estimator->belief().inertia.mass(), 8.0);
}

// The estimator runs inside the control loop: its observations and the publication of a new
// inertia into the entity (two alternating models, as the run's observer does) allocate
// nothing.
TEST(ObjectInertiaEstimator, ObservingAndPublishingAllocateNothing) {
  Fixture fx(0.35);
  Entity& box = fx.world.entity(0);
  std::shared_ptr<Model> models[2] = {std::make_shared<Model>(box.model()),
                                      std::make_shared<Model>(box.model())};
  const Inertia truth(3.0, Eigen::Vector3d(0, 0.02, 0), Eigen::Matrix3d::Identity() * 0.03);
  feed(
      *fx.estimator, truth, 10, [](double) { return Eigen::Vector3d::Zero(); },
      [](double) { return Eigen::Vector3d::Zero(); });  // warm up
  long allocations = 0;
  {
    testing::AllocationCounter counter;
    feed(
        *fx.estimator, truth, 200, [](double t) { return Eigen::Vector3d(std::sin(t), 0, 0); },
        [](double t) { return Eigen::Vector3d(0, 0, std::cos(t)); });
    for (int k = 0; k < 50; ++k) {
      std::shared_ptr<Model>& m = models[k % 2];
      m->setBodyInertia(1, fx.estimator->belief().inertia);
      box.setModel(m);
    }
    allocations = counter.count();
  }
  // feed's own three-force vector is made before the loop; nothing else may allocate.
  EXPECT_EQ(allocations, 1);
  EXPECT_NEAR(box.mass(), 3.0, 1e-3);
  EXPECT_THROW(models[0]->setBodyInertia(0, truth), ModelError);
  // A replacement must have the entity's structure.
  EXPECT_THROW(box.setModel(nullptr), Error);
  EXPECT_THROW(box.setModel(std::make_shared<const Model>(makeDoor("door", DoorParams{}))), Error);
}

}  // namespace
}  // namespace mrqp
