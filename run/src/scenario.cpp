#include "mrqp/run/scenario.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <ostream>

#include "mrqp/error.hpp"
#include "mrqp/fsm/fsm_options.hpp"
#include "mrqp/model/algorithms.hpp"
#include "mrqp/model/objects.hpp"
#include "mrqp/model/urdf.hpp"
#include "mrqp/tasks/com_task.hpp"
#include "mrqp/tasks/posture_task.hpp"
#include "scenario_sections.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

// A day of simulated time: far beyond any scenario, and small enough that the run's tick
// counts (duration / dt at dt >= 1 µs) stay exact integers.
constexpr double kMaxDuration = 86400.0;

// The keys of the file's root that are read here; the sections have bindings of their own.
struct RootSection {
  std::string scenario, description;
  double duration = 10;
  std::vector<std::string> pluginPaths;
  PluginRegistry::OnFailure pluginErrors = PluginRegistry::OnFailure::Refuse;
};

// `objects:`: name -> object, each of a kind (a plugin) with the keys every object has.
SchemaField objectsField() {
  SchemaField f = pluginField("objects", ValueKind::PluginMap, "object kind",
                              {.doc = "objects by name, created in file order"}, "kind");
  f.section = objectBinding().schema();
  return f;
}

const Binding<RootSection>& rootBinding() {
  using R = RootSection;
  using K = ValueKind;
  static const Binding<R> b = [] {
    Binding<R> s("scenario", "a scenario file (configs/*.yaml)");
    s.field("scenario", &R::scenario,
            {.doc = "name of the run (`mrqp run --out` defaults to out/<scenario>)",
             .defaultText = "the file's stem"})
        .field("description", &R::description,
               {.doc = "what the scenario shows (free text, not read)"})
        .field("duration", &R::duration,
               {.doc = "simulated time; with a demonstration, the time it must end by",
                .unit = "s",
                .min = 0.0,
                .max = kMaxDuration,
                .exclusiveMin = true})
        .declare(sectionField("robot", K::Section, robotBinding().schema(),
                              {.doc = "the robot", .required = true}))
        .declare(objectsField())
        .declare(sectionField("contacts", K::SectionList, contactBinding().schema(),
                              {.doc = "contacts holding at the start, besides the stance"}))
        .declare(
            sectionField("controller", K::Section, controllerBinding().schema(), {.doc = "the QP"}))
        .declare(sectionField("sim", K::Section, simBinding().schema(), {.doc = "the simulator"}))
        .declare(sectionField("setup", K::Section, setupBinding().schema(),
                              {.doc = "QP-only settling before physics starts"}))
        .declare(sectionField("disturbances", K::SectionList, disturbanceBinding().schema(),
                              {.doc = "pushes during the run"}))
        .declare(sectionField("goals", K::SectionList, goalSchema(),
                              {.doc = "what must hold at the end"}))
        .declare(sectionField("snapshots", K::Section, snapshotsBinding().schema(),
                              {.doc = "PNG snapshots"}))
        .declare(sectionField("video", K::Section, videoBinding().schema(),
                              {.doc = "video.mp4 of the whole run"}))
        .declare(
            sectionField("report", K::Section, reportBinding().schema(), {.doc = "report.html"}))
        .declare(pluginField("telemetry", K::PluginList, "telemetry sink",
                             {.doc = "where every tick is published (docs/lcm.md)"}))
        .declare(pluginField("estimators", K::PluginList, "estimator",
                             {.doc = "what refines the controller's belief about an object while "
                                     "it is held (docs/estimators.md)"}))
        .declare(sectionField("checks", K::Section, checksBinding().schema(),
                              {.doc = "what counts as a fall"}))
        .field("plugin_paths", &R::pluginPaths,
               {.doc = "more plugin folders, after the built-in ones and MRQP_PLUGIN_PATH",
                .format = "path"})
        .choice("plugin_errors", &R::pluginErrors,
                {{"refuse", PluginRegistry::OnFailure::Refuse},
                 {"skip", PluginRegistry::OnFailure::Skip}},
                {.doc = "a plugin library on the search path that cannot be loaded: refuse to "
                        "start naming it, or skip it with a warning (its types are then unknown)"})
        .declare(sectionField("demonstration", K::Section, fsmOptionsBinding().schema(),
                              {.doc = "a human demonstration to retarget (docs/retargeting.md)"}));
    return s;
  }();
  return b;
}

