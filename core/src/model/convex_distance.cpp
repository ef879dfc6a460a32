#include "mrqp/model/convex_distance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace mrqp {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kInf = std::numeric_limits<double>::infinity();
// Core points closer than this coincide: their difference no longer gives a direction.
constexpr double kCoincident = 1e-12;
// GJK results closer than this go to the separating axes, whose normal is reliable at contact.
constexpr double kTouching = 1e-10;
// Squared length under which a capsule's segment is a point.
constexpr double kDegenerateSquared = 1e-24;
// Extra translation past the penetration depth, so that GJK sees the cores apart.
constexpr double kSeparationMargin = 1e-8;

// A shape's core in world coordinates as a box that may be flat: a point has zero extents, a
// segment only a z extent. One representation lets GJK and the separating axes treat all.
struct Core {
  Matrix3d R;
  Vector3d c;
  Vector3d e = Vector3d::Zero();
  double radius = 0;
};

Core makeCore(const ConvexShape& s, const SE3& pose) {
  Core k{pose.rotation(), pose.translation()};
  switch (s.type) {
    case ConvexShape::Type::Sphere:
      k.radius = s.radius;
      break;
    case ConvexShape::Type::Capsule:
      k.e.z() = s.halfLength;
      k.radius = s.radius;
      break;
    case ConvexShape::Type::Box:
      k.e = s.halfExtents;
      break;
  }
  return k;
}

Vector3d coreSupport(const Core& k, const Vector3d& d) {
  const Vector3d l = k.R.transpose() * d;
  Vector3d p;
  for (int i = 0; i < 3; ++i) p[i] = l[i] >= 0 ? k.e[i] : -k.e[i];
  return k.c + k.R * p;
}

// Closest (or, overlapping, deepest) points of two cores: a − b = distance n, n from B to A.
struct CoreResult {
  Vector3d a, b, n;
  double distance;
};

CoreResult fromPoints(const Vector3d& a, const Vector3d& b, const Vector3d& fallbackNormal) {
  const Vector3d d = a - b;
  const double len = d.norm();
  if (len > kCoincident) return {a, b, d / len, len};
  return {a, b, fallbackNormal, len};
}

CoreResult flipped(const CoreResult& r) {
  return {r.b, r.a, -r.n, r.distance};
}

// A unit vector the caller's fallback normal should point along when possible.
Vector3d orientedLike(const Vector3d& n, const Vector3d& hint) {
  return n.dot(hint) < 0 ? -n : n;
}

Vector3d segmentStart(const Core& k) {
  return k.c - k.e.z() * k.R.col(2);
}
Vector3d segmentEnd(const Core& k) {
  return k.c + k.e.z() * k.R.col(2);
}

CoreResult pointPoint(const Core& A, const Core& B) {
  return fromPoints(A.c, B.c, Vector3d::UnitZ());
}

// Point core A against segment core B.
CoreResult pointSegment(const Core& A, const Core& B) {
  const Vector3d q0 = segmentStart(B), d = segmentEnd(B) - q0;
  const double dd = d.squaredNorm();
  const double t = dd > kDegenerateSquared ? std::clamp((A.c - q0).dot(d) / dd, 0.0, 1.0) : 0.0;
  // On the axis any direction across it is a shortest way out.
  return fromPoints(A.c, q0 + t * d, B.R.col(0));
}

CoreResult segmentSegment(const Core& A, const Core& B) {
  const Vector3d p0 = segmentStart(A), p1 = segmentEnd(A), q0 = segmentStart(B), q1 = segmentEnd(B);
  double s = 0, t = 0;
  closestSegmentParameters(p0, p1, q0, q1, s, t);
  const Vector3d a = p0 + s * (p1 - p0), b = q0 + t * (q1 - q0);
  // Crossing segments: the common perpendicular; parallel ones: any perpendicular of A.
  Vector3d fallback = A.R.col(2).cross(B.R.col(2));
  const double len = fallback.norm();
  fallback = len > 1e-9 ? Vector3d(fallback / len) : Vector3d(A.R.col(0));
  return fromPoints(a, b, orientedLike(fallback, A.c - B.c));
}

