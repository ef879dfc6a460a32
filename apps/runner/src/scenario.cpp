#include "mrqp/run/scenario.hpp"

#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <numbers>

#include "mrqp/error.hpp"
#include "mrqp/model/algorithms.hpp"
#include "mrqp/model/objects.hpp"
#include "mrqp/model/urdf.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

SE3 poseFrom(const ConfigNode& n,
             const Eigen::Vector3d& defaultPosition = Eigen::Vector3d::Zero()) {
  Eigen::Vector3d p = defaultPosition;
  if (n.has("position")) {
    const ConfigNode pn = n["position"];
    const std::vector<double> v = pn.as<std::vector<double>>();
    if (v.size() == 2)
      p.head<2>() << v[0], v[1];
    else if (v.size() == 3)
      p << v[0], v[1], v[2];
    else
      pn.fail("expected [x, y] or [x, y, z] (m)");
  }
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  if (n.has("rpy")) rpy = n.get<Eigen::Vector3d>("rpy");
  if (n.has("yaw")) rpy.z() = n.get<double>("yaw");
  return SE3::fromRpyXyz(rpy, p);
}

// "entity/surface" → (entity, surface) names.
std::pair<std::string, std::string> splitRef(const ConfigNode& n) {
  const std::string s = n.as<std::string>();
  const auto slash = s.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == s.size())
    n.fail(fmt::format("expected 'entity/surface', got '{}'", s));
  return {s.substr(0, slash), s.substr(slash + 1)};
}

