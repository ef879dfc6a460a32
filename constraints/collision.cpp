// collision: keeps convex shapes (spheres, capsules, boxes) on bodies of entities apart with
// one velocity damper per pair of shapes (as in the Tasks library, after Kanoun): within the
// interaction distance di the distance d may shrink at most at ξ (d − ds)/(di − ds), which
// reaches zero at the security distance ds. At acceleration level, over one period dt,
//   nᵀ (J_A qdd_A − J_B qdd_B) ≥ (−ξ (d − ds)/(di − ds) − ḋ)/dt − ½ nᵀ (bias_A − bias_B),
// with n the unit normal from B to A and J, bias those of the witness points on their bodies
// (taken on the shapes' cores: a sphere's centre, a capsule's segment). Half the bias, not all
// of it: the state advances by semi-implicit Euler (v += qdd dt, q ⊕= v dt), so the distance
// after one tick is d + dt ḋ + dt² (nᵀ J qdd + ½ nᵀ bias); with the whole bias the distance
// creeps below ds by ½ nᵀ bias dt (di − ds)/ξ whenever the points move on curved paths.
// Beyond di a row stays in the layout with no lower side, so rows never come and go between
// contact events.

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "mrqp/config/schema.hpp"
#include "mrqp/control/context.hpp"
#include "mrqp/model/algorithms.hpp"
#include "mrqp/model/convex_distance.hpp"
#include "mrqp/plugin/plugin.hpp"
#include "mrqp/qp/constraint.hpp"
#include "mrqp/qp/qp_problem.hpp"

namespace mrqp {
namespace {

std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size() && i < 60; ++i) out += (i ? ", " : "") + names[i];
  if (names.size() > 60) out += ", ...";
  return out.empty() ? "none" : out;
}

SE3 readOrigin(const ConfigNode& node) {
  const ConfigNode o = node["origin"];
  if (!o.isDefined() || o.isNull()) return SE3();
  o.checkKeys({"xyz", "rpy"});
  return SE3::fromRpyXyz(o.get<Eigen::Vector3d>("rpy", Eigen::Vector3d::Zero()),
                         o.get<Eigen::Vector3d>("xyz", Eigen::Vector3d::Zero()));
}

// The scalar settings; shapes and pairs are read from the YAML by the constraint itself.
struct CollisionConfig {
  std::string name = "collision";
  std::optional<double> dt;  // the controller's period when absent
  double interactionDistance = 0.05, safetyDistance = 0.01, damping = 0.5;
  double maxAcceleration = 20.0;
};

SchemaField listField(const char* key, const char* doc) {
  return anyField(key, {.doc = doc, .required = true});
}

const Binding<CollisionConfig>& binding() {
  using C = CollisionConfig;
  static const Binding<C> b = std::move(
      Binding<C>("collision",
                 "Collision avoidance between convex shapes on entities' bodies (velocity damper "
                 "per pair)")
          .field("name", &C::name, {.doc = "unique name in the controller"})
          .field("dt", &C::dt,
                 {.doc = "period over which the distance velocity changes",
                  .unit = "s",
                  .min = 0.0,
                  .exclusiveMin = true,
                  .defaultText = "the controller's dt"})
          .field("interaction_distance", &C::interactionDistance,
                 positive("distance di where a pair's damper starts", "m"))
          .field("safety_distance", &C::safetyDistance,
                 {.doc = "distance ds the shapes never come closer than (< di)",
                  .unit = "m",
                  .min = 0.0})
          .field("damping", &C::damping,
                 positive("damper gain xi: approach speed allowed at di", "m/s"))
          .field("max_acceleration", &C::maxAcceleration,
                 positive("largest separating acceleration a row demands; beyond it a pair may "
                          "overshoot into ds instead of the QP failing",
                          "m/s^2"))
          .custom(listField("shapes",
                            "each {name, entity, link (link or surface), type: "
                            "sphere|capsule|box, radius (sphere, capsule), length (capsule "
                            "segment along z), size (box [x y z]), origin {xyz, rpy} in the link "
                            "frame}, or {from_model: true, entity, links (default: all), "
                            "cylinders: capsule|box} naming shapes <entity>/<link>[/<k>]"),
                  [](const ConfigNode&, C&) {})
          .custom(listField("pairs",
                            "each [shapeA, shapeB], or {shape, entity}: the shape against every "
                            "shape of the entity"),
                  [](const ConfigNode&, C&) {}));
  return b;
}

