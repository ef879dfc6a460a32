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

}  // namespace
}  // namespace mrqp