Eigen::Vector4d colour(const ConfigNode& n, const Eigen::Vector4d& fallback) {
  if (!n.has("color")) return fallback;
  const std::vector<double> c = n["color"].as<std::vector<double>>();
  if (c.size() != 3 && c.size() != 4) n["color"].fail("expected [r, g, b] or [r, g, b, a] in 0..1");
  return Eigen::Vector4d(c[0], c[1], c[2], c.size() == 4 ? c[3] : 1.0);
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

const std::vector<std::string> kRootKeys = {
    "scenario",   "description", "duration",     "robot",        "objects", "contacts",
    "controller", "sim",         "setup",        "disturbances", "goals",   "snapshots",
    "telemetry",  "checks",      "plugin_paths", "demonstration"};

}  // namespace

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
  root.checkKeys(kRootKeys);
  s->name_ = root.get<std::string>("scenario", fs::path(root.file()).stem().string());
  s->duration_ = root.getPositive("duration", 10.0);
  for (const ConfigNode& p : root["plugin_paths"].elements())
    s->registry_.addSearchPath(root.resolvePath(p.as<std::string>()));
  s->registry_.loadAll();

  s->ground_ = s->world_.addEntity(
      Entity("ground", std::make_shared<const Model>(makeGround()), EntityKind::Environment));
  s->loadRobot(root.required("robot"));
  const ConfigNode objects = root["objects"];
  if (objects.isDefined() && !objects.isMap())
    objects.fail("expected a map of object name -> parameters");
  for (const std::string& name : objects.keys()) s->loadObject(name, objects[name]);
  for (const ConfigNode& c : root["contacts"].elements()) s->addContact(c);

  const ConfigNode sim = root["sim"];
  sim.checkKeys({"backend", "dt", "ground_friction", "contact_patch_radius", "feedforward",
                 "solver_iterations", "servo", "grip"});
  s->sim_.backend = sim.getChoice("backend", {"bullet", "ode"}, "bullet");
  s->sim_.dt = sim.getPositive("dt", 0.001);
  s->sim_.groundFriction = sim.getPositive("ground_friction", 0.8);
  s->sim_.contactPatchRadius =
      sim.getNonNegative("contact_patch_radius", s->sim_.contactPatchRadius);
  s->sim_.feedforward = sim.get<bool>("feedforward", true);
  s->sim_.solverIterations = sim.get<int>("solver_iterations", 50);
  const ConfigNode servo = sim["servo"];
  servo.checkKeys({"saturation", "joints"});
  s->sim_.servoSaturation = servo.getPositive("saturation", s->sim_.servoSaturation);
  for (const std::string& pattern : servo["joints"].keys())
    s->sim_.servoJoints.emplace_back(pattern, servo["joints"].getPositive(pattern));
  const ConfigNode grip = sim["grip"];
  grip.checkKeys({"stiffness", "damping", "angular_stiffness", "angular_damping"});
  s->sim_.gripStiffness = grip.getNonNegative("stiffness", 0.0);
  s->sim_.gripDamping = grip.getNonNegative("damping", 0.0);
  s->sim_.gripAngularStiffness = grip.getNonNegative("angular_stiffness", 0.0);
  s->sim_.gripAngularDamping = grip.getNonNegative("angular_damping", 0.0);

  s->loadController(root["controller"]);
  const double ratio = s->controller_->options().dt / s->sim_.dt;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 || ratio < 1)
    root["controller"]["dt"].fail(
        fmt::format("the controller period ({} s) must be a whole multiple of sim.dt ({} s)",
                    s->controller_->options().dt, s->sim_.dt));

  for (const ConfigNode& d : root["disturbances"].elements()) {
    d.checkKeys({"time", "duration", "entity", "body", "force", "moment"});
    Disturbance dist;
    dist.time = d.getNonNegative("time");
    dist.duration = d.getPositive("duration");
    const int e = d.has("entity") ? configEntity(d, s->world_, "entity") : s->robot_;
    dist.entity = s->world_.entity(e).name();
    dist.body =
        d.get<std::string>("body", s->world_.entity(e)
                                       .model()
                                       .body(s->world_.entity(e).model().hasFloatingBase() ? 1 : 0)
                                       .name);
    if (!s->world_.entity(e).model().findBodyOfLink(dist.body))
      d["body"].fail(fmt::format("entity '{}' has no link '{}'", dist.entity, dist.body));
    dist.force = d.get<Eigen::Vector3d>("force", Eigen::Vector3d::Zero());
    dist.moment = d.get<Eigen::Vector3d>("moment", Eigen::Vector3d::Zero());
    s->disturbances_.push_back(dist);
  }

  for (const ConfigNode& g : root["goals"].elements()) {
    g.checkKeys({"reach", "holding", "on", "lifted", "opened"});
    Goal goal;
    if (g.has("reach")) {
      const ConfigNode r = g["reach"];
      r.checkKeys({"entity", "frame", "target", "tolerance"});
      goal.kind = Goal::Kind::Reach;
      // The robot unless another entity is named.
      const int e = r.has("entity") ? configEntity(r, s->world_, "entity") : s->robot_;
      goal.entity = s->world_.entity(e).name();
      configFrame(r, s->world_, e, "frame");
      goal.frame = r.get<std::string>("frame");
      goal.target = r.get<Eigen::Vector3d>("target");
      goal.tolerance = r.getPositive("tolerance", 0.01);
      goal.text = fmt::format("{} reaches ({:.3f}, {:.3f}, {:.3f}) within {} m", goal.frame,
                              goal.target.x(), goal.target.y(), goal.target.z(), goal.tolerance);
    } else if (g.has("holding")) {
      const ConfigNode h = g["holding"];
      h.checkKeys({"object", "tolerance"});
      goal.kind = Goal::Kind::Holding;
      configEntity(h, s->world_, "object");
      goal.entity = h.get<std::string>("object");
      goal.tolerance = h.getPositive("tolerance", 0.5);
      goal.text = fmt::format("{} not dropped (ends within {} m of the robot)", goal.entity,
                              goal.tolerance);
    } else if (g.has("on")) {
      const ConfigNode o = g["on"];
      o.checkKeys({"object", "surface", "tolerance"});
      goal.kind = Goal::Kind::ObjectOn;
      configEntity(o, s->world_, "object");
      goal.entity = o.get<std::string>("object");
      std::tie(goal.surfaceEntity, goal.surface) = splitRef(o.required("surface"));
      const int se = s->world_.findEntity(goal.surfaceEntity).value_or(-1);
      if (se < 0) o["surface"].fail(fmt::format("unknown entity '{}'", goal.surfaceEntity));
      if (!s->world_.entity(se).model().findSurface(goal.surface))
        o["surface"].fail(
            fmt::format("entity '{}' has no surface '{}'", goal.surfaceEntity, goal.surface));
      goal.tolerance = o.getPositive("tolerance", 0.03);
      goal.text = fmt::format("{} ends on {}/{}", goal.entity, goal.surfaceEntity, goal.surface);
    } else if (g.has("lifted")) {
      // Lifted off a surface (not dropped, not left on it), judged like `on` on the
      // simulated state; it does not make the object "held" from the start, since it is
      // picked up from where it lies.
      const ConfigNode l = g["lifted"];
      l.checkKeys({"object", "above", "height", "by", "at", "tolerance"});
      goal.kind = Goal::Kind::Lifted;
      const int oe = configEntity(l, s->world_, "object");
      goal.entity = l.get<std::string>("object");
      if (!s->world_.entity(oe).model().findSurface("Bottom"))
        l["object"].fail(fmt::format("object '{}' has no 'Bottom' surface", goal.entity));
      std::tie(goal.surfaceEntity, goal.surface) = splitRef(l.required("above"));
      const int se = s->world_.findEntity(goal.surfaceEntity).value_or(-1);
      if (se < 0) l["above"].fail(fmt::format("unknown entity '{}'", goal.surfaceEntity));
      if (!s->world_.entity(se).model().findSurface(goal.surface))
        l["above"].fail(
            fmt::format("entity '{}' has no surface '{}'", goal.surfaceEntity, goal.surface));
      goal.height = l.getPositive("height", 0.05);
      goal.tolerance = l.getPositive("tolerance", 0.05);
      if (l.has("by") != l.has("at"))
        l.fail("'by' (a robot surface) and 'at' (the object's) go together");
      if (l.has("by")) {
        goal.gripper = l.get<std::string>("by");
        goal.grip = l.get<std::string>("at");
        if (!s->world_.entity(s->robot_).model().findSurface(goal.gripper))
          l["by"].fail(fmt::format("the robot has no surface '{}'", goal.gripper));
        if (!s->world_.entity(oe).model().findSurface(goal.grip))
          l["at"].fail(fmt::format("object '{}' has no surface '{}'", goal.entity, goal.grip));
      }
      goal.text = fmt::format("{} lifted {:.0f} cm above {}/{}", goal.entity, 100 * goal.height,
                              goal.surfaceEntity, goal.surface);
      if (!goal.gripper.empty())
        goal.text +=
            fmt::format(" in {} (at {} within {} m)", goal.gripper, goal.grip, goal.tolerance);
    } else if (g.has("opened")) {
      // An articulated object (a door) opened on its joint, judged on the simulated joint
      // angle: the largest it reached, since a door on a spring closes again once released.
      const ConfigNode o = g["opened"];
      o.checkKeys({"object", "joint", "angle"});
      goal.kind = Goal::Kind::Opened;
      const int oe = configEntity(o, s->world_, "object");
      goal.entity = o.get<std::string>("object");
      const Model& om = s->world_.entity(oe).model();
      if (s->world_.entity(oe).kind() != EntityKind::Articulated || om.nv() < 1)
        o["object"].fail(fmt::format("'{}' is not an articulated object (a door)", goal.entity));
      goal.joint = o.get<std::string>("joint", om.dofName(om.firstActuatedDof()));
      if (!om.findJoint(goal.joint))
        o["joint"].fail(fmt::format("object '{}' has no joint '{}'", goal.entity, goal.joint));
      goal.angle = o.getPositive("angle");
      goal.text = fmt::format("{} opened to {} rad on {}", goal.entity, goal.angle, goal.joint);
    } else {
      g.fail("expected one of reach, holding, on, lifted, opened");
    }
    s->goals_.push_back(goal);
  }
  for (const Goal& g : s->goals_)
    if (g.kind == Goal::Kind::Holding) s->held_.push_back(s->world_.entityId(g.entity));

  const ConfigNode snap = root["snapshots"];
  snap.checkKeys({"times", "camera", "width", "height", "forces", "com"});
  for (const ConfigNode& t : snap["times"].elements())
    s->snapshots_.times.push_back(t.as<double>());
  if (snap.has("camera")) {
    const ConfigNode cam = snap["camera"];
    cam.checkKeys({"eye", "target", "fov"});
    s->snapshots_.eye = cam.get<Eigen::Vector3d>("eye", s->snapshots_.eye);
    s->snapshots_.target = cam.get<Eigen::Vector3d>("target", s->snapshots_.target);
    s->snapshots_.fovY = cam.getPositive("fov", s->snapshots_.fovY);
  }
  s->snapshots_.width = snap.get<int>("width", 640);
  s->snapshots_.height = snap.get<int>("height", 480);
  if (s->snapshots_.width < 16 || s->snapshots_.height < 16)
    snap.fail("width and height must be at least 16 pixels");
  s->snapshots_.forces = snap.get<bool>("forces", true);
  s->snapshots_.com = snap.get<bool>("com", true);

  for (const ConfigNode& t : root["telemetry"].elements()) s->telemetry_.push_back(t);
  const ConfigNode checks = root["checks"];
  checks.checkKeys({"fall_drop", "fall_tilt"});
  s->fallDrop_ = checks.getPositive("fall_drop", 0.2);
  s->fallTilt_ = checks.getPositive("fall_tilt", 0.6);
  return s;
}

