// Physics identities of the rigid-body algorithms, checked at random states on the
// project's humanoid, on JVRC-1 (when ../shared is present) and on random trees.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "allocation_counter.hpp"
#include "mrqp/model/algorithms.hpp"
#include "mrqp/model/urdf.hpp"
#include "test_models.hpp"

namespace mrqp {
namespace {

enum class Which { Humanoid, Jvrc1, RandomFloating, RandomFixed };

std::string toName(Which w) {
  switch (w) {
    case Which::Humanoid:
      return "Humanoid";
    case Which::Jvrc1:
      return "Jvrc1";
    case Which::RandomFloating:
      return "RandomFloating";
    case Which::RandomFixed:
      return "RandomFixed";
  }
  return "Unknown";
}
std::string whichName(const ::testing::TestParamInfo<Which>& info) {
  return toName(info.param);
}
// gtest prints parameters in test names; a name reads better than raw bytes.
void PrintTo(Which w, std::ostream* os) {
  *os << toName(w);
}

class Dynamics : public ::testing::TestWithParam<Which> {
 protected:
  void SetUp() override {
    std::mt19937 rng(7);
    switch (GetParam()) {
      case Which::Humanoid:
        model_ = testing::loadHumanoid();
        break;
      case Which::Jvrc1: {
        auto p = testing::jvrc1Urdf();
        if (!p) GTEST_SKIP() << testing::sharedDataSkipReason();
        model_ = loadUrdf(*p);
        break;
      }
      case Which::RandomFloating:
        model_ = testing::randomTree(rng, 25, true);
        break;
      case Which::RandomFixed:
        model_ = testing::randomTree(rng, 12, false);
        break;
    }
  }

  // A random state: configuration within limits, velocities and accelerations ~ N(0, 1).
  void randomState(std::mt19937& rng, Eigen::VectorXd& q, Eigen::VectorXd& v,
                   Eigen::VectorXd& a) const {
    std::normal_distribution<double> g(0, 1);
    q = randomConfiguration(model_, rng);
    v = Eigen::VectorXd::NullaryExpr(model_.nv(), [&] { return g(rng); });
    a = Eigen::VectorXd::NullaryExpr(model_.nv(), [&] { return g(rng); });
  }

