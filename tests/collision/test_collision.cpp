// Collision avoidance: the convex distances against independent geometry (support functions,
// projections, dense sampling) for every pair type; the collision constraint in closed loop
// keeping the hand out of an obstacle and out of the torso; its YAML errors; and no heap
// allocation in its update nor in the tick.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>

#include <fmt/format.h>

#include "allocation_counter.hpp"
#include "mrqp/model/algorithms.hpp"
#include "mrqp/model/convex_distance.hpp"
#include "mrqp/model/objects.hpp"
#include "scenes.hpp"

namespace mrqp {
namespace {

using Eigen::Vector3d;
using Type = ConvexShape::Type;

// ---------------------------------------------------------------------------------------
// Ground truth written from the shapes' definitions only, sharing no code with the module.

struct Placed {
  ConvexShape shape;
  SE3 pose;
};

Vector3d toLocal(const Placed& s, const Vector3d& x) {
  return s.pose.actInvPoint(x);
}

// Closest point of the solid shape to x.
Vector3d project(const Placed& s, const Vector3d& x) {
  const Vector3d l = toLocal(s, x);
  Vector3d p = l;
  switch (s.shape.type) {
    case Type::Sphere:
      p = l.norm() > s.shape.radius ? Vector3d(l.normalized() * s.shape.radius) : l;
      break;
    case Type::Capsule: {
      const Vector3d axis(0, 0, std::clamp(l.z(), -s.shape.halfLength, s.shape.halfLength));
      const Vector3d d = l - axis;
      p = d.norm() > s.shape.radius ? Vector3d(axis + d.normalized() * s.shape.radius) : l;
      break;
    }
    case Type::Box:
      p = l.cwiseMax(-s.shape.halfExtents).cwiseMin(s.shape.halfExtents);
      break;
  }
  return s.pose.actPoint(p);
}

// Signed distance of x to the shape's surface (negative inside).
double surfaceDistance(const Placed& s, const Vector3d& x) {
  const Vector3d l = toLocal(s, x);
  switch (s.shape.type) {
    case Type::Sphere:
      return l.norm() - s.shape.radius;
    case Type::Capsule:
      return (l - Vector3d(0, 0, std::clamp(l.z(), -s.shape.halfLength, s.shape.halfLength)))
                 .norm() -
             s.shape.radius;
    case Type::Box: {
      const Vector3d q = l.cwiseAbs() - s.shape.halfExtents;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
  }
  return 0;
}

// max over the shape of u·x.
double supportHeight(const Placed& s, const Vector3d& u) {
  const Eigen::Matrix3d& R = s.pose.rotation();
  const double c = u.dot(s.pose.translation());
  switch (s.shape.type) {
    case Type::Sphere:
      return c + s.shape.radius * u.norm();
    case Type::Capsule:
      return c + s.shape.halfLength * std::abs(u.dot(R.col(2))) + s.shape.radius * u.norm();
    case Type::Box:
      return c + s.shape.halfExtents.dot((R.transpose() * u).cwiseAbs());
  }
  return 0;
}

Vector3d randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> g;
  Vector3d u;
  do u = Vector3d(g(rng), g(rng), g(rng));
  while (u.norm() < 1e-6);
  return u.normalized();
}

std::vector<Vector3d> sampleSurface(const Placed& s, int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u01(0, 1);
  std::vector<Vector3d> pts;
  const double r = s.shape.radius, h = s.shape.halfLength;
  const Vector3d& e = s.shape.halfExtents;
  for (int i = 0; i < n; ++i) {
    Vector3d l;
    if (s.shape.type == Type::Sphere) {
      l = r * randomUnit(rng);
    } else if (s.shape.type == Type::Capsule) {
      const double side = 4 * std::numbers::pi * r * h, caps = 4 * std::numbers::pi * r * r;
      if (u01(rng) * (side + caps) < side) {
        const double a = 2 * std::numbers::pi * u01(rng);
        l = Vector3d(r * std::cos(a), r * std::sin(a), h * (2 * u01(rng) - 1));
      } else {
        const Vector3d d = randomUnit(rng);
        l = r * d + Vector3d(0, 0, d.z() >= 0 ? h : -h);
      }
    } else {
      const double areas[3] = {e.y() * e.z(), e.x() * e.z(), e.x() * e.y()};
      double pick = u01(rng) * (areas[0] + areas[1] + areas[2]);
      int axis = 0;
      while (axis < 2 && pick > areas[axis]) pick -= areas[axis++];
      for (int k = 0; k < 3; ++k) l[k] = e[k] * (2 * u01(rng) - 1);
      l[axis] = u01(rng) < 0.5 ? e[axis] : -e[axis];
    }
    pts.push_back(s.pose.actPoint(l));
  }
  return pts;
}

// Distance of separated shapes: the closest pair of dense surface samples, refined by
// alternating projections (which converge to a closest pair of disjoint convex sets).
double bruteDistance(const Placed& A, const Placed& B, std::mt19937& rng, double* sampledMin) {
  const auto pa = sampleSurface(A, 500, rng), pb = sampleSurface(B, 500, rng);
  double best = std::numeric_limits<double>::infinity();
  Vector3d x = pa[0];
  for (const Vector3d& a : pa)
    for (const Vector3d& b : pb) {
      const double d = (a - b).squaredNorm();
      if (d < best) {
        best = d;
        x = a;
      }
    }
  if (sampledMin) *sampledMin = std::sqrt(best);
  for (int it = 0; it < 200000; ++it) {
    const Vector3d next = project(A, project(B, x));
    const bool done = (next - x).norm() < 1e-15;
    x = next;
    if (done) break;
  }
  return (x - project(B, x)).norm();
}

// Translation of A along unit u that separates it from B.
double depthAlong(const Placed& A, const Placed& B, const Vector3d& u) {
  return supportHeight(B, u) + supportHeight(A, -u);
}

// Penetration depth: the smallest separating translation over all directions, by a dense
// Fibonacci sphere refined around the best directions with shrinking tangent-plane grids
// (grids, not descent: the depth has sharp valleys where a support point jumps).
double bruteDepth(const Placed& A, const Placed& B) {
  const int n = 20000;
  std::vector<std::pair<double, Vector3d>> samples;
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z),
                 a = i * std::numbers::pi * (3 - std::sqrt(5.0));
    const Vector3d d(r * std::cos(a), r * std::sin(a), z);
    samples.emplace_back(depthAlong(A, B, d), d);
  }
  std::partial_sort(samples.begin(), samples.begin() + 8, samples.end(),
                    [](const auto& x, const auto& y) { return x.first < y.first; });
  double best = samples.front().first;
  for (int k = 0; k < 8; ++k) {
    Vector3d u = samples[static_cast<std::size_t>(k)].second;
    double value = samples[static_cast<std::size_t>(k)].first;
    for (double w = 0.05; w > 1e-10; w /= 2) {
      const Vector3d t1 = u.unitOrthogonal(), t2 = u.cross(t1);
      Vector3d centre = u;
      for (int i = -20; i <= 20; ++i)
        for (int j = -20; j <= 20; ++j) {
          const Vector3d c = (centre + w / 20 * (i * t1 + j * t2)).normalized();
          const double v = depthAlong(A, B, c);
          if (v < value) {
            value = v;
            u = c;
          }
        }
    }
    best = std::min(best, value);
  }
  return best;
}