void Scenario::loadRobot(const ConfigNode& n) {
  n.checkKeys({"name", "module", "urdf", "surfaces", "package_paths", "posture", "joints",
               "position", "yaw", "stance", "friction"});
  std::vector<fs::path> pkg;
  for (const ConfigNode& p : n["package_paths"].elements())
    pkg.push_back(n.resolvePath(p.as<std::string>()));
  std::shared_ptr<const Model> model;
  std::string defaultPosture;
  try {
    if (n.has("module")) {
      RobotModule mod;
      model = std::make_shared<const Model>(
          loadRobotModule(n.resolvePath(n.get<std::string>("module")), &mod, pkg));
      defaultPosture = mod.defaultPosture;
    } else if (n.has("urdf")) {
      UrdfOptions opt;
      opt.packagePaths = pkg;
      opt.base = BaseKind::Floating;
      if (n.has("surfaces")) opt.surfacesFile = n.resolvePath(n.get<std::string>("surfaces"));
      model =
          std::make_shared<const Model>(loadUrdf(n.resolvePath(n.get<std::string>("urdf")), opt));
    } else {
      n.fail("expected 'module' (a robot module YAML) or 'urdf'");
    }
  } catch (const ModelError& e) {
    throw ConfigError(fmt::format("{}: robot: {}", n.location(), e.what()));
  }
  const std::string name = n.get<std::string>("name", "robot");
  Eigen::VectorXd q = model->neutralConfiguration();
  const std::string posture = n.get<std::string>("posture", defaultPosture);
  if (!posture.empty()) {
    if (!model->postures().count(posture))
      n["posture"].fail(fmt::format("the robot has no posture '{}'", posture));
    q = model->postureConfiguration(posture);
  }
  for (const std::string& j : n["joints"].keys()) {
    auto b = model->findJoint(j);
    if (!b) n["joints"][j].fail(fmt::format("the robot has no joint '{}'", j));
    q[model->body(*b).idxQ] = n["joints"][j].as<double>();
  }
  const SE3 base = poseFrom(n);
  std::vector<int> stance;
  std::vector<std::string> stanceNames =
      n.get<std::vector<std::string>>("stance", {"LeftFoot", "RightFoot"});
  for (const std::string& st : stanceNames) {
    auto sid = model->findSurface(st);
    if (!sid) n["stance"].fail(fmt::format("the robot has no surface '{}'", st));
    stance.push_back(*sid);
  }
  if (model->hasFloatingBase()) {
    Eigen::Quaterniond quat(base.rotation());
    q.segment<3>(0) = base.translation();
    q.segment<4>(3) = quat.coeffs();
    if (!stance.empty()) {
      Eigen::VectorXd q0 = q;
      q0[2] = 0;
      q[2] = -lowestSurfacePoint(*model, q0, stance);
    }
  }
  Entity robot(name, model, EntityKind::Robot);
  robot.setState(q, Eigen::VectorXd::Zero(model->nv()));
  robot_ = world_.addEntity(std::move(robot));
  const double mu = n.getPositive("friction", 0.8);
  for (const std::string& st : stanceNames)
    world_.addContact({name, st, "ground", "Ground", mu, 0.0, ""});
}