class CollisionConstraint final : public Constraint {
 public:
  CollisionConstraint(const ConfigNode& cfg, const ControlContext& ctx)
      : CollisionConstraint(binding().load(cfg), cfg, ctx) {}
  CollisionConstraint(const CollisionConfig& c, const ConfigNode& cfg, const ControlContext& ctx)
      : Constraint(c.name), world_(*ctx.world) {
    dt_ = c.dt.value_or(ctx.options.dt);
    di_ = c.interactionDistance;
    ds_ = c.safetyDistance;
    if (!(ds_ < di_)) cfg["safety_distance"].fail("must be smaller than interaction_distance");
    xi_ = c.damping;
    maxSeparation_ = c.maxAcceleration;

    const ConfigNode shapes = cfg.required("shapes");
    if (!shapes.isSequence() || shapes.size() == 0)
      shapes.fail("expected a non-empty list of shapes");
    for (const ConfigNode& s : shapes.elements()) {
      if (s.has("from_model"))
        readModelShapes(s);
      else
        readShape(s);
    }
    const ConfigNode pairs = cfg.required("pairs");
    if (!pairs.isSequence() || pairs.size() == 0)
      pairs.fail(
          "expected a non-empty list of pairs ([shapeA, shapeB] or {shape: name, entity: name})");
    for (const ConfigNode& p : pairs.elements()) readPair(p);

    for (const Shape& s : shapes_) {
      const Entity& e = world_.entity(s.entity);
      if (jacobians_.count(s.entity) == 0) jacobians_[s.entity] = Matrix6Xd::Zero(6, e.nv());
    }
  }

  std::string typeName() const override { return "collision"; }

  void layoutChanged(const VariableLayout& layout) override {
    sets_.clear();
    slots_.clear();
    findCarriers();
    ConstraintRows set;
    set.reset(ConstraintRows::Type::Inequality, static_cast<int>(pairs_.size()));
    // One block per entity that is in the QP, shared by every row involving it.
    for (const Pair& p : pairs_)
      for (int shapeEntity : {shapes_[p.a].entity, shapes_[p.b].entity}) {
        const auto carrier = carriers_.find(shapeEntity);
        const int e = carrier == carriers_.end() ? shapeEntity : carrier->second.entity;
        if (slots_.count(e)) continue;
        if (auto b = layout.accelerationBlock(e)) slots_[e] = set.addBlock(layout, *b);
      }
    for (std::size_t r = 0; r < pairs_.size(); ++r) {
      Pair& p = pairs_[r];
      p.slotA = slotOf(p.a);
      p.slotB = slotOf(p.b);
      set.rowNames()[r] = fmt::format("{}[{}~{}]", name(), shapes_[p.a].name, shapes_[p.b].name);
    }
    sets_.push_back(std::move(set));
  }

  void update() override {
    for (Shape& s : shapes_) {
      const Entity& e = world_.entity(s.entity);
      if (e.nv() > 0 && s.body != 0) s.world = e.data().bodyPlacement(s.body) * s.local;
    }
    ConstraintRows& set = sets_.front();
    for (int i = 0; i < set.numBlocks(); ++i) set.coefficients(i).setZero();
    for (std::size_t r = 0; r < pairs_.size(); ++r) {
      const auto row = static_cast<Eigen::Index>(r);
      const Pair& p = pairs_[r];
      const Shape& A = shapes_[p.a];
      const Shape& B = shapes_[p.b];
      set.lower()[row] = -kInf;
      set.upper()[row] = kInf;
      // Broad phase: bounding balls farther apart than di cannot bring the row to life.
      const double reach = A.geometry.boundingRadius() + B.geometry.boundingRadius() + di_;
      if ((A.world.translation() - B.world.translation()).squaredNorm() >= reach * reach) continue;
      const ShapeDistance res = shapeDistance(A.geometry, A.world, B.geometry, B.world);
      // Nothing in the QP moves either shape (an object left out of it): no side to set.
      if (res.distance >= di_ || (p.slotA < 0 && p.slotB < 0)) continue;
      const Eigen::Vector3d& n = res.normal;
      double rate = 0, bias = 0;
      // At the core witnesses: the distance moves with them alone (see ShapeDistance).
      accumulate(A, p.slotA, res.coreA, n, 1.0, row, rate, bias);
      accumulate(B, p.slotB, res.coreB, n, -1.0, row, rate, bias);
      // Shapes that move rigidly together in this configuration: no acceleration changes
      // their distance, and a side would only make the QP infeasible.
      double reachable = 0;
      if (p.slotA >= 0) reachable += set.coefficients(p.slotA).row(row).squaredNorm();
      if (p.slotB >= 0 && p.slotB != p.slotA)
        reachable += set.coefficients(p.slotB).row(row).squaredNorm();
      if (reachable < 1e-18) continue;
      // An object set down on the environment (a box on the table): the contact constraint
      // governs their distance; a damper on top would fight it.
      if (inContact(A.entity, B.entity)) continue;
      // Capped like the joint-limit damper: a shape swung fast into the band may overshoot
      // into its safety distance, rather than demand accelerations no motor has.
      set.lower()[row] = std::min(
          (-xi_ * (res.distance - ds_) / (di_ - ds_) - rate) / dt_ - 0.5 * bias, maxSeparation_);
    }
  }

