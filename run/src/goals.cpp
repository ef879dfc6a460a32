// Scenario goals (YAML `goals:`): each entry one of reach, holding, on, lifted, opened, with
// its own keys; judged at the end of the run by the goals observer.

#include <fmt/format.h>

#include "mrqp/run/scenario.hpp"
#include "scenario_sections.hpp"

namespace mrqp {
namespace {

struct ReachGoal {
  std::string entity, frame;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  double tolerance = 0.01;
};
struct HoldingGoal {
  std::string object;
  double tolerance = 0.5;
};
struct OnGoal {
  std::string object, surface;
  double tolerance = 0.03;
};
struct LiftedGoal {
  std::string object, above;
  double height = 0.05;
  std::string by, at;
  double tolerance = 0.05;
};
struct OpenedGoal {
  std::string object, joint;
  double angle = 0;
};

FieldSpec object(const char* doc) {
  return {.doc = doc, .required = true, .format = "entity"};
}

const Binding<ReachGoal>& reachBinding() {
  using G = ReachGoal;
  static const Binding<G> b = std::move(
      Binding<G>("reach", "a frame ends within tolerance of a point")
          .field("entity", &G::entity,
                 {.doc = "entity of the frame", .format = "entity", .defaultText = "the robot"})
          .field("frame", &G::frame,
                 {.doc = "link or surface", .required = true, .format = "frame"})
          .field("target", &G::target,
                 {.doc = "the point the frame's origin ends at", .unit = "m", .required = true})
          .field("tolerance", &G::tolerance, positive("how close", "m")));
  return b;
}

const Binding<HoldingGoal>& holdingBinding() {
  using G = HoldingGoal;
  static const Binding<G> b = std::move(
      Binding<G>("holding", "an object is not dropped (it is watched throughout the run)")
          .field("object", &G::object, object("the held object"))
          .field("tolerance", &G::tolerance, positive("it ends this close to the robot", "m")));
  return b;
}

const Binding<OnGoal>& onBinding() {
  using G = OnGoal;
  static const Binding<G> b = std::move(
      Binding<G>("on", "an object ends at rest on a surface (within its extent, under 0.1 m/s)")
          .field("object", &G::object, object("the object (its Bottom surface)"))
          .field("surface", &G::surface,
                 {.doc = "where it must rest", .required = true, .format = "entity/surface"})
          .field("tolerance", &G::tolerance, positive("largest gap to the surface", "m")));
  return b;
}

const Binding<LiftedGoal>& liftedBinding() {
  using G = LiftedGoal;
  static const Binding<G> b = std::move(
      Binding<G>("lifted", "an object ends lifted above a surface (and held there)")
          .field("object", &G::object, object("the object (its Bottom surface)"))
          .field(
              "above", &G::above,
              {.doc = "the surface it is lifted off", .required = true, .format = "entity/surface"})
          .field("height", &G::height,
                 positive("least height of its Bottom above the surface", "m"))
          .field("by", &G::by,
                 {.doc = "robot surface that must hold it (with `at`)", .format = "surface"})
          .field("at", &G::at,
                 {.doc = "the object's surface held (with `by`)", .format = "surface"})
          .field("tolerance", &G::tolerance, positive("`by` this close to `at`", "m")));
  return b;
}

const Binding<OpenedGoal>& openedBinding() {
  using G = OpenedGoal;
  static const Binding<G> b = std::move(
      Binding<G>("opened", "an articulated object (a door) opened on its joint at some time")
          .field("object", &G::object, object("the articulated object"))
          .field("joint", &G::joint,
                 {.doc = "its joint", .format = "joint", .defaultText = "its first"})
          .field("angle", &G::angle,
                 {.doc = "least angle reached in the simulator",
                  .unit = "rad",
                  .min = 0.0,
                  .exclusiveMin = true,
                  .required = true}));
  return b;
}

// The entity and surface of an "entity/surface" key, checked against the world.
void surfaceRef(const ConfigNode& n, const World& world, Goal& goal) {
  std::tie(goal.surfaceEntity, goal.surface) = splitRef(n);
  const int se = world.findEntity(goal.surfaceEntity).value_or(-1);
  if (se < 0) n.fail(fmt::format("unknown entity '{}'", goal.surfaceEntity));
  if (!world.entity(se).model().findSurface(goal.surface))
    n.fail(fmt::format("entity '{}' has no surface '{}'", goal.surfaceEntity, goal.surface));
}

Goal reach(const ConfigNode& r, const World& world, int robot) {
  const ReachGoal c = reachBinding().load(r);
  Goal goal;
  goal.kind = Goal::Kind::Reach;
  const int e = r.has("entity") ? configEntity(r, world, "entity") : robot;
  goal.entity = world.entity(e).name();
  configFrame(r, world, e, "frame");
  goal.frame = c.frame;
  goal.target = c.target;
  goal.tolerance = c.tolerance;
  goal.text = fmt::format("{} reaches ({:.3f}, {:.3f}, {:.3f}) within {} m", goal.frame,
                          goal.target.x(), goal.target.y(), goal.target.z(), goal.tolerance);
  return goal;
}

Goal lifted(const ConfigNode& l, const World& world, int robot) {
  const LiftedGoal c = liftedBinding().load(l);
  Goal goal;
  goal.kind = Goal::Kind::Lifted;
  const int oe = configEntity(l, world, "object");
  goal.entity = c.object;
  if (!world.entity(oe).model().findSurface("Bottom"))
    l["object"].fail(fmt::format("object '{}' has no 'Bottom' surface", goal.entity));
  surfaceRef(l["above"], world, goal);
  goal.height = c.height;
  goal.tolerance = c.tolerance;
  if (c.by.empty() != c.at.empty())
    l.fail("'by' (a robot surface) and 'at' (the object's) go together");
  if (!c.by.empty()) {
    goal.gripper = c.by;
    goal.grip = c.at;
    if (!world.entity(robot).model().findSurface(goal.gripper))
      l["by"].fail(fmt::format("the robot has no surface '{}'", goal.gripper));
    if (!world.entity(oe).model().findSurface(goal.grip))
      l["at"].fail(fmt::format("object '{}' has no surface '{}'", goal.entity, goal.grip));
  }
  goal.text = fmt::format("{} lifted {:.0f} cm above {}/{}", goal.entity, 100 * goal.height,
                          goal.surfaceEntity, goal.surface);
  if (!goal.gripper.empty())
    goal.text += fmt::format(" in {} (at {} within {} m)", goal.gripper, goal.grip, goal.tolerance);
  return goal;
}

Goal opened(const ConfigNode& o, const World& world) {
  const OpenedGoal c = openedBinding().load(o);
  Goal goal;
  goal.kind = Goal::Kind::Opened;
  const int oe = configEntity(o, world, "object");
  goal.entity = c.object;
  const Model& om = world.entity(oe).model();
  if (world.entity(oe).kind() != EntityKind::Articulated || om.nv() < 1)
    o["object"].fail(fmt::format("'{}' is not an articulated object (a door)", goal.entity));
  goal.joint = c.joint.empty() ? om.dofName(om.firstActuatedDof()) : c.joint;
  if (!om.findJoint(goal.joint))
    o["joint"].fail(fmt::format("object '{}' has no joint '{}'", goal.entity, goal.joint));
  goal.angle = c.angle;
  goal.text = fmt::format("{} opened to {} rad on {}", goal.entity, goal.angle, goal.joint);
  return goal;
}

Goal holding(const ConfigNode& h, const World& world) {
  const HoldingGoal c = holdingBinding().load(h);
  Goal goal;
  goal.kind = Goal::Kind::Holding;
  configEntity(h, world, "object");
  goal.entity = c.object;
  goal.tolerance = c.tolerance;
  goal.text =
      fmt::format("{} not dropped (ends within {} m of the robot)", goal.entity, goal.tolerance);
  return goal;
}

Goal on(const ConfigNode& o, const World& world) {
  const OnGoal c = onBinding().load(o);
  Goal goal;
  goal.kind = Goal::Kind::ObjectOn;
  configEntity(o, world, "object");
  goal.entity = c.object;
  surfaceRef(o["surface"], world, goal);
  goal.tolerance = c.tolerance;
  goal.text = fmt::format("{} ends on {}/{}", goal.entity, goal.surfaceEntity, goal.surface);
  return goal;
}

}  // namespace

std::shared_ptr<const Schema> goalSchema() {
  static const std::shared_ptr<const Schema> s = [] {
    auto schema = std::make_shared<Schema>("goal", "one of reach, holding, on, lifted, opened");
    schema->add(sectionField("reach", ValueKind::Section, reachBinding().schema(),
                             {.doc = reachBinding().schema()->doc()}));
    schema->add(sectionField("holding", ValueKind::Section, holdingBinding().schema(),
                             {.doc = holdingBinding().schema()->doc()}));
    schema->add(sectionField("on", ValueKind::Section, onBinding().schema(),
                             {.doc = onBinding().schema()->doc()}));
    schema->add(sectionField("lifted", ValueKind::Section, liftedBinding().schema(),
                             {.doc = liftedBinding().schema()->doc()}));
    schema->add(sectionField("opened", ValueKind::Section, openedBinding().schema(),
                             {.doc = openedBinding().schema()->doc()}));
    schema->setExactlyOne(true);
    return schema;
  }();
  return s;
}

void Scenario::loadGoals(const ConfigNode& node) {
  for (const ConfigNode& g : node.elements()) {
    goalSchema()->validate(g);
    if (g.has("reach"))
      goals_.push_back(reach(g["reach"], world_, robot_));
    else if (g.has("holding"))
      goals_.push_back(holding(g["holding"], world_));
    else if (g.has("on"))
      goals_.push_back(on(g["on"], world_));
    else if (g.has("lifted"))
      goals_.push_back(lifted(g["lifted"], world_, robot_));
    else
      goals_.push_back(opened(g["opened"], world_));
  }
  for (const Goal& g : goals_)
    if (g.kind == Goal::Kind::Holding) held_.push_back(world_.entityId(g.entity));
}

}  // namespace mrqp