SE3 randomPose(std::mt19937& rng, double spread) {
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  std::uniform_real_distribution<double> u(-spread, spread);
  return SE3(q.toRotationMatrix(), Vector3d(u(rng), u(rng), u(rng)));
}

ConvexShape randomShape(Type t, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  switch (t) {
    case Type::Sphere:
      return ConvexShape::sphere(0.02 + 0.12 * u(rng));
    case Type::Capsule:
      return ConvexShape::capsule(0.01 + 0.08 * u(rng), u(rng) < 0.1 ? 0.0 : 0.3 * u(rng));
    case Type::Box:
      return ConvexShape::box(
          Vector3d(0.02 + 0.3 * u(rng), 0.02 + 0.3 * u(rng), 0.02 + 0.3 * u(rng)));
  }
  return {};
}

struct PairCase {
  Type a, b;
  double tolerance;  // analytic 1e-6, general 1e-5
};

class Distance : public ::testing::TestWithParam<PairCase> {};

TEST_P(Distance, MatchesBruteForceForRandomPoses) {
  const PairCase pc = GetParam();
  std::mt19937 rng(1234 + 17 * static_cast<int>(pc.a) + 5 * static_cast<int>(pc.b));
  int apart = 0, overlapping = 0;
  double worst = 0, worstDepth = 0, worstWitness = 0, worstGeneral = 0;
  for (int trial = 0; trial < 150; ++trial) {
    // A third of the poses close together, for overlaps.
    const double spread = trial % 3 == 0 ? 0.08 : 0.25;
    const Placed A{randomShape(pc.a, rng), randomPose(rng, spread)};
    const Placed B{randomShape(pc.b, rng), randomPose(rng, spread)};
    const ShapeDistance r = shapeDistance(A.shape, A.pose, B.shape, B.pose);
    const std::string what = fmt::format("trial {}: {} vs {}, d = {}", trial, toString(pc.a),
                                         toString(pc.b), r.distance);
    ASSERT_NEAR(r.normal.norm(), 1.0, 1e-12) << what;
    EXPECT_LE((r.pointA - r.pointB - r.distance * r.normal).norm(), 1e-9) << what;
    EXPECT_LE((r.coreA - A.shape.radius * r.normal - r.pointA).norm(), 1e-12) << what;
    EXPECT_LE((r.coreB + B.shape.radius * r.normal - r.pointB).norm(), 1e-12) << what;
    // The normal's slab: min over A and max over B along n are d apart (a certificate of
    // the distance when apart, of the depth along n when overlapping).
    EXPECT_NEAR(-supportHeight(A, -r.normal) - supportHeight(B, r.normal), r.distance, 1e-9)
        << what;
    // The general method agrees wherever the closed forms are used.
    const ShapeDistance g = shapeDistanceGeneral(A.shape, A.pose, B.shape, B.pose);
    worstGeneral = std::max(worstGeneral, std::abs(g.distance - r.distance));
    EXPECT_NEAR(g.distance, r.distance, 1e-8) << what;
    if (r.distance > 1e-6) {
      ++apart;
      double sampled = 0;
      const double brute = bruteDistance(A, B, rng, &sampled);
      worst = std::max(worst, std::abs(brute - r.distance));
      EXPECT_NEAR(r.distance, brute, pc.tolerance) << what;
      EXPECT_GE(sampled, r.distance - 1e-9) << what;
      const double wa = std::abs(surfaceDistance(A, r.pointA)),
                   wb = std::abs(surfaceDistance(B, r.pointB));
      worstWitness = std::max({worstWitness, wa, wb});
      EXPECT_LE(wa, 1e-9) << what;
      EXPECT_LE(wb, 1e-9) << what;
    } else if (r.distance < -1e-6) {
      ++overlapping;
      // The depth is achieved along n (the slab above) and no direction may need less; the
      // search over directions is itself only good to a few micrometres in sharp valleys.
      const double depth = bruteDepth(A, B);
      worstDepth = std::max(worstDepth, std::abs(depth + r.distance));
      EXPECT_NEAR(-r.distance, depth, 1e-5) << what;
      EXPECT_GE(depth, -r.distance - 1e-9) << what;
      // The deepest points: B's on its surface, A's within the general method's margin.
      EXPECT_LE(std::abs(surfaceDistance(B, r.pointB)), 1e-9) << what;
      EXPECT_LE(std::abs(surfaceDistance(A, r.pointA)), 1e-7) << what;
      // The sign on its own: overlapping convex solids have surface points inside each other
      // (or one holds the other whole).
      if (r.distance < -1e-3) {
        double inside = std::numeric_limits<double>::infinity();
        for (const Vector3d& a : sampleSurface(A, 2000, rng))
          inside = std::min(inside, surfaceDistance(B, a));
        for (const Vector3d& b : sampleSurface(B, 2000, rng))
          inside = std::min(inside, surfaceDistance(A, b));
        EXPECT_LT(inside, 0) << what;
      }
    }
  }
  std::cout << toString(pc.a) << "/" << toString(pc.b) << ": " << apart << " apart, " << overlapping
            << " overlapping; max error vs brute force: distance " << worst << " m, depth "
            << worstDepth << " m; witness off surface " << worstWitness
            << " m, general vs closed form " << worstGeneral << " m\n";
  RecordProperty("max_distance_error_m", fmt::format("{:.3g}", worst));
  RecordProperty("max_depth_error_m", fmt::format("{:.3g}", worstDepth));
  EXPECT_GE(apart, 20);
  EXPECT_GE(overlapping, 10);
}