 private:
  bool inContact(int a, int b) const {
    // Only an object resting on the environment: a robot touching something keeps its
    // pairs (a held box must still stay off the robot's own body).
    const auto kind = [&](int e) { return world_.entity(e).kind(); };
    const bool objectOnEnvironment =
        (kind(a) == EntityKind::Object && kind(b) == EntityKind::Environment) ||
        (kind(b) == EntityKind::Object && kind(a) == EntityKind::Environment);
    if (a == b || !objectOnEnvironment) return false;
    for (const Contact& c : world_.contacts())
      if ((c.entityA == a && c.entityB == b) || (c.entityA == b && c.entityB == a)) return true;
    return false;
  }

  struct Shape {
    std::string name;
    int entity = -1;
    int body = 0;
    SE3 local;  // shape frame in the body frame
    SE3 world;  // shape frame in the world, refreshed every tick (fixed for body 0)
    ConvexShape geometry;
  };
  struct Pair {
    std::size_t a = 0, b = 0;  // shapes; n points from b to a
    int slotA = -1, slotB = -1;
  };

  // An object the QP leaves out (single-robot mode) but the robot holds moves rigidly with
  // the holding body: its shapes are kept clear through that body's motion.
  struct Carrier {
    int entity = -1, body = 0;
  };
  void findCarriers() {
    carriers_.clear();
    for (int i = 0; i < static_cast<int>(world_.contacts().size()); ++i) {
      if (!world_.contactOneSided(i)) continue;
      const Contact& c = world_.contact(i);
      const bool aPlanned = world_.entity(c.entityA).inQp();
      const int held = aPlanned ? c.entityB : c.entityA;
      const int by = aPlanned ? c.entityA : c.entityB;
      const Model& m = world_.entity(by).model();
      const int body = aPlanned ? m.frame(m.surface(c.surfaceA).frame).body : c.bodyB;
      if (carriers_.count(held)) continue;
      carriers_[held] = {by, body};
      if (!jacobians_.count(by)) jacobians_[by] = Matrix6Xd::Zero(6, world_.entity(by).nv());
    }
  }

  int slotOf(std::size_t shape) const {
    const int e = shapes_[shape].entity;
    const auto carrier = carriers_.find(e);
    auto it = slots_.find(carrier == carriers_.end() ? e : carrier->second.entity);
    return it == slots_.end() ? -1 : it->second;
  }

  // Adds sign · nᵀ J of the witness point to the row, and its velocity and bias terms.
  void accumulate(const Shape& s, int slot, const Eigen::Vector3d& point, const Eigen::Vector3d& n,
                  double sign, Eigen::Index row, double& rate, double& bias) {
    const auto carrier = carriers_.find(s.entity);
    const bool carried = carrier != carriers_.end();
    const int entity = carried ? carrier->second.entity : s.entity;
    const int body = carried ? carrier->second.body : s.body;
    const Entity& e = world_.entity(entity);
    if (e.nv() == 0 || body == 0) return;
    const Model& m = e.model();
    rate += sign * n.dot(pointVelocity(m, e.data(), body, point).head<3>());
    bias += sign * n.dot(pointClassicalAcceleration(m, e.data(), body, point).head<3>());
    if (slot < 0) return;
    Matrix6Xd& J = jacobians_.find(entity)->second;
    pointJacobian(m, e.data(), body, point, J);
    Eigen::MatrixXd& C = sets_.front().coefficients(slot);
    for (int k : m.supportDofs(body)) C(row, k) += sign * n.dot(J.col(k).head<3>());
  }

