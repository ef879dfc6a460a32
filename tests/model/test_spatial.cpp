// Spatial algebra against its matrix forms.

#include <gtest/gtest.h>

#include <random>

#include "mrqp/model/spatial.hpp"

namespace mrqp {
namespace {

SE3 randomSE3(std::mt19937& rng) {
  std::normal_distribution<double> g(0, 1);
  return SE3(Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix(),
             Eigen::Vector3d(g(rng), g(rng), g(rng)));
}

Vector6d randomVec(std::mt19937& rng) {
  std::normal_distribution<double> g(0, 1);
  return Vector6d::NullaryExpr([&] { return g(rng); });
}

TEST(Spatial, ActionsAgreeWithTheAdjointMatrix) {
  std::mt19937 rng(1);
  for (int i = 0; i < 100; ++i) {
    const SE3 M = randomSE3(rng);
    const Vector6d m = randomVec(rng), f = randomVec(rng);
    const Matrix6d X = M.toActionMatrix();
    EXPECT_LE((M.actMotion(m) - X * m).norm(), 1e-12);
    EXPECT_LE((M.actInvMotion(M.actMotion(m)) - m).norm(), 1e-12);
    // Forces transform with the dual: X^{-T}.
    EXPECT_LE((M.actForce(f) - X.inverse().transpose() * f).norm(), 1e-10);
    EXPECT_LE((M.actInvForce(M.actForce(f)) - f).norm(), 1e-12);
    // Power is frame-independent.
    EXPECT_NEAR(M.actMotion(m).dot(M.actForce(f)), m.dot(f), 1e-10);
  }
}

TEST(Spatial, InertiaMatrixFormAndTransformAgree) {
  std::mt19937 rng(2);
  for (int i = 0; i < 100; ++i) {
    const SE3 M = randomSE3(rng);
    const Inertia I = Inertia(2.0, Eigen::Vector3d(0.1, -0.2, 0.3),
                              Inertia::box(2.0, Eigen::Vector3d(0.3, 0.2, 0.1)).inertiaAboutCom());
    const Vector6d v = randomVec(rng);
    EXPECT_LE((I * v - I.matrix() * v).norm(), 1e-12);
    // Momentum transforms as a force.
    EXPECT_LE((I.transformedBy(M) * M.actMotion(v) - M.actForce(I * v)).norm(), 1e-10);
    // Sum of inertias is the sum of the matrices.
    const Inertia J = I.transformedBy(M);
    EXPECT_LE(((I + J).matrix() - I.matrix() - J.matrix()).norm(), 1e-10);
  }
}

TEST(Spatial, ExpAndLogAreInverse) {
  std::mt19937 rng(3);
  for (int i = 0; i < 100; ++i) {
    Vector6d v = randomVec(rng);
    v.tail<3>() *= 0.9 / std::max(1.0, v.tail<3>().norm());
    EXPECT_LE((log6(exp6(v)) - v).norm(), 1e-10);
    Vector6d small = 1e-7 * v;
    EXPECT_LE((log6(exp6(small)) - small).norm(), 1e-16);
  }
}

}  // namespace
}  // namespace mrqp
