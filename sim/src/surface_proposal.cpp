// Contact surfaces from collision geometry: every collision shape as the box the simulators
// collide (a primitive's bounds, a mesh's bounds), placed at a configuration; soles on the
// lowest downward faces, palms on the most medial faces of the hands.

#include "mrqp/sim/surface_proposal.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "mrqp/error.hpp"
#include "mrqp/model/algorithms.hpp"
#include "mrqp/model/data.hpp"
#include "mrqp/sim/mesh_bounds.hpp"

namespace mrqp {
namespace {

// A collision shape as a box: its centre frame in the link frame, half extents, and where
// the link is at the configuration.
struct CollisionBox {
  std::string link;
  int body = 0;
  SE3 inLink;  // box centre frame in the link frame
  SE3 world;   // box centre frame in the world at q
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
};

std::vector<CollisionBox> collisionBoxes(const Model& model, const Data& data) {
  std::vector<CollisionBox> out;
  for (const Geometry& g : model.collisions()) {
    Eigen::AlignedBox3d box;
    switch (g.shape) {
      case Geometry::Shape::Box:
        box = Eigen::AlignedBox3d(-g.size / 2, g.size / 2);
        break;
      case Geometry::Shape::Cylinder:
        box = Eigen::AlignedBox3d(Eigen::Vector3d(-g.radius, -g.radius, -g.length / 2),
                                  Eigen::Vector3d(g.radius, g.radius, g.length / 2));
        break;
      case Geometry::Shape::Sphere:
        box = Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-g.radius),
                                  Eigen::Vector3d::Constant(g.radius));
        break;
      case Geometry::Shape::Mesh: {
        const auto b = meshBounds(g.meshFile.empty() ? g.meshUri : g.meshFile, g.scale);
        if (!b) continue;  // the simulators collide a placeholder: nothing to stand on
        box = *b;
        break;
      }
    }
    const int frame = g.frame >= 0 ? g.frame : model.findFrame(g.link).value_or(-1);
    if (frame < 0) continue;
    CollisionBox c;
    c.link = g.link;
    c.body = model.frame(frame).body;
    c.inLink = g.origin * SE3(Eigen::Matrix3d::Identity(), box.center());
    c.world = data.framePlacement(frame) * c.inLink;
    c.half = box.sizes() / 2;
    out.push_back(c);
  }
  return out;
}

// One face of a box: axis k, sign s (outward normal s e_k in the box frame).
struct Face {
  const CollisionBox* box = nullptr;
  int axis = 0;
  double sign = 1;
  Eigen::Vector3d normal() const { return box->world.rotation().col(axis) * sign; }
  Eigen::Vector3d centre() const {
    return box->world.actPoint(sign * box->half[axis] * Eigen::Vector3d::Unit(axis));
  }
};

// The surface on `f`: x the in-plane box axis nearest world +x, z the face normal.
ProposedSurface surfaceOn(const Face& f, const std::string& name, const std::string& why) {
  const CollisionBox& b = *f.box;
  const Eigen::Matrix3d& R = b.world.rotation();
  int xAxis = -1;
  double best = -1;
  for (int k = 0; k < 3; ++k)
    if (k != f.axis && std::abs(R(0, k)) > best) best = std::abs(R(0, k)), xAxis = k;
  const int yAxis = 3 - f.axis - xAxis;
  // Box-frame axes of the surface frame.
  const Eigen::Vector3d z = f.sign * Eigen::Vector3d::Unit(f.axis);
  const Eigen::Vector3d x = (R(0, xAxis) >= 0 ? 1.0 : -1.0) * Eigen::Vector3d::Unit(xAxis);
  Eigen::Matrix3d S;
  S << x, z.cross(x), z;
  ProposedSurface p;
  p.name = name;
  p.link = b.link;
  p.placement = b.inLink * SE3(S, f.sign * b.half[f.axis] * Eigen::Vector3d::Unit(f.axis));
  p.size = Eigen::Vector2d(1.8 * b.half[xAxis], 1.8 * b.half[yAxis]);
  p.why = fmt::format("{}: the {}{} face of a {:.3f} x {:.3f} x {:.3f} collision box", why,
                      f.sign > 0 ? "+" : "-", "xyz"[f.axis], 2 * b.half.x(), 2 * b.half.y(),
                      2 * b.half.z());
  return p;
}

// The faces of `boxes` whose world normal is within `angle` of `dir`.
std::vector<Face> facesToward(const std::vector<const CollisionBox*>& boxes,
                              const Eigen::Vector3d& dir, double angle) {
  std::vector<Face> out;
  for (const CollisionBox* b : boxes)
    for (int k = 0; k < 3; ++k)
      for (double s : {1.0, -1.0}) {
        Face f{b, k, s};
        if (f.normal().dot(dir) > std::cos(angle)) out.push_back(f);
      }
  return out;
}