void Scenario::loadObject(const std::string& name, const ConfigNode& n) {
  const std::string kind = n.getChoice("kind", {"box", "bag", "door", "table", "urdf"});
  std::vector<std::string> keys{"kind", "position", "rpy", "yaw", "on", "friction", "color"};
  auto allow = [&](std::initializer_list<const char*> more) {
    for (const char* k : more) keys.push_back(k);
    n.checkKeys(keys);
  };
  std::shared_ptr<const Model> model;
  EntityKind ek = EntityKind::Object;
  std::vector<JointSpring> springs;
  if (kind == "box") {
    allow({"size", "mass", "grip_offset"});
    BoxParams p;
    p.size = n.get<Eigen::Vector3d>("size", p.size);
    if ((p.size.array() <= 0).any()) n["size"].fail("expected three positive lengths (m)");
    p.mass = n.getPositive("mass", p.mass);
    p.gripOffset = n.get<Eigen::Vector2d>("grip_offset", p.gripOffset);
    if (2 * std::abs(p.gripOffset.x()) >= p.size.x() ||
        2 * std::abs(p.gripOffset.y()) >= p.size.z())
      n["grip_offset"].fail("expected [x, z] offsets (m) within the box's side faces");
    p.rgba = colour(n, p.rgba);
    model = std::make_shared<const Model>(makeBox(name, p));
  } else if (kind == "bag") {
    allow({"size", "mass", "handle_height"});
    BagParams p;
    p.size = n.get<Eigen::Vector3d>("size", p.size);
    p.mass = n.getPositive("mass", p.mass);
    p.handleHeight = n.getPositive("handle_height", p.handleHeight);
    p.rgba = colour(n, p.rgba);
    model = std::make_shared<const Model>(makeBag(name, p));
  } else if (kind == "door") {
    allow({"width", "height", "thickness", "mass", "handle_height", "handle_inset", "hinge",
           "stiffness", "damping", "rest", "max_opening", "handle_side"});
    DoorParams p;
    p.width = n.getPositive("width", p.width);
    p.height = n.getPositive("height", p.height);
    p.thickness = n.getPositive("thickness", p.thickness);
    p.mass = n.getPositive("mass", p.mass);
    p.handleHeight = n.getPositive("handle_height", p.handleHeight);
    p.handleInset = n.getPositive("handle_inset", p.handleInset);
    p.hingeOnLeft = n.getChoice("hinge", {"left", "right"}, "left") == "left";
    p.gripFromFreeEdge = n.getChoice("handle_side", {"hinge", "free_edge"}, "hinge") == "free_edge";
    p.maxOpening = n.getPositive("max_opening", p.maxOpening);
    p.rgba = colour(n, p.rgba);
    ek = EntityKind::Articulated;
    springs.push_back({0, n.getNonNegative("stiffness", 0.0), n.getNonNegative("damping", 1.0),
                       n.get<double>("rest", 0.0)});
    model = std::make_shared<const Model>(makeDoor(name, p).placedAt(poseFrom(n)));
  } else if (kind == "table") {
    allow({"height", "top", "thickness"});
    TableParams p;
    p.height = n.getPositive("height", p.height);
    p.topSize = n.get<Eigen::Vector2d>("top", p.topSize);
    p.thickness = n.getPositive("thickness", p.thickness);
    p.rgba = colour(n, p.rgba);
    ek = EntityKind::Environment;
    model = std::make_shared<const Model>(makeTable(name, p).placedAt(poseFrom(n)));
  } else {
    allow({"urdf", "surfaces", "package_paths", "base"});
    UrdfOptions opt;
    for (const ConfigNode& p : n["package_paths"].elements())
      opt.packagePaths.push_back(n.resolvePath(p.as<std::string>()));
    opt.base = n.getChoice("base", {"floating", "fixed"}, "floating") == "floating"
                   ? BaseKind::Floating
                   : BaseKind::Fixed;
    if (n.has("surfaces")) opt.surfacesFile = n.resolvePath(n.get<std::string>("surfaces"));
    try {
      Model m = loadUrdf(n.resolvePath(n.get<std::string>("urdf")), opt);
      if (opt.base == BaseKind::Fixed) {
        ek = m.nv() > 0 ? EntityKind::Articulated : EntityKind::Environment;
        m = m.placedAt(poseFrom(n));
      }
      model = std::make_shared<const Model>(std::move(m));
    } catch (const ModelError& e) {
      throw ConfigError(fmt::format("{}: objects.{}: {}", n.location(), name, e.what()));
    }
  }
  Entity e(name, model, ek);
  if (model->hasFloatingBase()) {
    SE3 pose = poseFrom(n);
    if (n.has("on")) {
      // Rest the object's Bottom surface on the named surface (its centre, plus `position` x y).
      const auto [other, surf] = splitRef(n["on"]);
      const auto oi = world_.findEntity(other);
      if (!oi)
        n["on"].fail(fmt::format("unknown entity '{}' (objects are created in file order)", other));
      const Entity& base = world_.entity(*oi);
      const auto si = base.model().findSurface(surf);
      if (!si) n["on"].fail(fmt::format("entity '{}' has no surface '{}'", other, surf));
      Data d(base.model());
      forwardKinematics(base.model(), d, base.q());
      const SE3 top = updateFramePlacement(base.model(), d, base.model().surface(*si).frame);
      auto bottom = model->findSurface("Bottom");
      if (!bottom)
        n["on"].fail(fmt::format("object '{}' has no 'Bottom' surface to rest on", name));
      const Frame& bf = model->frame(model->surface(*bottom).frame);
      const double drop = -bf.placement.translation().z();
      Eigen::Vector3d p = top.translation() + drop * top.rotation().col(2);
      if (n.has("position")) p.head<2>() += poseFrom(n).translation().head<2>();
      pose = SE3(pose.rotation(), p);
    }
    Eigen::VectorXd q = model->neutralConfiguration();
    q.head<3>() = pose.translation();
    q.segment<4>(3) = Eigen::Quaterniond(pose.rotation()).coeffs();
    e.setState(q, Eigen::VectorXd::Zero(model->nv()));
  }
  if (!springs.empty()) {
    springs[0].rest = springs[0].rest;
    e.setSprings(springs);
    Eigen::VectorXd q = e.q();
    q[0] = springs[0].rest;
    e.setState(q, e.v());
  }
  world_.addEntity(std::move(e));
  if (n.has("on")) {
    const auto [other, surf] = splitRef(n["on"]);
    world_.addContact({name, "Bottom", other, surf, n.getPositive("friction", 0.8), 0.0, ""});
  }
}

