#pragma once
/// @file
/// Signed distance between convex shapes (sphere, capsule, oriented box) with witness points
/// and normal, for collision avoidance. Every function here is allocation-free.
///
/// Each shape is a core (a point, a segment along its frame's z axis, or a box) swept by a
/// sphere of its radius, so the distance of two shapes is the distance of their cores minus
/// both radii. Cores of spheres and capsules are handled in closed form; pairs involving a
/// box core use GJK on the support functions when apart, and the separating-axis theorem
/// (exact for these polytopes) for the penetration depth when they overlap.

#include <Eigen/Core>
#include <cstdint>

#include "mrqp/model/spatial.hpp"

namespace mrqp {

/// A convex shape in its own frame: sphere about the origin, capsule along z, or box
/// centred at the origin with axes along the frame's.
struct ConvexShape {
  enum class Type : std::uint8_t { Sphere, Capsule, Box };
  Type type = Type::Sphere;
  double radius = 0;      ///< Sphere and capsule radius (m).
  double halfLength = 0;  ///< Capsule: half the length of its segment, from −h z to +h z (m).
  Eigen::Vector3d halfExtents = Eigen::Vector3d::Zero();  ///< Box: half side lengths (m).

  /// A sphere of `radius`.
  static ConvexShape sphere(double radius);
  /// A capsule of `radius` around a segment of `length` along z (total extent length + 2 r).
  static ConvexShape capsule(double radius, double length);
  /// A box of full side lengths `size`.
  static ConvexShape box(const Eigen::Vector3d& size);
  /// Radius of the ball about the frame origin that contains the shape (broad phase).
  double boundingRadius() const;
};

/// "sphere", "capsule", "box".
const char* toString(ConvexShape::Type type);

/// Result of a distance query between shapes A and B.
struct ShapeDistance {
  /// Signed distance: positive apart, zero touching, negative overlapping (−depth, the
  /// smallest translation of A along `normal` that separates them).
  double distance = 0;
  /// Witness points on the surfaces of A and B (world): the closest points when apart, the
  /// deepest points when overlapping. Always pointA − pointB = distance · normal.
  Eigen::Vector3d pointA = Eigen::Vector3d::Zero();
  Eigen::Vector3d pointB = Eigen::Vector3d::Zero();
  /// Unit normal from B to A: moving A along it increases the distance.
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  /// The witnesses on the cores (a sphere's centre, a point of a capsule's segment; for a box
  /// its surface point): pointA = coreA − radiusA · normal, likewise for B. The distance moves
  /// with these material points only, so derivatives taken at them are free of the spurious
  /// centripetal term a surface point of a spinning sphere would add.
  Eigen::Vector3d coreA = Eigen::Vector3d::Zero();
  Eigen::Vector3d coreB = Eigen::Vector3d::Zero();
};

/// Signed distance of `a` placed at `poseA` and `b` at `poseB` (world). Closed forms for
/// sphere/sphere, sphere/capsule, capsule/capsule and sphere/box; GJK and the separating
/// axes for pairs with a box and a capsule or two boxes.
ShapeDistance shapeDistance(const ConvexShape& a, const SE3& poseA, const ConvexShape& b,
                            const SE3& poseB);

/// The same query always through the general method (GJK and separating axes), for any
/// pair; agrees with shapeDistance up to the general method's tolerance (about 1e-9 m).
ShapeDistance shapeDistanceGeneral(const ConvexShape& a, const SE3& poseA, const ConvexShape& b,
                                   const SE3& poseB);

/// Support point: the point of the shape farthest along `direction` (world, non-zero).
Eigen::Vector3d shapeSupport(const ConvexShape& shape, const SE3& pose,
                             const Eigen::Vector3d& direction);

/// Parameters s, t in [0, 1] of the closest points p0 + s (p1 − p0) and q0 + t (q1 − q0) of
/// two segments. Degenerate segments (points) are allowed; for parallel overlapping
/// segments the middle of the overlap is returned, which keeps the witness steady.
void closestSegmentParameters(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                              const Eigen::Vector3d& q0, const Eigen::Vector3d& q1, double& s,
                              double& t);

}  // namespace mrqp