// Lowest point of the given surfaces at q (base at the origin): what to lift the base by.
double lowestSurfacePoint(const Model& m, const Eigen::VectorXd& q,
                          const std::vector<int>& surfaces) {
  Data d(m);
  forwardKinematics(m, d, q);
  double lowest = std::numeric_limits<double>::infinity();
  for (int s : surfaces) {
    const SE3& M = updateFramePlacement(m, d, m.surface(s).frame);
    for (const auto& p : m.surface(s).points) lowest = std::min(lowest, M.actPoint(p).z());
  }
  return lowest;
}

// The robot's model from its module or URDF, and the module's default posture.
std::shared_ptr<const Model> robotModel(const ConfigNode& n, const RobotSection& r,
                                        std::string& defaultPosture) {
  UrdfOptions opt;
  for (const std::string& p : r.packagePaths) opt.packagePaths.push_back(n.resolvePath(p));
  opt.strict = r.strict;
  try {
    if (!r.module.empty()) {
      RobotModule mod;
      auto model =
          std::make_shared<const Model>(loadRobotModule(n.resolvePath(r.module), opt, &mod));
      defaultPosture = mod.defaultPosture;
      return model;
    }
    if (r.urdf.empty()) n.fail("expected 'module' (a robot module YAML) or 'urdf'");
    opt.base = BaseKind::Floating;
    if (!r.surfaces.empty()) opt.surfacesFile = n.resolvePath(r.surfaces);
    return std::make_shared<const Model>(loadUrdf(n.resolvePath(r.urdf), opt));
  } catch (const ModelError& e) {
    throw ConfigError(fmt::format("{}: robot: {}", n.location(), e.what()));
  }
}

// A camera that looks somewhere: not from its target, not straight along the up axis (z),
// where the view has no orientation (both rendered a blank image).
void checkCamera(const ConfigNode& snapshots, const SnapshotSettings& s) {
  const Eigen::Vector3d view = s.target - s.eye;
  if (view.norm() < 1e-6)
    snapshots["camera"]["eye"].fail(
        "the camera's eye is at its target: it looks nowhere (move eye or target)");
  if (view.normalized().cross(Eigen::Vector3d::UnitZ()).norm() < 1e-6)
    snapshots["camera"]["eye"].fail(
        "the camera looks straight along the vertical: its image has no up; move eye or target "
        "sideways a little");
}

}  // namespace

const Schema& scenarioSchema() {
  return *rootBinding().schema();
}

std::unique_ptr<Scenario> loadScenario(const fs::path& file,
                                       const std::vector<std::string>& overrides,
                                       const std::vector<fs::path>& pluginPaths) {
  ConfigNode root = ConfigNode::loadFile(file);
  for (const std::string& kv : overrides) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ConfigError(
          fmt::format("--set '{}': expected key=value (e.g. objects.box.mass=8)", kv));
    root.set(kv.substr(0, eq), kv.substr(eq + 1));
  }
  if (!pluginPaths.empty()) {
    // Appended to plugin_paths: as absolute paths, so the file's own entries keep resolving
    // against its folder and the extra ones against the working directory.
    YAML::Node paths(YAML::NodeType::Sequence);
    for (const ConfigNode& p : root["plugin_paths"].elements())
      paths.push_back(fs::absolute(root.resolvePath(p.as<std::string>())).string());
    for (const fs::path& p : pluginPaths) paths.push_back(fs::absolute(p).string());
    YAML::Emitter yaml;
    yaml << YAML::Flow << paths;
    root.set("plugin_paths", yaml.c_str());
  }
  return Scenario::load(root);
}

