#pragma once
/// @file
/// Support polygons: the convex hull of the ground projections of support contact points.

#include <Eigen/Core>
#include <vector>

#include "mrqp/control/world.hpp"

namespace mrqp {

/// Convex hull (counter-clockwise) of `points` into `hull`; collinear points dropped and
/// `points` snapped to a 1 nm grid and sorted in place. Allocation-free when `hull` has
/// capacity for points.size() + 1 entries.
void convexHull(std::vector<Eigen::Vector2d>& points, std::vector<Eigen::Vector2d>& hull);
/// Area centroid of a convex polygon (vertex mean for degenerate ones).
Eigen::Vector2d polygonCentroid(const std::vector<Eigen::Vector2d>& hull);
/// Signed distance from `p` to the polygon's boundary: positive inside, negative outside.
double polygonMargin(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p);

/// Capture point of a linear inverted pendulum: where a CoM at `com` moving at `vel`, at
/// height `height` above its supports, would have to step to come to rest (ground plane).
Eigen::Vector2d capturePoint(const Eigen::Vector3d& com, const Eigen::Vector3d& vel, double height,
                             double gravity);
/// Whether a support may be let go of, leaving `hull`: the CoM is `margin` inside it, and
/// has either settled (slower than `speed`) or has its capture point `margin` inside too (a
/// CoM drifting inwards need not stop first).
bool comReadyForRemoval(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector3d& com,
                        const Eigen::Vector3d& vel, double height, double gravity, double margin,
                        double speed);

/// Support polygon of entity `entity`: its contacts with environment entities (E1), after
/// World::updateDynamics. `points` is a scratch buffer. Returns the mean height of the
/// contact points (what a CoM height is taken above; 0 without support).
double supportPolygon(const World& world, int entity, std::vector<Eigen::Vector2d>& points,
                      std::vector<Eigen::Vector2d>& hull);

}  // namespace mrqp