INSTANTIATE_TEST_SUITE_P(Pairs, Distance,
                         ::testing::Values(PairCase{Type::Sphere, Type::Sphere, 1e-6},
                                           PairCase{Type::Sphere, Type::Capsule, 1e-6},
                                           PairCase{Type::Capsule, Type::Sphere, 1e-6},
                                           PairCase{Type::Capsule, Type::Capsule, 1e-6},
                                           PairCase{Type::Sphere, Type::Box, 1e-6},
                                           PairCase{Type::Box, Type::Sphere, 1e-6},
                                           PairCase{Type::Box, Type::Box, 1e-5},
                                           PairCase{Type::Box, Type::Capsule, 1e-5},
                                           PairCase{Type::Capsule, Type::Box, 1e-5}),
                         [](const auto& info) {
                           return fmt::format("{}_{}", toString(info.param.a),
                                              toString(info.param.b));
                         });

SE3 at(const Vector3d& p, const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  return SE3(R, p);
}
Eigen::Matrix3d rotX(double a) {
  return Eigen::AngleAxisd(a, Vector3d::UnitX()).toRotationMatrix();
}
Eigen::Matrix3d rotY(double a) {
  return Eigen::AngleAxisd(a, Vector3d::UnitY()).toRotationMatrix();
}

TEST(DistanceDegenerate, ParallelCapsulesUseTheMiddleOfTheirOverlap) {
  const ConvexShape c = ConvexShape::capsule(0.05, 0.4);  // along z, z in [-0.2, 0.2]
  const ShapeDistance r = shapeDistance(c, at(Vector3d(0.3, 0, 0.1)), c, at(Vector3d::Zero()));
  EXPECT_NEAR(r.distance, 0.2, 1e-12);
  EXPECT_NEAR((r.normal - Vector3d::UnitX()).norm(), 0, 1e-12);
  EXPECT_NEAR(r.pointA.z(), 0.05, 1e-12);  // the overlap is z in [-0.1, 0.2]
  EXPECT_NEAR(r.pointB.z(), 0.05, 1e-12);
  // End to end on one line: the gap between the caps.
  const ShapeDistance e = shapeDistance(c, at(Vector3d(0, 0, 0.6)), c, at(Vector3d::Zero()));
  EXPECT_NEAR(e.distance, 0.1, 1e-12);
  EXPECT_NEAR((e.normal - Vector3d::UnitZ()).norm(), 0, 1e-12);
  // Antiparallel and overlapping through each other: the depth is both radii.
  const ShapeDistance o =
      shapeDistance(c, at(Vector3d(0, 0, 0.1), rotX(std::numbers::pi)), c, at(Vector3d::Zero()));
  EXPECT_NEAR(o.distance, -0.1, 1e-12);
  EXPECT_NEAR(o.normal.norm(), 1, 1e-12);
  EXPECT_NEAR(o.normal.z(), 0, 1e-12);
}

TEST(DistanceDegenerate, CrossingAxesAndCoincidentCentres) {
  const ConvexShape c = ConvexShape::capsule(0.03, 0.4);
  const ShapeDistance x =
      shapeDistance(c, at(Vector3d::Zero(), rotX(std::numbers::pi / 2)), c, at(Vector3d::Zero()));
  EXPECT_NEAR(x.distance, -0.06, 1e-12);
  EXPECT_NEAR(std::abs(x.normal.x()), 1, 1e-12);  // across both axes
  const ConvexShape s = ConvexShape::sphere(0.1);
  const ShapeDistance ss = shapeDistance(s, at(Vector3d::Zero()), s, at(Vector3d::Zero()));
  EXPECT_NEAR(ss.distance, -0.2, 1e-12);
  EXPECT_NEAR(ss.normal.norm(), 1, 1e-12);
  const ShapeDistance sc = shapeDistance(s, at(Vector3d(0, 0, 0.1)), c, at(Vector3d::Zero()));
  EXPECT_NEAR(sc.distance, -0.13, 1e-12);
  EXPECT_NEAR(sc.normal.z(), 0, 1e-12);
  // Touching spheres.
  const ShapeDistance t = shapeDistance(s, at(Vector3d(0.2, 0, 0)), s, at(Vector3d::Zero()));
  EXPECT_NEAR(t.distance, 0, 1e-15);
  EXPECT_NEAR((t.pointA - Vector3d(0.1, 0, 0)).norm(), 0, 1e-15);
}