// The bodies from `body` up to the root.
std::set<int> chainToRoot(const Model& model, int body) {
  std::set<int> out;
  for (int b = body; b > 0; b = model.body(b).parent) out.insert(b);
  return out;
}

}  // namespace

std::vector<ProposedSurface> proposeSurfaces(const Model& model, const Eigen::VectorXd& q) {
  Data data(model);
  forwardKinematics(model, data, q);
  updateFramePlacements(model, data);
  const std::vector<CollisionBox> boxes = collisionBoxes(model, data);
  if (boxes.empty())
    throw Error(
        fmt::format("model '{}' has no collision geometry to put surfaces on", model.name()));
  const double rootY = data.bodyPlacement(model.hasFloatingBase() ? 1 : 0).translation().y();
  std::vector<ProposedSurface> out;
  std::set<int> legs;
  for (const auto& [side, sign] : {std::pair{"Left", 1.0}, std::pair{"Right", -1.0}}) {
    // Feet: the lowest box on this side, its face that looks down.
    const CollisionBox* foot = nullptr;
    double lowest = 1e9;
    for (const CollisionBox& b : boxes) {
      if (sign * (b.world.translation().y() - rootY) <= 0) continue;
      double z = b.world.translation().z();
      for (int k = 0; k < 3; ++k) z -= std::abs(b.world.rotation()(2, k)) * b.half[k];
      if (z < lowest - 1e-9) lowest = z, foot = &b;
    }
    if (!foot)
      throw Error(
          fmt::format("model '{}': no collision geometry on its {} side", model.name(), side));
    const auto down = facesToward({foot}, -Eigen::Vector3d::UnitZ(), 15 * std::numbers::pi / 180);
    if (down.empty())
      throw Error(
          fmt::format("model '{}': the lowest box on the {} side ({}) has no face "
                      "within 15 deg of level: no sole proposed",
                      model.name(), side, foot->link));
    out.push_back(surfaceOn(down.front(), fmt::format("{}Foot", side),
                            fmt::format("the lowest collision box on the {} side", side)));
    const std::set<int> chain = chainToRoot(model, foot->body);
    legs.insert(chain.begin(), chain.end());
  }
  for (const auto& [side, sign] : {std::pair{"Left", 1.0}, std::pair{"Right", -1.0}}) {
    // Hands: the lowest body outside the legs on this side; its boxes, its parent's and its
    // children's; the face toward the midline that stands out most toward it.
    const CollisionBox* low = nullptr;
    for (const CollisionBox& b : boxes)
      if (!legs.count(b.body) && b.body > (model.hasFloatingBase() ? 1 : 0) &&
          sign * (b.world.translation().y() - rootY) > 0 &&
          (!low || b.world.translation().z() < low->world.translation().z()))
        low = &b;
    if (!low) continue;  // no arm on this side: no palm proposed
    const int hand = low->body;
    std::vector<const CollisionBox*> near;
    for (const CollisionBox& b : boxes)
      if (b.body == hand || b.body == model.body(hand).parent || model.body(b.body).parent == hand)
        near.push_back(&b);
    const Eigen::Vector3d medial(0, -sign, 0);
    const Face* best = nullptr;
    const auto faces = facesToward(near, medial, 30 * std::numbers::pi / 180);
    for (const Face& f : faces) {
      const double area = 4 * f.box->half.prod() / f.box->half[f.axis];
      if (area < 0.02 * 0.03) continue;  // an edge of a finger is no palm
      if (!best || f.centre().dot(medial) > best->centre().dot(medial) + 1e-6) best = &f;
    }
    if (!best) continue;
    out.push_back(surfaceOn(*best, fmt::format("{}Hand", side),
                            fmt::format("the face of the {} hand toward the midline", side)));
  }
  return out;
}

std::string surfacesYaml(const std::vector<ProposedSurface>& surfaces, const std::string& header) {
  std::string out = header + "surfaces:\n";
  for (const ProposedSurface& s : surfaces) {
    const Eigen::Vector3d t = s.placement.translation(), r = matrixToRpy(s.placement.rotation());
    out += fmt::format(
        "  # {}\n  - name: {}\n    link: {}\n    type: planar\n"
        "    origin: {{xyz: [{:.4f}, {:.4f}, {:.4f}], rpy: [{:.6f}, {:.6f}, {:.6f}]}}\n"
        "    size: [{:.3f}, {:.3f}]\n",
        s.why, s.name, s.link, t.x(), t.y(), t.z(), r.x(), r.y(), r.z(), s.size.x(), s.size.y());
  }
  return out;
}

}  // namespace mrqp