  void addShape(const ConfigNode& at, Shape shape) {
    for (const Shape& s : shapes_)
      if (s.name == shape.name) at.fail(fmt::format("shape '{}' is declared twice", shape.name));
    const Entity& e = world_.entity(shape.entity);
    if (e.nv() == 0 || shape.body == 0) {
      // Never moves: placed once from the model (environment frames are in the world).
      shape.world = shape.local;
    }
    shapes_.push_back(std::move(shape));
  }

  void readShape(const ConfigNode& s) {
    if (!s.isMap())
      s.fail(
          "expected a map (name, entity, link, type, dimensions, origin) or {from_model: true, "
          "...}");
    const std::string type = s.getChoice("type", {"sphere", "capsule", "box"});
    std::vector<std::string> keys{"name", "entity", "link", "type", "origin"};
    if (type == "sphere") keys.insert(keys.end(), {"radius"});
    if (type == "capsule") keys.insert(keys.end(), {"radius", "length"});
    if (type == "box") keys.insert(keys.end(), {"size"});
    s.checkKeys(keys);
    Shape shape;
    shape.name = s.get<std::string>("name");
    if (shape.name.empty()) s["name"].fail("expected a non-empty shape name");
    shape.entity = configEntity(s, world_);
    const int frame = configFrame(s, world_, shape.entity, "link");
    const Frame& f = world_.entity(shape.entity).model().frame(frame);
    shape.body = f.body;
    shape.local = f.placement * readOrigin(s);
    if (type == "sphere") {
      shape.geometry = ConvexShape::sphere(s.getPositive("radius"));
    } else if (type == "capsule") {
      shape.geometry = ConvexShape::capsule(s.getPositive("radius"), s.getNonNegative("length"));
    } else {
      const ConfigNode sz = s.required("size");
      const Eigen::VectorXd size = sz.as<Eigen::VectorXd>();
      if (size.size() != 3 || !(size.array() > 0).all())
        sz.fail("expected 3 positive side lengths [x, y, z] (m)");
      shape.geometry = ConvexShape::box(size);
    }
    addShape(s, std::move(shape));
  }

  // Box, sphere and cylinder collision geometry of a model's links, named
  // "<entity>/<link>" (and "<entity>/<link>/<k>" for a link's k-th geometry, k ≥ 1).
  void readModelShapes(const ConfigNode& s) {
    s.checkKeys({"from_model", "entity", "links", "cylinders"});
    if (!s.get<bool>("from_model"))
      s["from_model"].fail("expected true (or leave it out and declare the shape)");
    const int entity = configEntity(s, world_);
    const Entity& e = world_.entity(entity);
    const Model& m = e.model();
    const bool asBox = s.getChoice("cylinders", {"capsule", "box"}, "capsule") == "box";
    std::vector<std::string> withGeometry;
    for (const Geometry& g : m.collisions())
      if (g.shape != Geometry::Shape::Mesh &&
          std::find(withGeometry.begin(), withGeometry.end(), g.link) == withGeometry.end())
        withGeometry.push_back(g.link);
    std::vector<std::string> links = withGeometry;
    if (s.has("links")) {
      const ConfigNode l = s["links"];
      if (!l.isSequence() || l.size() == 0) l.fail("expected a non-empty list of link names");
      links.clear();
      for (std::size_t i = 0; i < l.size(); ++i) {
        const std::string link = l[i].as<std::string>();
        if (std::find(withGeometry.begin(), withGeometry.end(), link) == withGeometry.end())
          l[i].fail(fmt::format(
              "entity '{}' has no box, sphere or cylinder collision geometry on link '{}' "
              "(links with some: {})",
              e.name(), link, joinNames(withGeometry)));
        links.push_back(link);
      }
    }
    if (links.empty())
      s.fail(
          fmt::format("entity '{}' has no box, sphere or cylinder collision geometry", e.name()));
    for (const std::string& link : links) {
      int k = 0;
      for (const Geometry& g : m.collisions()) {
        if (g.link != link) continue;
        const int index = k++;
        if (g.shape == Geometry::Shape::Mesh) continue;
        Shape shape;
        shape.name = index == 0 ? fmt::format("{}/{}", e.name(), link)
                                : fmt::format("{}/{}/{}", e.name(), link, index);
        shape.entity = entity;
        const Frame& f = m.frame(g.frame);
        shape.body = f.body;
        shape.local = f.placement * g.origin;
        if (g.shape == Geometry::Shape::Box)
          shape.geometry = ConvexShape::box(g.size);
        else if (g.shape == Geometry::Shape::Sphere)
          shape.geometry = ConvexShape::sphere(g.radius);
        // A capsule over the cylinder's length, or its bounding box: both contain it.
        else if (asBox)
          shape.geometry = ConvexShape::box(Eigen::Vector3d(2 * g.radius, 2 * g.radius, g.length));
        else
          shape.geometry = ConvexShape::capsule(g.radius, g.length);
        addShape(s, std::move(shape));
      }
    }
  }