TEST(DistanceDegenerate, InsideAndTouchingBoxes) {
  const ConvexShape box = ConvexShape::box(Vector3d(0.4, 0.6, 0.2));  // half 0.2, 0.3, 0.1
  const ConvexShape s = ConvexShape::sphere(0.05);
  // Sphere centre inside, nearest the top face.
  const ShapeDistance in = shapeDistance(s, at(Vector3d(0.05, 0, 0.08)), box, at(Vector3d::Zero()));
  EXPECT_NEAR(in.distance, -0.07, 1e-12);
  EXPECT_NEAR((in.normal - Vector3d::UnitZ()).norm(), 0, 1e-12);
  EXPECT_NEAR((in.pointB - Vector3d(0.05, 0, 0.1)).norm(), 0, 1e-12);
  const ShapeDistance flip =
      shapeDistance(box, at(Vector3d::Zero()), s, at(Vector3d(0.05, 0, 0.08)));
  EXPECT_NEAR(flip.distance, -0.07, 1e-12);
  EXPECT_NEAR((flip.normal + Vector3d::UnitZ()).norm(), 0, 1e-12);
  // Faces parallel: apart by 0.05, then overlapping by 0.03.
  const ConvexShape small = ConvexShape::box(Vector3d(0.1, 0.1, 0.1));
  const ShapeDistance face =
      shapeDistance(small, at(Vector3d(0.1, 0.1, 0.2)), box, at(Vector3d::Zero()));
  EXPECT_NEAR(face.distance, 0.05, 1e-9);
  EXPECT_NEAR((face.normal - Vector3d::UnitZ()).norm(), 0, 1e-9);
  const ShapeDistance deep =
      shapeDistance(small, at(Vector3d(0.1, 0.1, 0.12)), box, at(Vector3d::Zero()));
  EXPECT_NEAR(deep.distance, -0.03, 1e-12);
  EXPECT_NEAR((deep.normal - Vector3d::UnitZ()).norm(), 0, 1e-12);
  // Exactly touching face to face.
  const ShapeDistance touch =
      shapeDistance(small, at(Vector3d(0.1, 0.1, 0.15)), box, at(Vector3d::Zero()));
  EXPECT_NEAR(touch.distance, 0, 1e-9);
  EXPECT_NEAR((touch.normal - Vector3d::UnitZ()).norm(), 0, 1e-9);
  // Edge on edge: the small box turned 45° about y, resting its lower edge on the top face.
  const double edge = 0.05 * std::sqrt(2.0);
  const ShapeDistance ee =
      shapeDistance(small, at(Vector3d(0, 0, 0.1 + edge + 0.01), rotY(std::numbers::pi / 4)), box,
                    at(Vector3d::Zero()));
  EXPECT_NEAR(ee.distance, 0.01, 1e-9);
  // A capsule through the box along x, and one lying inside it parallel to the top face.
  const ConvexShape cap = ConvexShape::capsule(0.02, 1.0);
  const ShapeDistance through = shapeDistance(
      cap, at(Vector3d(0, 0, 0.06), rotY(std::numbers::pi / 2)), box, at(Vector3d::Zero()));
  EXPECT_NEAR(through.distance, -0.06, 1e-9);
  EXPECT_NEAR((through.normal - Vector3d::UnitZ()).norm(), 0, 1e-9);
  const ConvexShape shortCap = ConvexShape::capsule(0.02, 0.1);
  const ShapeDistance lying = shapeDistance(
      shortCap, at(Vector3d(0, 0.25, 0), rotY(std::numbers::pi / 2)), box, at(Vector3d::Zero()));
  EXPECT_NEAR(lying.distance, -0.07, 1e-9);  // 0.05 to the +y face plus the radius
  EXPECT_NEAR((lying.normal - Vector3d::UnitY()).norm(), 0, 1e-9);
}

// ---------------------------------------------------------------------------------------
// The constraint in closed loop on the standing humanoid (QP only, integrated state).

// A shape as the test declares it to the constraint and measures it on its own.
struct ShapeSpec {
  std::string name, entity, link;
  ConvexShape shape;
  Vector3d xyz = Vector3d::Zero();  // origin in the link frame
};

std::string toYaml(const ShapeSpec& s) {
  std::string dims;
  if (s.shape.type == Type::Sphere) dims = fmt::format("radius: {}", s.shape.radius);
  if (s.shape.type == Type::Capsule)
    dims = fmt::format("radius: {}, length: {}", s.shape.radius, 2 * s.shape.halfLength);
  if (s.shape.type == Type::Box) {
    const Vector3d size = 2 * s.shape.halfExtents;
    dims = fmt::format("size: [{}, {}, {}]", size.x(), size.y(), size.z());
  }
  return fmt::format(
      "  - {{name: {}, entity: {}, link: {}, type: {}, {}, origin: {{xyz: [{}, {}, {}]}}}}\n",
      s.name, s.entity, s.link, toString(s.shape.type), dims, s.xyz.x(), s.xyz.y(), s.xyz.z());
}

// World pose of a declared shape at the entity's current kinematics.
SE3 worldPose(const World& w, const ShapeSpec& s) {
  const Entity& e = w.entity(w.entityId(s.entity));
  const int f = e.model().frameId(s.link);
  const SE3 frame = e.nv() > 0 ? e.data().framePlacement(f) : e.model().frame(f).placement;
  return frame * SE3(Eigen::Matrix3d::Identity(), s.xyz);
}

double pairDistance(const World& w, const ShapeSpec& a, const ShapeSpec& b) {
  return shapeDistance(a.shape, worldPose(w, a), b.shape, worldPose(w, b)).distance;
}

struct RunResult {
  double minDistance = std::numeric_limits<double>::infinity();
  double finalDistance = 0;
  int failures = 0;
  std::string firstFailure;
  int ticks = 0;
};

// Ticks and integrates for `seconds`, measuring the smallest distance of `pairs` at every
// state the run goes through.
RunResult runMeasuring(testing::Scene& s, double seconds,
                       const std::vector<std::pair<ShapeSpec, ShapeSpec>>& pairs) {
  RunResult out;
  const double dt = s.qp->options().dt;
  auto measure = [&] {
    double d = std::numeric_limits<double>::infinity();
    for (const auto& [a, b] : pairs) d = std::min(d, pairDistance(s.world, a, b));
    out.minDistance = std::min(out.minDistance, d);
    return d;
  };
  const int steps = static_cast<int>(std::lround(seconds / dt));
  for (int i = 0; i < steps; ++i) {
    const TickReport& rep = s.qp->tick();
    if (rep.status != QpStatus::Optimal) {
      if (out.failures++ == 0) out.firstFailure = rep.failure;
      break;
    }
    measure();
    if (std::getenv("MRQP_DEBUG_COLLISION")) {
      std::cerr << "t " << i * dt;
      for (const auto& [a, b] : pairs)
        std::cerr << " " << a.name << " " << pairDistance(s.world, a, b);
      for (const auto& c : s.qp->constraints())
        if (c->typeName() == "collision")
          for (int r = 0; r < c->rowSets()[0].numRows(); ++r)
            std::cerr << " lo" << r << " " << c->rowSets()[0].lower()[r];
      std::cerr << "\n";
    }
    s.qp->integrate(dt);
    ++out.ticks;
  }
  s.world.updateDynamics();
  out.finalDistance = measure();
  return out;
}

std::string collisionYaml(const std::vector<ShapeSpec>& shapes,
                          const std::vector<std::pair<ShapeSpec, ShapeSpec>>& pairs) {
  std::string y = "type: collision\nshapes:\n";
  for (const ShapeSpec& s : shapes) y += toYaml(s);
  y += "pairs:\n";
  for (const auto& [a, b] : pairs) y += fmt::format("  - [{}, {}]\n", a.name, b.name);
  return y;
}

Vector3d framePosition(testing::Scene& s, const char* frame) {
  Entity& r = s.world.entity(s.robot);
  forwardKinematics(r.model(), r.data(), r.q());
  return updateFramePlacement(r.model(), r.data(), r.model().frameId(frame)).translation();
}

