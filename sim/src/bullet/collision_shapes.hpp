#pragma once
// Private to the Bullet backend: collision shapes from a Model's collision geometry.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bullet_includes.hpp"
#include "mrqp/model/model.hpp"

namespace mrqp::bullet {

/// Collision margin of boxes and cylinders (m), capped at a fifth of the smallest half
/// extent. Bullet's default of 4 cm is larger than half the humanoid's 3 cm sole box and
/// would round its edges; the margin sits inside the shape, so the size stays exact.
inline constexpr double kShapeMargin = 0.002;
/// Radius of the sphere given to bodies without collision geometry (never collides).
inline constexpr double kPlaceholderRadius = 0.005;
/// Side of the box that stands in for a mesh assimp cannot read (m).
inline constexpr double kPlaceholderMeshBox = 0.02;

/// Owns the shapes of a simulator and builds one compound shape per body.
class ShapeFactory {
 public:
  /// The compound of the collision geometry of every link merged into body `body`, with
  /// child shapes placed relative to `bodyToFrame`⁻¹ (the frame the shape will move with,
  /// given in the body frame). Returns nullptr when the body has no collision geometry.
  btCompoundShape* bodyShape(const Model& model, int body, const SE3& bodyToFrame);
  /// A small sphere for bodies without geometry (Bullet needs a collider on every link).
  btCollisionShape* placeholder();
  /// The plane z = 0.
  btCollisionShape* groundPlane();

 private:
  btCollisionShape* primitive(const Geometry& g, SE3& offset);
  /// Axis-aligned bounds of a mesh file in its own frame (assimp), cached per file.
  bool meshBounds(const std::string& file, Eigen::Vector3d& lower, Eigen::Vector3d& upper);

  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::map<std::string, std::pair<Eigen::Vector3d, Eigen::Vector3d>> meshCache_;
  btCollisionShape* placeholder_ = nullptr;
  btCollisionShape* ground_ = nullptr;
};

}  // namespace mrqp::bullet