  std::size_t shapeIndex(const ConfigNode& at) const {
    const std::string n = at.as<std::string>();
    for (std::size_t i = 0; i < shapes_.size(); ++i)
      if (shapes_[i].name == n) return i;
    std::vector<std::string> names;
    for (const Shape& s : shapes_) names.push_back(s.name);
    at.fail(fmt::format("unknown shape '{}' (shapes: {})", n, joinNames(names)));
  }

  // A pair a rule produces again is skipped; listing one twice by name is an error.
  void addPair(const ConfigNode& at, std::size_t a, std::size_t b, bool fromRule) {
    const Shape& A = shapes_[a];
    const Shape& B = shapes_[b];
    if (a == b) at.fail(fmt::format("shape '{}' is paired with itself", A.name));
    if (A.entity == B.entity && A.body == B.body)
      at.fail(fmt::format("shapes '{}' and '{}' are on the same body: their distance never changes",
                          A.name, B.name));
    if (world_.entity(A.entity).nv() == 0 && world_.entity(B.entity).nv() == 0)
      at.fail(fmt::format("shapes '{}' and '{}' are both on fixed entities: nothing can move them",
                          A.name, B.name));
    for (const Pair& p : pairs_)
      if ((p.a == a && p.b == b) || (p.a == b && p.b == a)) {
        if (fromRule) return;
        at.fail(fmt::format("pair '{}~{}' is listed twice", A.name, B.name));
      }
    pairs_.push_back({a, b});
  }

  void readPair(const ConfigNode& p) {
    if (p.isSequence()) {
      if (p.size() != 2) p.fail("expected two shape names [shapeA, shapeB]");
      addPair(p, shapeIndex(p[std::size_t{0}]), shapeIndex(p[std::size_t{1}]), false);
      return;
    }
    if (!p.isMap()) p.fail("expected [shapeA, shapeB] or {shape: name, entity: name}");
    // A rule: the shape against every shape of an entity (but those on its own body).
    p.checkKeys({"shape", "entity"});
    const std::size_t a = shapeIndex(p.required("shape"));
    const int entity = configEntity(p, world_);
    int candidates = 0;
    for (std::size_t b = 0; b < shapes_.size(); ++b) {
      if (shapes_[b].entity != entity) continue;
      if (shapes_[b].entity == shapes_[a].entity && shapes_[b].body == shapes_[a].body) continue;
      ++candidates;
      addPair(p, a, b, true);
    }
    if (candidates == 0)
      p["entity"].fail(fmt::format("entity '{}' has no shapes to pair with '{}'",
                                   world_.entity(entity).name(), shapes_[a].name));
  }

  World& world_;
  double dt_ = 0.005, di_ = 0.05, ds_ = 0.01, xi_ = 0.5, maxSeparation_ = 20.0;
  std::vector<Shape> shapes_;
  std::vector<Pair> pairs_;
  std::map<int, int> slots_;            // entity -> block slot in the row set
  std::map<int, Carrier> carriers_;     // held entity left out of the QP -> what holds it
  std::map<int, Matrix6Xd> jacobians_;  // entity -> point Jacobian workspace
};

}  // namespace
}  // namespace mrqp

MRQP_PLUGIN("constraint_collision") {
  registrar.addConstraint({"collision", mrqp::binding().schema()->doc(), mrqp::binding().schema()},
                          [](const mrqp::ConfigNode& c, const mrqp::ControlContext& ctx) {
                            return std::make_unique<mrqp::CollisionConstraint>(c, ctx);
                          });
}