std::unique_ptr<Scenario> Scenario::load(const ConfigNode& root) {
  std::unique_ptr<Scenario> s(new Scenario());
  s->root_ = root;
  const RootSection r = rootBinding().load(root);
  s->name_ = r.scenario.empty() ? fs::path(root.file()).stem().string() : r.scenario;
  s->duration_ = r.duration;
  for (const std::string& p : r.pluginPaths) s->registry_.addSearchPath(root.resolvePath(p));
  s->registry_.loadAll(r.pluginErrors);  // skipped libraries: the run's summary events

  s->ground_ = s->world_.addEntity(
      Entity("ground", std::make_shared<const Model>(makeGround()), EntityKind::Environment));
  s->loadRobot(root.required("robot"));
  const ConfigNode objects = root["objects"];
  for (const std::string& name : objects.keys()) s->loadObject(name, objects[name]);
  for (const ConfigNode& c : root["contacts"].elements()) s->addContact(c);
  s->sim_ = simBinding().load(root["sim"]);
  s->loadController(root["controller"]);
  if (s->controller_->options().dt > s->duration())
    root["controller"]["dt"].fail(
        fmt::format("the controller period ({} s) is longer than the scenario's duration ({} s): "
                    "not one tick would run",
                    s->controller_->options().dt, s->duration()));
  const double ratio = s->controller_->options().dt / s->sim_.dt;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 || ratio < 1)
    root["controller"]["dt"].fail(
        fmt::format("the controller period ({} s) must be a whole multiple of sim.dt ({} s)",
                    s->controller_->options().dt, s->sim_.dt));
  s->loadDisturbances(root["disturbances"]);
  s->loadGoals(root["goals"]);
  s->snapshots_ = snapshotsBinding().load(root["snapshots"]);
  checkCamera(root["snapshots"], s->snapshots_);
  s->video_ = videoBinding().load(root["video"]);
  if (s->video_.width % 2 || s->video_.height % 2)
    root["video"][s->video_.width % 2 ? "width" : "height"].fail(
        fmt::format("the video is {}x{}: H.264 needs an even width and height", s->video_.width,
                    s->video_.height));
  s->report_ = reportBinding().load(root["report"]);
  for (const ConfigNode& t : root["telemetry"].elements()) s->telemetry_.push_back(t);
  s->checks_ = checksBinding().load(root["checks"]);
  for (const ConfigNode& e : root["estimators"].elements())
    s->estimators_.push_back(s->registry_.createEstimator(
        e, EstimatorContext{&s->world_, s->controller_->options().dt}));
  return s;
}

void Scenario::loadRobot(const ConfigNode& n) {
  const RobotSection r = robotBinding().load(n);
  std::string defaultPosture;
  const std::shared_ptr<const Model> model = robotModel(n, r, defaultPosture);
  Eigen::VectorXd q = model->neutralConfiguration();
  const std::string posture = r.posture.empty() ? defaultPosture : r.posture;
  if (!posture.empty()) {
    if (!model->postures().count(posture))
      n["posture"].fail(fmt::format("the robot has no posture '{}'", posture));
    q = model->postureConfiguration(posture);
  }
  for (const std::string& j : n["joints"].keys()) {
    auto b = model->findJoint(j);
    if (!b) n["joints"][j].fail(fmt::format("the robot has no joint '{}'", j));
    q[model->body(*b).idxQ] = r.joints.at(j);
  }
  std::vector<int> stance;
  for (const std::string& st : r.stance) {
    auto sid = model->findSurface(st);
    if (!sid) n["stance"].fail(fmt::format("the robot has no surface '{}'", st));
    stance.push_back(*sid);
  }
  if (model->hasFloatingBase()) {
    const SE3 base = poseFrom(n);
    q.segment<3>(0) = base.translation();
    q.segment<4>(3) = Eigen::Quaterniond(base.rotation()).coeffs();
    if (!stance.empty()) {
      Eigen::VectorXd q0 = q;
      q0[2] = 0;
      q[2] = -lowestSurfacePoint(*model, q0, stance);
    }
  }
  Entity robot(r.name, model, EntityKind::Robot);
  robot.setState(q, Eigen::VectorXd::Zero(model->nv()));
  robot_ = world_.addEntity(std::move(robot));
  for (const std::string& st : r.stance)
    world_.addContact({r.name, st, "ground", "Ground", r.friction, 0.0, ""});
}

void Scenario::addContact(const ConfigNode& n) {
  const ContactSection c = contactBinding().load(n);
  const auto [ea, sa] = splitRef(n["a"]);
  const auto [eb, sb] = splitRef(n["b"]);
  try {
    world_.addContact({ea, sa, eb, sb, c.friction, c.minNormalForce, c.name, c.kind});
  } catch (const ConfigError&) {
    throw;
  } catch (const Error& e) {
    n.fail(e.what());
  }
}