void Scenario::addContact(const ConfigNode& n) {
  n.checkKeys({"a", "b", "friction", "kind", "min_normal_force", "name"});
  const auto [ea, sa] = splitRef(n.required("a"));
  const auto [eb, sb] = splitRef(n.required("b"));
  ContactSpec spec{ea,
                   sa,
                   eb,
                   sb,
                   n.getPositive("friction", 0.8),
                   n.getNonNegative("min_normal_force", 0.0),
                   n.get<std::string>("name", ""),
                   ContactKind::Auto};
  const std::string kind = n.getChoice("kind", {"auto", "unilateral", "grasp"}, "auto");
  spec.kind = kind == "grasp"        ? ContactKind::Grasp
              : kind == "unilateral" ? ContactKind::Unilateral
                                     : ContactKind::Auto;
  try {
    world_.addContact(spec);
  } catch (const ConfigError&) {
    throw;
  } catch (const Error& e) {
    n.fail(e.what());
  }
}

void Scenario::loadController(const ConfigNode& n) {
  n.checkKeys({"mode", "dt", "solver", "regularization", "tasks", "constraints"});
  ControllerOptions opt;
  opt.dt = n.getPositive("dt", 0.005);
  opt.mode = n.getChoice("mode", {"multi-robot", "single-robot"}, "multi-robot") == "single-robot"
                 ? ControllerMode::SingleRobot
                 : ControllerMode::MultiRobot;
  const ConfigNode reg = n["regularization"];
  reg.checkKeys({"accelerations", "forces"});
  opt.accelerationRegularization = reg.getPositive("accelerations", opt.accelerationRegularization);
  opt.forceRegularization = reg.getPositive("forces", opt.forceRegularization);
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
  ConfigNode tasks = n["tasks"];
  if (!tasks.isDefined())
    tasks = ConfigNode::loadString(
        fmt::format("- {{type: com, entity: {0}, weight: 1000, stiffness: 50}}\n"
                    "- {{type: posture, entity: {0}, weight: 1, stiffness: 10}}\n",
                    world_.entity(robot_).name()),
        "<default tasks>");
  for (const ConfigNode& t : tasks.elements()) {
    auto made = registry_.createTask(t, ctx);
    if (controller_->findTask(made->name()))
      t.fail(fmt::format("a task named '{}' already exists: give this one a 'name'", made->name()));
    controller_->addTask(std::move(made));
  }
}

