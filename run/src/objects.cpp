// Scenario objects: the keys every object has (kind, pose, `on`, friction) are read here; the
// kind's own keys go to its object-kind plugin (plugins/objects/), which builds the model.

#include <fmt/format.h>

#include <algorithm>

#include "mrqp/model/algorithms.hpp"
#include "mrqp/run/scenario.hpp"
#include "scenario_sections.hpp"

namespace mrqp {
namespace {

// The pose that rests `model`'s Bottom surface on surface `on` of an entity of `world` (its
// centre, plus `position` x y), keeping `pose`'s rotation.
SE3 restingPose(const World& world, const ConfigNode& n, const std::string& name,
                const Model& model, const SE3& pose) {
  const auto [other, surf] = splitRef(n["on"]);
  const auto oi = world.findEntity(other);
  if (!oi)
    n["on"].fail(fmt::format("unknown entity '{}' (objects are created in file order)", other));
  const Entity& base = world.entity(*oi);
  const auto si = base.model().findSurface(surf);
  if (!si) n["on"].fail(fmt::format("entity '{}' has no surface '{}'", other, surf));
  Data d(base.model());
  forwardKinematics(base.model(), d, base.q());
  const SE3 top = updateFramePlacement(base.model(), d, base.model().surface(*si).frame);
  auto bottom = model.findSurface("Bottom");
  if (!bottom) n["on"].fail(fmt::format("object '{}' has no 'Bottom' surface to rest on", name));
  const Frame& bf = model.frame(model.surface(*bottom).frame);
  const double drop = -bf.placement.translation().z();
  Eigen::Vector3d p = top.translation() + drop * top.rotation().col(2);
  if (n.has("position")) p.head<2>() += poseFrom(n).translation().head<2>();
  return SE3(pose.rotation(), p);
}

// What the controller believes of a free object told `controller_mass` / `controller_com`:
// the same shape, its rotational inertia scaled with the mass (the same density).
std::shared_ptr<const Model> believedModel(const std::shared_ptr<const Model>& model,
                                           const ObjectSection& o, const ConfigNode& n) {
  const bool com = n.has("controller_com");
  if (!o.controllerMass && !com) return model;
  if (!model->hasFloatingBase() || model->numBodies() != 2)
    n[o.controllerMass ? "controller_mass" : "controller_com"].fail(
        "expected only on a free-floating object of one body (a box, a bag)");
  const Inertia& truth = model->body(1).inertia;
  const double mass = o.controllerMass.value_or(truth.mass());
  const double scale = truth.mass() > 0 ? mass / truth.mass() : 1.0;
  return std::make_shared<const Model>(model->withBodyInertia(
      1, Inertia(mass, com ? o.controllerCom : truth.com(), scale * truth.inertiaAboutCom())));
}

}  // namespace

std::shared_ptr<const Model> Scenario::simModel(int entity) const {
  const auto it = simModels_.find(entity);
  return it != simModels_.end() ? it->second : world_.entity(entity).modelPointer();
}

void Scenario::loadObject(const std::string& name, const ConfigNode& n) {
  if (!n.isMap()) n.fail("expected a map of an object's keys ({kind: box, ...})");
  std::vector<std::string> own;  // the kind's keys, checked by its plugin
  const std::vector<std::string>& common = commonObjectKeys();
  for (const std::string& k : n.keys())
    if (std::find(common.begin(), common.end(), k) == common.end()) own.push_back(k);
  const ObjectSection o = objectBinding().load(n.without(own));
  ObjectDefinition def;
  try {
    def = registry_.createObject(n, ObjectContext{name});
  } catch (const ConfigError&) {
    throw;
  } catch (const Error& e) {
    throw ConfigError(fmt::format("{}: objects.{}: {}", n.location(), name, e.what()));
  }
  std::shared_ptr<const Model> model = def.model;
  // A fixed-base object (a door, a table) is placed by its model; a floating one by its state.
  if (!model->hasFloatingBase())
    model = std::make_shared<const Model>(model->placedAt(poseFrom(n)));
  const std::shared_ptr<const Model> believed = believedModel(model, o, n);
  if (believed != model) simModels_[world_.numEntities()] = model;
  Entity e(name, believed, def.kind);
  if (model->hasFloatingBase()) {
    SE3 pose = poseFrom(n);
    if (!o.on.empty()) pose = restingPose(world_, n, name, *model, pose);
    Eigen::VectorXd q = model->neutralConfiguration();
    q.head<3>() = pose.translation();
    q.segment<4>(3) = Eigen::Quaterniond(pose.rotation()).coeffs();
    e.setState(q, Eigen::VectorXd::Zero(model->nv()));
  }
  if (!def.springs.empty()) {
    // Springs start at rest.
    e.setSprings(def.springs);
    Eigen::VectorXd q = e.q();
    for (const JointSpring& sp : def.springs) q[model->body(model->dofBody(sp.dof)).idxQ] = sp.rest;
    e.setState(q, e.v());
  }
  world_.addEntity(std::move(e));
  if (!o.on.empty()) {
    const auto [other, surf] = splitRef(n["on"]);
    world_.addContact({name, "Bottom", other, surf, o.friction, 0.0, ""});
  }
}

}  // namespace mrqp