void addReach(testing::Scene& s, const Vector3d& target) {
  s.addTask(fmt::format(
      "type: transform\nname: reach\nentity: robot\nframe: RightHand\ncomponents: position\n"
      "weight: 100\nstiffness: 30\ntarget: {{xyz: [{}, {}, {}]}}\n",
      target.x(), target.y(), target.z()));
}

// The right hand and finger as balls around their collision boxes, the wrist and forearm
// as the model has them: contacts with a face are single points.
std::vector<ShapeSpec> roundArm() {
  return {
      {"r_hand", "robot", "R_WRIST_R_LINK", ConvexShape::sphere(0.06), Vector3d(0, 0.0015, -0.055)},
      {"r_finger", "robot", "R_HAND_J0_LINK", ConvexShape::sphere(0.043), Vector3d(0, 0, -0.035)},
      {"r_wrist", "robot", "R_WRIST_P_LINK", ConvexShape::sphere(0.028), Vector3d::Zero()},
      {"r_forearm", "robot", "R_WRIST_Y_LINK", ConvexShape::capsule(0.03, 0.09),
       Vector3d(0, 0, -0.055)}};
}

// The same arm with the hand and finger as their collision boxes: pressed on the obstacle,
// a box face lies flat on it.
std::vector<ShapeSpec> boxArm() {
  std::vector<ShapeSpec> arm = roundArm();
  arm[0].shape = ConvexShape::box(Vector3d(0.07, 0.038, 0.09));
  arm[1].shape = ConvexShape::box(Vector3d(0.065, 0.024, 0.05));
  return arm;
}

constexpr double kSafety = 0.01;  // the constraint's default security distance

// A static box (declared on the ground entity) around a target 25 cm in front of the hand.
struct ObstacleRun {
  RunResult run;
  double initialDistance = 0;
  double targetInside = 0;  // how deep the target is inside the obstacle
};
ObstacleRun reachIntoObstacle(double dt, bool withConstraint, const std::vector<ShapeSpec>& arm) {
  auto s = testing::standingScene(dt);
  const Vector3d start = framePosition(*s, "RightHand");
  const Vector3d target = start + Vector3d(0.25, 0, 0);
  const ShapeSpec obstacle{"obstacle", "ground", "ground",
                           ConvexShape::box(Vector3d(0.3, 0.3, 0.3)),
                           Vector3d(start.x() + 0.30, start.y(), start.z())};
  std::vector<std::pair<ShapeSpec, ShapeSpec>> pairs;
  for (const ShapeSpec& a : arm) pairs.emplace_back(a, obstacle);
  std::vector<ShapeSpec> shapes = arm;
  shapes.push_back(obstacle);
  if (withConstraint) s->addConstraint(collisionYaml(shapes, pairs));
  addReach(*s, target);
  ObstacleRun out;
  s->world.updateDynamics();
  out.initialDistance = std::numeric_limits<double>::infinity();
  for (const auto& [a, b] : pairs)
    out.initialDistance = std::min(out.initialDistance, pairDistance(s->world, a, b));
  const ConvexShape point = ConvexShape::sphere(1e-9);
  out.targetInside = -shapeDistance(point, SE3(Eigen::Matrix3d::Identity(), target), obstacle.shape,
                                    worldPose(s->world, obstacle))
                          .distance;
  out.run = runMeasuring(*s, 3.0, pairs);
  return out;
}

class ClosedLoop : public ::testing::TestWithParam<double> {};

TEST_P(ClosedLoop, HandStopsOutsideAStaticBoxItIsSentInto) {
  const ObstacleRun with = reachIntoObstacle(GetParam(), true, roundArm());
  const ObstacleRun without = reachIntoObstacle(GetParam(), false, roundArm());
  std::cout << std::setprecision(9) << "obstacle: target " << with.targetInside * 1000
            << " mm inside, start " << with.initialDistance * 1000
            << " mm away; minimum distance with the constraint " << with.run.minDistance * 1000
            << " mm (final " << with.run.finalDistance * 1000 << " mm), without "
            << without.run.minDistance * 1000 << " mm\n";
  RecordProperty("min_distance_with_m", fmt::format("{:.6g}", with.run.minDistance));
  RecordProperty("min_distance_without_m", fmt::format("{:.6g}", without.run.minDistance));
  EXPECT_GT(with.targetInside, 0.05);
  EXPECT_GT(with.initialDistance, 0.05);  // starts outside the interaction distance
  EXPECT_EQ(with.run.failures, 0) << with.run.firstFailure;
  EXPECT_GE(with.run.minDistance, kSafety - 1e-6);
  EXPECT_LT(with.run.finalDistance, 0.02);  // pressed against it, not held far away
  EXPECT_EQ(without.run.failures, 0) << without.run.firstFailure;
  EXPECT_LT(without.run.minDistance, -0.02);  // the task alone drives the hand inside
}

TEST_P(ClosedLoop, HandDrivenIntoTheTorsoKeepsItsDistance) {
  auto run = [&](bool withConstraint) {
    auto s = testing::standingScene(GetParam());
    const ShapeSpec torso{"torso", "robot", "CHEST_Y_LINK",
                          ConvexShape::box(Vector3d(0.17, 0.24, 0.27)), Vector3d(0, 0, 0.16)};
    const ShapeSpec hand{"r_hand", "robot", "R_WRIST_R_LINK", ConvexShape::capsule(0.035, 0.06),
                         Vector3d(0, 0, -0.055)};
    const ShapeSpec forearm{"r_forearm", "robot", "R_WRIST_Y_LINK",
                            ConvexShape::capsule(0.03, 0.09), Vector3d(0, 0, -0.055)};
    const std::vector<std::pair<ShapeSpec, ShapeSpec>> pairs{{hand, torso}, {forearm, torso}};
    if (withConstraint) s->addConstraint(collisionYaml({hand, forearm, torso}, pairs));
    // The chest's front face is at x = 0.085 in the chest frame: the target is 4 cm behind it.
    const Vector3d chest = framePosition(*s, "CHEST_Y_LINK");
    addReach(*s, chest + Vector3d(0.045, -0.06, 0.12));
    return runMeasuring(*s, 3.0, pairs);
  };
  const RunResult with = run(true), without = run(false);
  std::cout << std::setprecision(9)
            << "self-collision: minimum hand/forearm-torso distance with the constraint "
            << with.minDistance * 1000 << " mm (final " << with.finalDistance * 1000
            << " mm), without " << without.minDistance * 1000 << " mm\n";
  RecordProperty("min_distance_with_m", fmt::format("{:.6g}", with.minDistance));
  RecordProperty("min_distance_without_m", fmt::format("{:.6g}", without.minDistance));
  EXPECT_EQ(with.failures, 0) << with.firstFailure;
  EXPECT_GE(with.minDistance, kSafety - 1e-6);
  EXPECT_LT(with.finalDistance, 0.03);
  EXPECT_EQ(without.failures, 0) << without.firstFailure;
  EXPECT_LT(without.minDistance, -0.01);
}