// Point core A against box core B; inside, the way out is through the nearest face.
CoreResult pointBox(const Core& A, const Core& B) {
  const Vector3d local = B.R.transpose() * (A.c - B.c);
  const Vector3d clamped = local.cwiseMax(-B.e).cwiseMin(B.e);
  if ((local - clamped).squaredNorm() > kCoincident * kCoincident)
    return fromPoints(A.c, B.c + B.R * clamped, Vector3d::UnitZ());
  double depth = kInf;
  Vector3d n = Vector3d::UnitZ();
  for (int i = 0; i < 3; ++i) {
    const double up = B.e[i] - local[i], down = B.e[i] + local[i];
    if (up < depth) {
      depth = up;
      n = B.R.col(i);
    }
    if (down < depth) {
      depth = down;
      n = -B.R.col(i);
    }
  }
  return {A.c, A.c + depth * n, n, -depth};
}

// The simplex of GJK: vertices w = a − b of the Minkowski difference, with the points of A
// and B they come from and their barycentric weights in the current closest point.
struct Simplex {
  std::array<Vector3d, 4> w, a, b;
  std::array<double, 4> lambda{};
  int size = 0;
};

// Closest point to the origin of the hull of the simplex, by trying every face (at most 15):
// each candidate is a point of the hull, so the nearest valid one is the answer, with no
// region logic to get wrong in degenerate cases. Reduces the simplex to that face. Returns
// false when the origin is inside the tetrahedron.
bool closestOnSimplex(Simplex& s, Vector3d& v) {
  double best = kInf;
  int bestMask = 0;
  std::array<double, 4> bestLambda{};
  const int n = s.size;
  for (int k = 1; k <= n; ++k) {
    for (int mask = 1; mask < (1 << n); ++mask) {
      int idx[4], m = 0;
      for (int i = 0; i < n; ++i)
        if (mask & (1 << i)) idx[m++] = i;
      if (m != k) continue;
      std::array<double, 4> lam{};
      Vector3d x;
      if (k == 1) {
        x = s.w[idx[0]];
        lam[0] = 1;
      } else if (k == 2) {
        const Vector3d& p0 = s.w[idx[0]];
        const Vector3d e = s.w[idx[1]] - p0;
        const double ee = e.squaredNorm();
        if (ee <= kDegenerateSquared) continue;
        const double t = -p0.dot(e) / ee;
        if (t < 0 || t > 1) continue;
        x = p0 + t * e;
        lam[0] = 1 - t;
        lam[1] = t;
      } else if (k == 3) {
        const Vector3d &p0 = s.w[idx[0]], &p1 = s.w[idx[1]], &p2 = s.w[idx[2]];
        const Vector3d nrm = (p1 - p0).cross(p2 - p0);
        const double nn = nrm.squaredNorm();
        if (nn <= 1e-20 * (p1 - p0).squaredNorm() * (p2 - p0).squaredNorm() || nn == 0) continue;
        x = nrm * (nrm.dot(p0) / nn);
        lam[0] = (p1 - x).cross(p2 - x).dot(nrm) / nn;
        lam[1] = (p2 - x).cross(p0 - x).dot(nrm) / nn;
        lam[2] = 1 - lam[0] - lam[1];
        if (lam[0] < 0 || lam[1] < 0 || lam[2] < 0) continue;
      } else {
        const Vector3d &p0 = s.w[idx[0]], e1 = s.w[idx[1]] - p0, e2 = s.w[idx[2]] - p0,
                       e3 = s.w[idx[3]] - p0;
        const double det = e1.dot(e2.cross(e3));
        if (std::abs(det) <= 1e-14 * e1.norm() * e2.norm() * e3.norm() || det == 0) continue;
        lam[1] = -p0.dot(e2.cross(e3)) / det;
        lam[2] = e1.dot((-p0).cross(e3)) / det;
        lam[3] = e1.dot(e2.cross(-p0)) / det;
        lam[0] = 1 - lam[1] - lam[2] - lam[3];
        if (lam[0] < 0 || lam[1] < 0 || lam[2] < 0 || lam[3] < 0) continue;
        v.setZero();
        return false;
      }
      const double xx = x.squaredNorm();
      if (xx < best) {
        best = xx;
        bestMask = mask;
        for (int i = 0; i < k; ++i)
          bestLambda[static_cast<std::size_t>(idx[i])] = lam[static_cast<std::size_t>(i)];
        v = x;
      }
    }
  }
  Simplex r;
  for (int i = 0; i < n; ++i) {
    if (!(bestMask & (1 << i))) continue;
    const auto j = static_cast<std::size_t>(r.size++), si = static_cast<std::size_t>(i);
    r.w[j] = s.w[si];
    r.a[j] = s.a[si];
    r.b[j] = s.b[si];
    r.lambda[j] = bestLambda[si];
  }
  s = r;
  return true;
}

