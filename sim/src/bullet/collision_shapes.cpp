#include "collision_shapes.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>

#include "mrqp/sim/mesh_bounds.hpp"

namespace mrqp::bullet {

namespace {

double marginFor(const Eigen::Vector3d& halfExtents) {
  return std::min(kShapeMargin, 0.2 * halfExtents.minCoeff());
}

}  // namespace

btCollisionShape* ShapeFactory::primitive(const Geometry& g, SE3& offset) {
  offset = SE3();
  std::unique_ptr<btCollisionShape> shape;
  switch (g.shape) {
    case Geometry::Shape::Box: {
      const Eigen::Vector3d h = g.size / 2;
      auto box = std::make_unique<btBoxShape>(toBt(h));
      box->setMargin(marginFor(h));
      shape = std::move(box);
      break;
    }
    case Geometry::Shape::Cylinder: {
      const Eigen::Vector3d h(g.radius, g.radius, g.length / 2);
      auto cyl = std::make_unique<btCylinderShapeZ>(toBt(h));
      cyl->setMargin(marginFor(h));
      shape = std::move(cyl);
      break;
    }
    case Geometry::Shape::Sphere:
      // A sphere's margin is its radius: nothing to tune.
      shape = std::make_unique<btSphereShape>(g.radius);
      break;
    case Geometry::Shape::Mesh: {
      Eigen::Vector3d lower, upper;
      Eigen::Vector3d h = Eigen::Vector3d::Constant(kPlaceholderMeshBox / 2);
      if (meshBounds(g.meshFile, lower, upper)) {
        lower = lower.cwiseProduct(g.scale);
        upper = upper.cwiseProduct(g.scale);
        // A negative scale mirrors the mesh: the box is the same, only its corners swap.
        h = ((upper - lower).cwiseAbs() / 2).cwiseMax(1e-4);
        offset.translation() = (lower + upper) / 2;
      }
      auto box = std::make_unique<btBoxShape>(toBt(h));
      box->setMargin(marginFor(h));
      shape = std::move(box);
      break;
    }
  }
  shapes_.push_back(std::move(shape));
  return shapes_.back().get();
}

bool ShapeFactory::meshBounds(const std::string& file, Eigen::Vector3d& lower,
                              Eigen::Vector3d& upper) {
  if (auto it = meshCache_.find(file); it != meshCache_.end()) {
    lower = it->second.first;
    upper = it->second.second;
    return lower.x() <= upper.x();
  }
  lower = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  upper = -lower;
  if (auto box = file.empty() ? std::nullopt : mrqp::meshBounds(file)) {
    lower = box->min();
    upper = box->max();
  } else {
    std::fprintf(stderr, "mrqp bullet: cannot read mesh '%s'; colliding with a %.0f mm box\n",
                 file.c_str(), kPlaceholderMeshBox * 1000);
  }
  meshCache_[file] = {lower, upper};
  return lower.x() <= upper.x();
}

btCompoundShape* ShapeFactory::bodyShape(const Model& model, int body, const SE3& bodyToFrame) {
  btCompoundShape* compound = nullptr;
  const SE3 frameFromBody = bodyToFrame.inverse();
  for (const Geometry& g : model.collisions()) {
    int f = g.frame;
    if (f < 0) {
      const auto found = model.findFrame(g.link);
      if (!found) continue;
      f = *found;
    }
    const Frame& frame = model.frame(f);
    if (frame.body != body) continue;
    if (!compound) {
      auto owned = std::make_unique<btCompoundShape>();
      compound = owned.get();
      shapes_.push_back(std::move(owned));
    }
    SE3 offset;
    btCollisionShape* child = primitive(g, offset);
    compound->addChildShape(toBt(frameFromBody * frame.placement * g.origin * offset), child);
  }
  return compound;
}

btCollisionShape* ShapeFactory::placeholder() {
  if (!placeholder_) {
    shapes_.push_back(std::make_unique<btSphereShape>(kPlaceholderRadius));
    placeholder_ = shapes_.back().get();
  }
  return placeholder_;
}

btCollisionShape* ShapeFactory::groundPlane() {
  if (!ground_) {
    shapes_.push_back(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0));
    ground_ = shapes_.back().get();
  }
  return ground_;
}

}  // namespace mrqp::bullet