void Scenario::loadController(const ConfigNode& n) {
  const ControllerOptions opt = controllerBinding().load(n);
  ConfigNode solver = n["solver"];
  if (!solver.isDefined())
    solver = ConfigNode::loadString("type: dense-active-set\n", "<default solver>");
  controller_ = std::make_unique<MultiRobotQp>(world_, registry_.createSolver(solver), opt);
  const ControlContext ctx = context();
  ConfigNode constraints = n["constraints"];
  if (!constraints.isDefined())
    constraints = ConfigNode::loadString(
        "- {type: dynamics}\n- {type: torque_limits}\n- {type: contact}\n- {type: "
        "friction_cone}\n- {type: joint_limits}\n",
        "<default constraints>");
  for (const ConfigNode& c : constraints.elements()) {
    auto made = registry_.createConstraint(c, ctx);
    if (controller_->findConstraint(made->name()))
      c.fail(fmt::format("a constraint named '{}' already exists: give this one a 'name'",
                         made->name()));
    controller_->addConstraint(std::move(made));
  }
  if (!n["tasks"].isDefined()) {
    // A CoM over the robot's feet and a rest posture.
    const std::string& robot = world_.entity(robot_).name();
    controller_->addTask(registry_.create<ComTask>(
        {.name = "com", .entities = {robot}, .weight = 1000, .stiffness = 50}, ctx));
    controller_->addTask(registry_.create<PostureTask>(
        {.name = "posture", .entity = robot, .weight = 1, .stiffness = 10}, ctx));
    return;
  }
  for (const ConfigNode& t : n["tasks"].elements()) {
    auto made = registry_.createTask(t, ctx);
    if (controller_->findTask(made->name()))
      t.fail(fmt::format("a task named '{}' already exists: give this one a 'name'", made->name()));
    controller_->addTask(std::move(made));
  }
}

void Scenario::loadDisturbances(const ConfigNode& node) {
  for (const ConfigNode& d : node.elements()) {
    Disturbance dist = disturbanceBinding().load(d);
    const int e = d.has("entity") ? configEntity(d, world_, "entity") : robot_;
    const Model& m = world_.entity(e).model();
    dist.entity = world_.entity(e).name();
    if (dist.body.empty()) dist.body = m.body(m.hasFloatingBase() ? 1 : 0).name;
    if (!m.findBodyOfLink(dist.body))
      d["body"].fail(fmt::format("entity '{}' has no link '{}'", dist.entity, dist.body));
    disturbances_.push_back(dist);
  }
}

void Scenario::runSetup(std::ostream* log) {
  const ConfigNode n = root_["setup"];
  if (!n.isDefined()) return;
  const SetupSection setup = setupBinding().load(n);
  std::vector<int> frozen;
  for (std::size_t i = 0; i < setup.frozen.size(); ++i) {
    const int e = world_.findEntity(setup.frozen[i]).value_or(-1);
    if (e < 0) n["frozen"][i].fail(fmt::format("unknown entity '{}'", setup.frozen[i]));
    frozen.push_back(e);
    world_.entity(e).setInQp(false);
  }
  world_.touch();
  std::vector<std::string> added;
  const ControlContext ctx = context();
  for (const ConfigNode& t : n["tasks"].elements()) {
    auto made = registry_.createTask(t, ctx);
    added.push_back(made->name());
    controller_->addTask(std::move(made));
  }
  const double dt = controller_->options().dt;
  const int steps = static_cast<int>(std::lround(setup.duration / dt));
  for (int i = 0; i < steps; ++i) {
    const TickReport& r = controller_->tick();
    if (r.status != QpStatus::Optimal) throw Error(fmt::format("setup: {}", r.failure));
    controller_->integrate(dt);
  }
  for (const std::string& name : added) {
    const Task* t = controller_->findTask(name);
    const double err = t->error().size() >= 3 ? t->error().head<3>().norm() : t->error().norm();
    if (log)
      *log << fmt::format("setup: task '{}' ended {:.1f} mm from its target\n", name, 1000 * err);
    if (err > setup.tolerance)
      throw Error(fmt::format(
          "setup: task '{}' did not converge in {} s ({:.3f} m from its target, tolerance {} m)",
          name, setup.duration, err, setup.tolerance));
    controller_->removeTask(name);
  }
  for (int e : frozen) world_.entity(e).setInQp(true);
  controller_->setMode(controller_->options().mode);
  for (const ConfigNode& c : n["contacts_after"].elements()) addContact(c);
  // Settled: start from rest.
  for (int i = 0; i < world_.numEntities(); ++i) {
    Entity& e = world_.entity(i);
    e.assignState(e.q(), Eigen::VectorXd::Zero(e.nv()));
  }
  world_.setTime(0);
}

}  // namespace mrqp