// One row per pair holds one witness point per tick: with a face lying flat on the obstacle,
// the rest of the face can dip below ds by about the acceleration the QP asks for times dt²
// before its points become the witness (the limitation documented in docs/constraints.md).
TEST_P(ClosedLoop, BoxHandFlatOnTheObstacleDipsBelowDsByLessThanHalfAMillimetre) {
  const ObstacleRun with = reachIntoObstacle(GetParam(), true, boxArm());
  std::cout << std::setprecision(9) << "box hand on the obstacle: minimum distance "
            << with.run.minDistance * 1000 << " mm (final " << with.run.finalDistance * 1000
            << " mm)\n";
  RecordProperty("min_distance_with_m", fmt::format("{:.6g}", with.run.minDistance));
  EXPECT_EQ(with.run.failures, 0) << with.run.firstFailure;
  EXPECT_GE(with.run.minDistance, kSafety - 5e-4);
  EXPECT_LT(with.run.finalDistance, 0.02);
}

INSTANTIATE_TEST_SUITE_P(Periods, ClosedLoop, ::testing::Values(0.005, 0.001),
                         [](const auto& info) {
                           return info.param == 0.005 ? std::string("5ms") : std::string("1ms");
                         });

// ---------------------------------------------------------------------------------------
// Configuration: shapes from the model, rules, and errors that name file, line and key.

// The message of the ConfigError building `yaml` throws ("" when it builds).
std::string configError(testing::Scene& s, const std::string& yaml) {
  try {
    s.registry.createConstraint(ConfigNode::loadString(yaml, "<test constraint>"), s.context());
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(CollisionConfig, ErrorsNameTheFileLineAndKey) {
  auto s = testing::standingScene(0.005);
  s->world.addEntity(Entity("table",
                            std::make_shared<const Model>(makeTable("table", TableParams())),
                            EntityKind::Environment));
  const std::string hand =
      "  - {name: hand, entity: robot, link: r_palm, type: sphere, radius: 0.05}\n";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"type: collision\nshapes:\n  - {name: hand, entity: robott, link: r_palm, type: sphere, "
       "radius: 0.05}\npairs: []\n",
       "<test constraint>:3:26: shapes[0].entity: unknown entity 'robott' (entities: robot, "
       "ground, table)"},
      {"type: collision\nshapes:\n  - {name: wall, entity: ground, link: wal, type: box, size: [1, "
       "1, 1]}\npairs: []\n",
       "<test constraint>:3:40: shapes[0].link: entity 'ground' has no link or surface 'wal' "
       "(known: ground, Ground)"},
      {"type: collision\nshapes:\n" + hand +
           "  - {name: wall, entity: ground, link: ground, type: box, size: [1, 1]}\npairs: []\n",
       "<test constraint>:4:65: shapes[1].size: expected 3 positive side lengths [x, y, z] (m)"},
      {"type: collision\nshapes:\n  - {name: hand, entity: robot, link: r_palm, type: sphere, "
       "radius: -0.05}\npairs: []\n",
       "<test constraint>:3:69: shapes[0].radius: expected a positive number, got -0.05"},
      {"type: collision\nshapes:\n  - {name: hand, entity: robot, link: r_palm, type: capsule, "
       "radius: 0.05, length: -1}\npairs: []\n",
       "<test constraint>:3:84: shapes[0].length: expected a non-negative number, got -1"},
      {"type: collision\nshapes:\n  - {name: wall, entity: ground, link: ground, type: box, "
       "radius: 0.05}\npairs: []\n",
       "<test constraint>:3:59: shapes[0].radius: unknown key 'radius' (expected one of: name, "
       "entity, link, type, origin, size)"},
      {"type: collision\nshapes:\n  - {name: hand, entity: robot, link: r_palm, type: cone, "
       "radius: 0.05}\npairs: []\n",
       "<test constraint>:3:53: shapes[0].type: expected one of sphere, capsule, box, got 'cone'"},
      {"type: collision\nshapes:\n" + hand + hand + "pairs: []\n",
       "<test constraint>:4:5: shapes[1]: shape 'hand' is declared twice"},
      {"type: collision\nshapes:\n" + hand + "pairs:\n  - [hand, wall]\n",
       "<test constraint>:5:12: pairs[0][1]: unknown shape 'wall' (shapes: hand)"},
      {"type: collision\nshapes:\n" + hand +
           "  - {name: palm, entity: robot, link: RightHand, type: sphere, radius: 0.02}\npairs:\n "
           " - [hand, palm]\n",
       "<test constraint>:6:5: pairs[0]: shapes 'hand' and 'palm' are on the same body: their "
       "distance never changes"},
      {"type: collision\nshapes:\n" + hand + "pairs:\n  - [hand, hand]\n",
       "<test constraint>:5:5: pairs[0]: shape 'hand' is paired with itself"},
      {"type: collision\nshapes:\n" + hand +
           "  - {name: wall, entity: ground, link: ground, type: box, size: [1, 1, 1]}\npairs:\n  "
           "- [hand, wall]\n  - [wall, hand]\n",
       "<test constraint>:7:5: pairs[1]: pair 'wall~hand' is listed twice"},
      {"type: collision\nshapes:\n  - {name: wall, entity: ground, link: ground, type: box, size: "
       "[1, 1, 1]}\n  - {name: top, entity: table, link: table, type: box, size: [1, 1, "
       "1]}\npairs:\n  - [wall, top]\n",
       "<test constraint>:6:5: pairs[0]: shapes 'wall' and 'top' are both on fixed entities: "
       "nothing can move them"},
      {"type: collision\nshapes:\n" + hand + "pairs:\n  - {shape: hand, entity: table}\n",
       "<test constraint>:5:27: pairs[0].entity: entity 'table' has no shapes to pair with 'hand'"},
      {"type: collision\nshapes:\n" + hand + "pairs:\n  - [hand]\n",
       "<test constraint>:5:5: pairs[0]: expected two shape names [shapeA, shapeB]"},
      {"type: collision\nshapes:\n  - {from_model: true, entity: ground}\npairs: []\n",
       "<test constraint>:3:5: shapes[0]: entity 'ground' has no box, sphere or cylinder collision "
       "geometry"},
      {"type: collision\nshapes:\n  - {from_model: true, entity: robot, links: [R_WRIST_R_LINK], "
       "cylinder: box}\npairs: []\n",
       "<test constraint>:3:64: shapes[0].cylinder: unknown key 'cylinder' (expected one of: "
       "from_model, entity, links, cylinders)"},
      {"type: collision\nshapes:\n  - {from_model: true, entity: table, links: [tabel]}\npairs: "
       "[]\n",
       "<test constraint>:3:47: shapes[0].links[0]: entity 'table' has no box, sphere or cylinder "
       "collision geometry on link 'tabel' (links with some: table)"},
      {"type: collision\ninteraction_distance: 0.05\nsafety_distance: 0.05\nshapes:\n" + hand +
           "pairs: []\n",
       "<test constraint>:3:18: safety_distance: must be smaller than interaction_distance"},
      {"type: collision\nshapes:\n" + hand + "pairs: []\n",
       "<test constraint>:4:8: pairs: expected a non-empty list of pairs ([shapeA, shapeB] or "
       "{shape: name, entity: name})"},
      {"type: collision\nshapes: []\npairs: []\n",
       "<test constraint>:2:9: shapes: expected a non-empty list of shapes"},
  };
  for (const auto& [yaml, expected] : cases) EXPECT_EQ(configError(*s, yaml), expected) << yaml;
}

