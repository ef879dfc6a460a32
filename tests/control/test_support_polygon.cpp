// Convex hulls, centroids and margins of support polygons.

#include <gtest/gtest.h>

#include <random>

#include "mrqp/control/support_polygon.hpp"

namespace mrqp {
namespace {

std::vector<Eigen::Vector2d> twoFeet(double noise, std::mt19937& rng) {
  std::normal_distribution<double> g(0, noise);
  std::vector<Eigen::Vector2d> pts;
  for (double y : {0.08, -0.08})
    for (double dx : {0.11, -0.11})
      for (double dy : {0.06, -0.06}) pts.emplace_back(0.02 + dx + g(rng), y + dy + g(rng));
  return pts;
}

TEST(SupportPolygon, TwoFeetGiveTheirBoundingRectangle) {
  std::mt19937 rng(1);
  for (double noise : {0.0, 1e-17, 1e-12, 1e-9}) {
    for (int trial = 0; trial < 50; ++trial) {
      auto pts = twoFeet(noise, rng);
      std::shuffle(pts.begin(), pts.end(), rng);
      std::vector<Eigen::Vector2d> hull;
      convexHull(pts, hull);
      // Below the 1 nm grid, noise must not add vertices; at 1 nm it may, harmlessly.
      if (noise < 1e-10) {
        ASSERT_EQ(hull.size(), 4u) << "noise " << noise;
      }
      EXPECT_NEAR(polygonMargin(hull, Eigen::Vector2d(0.02, 0.0)), 0.11, 1e-6) << "noise " << noise;
      const Eigen::Vector2d c = polygonCentroid(hull);
      EXPECT_NEAR(c.x(), 0.02, 1e-6);
      EXPECT_NEAR(c.y(), 0.0, 1e-6);
    }
  }
}

TEST(SupportPolygon, MarginIsSignedDistanceToTheBoundary) {
  std::vector<Eigen::Vector2d> pts{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, hull;
  convexHull(pts, hull);
  EXPECT_NEAR(polygonMargin(hull, {0.5, 0.5}), 0.5, 1e-12);
  EXPECT_NEAR(polygonMargin(hull, {0.9, 0.5}), 0.1, 1e-12);
  EXPECT_NEAR(polygonMargin(hull, {1.5, 0.5}), -0.5, 1e-12);
  EXPECT_NEAR(polygonMargin(hull, {2.0, 2.0}), -std::sqrt(2.0), 1e-12);
}

// A foot 0.22 x 0.13 m (the centroid 0.065 m inside) under a CoM 0.8 m high: omega = 3.5 /s.
TEST(SupportPolygon, ACoMDriftingInwardsIsReadyForARemovalWithoutStopping) {
  std::vector<Eigen::Vector2d> pts{{-0.11, -0.065}, {0.11, -0.065}, {0.11, 0.065}, {-0.11, 0.065}},
      hull;
  convexHull(pts, hull);
  const double g = 9.81, h = 0.8, m = 0.03, speed = 0.05;
  const double omega = std::sqrt(g / h);
  const Eigen::Vector3d com(0.07, 0, h);
  // The capture point is the CoM plus its velocity over omega.
  const Eigen::Vector3d v(-0.1, 0.05, 0.3);
  EXPECT_NEAR(
      (capturePoint(com, v, h, g) - Eigen::Vector2d(0.07 - 0.1 / omega, 0.05 / omega)).norm(), 0.0,
      1e-12);
  // Settled 40 mm inside: ready, as before.
  EXPECT_TRUE(comReadyForRemoval(hull, com, Eigen::Vector3d(0.01, 0, 0), h, g, m, speed));
  // Moving inwards at 0.1 m/s: its capture point is 68.5 mm inside, ready without stopping.
  EXPECT_TRUE(comReadyForRemoval(hull, com, Eigen::Vector3d(-0.1, 0, 0), h, g, m, speed));
  // Moving outwards at 0.1 m/s: the capture point is 11.4 mm inside only, so it waits.
  EXPECT_FALSE(comReadyForRemoval(hull, com, Eigen::Vector3d(0.1, 0, 0), h, g, m, speed));
  // Moving inwards so fast that its capture point is past the other edge: it waits.
  EXPECT_FALSE(comReadyForRemoval(hull, com, Eigen::Vector3d(-0.7, 0, 0), h, g, m, speed));
  // Less than the margin inside, whatever its velocity: it waits.
  const Eigen::Vector3d edge(0.09, 0, h);
  EXPECT_FALSE(comReadyForRemoval(hull, edge, Eigen::Vector3d::Zero(), h, g, m, speed));
  EXPECT_FALSE(comReadyForRemoval(hull, edge, Eigen::Vector3d(-0.1, 0, 0), h, g, m, speed));
  // The pendulum's height is floored at 0.1 m: a CoM at the supports' height does not divide
  // by zero.
  EXPECT_TRUE(capturePoint(com, v, 0.0, g).allFinite());
}

}  // namespace
}  // namespace mrqp