// GJK on the cores (polytopes, so it ends exactly). Returns false when they overlap or
// touch within kTouching; otherwise the closest points.
bool gjk(const Core& A, const Core& B, Vector3d& ca, Vector3d& cb) {
  Simplex s;
  Vector3d v = A.c - B.c;
  if (v.squaredNorm() < kDegenerateSquared) v = Vector3d::UnitX();
  s.a[0] = coreSupport(A, -v);
  s.b[0] = coreSupport(B, v);
  s.w[0] = s.a[0] - s.b[0];
  s.lambda[0] = 1;
  s.size = 1;
  v = s.w[0];
  for (int it = 0; it < 64; ++it) {
    const double vv = v.squaredNorm();
    if (vv <= kTouching * kTouching) return false;
    const Vector3d a = coreSupport(A, -v), b = coreSupport(B, v), w = a - b;
    // The support plane bounds the distance from below: stop when it meets |v|.
    if (vv - v.dot(w) <= 1e-13 * vv) break;
    bool repeated = false;
    for (int i = 0; i < s.size; ++i)
      repeated =
          repeated || (w - s.w[static_cast<std::size_t>(i)]).squaredNorm() <= kDegenerateSquared;
    if (repeated) break;
    const auto j = static_cast<std::size_t>(s.size++);
    s.w[j] = w;
    s.a[j] = a;
    s.b[j] = b;
    Vector3d next = Vector3d::Zero();
    if (!closestOnSimplex(s, next)) return false;
    const bool progress = next.squaredNorm() < vv * (1 - 1e-14);
    v = next;
    if (!progress) break;
  }
  ca.setZero();
  cb.setZero();
  for (int i = 0; i < s.size; ++i) {
    const auto si = static_cast<std::size_t>(i);
    ca += s.lambda[si] * s.a[si];
    cb += s.lambda[si] * s.b[si];
  }
  return (ca - cb).squaredNorm() > kTouching * kTouching;
}

// Penetration depth of overlapping cores by the separating-axis theorem: for these
// polytopes the smallest separating translation is along a face normal of either or the
// cross product of an edge of each, so the 15 axes give it exactly.
void separatingAxes(const Core& A, const Core& B, Vector3d& n, double& depth) {
  depth = kInf;
  n = Vector3d::UnitZ();
  auto test = [&](const Vector3d& u, double preference) {
    const double ra = A.e.dot((A.R.transpose() * u).cwiseAbs());
    const double rb = B.e.dot((B.R.transpose() * u).cwiseAbs());
    const double ca = A.c.dot(u), cb = B.c.dot(u);
    const double plus = (cb + rb) - (ca - ra), minus = (ca + ra) - (cb - rb);
    if (plus + preference < depth) {
      depth = plus;
      n = u;
    }
    if (minus + preference < depth) {
      depth = minus;
      n = -u;
    }
  };
  for (int i = 0; i < 3; ++i) {
    test(A.R.col(i), 0);
    test(B.R.col(i), 0);
  }
  // Face normals win ties: an edge-edge axis equal to a face's only tilts the witness.
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const Vector3d u = A.R.col(i).cross(B.R.col(j));
      const double len = u.norm();
      if (len > 1e-9) test(u / len, 1e-12);
    }
}

CoreResult generalCore(const Core& A, const Core& B) {
  Vector3d a, b;
  if (gjk(A, B, a, b)) {
    const Vector3d d = a - b;
    const double len = d.norm();
    return {a, b, d / len, len};
  }
  Vector3d n;
  double depth = 0;
  separatingAxes(A, B, n, depth);
  // The deepest points are where the cores touch once A has been moved out along n.
  Core moved = A;
  moved.c += (depth + kSeparationMargin) * n;
  if (!gjk(moved, B, a, b)) {
    a = coreSupport(moved, -n);
    b = a - kSeparationMargin * n;
  }
  return {b - depth * n, b, n, -depth};
}

ShapeDistance compose(const CoreResult& r, double radiusA, double radiusB) {
  ShapeDistance out;
  out.normal = r.n;
  out.distance = r.distance - radiusA - radiusB;
  out.pointB = r.b + radiusB * r.n;
  out.pointA = out.pointB + out.distance * r.n;
  out.coreB = r.b;
  out.coreA = out.pointA + radiusA * r.n;
  return out;
}

}  // namespace

ConvexShape ConvexShape::sphere(double radius) {
  ConvexShape s;
  s.type = Type::Sphere;
  s.radius = radius;
  return s;
}