void Scenario::runSetup(std::ostream* log) {
  const ConfigNode n = root_["setup"];
  if (!n.isDefined()) return;
  n.checkKeys({"duration", "frozen", "tasks", "contacts_after", "tolerance"});
  const double duration = n.getPositive("duration", 3.0);
  std::vector<int> frozen;
  for (const ConfigNode& f : n["frozen"].elements()) {
    const int e = world_.findEntity(f.as<std::string>()).value_or(-1);
    if (e < 0) f.fail(fmt::format("unknown entity '{}'", f.as<std::string>()));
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
  const int steps = static_cast<int>(std::lround(duration / dt));
  for (int i = 0; i < steps; ++i) {
    const TickReport& r = controller_->tick();
    if (r.status != QpStatus::Optimal) throw Error(fmt::format("setup: {}", r.failure));
    controller_->integrate(dt);
  }
  const double tolerance = n.getPositive("tolerance", 0.01);
  for (const std::string& name : added) {
    const Task* t = controller_->findTask(name);
    const double err = t->error().size() >= 3 ? t->error().head<3>().norm() : t->error().norm();
    if (log)
      *log << fmt::format("setup: task '{}' ended {:.1f} mm from its target\n", name, 1000 * err);
    if (err > tolerance)
      throw Error(fmt::format(
          "setup: task '{}' did not converge in {} s ({:.3f} m from its target, tolerance {} m)",
          name, duration, err, tolerance));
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