// Shapes from the model's collision geometry, a rule pairing a shape with a whole entity,
// the row names, and a table the arm leans over: rows far away have no lower side.
TEST(CollisionConfig, ShapesFromTheModelAndPairRules) {
  auto s = testing::standingScene(0.005);
  TableParams tp;
  tp.height = 0.66;
  s->world.addEntity(
      Entity("table",
             std::make_shared<const Model>(
                 makeTable("table", tp)
                     .placedAt(SE3(Eigen::Matrix3d::Identity(), Vector3d(0.55, -0.2, 0)))),
             EntityKind::Environment));
  const double xi = 0.4, di = 0.08, ds = 0.01, dt = 0.005;
  Constraint& c = s->addConstraint(
      "type: collision\n"
      "damping: 0.4\n"
      "interaction_distance: 0.08\n"
      "shapes:\n"
      "  - {from_model: true, entity: robot, links: [R_WRIST_R_LINK, R_SHOULDER_R_LINK, "
      "R_ELBOW_P_LINK],\n"
      "     cylinders: box}\n"
      "  - {from_model: true, entity: table}\n"
      "  - {name: torso, entity: robot, link: CHEST_Y_LINK, type: box, size: [0.17, 0.24, 0.27],\n"
      "     origin: {xyz: [0, 0, 0.16], rpy: [0, 0, 0]}}\n"
      "pairs:\n"
      "  - {shape: robot/R_WRIST_R_LINK, entity: table}\n"
      "  - [robot/R_SHOULDER_R_LINK, torso]\n"
      "  - {shape: torso, entity: robot}\n");
  ASSERT_EQ(s->qp->tick().status, QpStatus::Optimal) << s->qp->lastReport().failure;
  ASSERT_EQ(c.rowSets().size(), 1u);
  const ConstraintRows& rows = c.rowSets()[0];
  EXPECT_EQ(rows.type(), ConstraintRows::Type::Inequality);
  // The table is a top and four legs; the torso rule skips the pair listed by name.
  const std::vector<std::string> expected{"collision[robot/R_WRIST_R_LINK~table/table]",
                                          "collision[robot/R_WRIST_R_LINK~table/table/1]",
                                          "collision[robot/R_WRIST_R_LINK~table/table/2]",
                                          "collision[robot/R_WRIST_R_LINK~table/table/3]",
                                          "collision[robot/R_WRIST_R_LINK~table/table/4]",
                                          "collision[robot/R_SHOULDER_R_LINK~torso]",
                                          "collision[torso~robot/R_WRIST_R_LINK]",
                                          "collision[torso~robot/R_ELBOW_P_LINK]",
                                          "collision[torso~robot/R_ELBOW_P_LINK/1]"};
  EXPECT_EQ(rows.rowNames(), expected);
  // Only the robot has variables: one block, over its accelerations.
  ASSERT_EQ(rows.numBlocks(), 1);
  EXPECT_EQ(rows.layoutBlock(0), *s->qp->layout().accelerationBlock(s->robot));

  Entity& r = s->world.entity(s->robot);
  const Model& m = r.model();
  // The hand's box within di of the table top (placed as makeTable and placedAt put it).
  const SE3 hand = r.data().framePlacement(m.frameId("R_WRIST_R_LINK")) *
                   SE3(Eigen::Matrix3d::Identity(), Vector3d(0, 0.011, -0.055));
  const SE3 top(Eigen::Matrix3d::Identity(), Vector3d(0.55, -0.2, tp.height - tp.thickness / 2));
  const double d0 = shapeDistance(ConvexShape::box(Vector3d(0.07, 0.057, 0.09)), hand,
                                  ConvexShape::box(Vector3d(0.8, 1.2, tp.thickness)), top)
                        .distance;
  std::cout << "hand to table top " << d0 << " m\n";
  ASSERT_LT(d0, di);
  // At rest the row is the damper alone: lower = −ξ (d − ds)/(di − ds)/dt.
  EXPECT_NEAR(rows.lower()[0], -xi * (d0 - ds) / (di - ds) / dt, 1e-9);
  // The shoulder's ball is centred on the shoulder joints, which keeps it still with respect
  // to the torso: within di, yet no acceleration can change that distance, so no side.
  const double shoulder = shapeDistance(ConvexShape::sphere(0.052),
                                        r.data().framePlacement(m.frameId("R_SHOULDER_R_LINK")),
                                        ConvexShape::box(Vector3d(0.17, 0.24, 0.27)),
                                        r.data().framePlacement(m.frameId("CHEST_Y_LINK")) *
                                            SE3(Eigen::Matrix3d::Identity(), Vector3d(0, 0, 0.16)))
                              .distance;
  EXPECT_LT(shoulder, di);
  EXPECT_EQ(rows.lower()[5], -kInf);
  EXPECT_EQ(rows.coefficients(0).row(5).norm(), 0.0);
  // At rest, then, lower gives each active row's distance back, and the coefficients must
  // be its gradient: central differences of that distance along random joint motions (rows
  // whose closest features are unique, as here: a box face flat on another has a kink).
  std::vector<int> active;
  for (int i = 0; i < rows.numRows(); ++i)
    if (std::isfinite(rows.lower()[i])) active.push_back(i);
  std::cout << active.size() << " active rows at rest\n";
  EXPECT_GE(active.size(), 1u);
  const Eigen::VectorXd q0 = r.q(), v0 = Eigen::VectorXd::Zero(r.nv());
  auto distances = [&](const Eigen::VectorXd& q) {
    r.setState(q, v0);
    s->world.updateDynamics();
    c.update();
    Eigen::VectorXd d(static_cast<Eigen::Index>(active.size()));
    for (std::size_t k = 0; k < active.size(); ++k)
      d[static_cast<Eigen::Index>(k)] = ds - rows.lower()[active[k]] * dt * (di - ds) / xi;
    return d;
  };
  const Eigen::MatrixXd C = (distances(q0), rows.coefficients(0));
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd dir(r.nv());
    for (int k = 0; k < r.nv(); ++k) dir[k] = g(rng);
    dir.normalize();
    const double eps = 1e-6;
    const Eigen::VectorXd fd =
        (distances(integrate(m, q0, eps * dir)) - distances(integrate(m, q0, -eps * dir))) /
        (2 * eps);
    for (std::size_t k = 0; k < active.size(); ++k)
      EXPECT_NEAR(C.row(active[k]).dot(dir), fd[static_cast<Eigen::Index>(k)], 1e-6)
          << rows.rowNames()[static_cast<std::size_t>(active[k])];
  }
  r.setState(q0, v0);
  // A few ticks of the standing robot with every row in place.
  for (int i = 0; i < 50; ++i) {
    ASSERT_EQ(s->qp->tick().status, QpStatus::Optimal) << s->qp->lastReport().failure;
    s->qp->integrate(0.005);
  }
}