ConvexShape ConvexShape::capsule(double radius, double length) {
  ConvexShape s;
  s.type = Type::Capsule;
  s.radius = radius;
  s.halfLength = length / 2;
  return s;
}

ConvexShape ConvexShape::box(const Eigen::Vector3d& size) {
  ConvexShape s;
  s.type = Type::Box;
  s.halfExtents = size / 2;
  return s;
}

double ConvexShape::boundingRadius() const {
  switch (type) {
    case Type::Sphere:
      return radius;
    case Type::Capsule:
      return halfLength + radius;
    case Type::Box:
      return halfExtents.norm();
  }
  return 0;
}

const char* toString(ConvexShape::Type type) {
  switch (type) {
    case ConvexShape::Type::Sphere:
      return "sphere";
    case ConvexShape::Type::Capsule:
      return "capsule";
    case ConvexShape::Type::Box:
      return "box";
  }
  return "?";
}

void closestSegmentParameters(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                              const Eigen::Vector3d& q0, const Eigen::Vector3d& q1, double& s,
                              double& t) {
  const Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  s = t = 0;
  if (a <= kDegenerateSquared && e <= kDegenerateSquared) return;
  if (a <= kDegenerateSquared) {
    t = std::clamp(f / e, 0.0, 1.0);
    return;
  }
  const double c = d1.dot(r);
  if (e <= kDegenerateSquared) {
    s = std::clamp(-c / a, 0.0, 1.0);
    return;
  }
  const double b = d1.dot(d2), denom = a * e - b * b;
  if (denom > 1e-12 * a * e) {
    s = (b * f - c * e) / denom;
    t = (a * f - b * c) / denom;
    if (s >= 0 && s <= 1 && t >= 0 && t <= 1) return;
  } else {
    // Parallel: where the projections overlap every pair across is closest; take the middle.
    const double s0 = -c / a, s1 = (b - c) / a;
    const double lo = std::max(0.0, std::min(s0, s1)), hi = std::min(1.0, std::max(s0, s1));
    if (lo <= hi) {
      s = 0.5 * (lo + hi);
      t = std::clamp((f + s * b) / e, 0.0, 1.0);
      return;
    }
  }
  // The minimum of the convex distance over the parameter square, away from its free
  // minimizer, lies on one of the square's four sides.
  double best = kInf;
  auto consider = [&](double si, double ti) {
    const double dd = (r + si * d1 - ti * d2).squaredNorm();
    if (dd < best) {
      best = dd;
      s = si;
      t = ti;
    }
  };
  consider(0.0, std::clamp(f / e, 0.0, 1.0));
  consider(1.0, std::clamp((f + b) / e, 0.0, 1.0));
  consider(std::clamp(-c / a, 0.0, 1.0), 0.0);
  consider(std::clamp((b - c) / a, 0.0, 1.0), 1.0);
}

Eigen::Vector3d shapeSupport(const ConvexShape& shape, const SE3& pose,
                             const Eigen::Vector3d& direction) {
  const Core k = makeCore(shape, pose);
  return coreSupport(k, direction) + k.radius * direction.normalized();
}

ShapeDistance shapeDistance(const ConvexShape& a, const SE3& poseA, const ConvexShape& b,
                            const SE3& poseB) {
  using T = ConvexShape::Type;
  const Core A = makeCore(a, poseA), B = makeCore(b, poseB);
  CoreResult r;
  if (a.type == T::Sphere && b.type == T::Sphere)
    r = pointPoint(A, B);
  else if (a.type == T::Sphere && b.type == T::Capsule)
    r = pointSegment(A, B);
  else if (a.type == T::Capsule && b.type == T::Sphere)
    r = flipped(pointSegment(B, A));
  else if (a.type == T::Capsule && b.type == T::Capsule)
    r = segmentSegment(A, B);
  else if (a.type == T::Sphere && b.type == T::Box)
    r = pointBox(A, B);
  else if (a.type == T::Box && b.type == T::Sphere)
    r = flipped(pointBox(B, A));
  else
    r = generalCore(A, B);
  return compose(r, A.radius, B.radius);
}

ShapeDistance shapeDistanceGeneral(const ConvexShape& a, const SE3& poseA, const ConvexShape& b,
                                   const SE3& poseB) {
  const Core A = makeCore(a, poseA), B = makeCore(b, poseB);
  return compose(generalCore(A, B), A.radius, B.radius);
}

}  // namespace mrqp