  Model model_;
  static constexpr int kStates = 100;
};

TEST_P(Dynamics, MassMatrixIsSymmetricPositiveDefinite) {
  Data data(model_);
  std::mt19937 rng(1);
  Eigen::VectorXd q, v, a;
  for (int s = 0; s < kStates; ++s) {
    randomState(rng, q, v, a);
    const Eigen::MatrixXd& M = crba(model_, data, q);
    ASSERT_LE((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-12 * M.cwiseAbs().maxCoeff());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M);
    ASSERT_GT(es.eigenvalues().minCoeff(), 0.0) << "state " << s;
  }
}

TEST_P(Dynamics, InverseDynamicsEqualsMassMatrixTimesAccelerationPlusNonlinearEffects) {
  Data data(model_);
  std::mt19937 rng(2);
  Eigen::VectorXd q, v, a;
  for (int s = 0; s < kStates; ++s) {
    randomState(rng, q, v, a);
    const Eigen::VectorXd tau = rnea(model_, data, q, v, a);
    const Eigen::VectorXd nle = nonLinearEffects(model_, data, q, v);
    const Eigen::MatrixXd M = crba(model_, data, q);
    const Eigen::VectorXd rhs = M * a + nle;
    ASSERT_LE((tau - rhs).norm(), 1e-9 * std::max(1.0, tau.norm())) << "state " << s;
    // Gravity torques are the nonlinear effects at rest.
    const Eigen::VectorXd g = computeGeneralizedGravity(model_, data, q);
    const Eigen::VectorXd nle0 =
        nonLinearEffects(model_, data, q, Eigen::VectorXd::Zero(model_.nv()));
    ASSERT_LE((g - nle0).norm(), 1e-9 * std::max(1.0, g.norm()));
  }
}

TEST_P(Dynamics, ForwardDynamicsInvertsInverseDynamics) {
  Data data(model_);
  std::mt19937 rng(3);
  Eigen::VectorXd q, v, a;
  for (int s = 0; s < kStates; ++s) {
    randomState(rng, q, v, a);
    const Eigen::VectorXd tau = rnea(model_, data, q, v, a);
    const Eigen::VectorXd qdd = forwardDynamics(model_, data, q, v, tau);
    ASSERT_LE((qdd - a).norm(), 1e-8 * std::max(1.0, a.norm())) << "state " << s;
  }
}

// Random torques of the size the joints see: N(0, 20).
Eigen::VectorXd randomTorques(std::mt19937& rng, int nv) {
  std::normal_distribution<double> g(0, 20);
  return Eigen::VectorXd::NullaryExpr(nv, [&] { return g(rng); });
}

// The articulated-body algorithm against the mass-matrix route, each on its own Data.
void expectAbaMatchesCrba(const Model& model, int states, unsigned seed) {
  Data dAba(model), dCrba(model);
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  double worst = 0;
  for (int s = 0; s < states; ++s) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd v = Eigen::VectorXd::NullaryExpr(model.nv(), [&] { return g(rng); });
    const Eigen::VectorXd tau = randomTorques(rng, model.nv());
    const Eigen::VectorXd& ref = forwardDynamicsCrba(model, dCrba, q, v, tau);
    const Eigen::VectorXd qdd = aba(model, dAba, q, v, tau);
    worst = std::max(worst, (qdd - ref).norm() / ref.norm());
    ASSERT_LE((qdd - ref).norm(), 1e-9 * ref.norm()) << "state " << s;
    const Eigen::VectorXd& fd = forwardDynamics(model, dAba, q, v, tau);
    ASSERT_EQ(&fd, &dAba.qdd());
    ASSERT_TRUE(fd == qdd) << "forwardDynamics is aba";
  }
  ::testing::Test::RecordProperty("worst_relative_difference", fmt::format("{:.1e}", worst));
}

TEST_P(Dynamics, AbaAgreesWithForwardDynamicsThroughTheMassMatrix) {
  expectAbaMatchesCrba(model_, 4 * kStates, 11);
}

TEST_P(Dynamics, AbaSatisfiesTheEquationsOfMotion) {
  Data data(model_);
  std::mt19937 rng(12);
  Eigen::VectorXd q, v, a;
  for (int s = 0; s < kStates; ++s) {
    randomState(rng, q, v, a);
    const Eigen::VectorXd tau = randomTorques(rng, model_.nv());
    const Eigen::VectorXd qdd = aba(model_, data, q, v, tau);
    const Eigen::VectorXd nle = nonLinearEffects(model_, data, q, v);
    const Eigen::MatrixXd& M = crba(model_, data, q);
    ASSERT_LE((M * qdd + nle - tau).norm(), 1e-9 * std::max(1.0, tau.norm())) << "state " << s;
    // And the inverse dynamics of its result gives the torques back.
    ASSERT_LE((rnea(model_, data, q, v, qdd) - tau).norm(), 1e-9 * std::max(1.0, tau.norm()));
  }
}

TEST_P(Dynamics, AbaLeavesThePlacementsAndTwistsOfForwardKinematics) {
  Data data(model_), fk(model_);
  std::mt19937 rng(13);
  Eigen::VectorXd q, v, a;
  randomState(rng, q, v, a);
  aba(model_, data, q, v, randomTorques(rng, model_.nv()));
  forwardKinematics(model_, fk, q, v);
  for (int i = 1; i < model_.numBodies(); ++i) {
    EXPECT_TRUE(data.bodyPlacement(i).isApprox(fk.bodyPlacement(i), 1e-14)) << "body " << i;
    EXPECT_LE((data.bodyVelocity(i) - fk.bodyVelocity(i)).norm(), 1e-14) << "body " << i;
  }
}

TEST_P(Dynamics, AbaAllocatesNothing) {
  Data data(model_);
  std::mt19937 rng(14);
  Eigen::VectorXd q, v, a;
  randomState(rng, q, v, a);
  const Eigen::VectorXd tau = randomTorques(rng, model_.nv());
  aba(model_, data, q, v, tau);
  {
    testing::AllocationCounter probe;  // the counter is live in this binary
    const Eigen::VectorXd e = Eigen::VectorXd::Zero(10);
    ASSERT_EQ(probe.count(), 1);
  }
  testing::AllocationCounter counter;
  for (int s = 0; s < 10; ++s) {
    aba(model_, data, q, v, tau);
    forwardDynamics(model_, data, q, v, tau);
  }
  EXPECT_EQ(counter.count(), 0);
}

// A fixed-base arm with every joint kind: along each frame axis (revolute, prismatic,
// continuous), about negative and oblique axes, with turned joint frames and offset CoMs.
Model armWithEveryJointKind() {
  ModelBuilder b("arm_every_joint_kind");
  b.setRoot("base", Inertia::box(5, Eigen::Vector3d(0.3, 0.3, 0.1)), false);
  const std::vector<std::pair<JointKind, Eigen::Vector3d>> joints{
      {JointKind::Revolute, Eigen::Vector3d::UnitZ()},
      {JointKind::Revolute, Eigen::Vector3d::UnitY()},
      {JointKind::Prismatic, Eigen::Vector3d::UnitX()},
      {JointKind::Continuous, Eigen::Vector3d::UnitX()},
      {JointKind::Prismatic, Eigen::Vector3d::UnitY()},
      {JointKind::Revolute, -Eigen::Vector3d::UnitY()},
      {JointKind::Prismatic, Eigen::Vector3d::UnitZ()},
      {JointKind::Revolute, Eigen::Vector3d(1, 2, -1).normalized()},
      {JointKind::Prismatic, Eigen::Vector3d(-1, 1, 3).normalized()},
      {JointKind::Continuous, Eigen::Vector3d(0, 1, 1).normalized()},
  };
  std::string parent = "base";
  for (std::size_t i = 0; i < joints.size(); ++i) {
    JointSpec j;
    j.name = "joint" + std::to_string(i);
    j.kind = joints[i].first;
    j.axis = joints[i].second;
    j.origin = SE3::fromRpyXyz(Eigen::Vector3d(0.1 * i, -0.2, 0.3), Eigen::Vector3d(0, 0.05, 0.2));
    if (j.kind == JointKind::Prismatic) {
      j.lower = -0.1;
      j.upper = 0.1;
    } else if (j.kind == JointKind::Revolute) {
      j.lower = -2;
      j.upper = 2;
    }
    const Inertia box = Inertia::box(2.0 - 0.1 * i, Eigen::Vector3d(0.05, 0.06, 0.2));
    const std::string link = "link" + std::to_string(i);
    b.addLink(link, parent, j,
              Inertia(box.mass(), Eigen::Vector3d(0.01, -0.02, 0.1), box.inertiaAboutCom()));
    parent = link;
  }
  return b.build();
}

TEST(Aba, AgreesWithTheMassMatrixRouteOnAFixedBaseArmWithEveryJointKind) {
  const Model model = armWithEveryJointKind();
  for (auto t : {JointType::RevoluteX, JointType::RevoluteY, JointType::RevoluteZ,
                 JointType::Revolute, JointType::PrismaticX, JointType::PrismaticY,
                 JointType::PrismaticZ, JointType::Prismatic}) {
    EXPECT_TRUE(std::any_of(model.bodies().begin(), model.bodies().end(),
                            [&](const Body& b) { return b.jointType == t; }));
  }
  expectAbaMatchesCrba(model, 400, 15);
  expectAbaMatchesCrba(testing::pendulumChain(7), 100, 16);
}

// A free body: the base's acceleration is gravity plus the applied wrench through its inertia.
TEST(Aba, FreeBodyFallsWithGravity) {
  const Model model = testing::ball(2.0, 0.1);
  Data data(model);
  Eigen::VectorXd q = model.neutralConfiguration(), v = Eigen::VectorXd::Zero(6);
  const Eigen::VectorXd& qdd = aba(model, data, q, v, Eigen::VectorXd::Zero(6));
  EXPECT_LE((qdd.head<3>() - model.gravity()).norm(), 1e-14);
  EXPECT_LE(qdd.tail<3>().norm(), 1e-14);
}

// World placement of frame f at q, from scratch.
SE3 framePose(const Model& model, Data& data, const Eigen::VectorXd& q, int f) {
  forwardKinematics(model, data, q);
  return updateFramePlacement(model, data, f);
}

TEST_P(Dynamics, FrameJacobiansMatchFiniteDifferencesOfKinematics) {
  Data data(model_), fd(model_);
  std::mt19937 rng(4);
  Eigen::VectorXd q, v, a;
  Matrix6Xd J(6, model_.nv()), Jl(6, model_.nv());
  const double h = 1e-6;
  double worst = 0;
  for (int s = 0; s < kStates; ++s) {
    randomState(rng, q, v, a);
    computeJointJacobians(model_, data, q);
    updateFramePlacements(model_, data);
    for (int f = 0; f < static_cast<int>(model_.frames().size()); ++f) {
      frameJacobian(model_, data, f, ReferenceFrame::LocalWorldAligned, J);
      frameJacobian(model_, data, f, ReferenceFrame::Local, Jl);
      const Eigen::Matrix3d R = data.framePlacement(f).rotation();
      for (int k = 0; k < model_.nv(); ++k) {
        Eigen::VectorXd dv = Eigen::VectorXd::Zero(model_.nv());
        dv[k] = h;
        const SE3 Mp = framePose(model_, fd, integrate(model_, q, dv), f);
        const SE3 Mm = framePose(model_, fd, integrate(model_, q, -dv), f);
        Vector6d col;
        col.head<3>() = (Mp.translation() - Mm.translation()) / (2 * h);
        col.tail<3>() = log3(Mp.rotation() * Mm.rotation().transpose()) / (2 * h);
        worst = std::max(worst, (J.col(k) - col).cwiseAbs().maxCoeff());
        Vector6d local;
        local << R.transpose() * col.head<3>(), R.transpose() * col.tail<3>();
        worst = std::max(worst, (Jl.col(k) - local).cwiseAbs().maxCoeff());
      }
    }
    if (s >= 20 && model_.frames().size() > 40) break;  // the large models: 20 states suffice
  }
  EXPECT_LE(worst, 1e-6);
}

TEST_P(Dynamics, FrameVelocityIsJacobianTimesVelocity) {
  Data data(model_);
  std::mt19937 rng(5);
  Eigen::VectorXd q, v, a;
  Matrix6Xd J(6, model_.nv());
  for (int s = 0; s < kStates; ++s) {
    randomState(rng, q, v, a);
    forwardKinematics(model_, data, q, v);
    computeJointJacobians(model_, data);
    for (int f = 0; f < static_cast<int>(model_.frames().size()); ++f) {
      for (auto rf : {ReferenceFrame::LocalWorldAligned, ReferenceFrame::Local}) {
        updateFramePlacement(model_, data, f);
        frameJacobian(model_, data, f, rf, J);
        const Vector6d jv = J * v;
        ASSERT_LE((frameVelocity(model_, data, f, rf) - jv).norm(), 1e-10 * (1 + jv.norm()));
      }
    }
  }
}

TEST_P(Dynamics, BiasAccelerationMatchesFiniteDifferenceOfJacobianTimesVelocity) {
  Data data(model_), fd(model_);
  std::mt19937 rng(6);
  Eigen::VectorXd q, v, a;
  Matrix6Xd Jp(6, model_.nv()), Jm(6, model_.nv());
  const double h = 1e-6;
  double worst = 0;
  for (int s = 0; s < kStates; ++s) {
    randomState(rng, q, v, a);
    forwardKinematics(model_, data, q, v, Eigen::VectorXd::Zero(model_.nv()));
    const Eigen::VectorXd qp = integrate(model_, q, h * v), qm = integrate(model_, q, -h * v);
    for (int f = 0; f < static_cast<int>(model_.frames().size()); ++f) {
      computeJointJacobians(model_, fd, qp);
      frameJacobian(model_, fd, f, ReferenceFrame::LocalWorldAligned, Jp);
      computeJointJacobians(model_, fd, qm);
      frameJacobian(model_, fd, f, ReferenceFrame::LocalWorldAligned, Jm);
      const Vector6d fdiff = (Jp * v - Jm * v) / (2 * h);
      const Vector6d bias =
          frameClassicalAcceleration(model_, data, f, ReferenceFrame::LocalWorldAligned);
      worst = std::max(worst, (bias - fdiff).cwiseAbs().maxCoeff() / (1 + fdiff.norm()));
    }
  }
  EXPECT_LE(worst, 1e-6);
}

TEST_P(Dynamics, CenterOfMassJacobianAndBiasMatchFiniteDifferences) {
  Data data(model_), fd(model_);
  std::mt19937 rng(8);
  Eigen::VectorXd q, v, a;
  const double h = 1e-6;
  double worstJ = 0, worstBias = 0, worstVel = 0;
  for (int s = 0; s < kStates; ++s) {
    randomState(rng, q, v, a);
    const Matrix3Xd Jc = jacobianCenterOfMass(model_, data, q);
    for (int k = 0; k < model_.nv(); ++k) {
      Eigen::VectorXd dv = Eigen::VectorXd::Zero(model_.nv());
      dv[k] = h;
      const Eigen::Vector3d cp = centerOfMass(model_, fd, integrate(model_, q, dv));
      const Eigen::Vector3d cm = centerOfMass(model_, fd, integrate(model_, q, -dv));
      worstJ = std::max(worstJ, (Jc.col(k) - (cp - cm) / (2 * h)).cwiseAbs().maxCoeff());
    }
    centerOfMass(model_, data, q, v, Eigen::VectorXd::Zero(model_.nv()));
    worstVel = std::max(worstVel, (data.comVelocity() - Jc * v).norm());
    const Eigen::Vector3d bias = data.comAcceleration();
    const Eigen::Vector3d jp = jacobianCenterOfMass(model_, fd, integrate(model_, q, h * v)) * v;
    const Eigen::Vector3d jm = jacobianCenterOfMass(model_, fd, integrate(model_, q, -h * v)) * v;
    worstBias = std::max(worstBias, (bias - (jp - jm) / (2 * h)).norm() / (1 + bias.norm()));
  }
  EXPECT_LE(worstJ, 1e-6);
  EXPECT_LE(worstVel, 1e-10);
  EXPECT_LE(worstBias, 1e-6);
}

TEST_P(Dynamics, ComputeAllTermsAgreesWithTheSeparateAlgorithms) {
  Data all(model_), one(model_);
  std::mt19937 rng(9);
  Eigen::VectorXd q, v, a;
  for (int s = 0; s < 10; ++s) {
    randomState(rng, q, v, a);
    computeAllTerms(model_, all, q, v);
    EXPECT_LE((all.massMatrix() - crba(model_, one, q)).norm(),
              1e-12 * (1 + one.massMatrix().norm()));
    EXPECT_LE((all.nonLinearEffects() - nonLinearEffects(model_, one, q, v)).norm(),
              1e-12 * (1 + one.nonLinearEffects().norm()));
    EXPECT_LE((all.comJacobian() - jacobianCenterOfMass(model_, one, q)).norm(), 1e-12);
    centerOfMass(model_, one, q, v, Eigen::VectorXd::Zero(model_.nv()));
    EXPECT_LE((all.comAcceleration() - one.comAcceleration()).norm(),
              1e-12 * (1 + one.comAcceleration().norm()));
  }
}

TEST_P(Dynamics, IntegrateAndDifferenceAreInverse) {
  std::mt19937 rng(10);
  Eigen::VectorXd q, v, a, d;
  for (int s = 0; s < kStates; ++s) {
    randomState(rng, q, v, a);
    const Eigen::VectorXd q1 = integrate(model_, q, 0.3 * v);
    difference(model_, q, q1, d);
    ASSERT_LE((d - 0.3 * v).norm(), 1e-9 * (1 + v.norm()));
  }
}

// Static torques by virtual work: along any motion the supports allow (J dq = 0), the torques
// do the work gravity does, tau . dq = dV/de (V the potential energy, by central differences).
// On one frame or two (a floating base), or none (a fixed base needs no support).
TEST_P(Dynamics, StaticTorquesDoGravitysWorkAlongTheMotionsTheSupportsAllow) {
  Data data(model_), fd(model_);
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(model_.frames().size()) - 1);
  Eigen::VectorXd q, v, a;
  const double h = 1e-6;
  double worst = 0, scale = 0;
  int checked = 0;
  for (int s = 0; s < 10; ++s) {
    randomState(rng, q, v, a);
    std::vector<int> frames;
    if (model_.hasFloatingBase())
      for (int k = 0; k < 1 + s % 2; ++k) frames.push_back(pick(rng));
    const Eigen::VectorXd tau = staticTorques(model_, data, q, frames);
    ASSERT_EQ(tau.size(), model_.nv());
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6 * static_cast<int>(frames.size()), model_.nv());
    computeJointJacobians(model_, data, q);
    updateFramePlacements(model_, data);
    Matrix6Xd Jf(6, model_.nv());
    for (std::size_t k = 0; k < frames.size(); ++k) {
      frameJacobian(model_, data, frames[k], ReferenceFrame::LocalWorldAligned, Jf);
      J.middleRows<6>(6 * static_cast<int>(k)) = Jf;
    }
    const Eigen::MatrixXd free =
        frames.empty() ? Eigen::MatrixXd(Eigen::MatrixXd::Identity(model_.nv(), model_.nv()))
                       : Eigen::MatrixXd(Eigen::FullPivLU<Eigen::MatrixXd>(J).kernel());
    for (int c = 0; c < free.cols(); ++c) {
      const Eigen::VectorXd dq = free.col(c).normalized();
      const double dV = (potentialEnergy(model_, fd, integrate(model_, q, h * dq)) -
                         potentialEnergy(model_, fd, integrate(model_, q, -h * dq))) /
                        (2 * h);
      worst = std::max(worst, std::abs(tau.dot(dq) - dV));
      scale = std::max(scale, std::abs(dV));
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
  EXPECT_GT(scale, 1e-3);  // gravity did work along some of them
  EXPECT_LE(worst, 1e-5 * (1 + scale)) << "largest dV/de " << scale;
}

INSTANTIATE_TEST_SUITE_P(Models, Dynamics,
                         ::testing::Values(Which::Humanoid, Which::Jvrc1, Which::RandomFloating,
                                           Which::RandomFixed),
                         whichName);

// Energy of a passive 5-link pendulum integrated with forward dynamics (RK4, 1 ms) over 10 s.
TEST(PendulumChain, ConservesEnergyOverTenSeconds) {
  const Model model = testing::pendulumChain(5);
  Data data(model);
  Eigen::VectorXd q(5), v = Eigen::VectorXd::Zero(5);
  q << 0.9, -0.4, 0.7, 0.2, -0.6;
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(5);
  auto energy = [&](const Eigen::VectorXd& qq, const Eigen::VectorXd& vv) {
    return kineticEnergy(model, data, qq, vv) + potentialEnergy(model, data, qq);
  };
  auto accel = [&](const Eigen::VectorXd& qq, const Eigen::VectorXd& vv) {
    return Eigen::VectorXd(forwardDynamics(model, data, qq, vv, tau));
  };
  const double e0 = energy(q, v);
  const double dt = 1e-3;
  double worst = 0, scale = 0;
  for (int step = 0; step < 10000; ++step) {
    const Eigen::VectorXd k1v = accel(q, v), k1q = v;
    const Eigen::VectorXd k2v = accel(q + 0.5 * dt * k1q, v + 0.5 * dt * k1v),
                          k2q = v + 0.5 * dt * k1v;
    const Eigen::VectorXd k3v = accel(q + 0.5 * dt * k2q, v + 0.5 * dt * k2v),
                          k3q = v + 0.5 * dt * k2v;
    const Eigen::VectorXd k4v = accel(q + dt * k3q, v + dt * k3v), k4q = v + dt * k3v;
    q += dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
    v += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    const double ke = kineticEnergy(model, data, q, v);
    scale = std::max(scale, ke);
    worst = std::max(worst, std::abs(energy(q, v) - e0));
  }
  ASSERT_GT(scale, 1.0);  // it really swung
  // Relative to the energy that moved between kinetic and potential form.
  EXPECT_LE(worst / scale, 1e-6);
}

}  // namespace
}  // namespace mrqp