TEST(CollisionConfig, EveryParameterIsDocumented) {
  PluginRegistry registry;
  registry.loadAll();
  const std::vector<RegisteredType> types = registry.types();
  const TypeInfo* info = nullptr;
  for (const RegisteredType& t : types)
    if (t.kind == PluginKind::Constraint && t.info.name == "collision") info = &t.info;
  ASSERT_NE(info, nullptr);
  std::vector<std::string> names;
  ASSERT_NE(info->schema, nullptr);
  for (const SchemaField& p : info->schema->fields()) {
    names.push_back(p.key);
    EXPECT_FALSE(p.spec.doc.empty()) << p.key;
  }
  EXPECT_EQ(names,
            (std::vector<std::string>{"name", "dt", "interaction_distance", "safety_distance",
                                      "damping", "max_acceleration", "shapes", "pairs"}));
}

// ---------------------------------------------------------------------------------------
// No heap allocation in update(), nor in the whole tick, with every kind of pair active.

TEST(CollisionAllocations, TwoHundredTicksWithActivePairsAllocateNothing) {
  auto s = testing::standingScene(0.005);
  const Vector3d start = framePosition(*s, "RightHand");
  std::string yaml = "type: collision\nshapes:\n";
  for (const ShapeSpec& a : boxArm()) yaml += toYaml(a);
  yaml += toYaml({"r_finger_ball", "robot", "R_HAND_J0_LINK", ConvexShape::sphere(0.043),
                  Vector3d(0, 0, -0.035)});
  yaml += toYaml({"obstacle", "ground", "ground", ConvexShape::box(Vector3d(0.3, 0.3, 0.3)),
                  Vector3d(start.x() + 0.30, start.y(), start.z())});
  yaml += toYaml({"ball", "ground", "ground", ConvexShape::sphere(0.05),
                  Vector3d(start.x() + 0.05, start.y(), start.z() - 0.12)});
  yaml += toYaml({"torso", "robot", "CHEST_Y_LINK", ConvexShape::box(Vector3d(0.17, 0.24, 0.27)),
                  Vector3d(0, 0, 0.16)});
  yaml += toYaml({"l_forearm", "robot", "L_WRIST_Y_LINK", ConvexShape::capsule(0.03, 0.09),
                  Vector3d(0, 0, -0.055)});
  yaml +=
      "pairs:\n"
      "  - [r_hand, obstacle]\n"         // box / box
      "  - [r_forearm, obstacle]\n"      // capsule / box
      "  - [obstacle, r_finger_ball]\n"  // box / sphere
      "  - [r_wrist, ball]\n"            // sphere / sphere
      "  - [ball, r_forearm]\n"          // sphere / capsule
      "  - [r_forearm, l_forearm]\n"     // capsule / capsule, robot / robot
      "  - [torso, r_finger]\n";         // box / box, robot / robot
  Constraint& c = s->addConstraint(yaml);
  addReach(*s, start + Vector3d(0.25, 0, 0));
  for (int i = 0; i < 200; ++i) {  // into contact with the obstacle
    ASSERT_EQ(s->qp->tick().status, QpStatus::Optimal) << s->qp->lastReport().failure;
    s->qp->integrate(0.005);
  }
  // The counter sees both ways of allocating.
  {
    testing::AllocationCounter probe;
    {
      const std::vector<int> v(10);
      const Eigen::VectorXd e = Eigen::VectorXd::Zero(10);
    }
    ASSERT_EQ(probe.count(), 2);
  }
  int activeTicks = 0, failed = 0;
  long inUpdate = 0, inTicks = 0;
  for (int i = 0; i < 200; ++i) {
    {
      testing::AllocationCounter counter;
      if (s->qp->tick().status != QpStatus::Optimal) ++failed;
      s->qp->integrate(0.005);
      inTicks += counter.count();
    }
    testing::AllocationCounter counter;
    c.update();
    inUpdate += counter.count();
    activeTicks += c.rowSets()[0].lower().array().isFinite().any() ? 1 : 0;
  }
  EXPECT_EQ(failed, 0);
  EXPECT_EQ(activeTicks, 200);
  EXPECT_EQ(inUpdate, 0);
  EXPECT_EQ(inTicks, 0);
}

}  // namespace
}  // namespace mrqp
