#include "mrqp/control/support_polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mrqp {
namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

}  // namespace

void convexHull(std::vector<Eigen::Vector2d>& pts, std::vector<Eigen::Vector2d>& hull) {
  hull.clear();
  if (pts.size() < 3) {
    hull.assign(pts.begin(), pts.end());
    return;
  }
  // Coordinates equal up to rounding (the corners of two coplanar feet) must compare equal,
  // or the monotone chain walks collinear points in a scrambled order: snap to 1 nm.
  for (auto& p : pts) p = (p * 1e9).array().round().matrix() / 1e9;
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  // Andrew's monotone chain, lower then upper hull.
  for (const auto& p : pts) {
    while (hull.size() >= 2 && cross(hull[hull.size() - 2], hull.back(), p) <= 1e-12)
      hull.pop_back();
    hull.push_back(p);
  }
  const std::size_t lower = hull.size() + 1;
  for (auto it = pts.rbegin() + 1; it != pts.rend(); ++it) {
    while (hull.size() >= lower && cross(hull[hull.size() - 2], hull.back(), *it) <= 1e-12)
      hull.pop_back();
    hull.push_back(*it);
  }
  hull.pop_back();
}

Eigen::Vector2d polygonCentroid(const std::vector<Eigen::Vector2d>& h) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : h) mean += p;
  if (h.empty()) return mean;
  mean /= static_cast<double>(h.size());
  if (h.size() < 3) return mean;
  double area = 0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < h.size(); ++i) {
    const Eigen::Vector2d& a = h[i];
    const Eigen::Vector2d& b = h[(i + 1) % h.size()];
    const double w = a.x() * b.y() - b.x() * a.y();
    area += w;
    c += w * (a + b);
  }
  if (std::abs(area) < 1e-12) return mean;
  return c / (3.0 * area);
}

double polygonMargin(const std::vector<Eigen::Vector2d>& h, const Eigen::Vector2d& p) {
  if (h.empty()) return -std::numeric_limits<double>::infinity();
  if (h.size() == 1) return -(p - h[0]).norm();
  double inside = std::numeric_limits<double>::infinity();
  double outside = std::numeric_limits<double>::infinity();
  bool out = false;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const Eigen::Vector2d& a = h[i];
    const Eigen::Vector2d& b = h[(i + 1) % h.size()];
    const Eigen::Vector2d e = b - a;
    const double len = e.norm();
    if (len < 1e-15) continue;
    // Counter-clockwise polygon: the inside is on the left of every edge.
    const double signedDist = cross(a, b, p) / len;
    inside = std::min(inside, signedDist);
    if (signedDist < 0) out = true;
    const double t = std::clamp((p - a).dot(e) / (len * len), 0.0, 1.0);
    outside = std::min(outside, (a + t * e - p).norm());
  }
  if (h.size() == 2) return -outside;
  return out ? -outside : inside;
}

Eigen::Vector2d capturePoint(const Eigen::Vector3d& com, const Eigen::Vector3d& vel, double height,
                             double gravity) {
  // Below 10 cm the pendulum's time constant would make any drift look like a fall.
  const double omega = std::sqrt(gravity / std::max(0.1, height));
  return com.head<2>() + vel.head<2>() / omega;
}

bool comReadyForRemoval(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector3d& com,
                        const Eigen::Vector3d& vel, double height, double gravity, double margin,
                        double speed) {
  if (polygonMargin(hull, com.head<2>()) < margin) return false;
  return vel.head<2>().norm() < speed ||
         polygonMargin(hull, capturePoint(com, vel, height, gravity)) >= margin;
}

double supportPolygon(const World& world, int entity, std::vector<Eigen::Vector2d>& points,
                      std::vector<Eigen::Vector2d>& hull) {
  points.clear();
  double z = 0;
  for (int c = 0; c < static_cast<int>(world.contacts().size()); ++c) {
    const Contact& ct = world.contact(c);
    if (ct.entityA != entity || world.entity(ct.entityB).kind() != EntityKind::Environment)
      continue;
    const ContactKinematics& k = world.contactKinematics(c);
    for (int p = 0; p < ct.numPoints(); ++p) {
      points.emplace_back(k.points(0, p), k.points(1, p));
      z += k.points(2, p);
    }
  }
  const double height = points.empty() ? 0.0 : z / static_cast<double>(points.size());
  convexHull(points, hull);
  return height;
}

}  // namespace mrqp
