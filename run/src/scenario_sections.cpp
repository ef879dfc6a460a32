#include "scenario_sections.hpp"

#include <fmt/format.h>

namespace mrqp {
namespace {

SchemaField vectorField(const char* key, int size, FieldSpec spec) {
  SchemaField f = anyField(key, std::move(spec));
  f.kind = ValueKind::Vector;
  f.spec.size = size;
  return f;
}

// "entity/surface" references, checked by splitRef when read.
FieldSpec reference(const char* doc, bool required = false) {
  return {.doc = doc, .required = required, .format = "entity/surface"};
}

}  // namespace

std::vector<SchemaField> poseFields() {
  SchemaField yaw = anyField(
      "yaw", {.doc = "heading about z, over rpy's", .unit = "rad", .defaultText = "rpy's"});
  yaw.kind = ValueKind::Number;
  SchemaField position = vectorField("position", 0, {.doc = "[x, y] or [x, y, z]", .unit = "m"});
  SchemaField rpy = vectorField("rpy", 3, {.doc = "roll, pitch, yaw", .unit = "rad"});
  position.defaultValue = rpy.defaultValue = "[0, 0, 0]";
  return {position, rpy, yaw};
}

SE3 poseFrom(const ConfigNode& n, const Eigen::Vector3d& defaultPosition) {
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

std::pair<std::string, std::string> splitRef(const ConfigNode& n) {
  const std::string s = n.as<std::string>();
  const auto slash = s.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == s.size())
    n.fail(fmt::format("expected 'entity/surface', got '{}'", s));
  return {s.substr(0, slash), s.substr(slash + 1)};
}

const Binding<RobotSection>& robotBinding() {
  using R = RobotSection;
  static const Binding<R> b = [] {
    Binding<R> s("robot", "the robot: a robot module or a URDF, its posture and where it stands");
    s.field("name", &R::name, {.doc = "entity name the other keys refer to"})
        .field("module", &R::module,
               {.doc = "robot module YAML (URDF, surfaces, postures); this or `urdf` is required",
                .format = "path"})
        .field("urdf", &R::urdf,
               {.doc = "URDF file, loaded with a floating base; or `module`", .format = "path"})
        .field(
            "surfaces", &R::surfaces,
            {.doc = "contact-surface YAML for `urdf` (a module names its own)", .format = "path"})
        .field("package_paths", &R::packagePaths,
               {.doc = "folders package:// URIs are found in", .format = "path"})
        .field("strict", &R::strict,
               {.doc = "refuse a URDF the loader accepts with a warning (an inertia off the "
                       "triangle inequality by CAD rounding); the warnings are in the run's "
                       "events either way"})
        .field("posture", &R::posture,
               {.doc = "a named posture of the model",
                .defaultText = "the module's default (`urdf`: the neutral configuration)"})
        .field("joints", &R::joints,
               {.doc = "joint -> position, over the posture", .unit = "rad or m"});
    addPoseFields(s)
        .field("stance", &R::stance,
               {.doc = "robot surfaces put on the ground, one contact <surface>/ground each",
                .format = "surface"})
        .field("friction", &R::friction, positive("friction of the stance contacts"));
    return s;
  }();
  return b;
}

const Binding<ContactSection>& contactBinding() {
  using C = ContactSection;
  static const Binding<C> b = std::move(
      Binding<C>("contact", "a contact holding at the start")
          .field("a", &C::a, reference("side A: the forces act at its surface points", true))
          .field("b", &C::b, reference("side B, which gets the opposite forces", true))
          .field("friction", &C::friction,
                 positive("friction coefficient of the QP's linearized cones"))
          .choice("kind", &C::kind,
                  {{"auto", ContactKind::Auto},
                   {"unilateral", ContactKind::Unilateral},
                   {"grasp", ContactKind::Grasp}},
                  {.doc = "unilateral (pushes only) or grasp (any force); auto: grasp if A is a "
                          "point set"})
          .field("min_normal_force", &C::minNormalForce,
                 nonNegative("least total normal force the QP keeps (unilateral)", "N"))
          .field("name", &C::name, {.doc = "contact name", .defaultText = "<surfaceA>/<entityB>"}));
  return b;
}

const Binding<SimSettings>& simBinding() {
  using S = SimSettings;
  static const Binding<ServoSettings> servo = [] {
    Binding<ServoSettings> s("servo", "the robot's position servos");
    s.field("saturation", &ServoSettings::saturation,
            positive("joint error at which a servo gives its full torque (kp = effort limit / "
                     "saturation)",
                     "rad or m"));
    SchemaField joints = anyField(
        "joints", {.doc = "fnmatch pattern on joint names -> saturation (the last match wins)",
                   .unit = "rad or m",
                   .min = 0.0,
                   .exclusiveMin = true});
    joints.kind = ValueKind::NumberMap;
    return std::move(s.custom(std::move(joints), [](const ConfigNode& n, ServoSettings& o) {
      for (const std::string& pattern : n.keys())
        o.joints.emplace_back(pattern, n[pattern].as<double>());
    }));
  }();
  static const Binding<GripSettings> grip = std::move(
      Binding<GripSettings>("grip", "opt-in simulated grippers: a spring-damper holds each grasp")
          .field("stiffness", &GripSettings::stiffness,
                 nonNegative("linear stiffness (0: no spring)", "N/m"))
          .field("damping", &GripSettings::damping, nonNegative("linear damping", "N s/m"))
          .field("angular_stiffness", &GripSettings::angularStiffness,
                 nonNegative("angular stiffness", "N m/rad"))
          .field("angular_damping", &GripSettings::angularDamping,
                 nonNegative("angular damping", "N m s/rad")));
  static const Binding<S> b = std::move(
      Binding<S>("sim", "the physics simulator")
          .choice("backend", &S::backend,
                  {{"bullet", std::string("bullet")}, {"ode", std::string("ode")}},
                  {.doc = "the physics engine"})
          .field("dt", &S::dt,
                 {.doc = "physics step; the controller period is a multiple",
                  .unit = "s",
                  .min = 1e-6,
                  .max = 0.1})
          .field("ground_friction", &S::groundFriction, positive("friction of the ground plane"))
          .field(
              "contact_patch_radius", &S::contactPatchRadius,
              nonNegative(
                  "patch radius a per contact point: twists resisted up to (2/3) mu a N; 0: none",
                  "m"))
          .field("feedforward", &S::feedforward,
                 {.doc = "send the QP's torques as feed-forward to the servos"})
          .field("solver_iterations", &S::solverIterations,
                 {.doc = "constraint solver iterations per step", .min = 1.0})
          .section("servo", &S::servo, servo, {.doc = "position servos"})
          .section("grip", &S::grip, grip, {.doc = "simulated grippers"}));
  return b;
}

const Binding<SetupSection>& setupBinding() {
  using S = SetupSection;
  static const Binding<S> b = [] {
    Binding<S> s("setup", "QP-only settling before physics starts (hands onto a box...)");
    s.field("duration", &S::duration, positive("how long the settling runs", "s"))
        .field("frozen", &S::frozen,
               {.doc = "entities left out of the QP meanwhile", .format = "entity"})
        .declare(pluginField(
            "tasks", ValueKind::PluginList, "task",
            {.doc = "tasks that bring the world into place (as controller.tasks); removed after"}))
        .declare(sectionField("contacts_after", ValueKind::SectionList, contactBinding().schema(),
                              {.doc = "contacts added once settled"}))
        .field("tolerance", &S::tolerance,
               positive("each setup task must end this close to its target (first 3 error terms)",
                        "m"));
    return s;
  }();
  return b;
}

const Binding<Disturbance>& disturbanceBinding() {
  using D = Disturbance;
  static const Binding<D> b = std::move(
      Binding<D>("disturbance", "a push on a body")
          .field("time", &D::time,
                 {.doc = "when the push starts", .unit = "s", .min = 0.0, .required = true})
          .field("duration", &D::duration,
                 {.doc = "how long it lasts",
                  .unit = "s",
                  .min = 0.0,
                  .exclusiveMin = true,
                  .required = true})
          .field("entity", &D::entity,
                 {.doc = "pushed entity", .format = "entity", .defaultText = "the robot"})
          .field("body", &D::body,
                 {.doc = "pushed link", .format = "link", .defaultText = "the entity's root link"})
          .field("force", &D::force, {.doc = "force, world axes", .unit = "N"})
          .field("moment", &D::moment,
                 {.doc = "moment about the body origin, world axes", .unit = "N m"}));
  return b;
}

const Binding<SnapshotSettings>& snapshotsBinding() {
  using S = SnapshotSettings;
  static const Binding<S> camera =
      std::move(Binding<S>("camera", "where the snapshots are seen from")
                    .field("eye", &S::eye, {.doc = "camera position", .unit = "m"})
                    .field("target", &S::target, {.doc = "point looked at", .unit = "m"})
                    .field("fov", &S::fovY,
                           {.doc = "vertical field of view",
                            .unit = "deg",
                            .min = 0.0,
                            .max = 180.0,
                            .exclusiveMin = true,
                            .exclusiveMax = true}));
  static const Binding<S> b = [] {
    Binding<S> s("snapshots", "PNG snapshots of the simulated scene");
    SchemaField times = vectorField(
        "times", 0,
        {.doc = "simulated times to render (snapshot_<t>s.png)", .unit = "s", .min = 0.0});
    s.custom(std::move(times),
             [](const ConfigNode& n, S& o) {
               for (const ConfigNode& t : n.elements()) o.times.push_back(t.as<double>());
             })
        .inlineSection("camera", camera, {.doc = "the camera"})
        .field("width", &S::width, {.doc = "image width", .unit = "px", .min = 16.0})
        .field("height", &S::height, {.doc = "image height", .unit = "px", .min = 16.0})
        .field("forces", &S::forces, {.doc = "draw contact forces above 1 N as arrows (2 mm/N)"})
        .field("com", &S::com, {.doc = "draw the robot's CoM over its support polygon"});
    return s;
  }();
  return b;
}

const Binding<VideoSettings>& videoBinding() {
  using V = VideoSettings;
  static const Binding<V> b = std::move(
      Binding<V>("video", "the whole run as an MP4 (H.264), rendered as the snapshots are")
          .field("enabled", &V::enabled, {.doc = "write <out>/video.mp4 (also mrqp run --video)"})
          .field("fps", &V::fps, {.doc = "frames per simulated second", .min = 1.0, .max = 120.0})
          .field("width", &V::width,
                 {.doc = "frame width (even: H.264 halves the colour planes)",
                  .unit = "px",
                  .min = 16.0,
                  .max = 3840.0})
          .field("height", &V::height,
                 {.doc = "frame height (even)", .unit = "px", .min = 16.0, .max = 2160.0})
          .choice("camera", &V::camera,
                  {{"fixed", std::string("fixed")}, {"follow", std::string("follow")}},
                  {.doc = "fixed: the snapshots' camera; follow: the same view moved with the "
                          "robot's base (x, y)"})
          .field("forces", &V::forces, {.doc = "draw contact forces above 1 N as arrows (2 mm/N)"})
          .field("caption", &V::caption,
                 {.doc = "draw the time, the demonstration's time and the FSM's state"})
          .field("shadows", &V::shadows,
                 {.doc = "shadows, as the snapshots have (about 4x the frame's rendering time)"})
          .field("antialias", &V::antialias,
                 {.doc = "4x multisample antialiasing, as the snapshots have (about 3x)"})
          .field("ghost", &V::ghost,
                 {.doc = "draw the human's demonstration as a skeleton beside the robot"})
          .field("ghost_offset", &V::ghostOffset,
                 {.doc = "where the skeleton is drawn, from where the human is", .unit = "m"})
          .field("crf", &V::crf,
                 {.doc = "H.264 quality: 0 lossless .. 51 worst; 18-23 look clean",
                  .min = 0.0,
                  .max = 51.0}));
  return b;
}

const Binding<ReportSettings>& reportBinding() {
  using R = ReportSettings;
  static const Binding<R> b = std::move(
      Binding<R>("report", "report.html: outcome, FSM timeline, video, snapshots and plots")
          .field("enabled", &R::enabled,
                 {.doc = "write <out>/report.html (mrqp run --no-report turns it off)"})
          .field("period", &R::period,
                 {.doc = "sampling period of the report's plots",
                  .unit = "s",
                  .min = 0.001,
                  .max = 1.0}));
  return b;
}

const Binding<CheckSettings>& checksBinding() {
  using C = CheckSettings;
  static const Binding<C> b = std::move(
      Binding<C>("checks", "what counts as a fall")
          .field("fall_drop", &C::fallDrop,
                 positive("the simulated base this far below the planned one is a fall", "m"))
          .field(
              "fall_tilt", &C::fallTilt,
              positive("the simulated base this far from the planned attitude is a fall", "rad")));
  return b;
}

const Binding<ControllerOptions>& controllerBinding() {
  using O = ControllerOptions;
  static const Binding<O> regularization =
      std::move(Binding<O>("regularization", "the QP's least-norm terms")
                    .field("accelerations", &O::accelerationRegularization,
                           positive("Hessian diagonal on the acceleration variables"))
                    .field("forces", &O::forceRegularization,
                           positive("Hessian diagonal on the contact-force variables")));
  static const Binding<O> b = std::move(
      Binding<O>("controller",
                 "the multi-robot QP: formulation, period, solver, tasks, constraints")
          .choice("mode", &O::mode,
                  {{"multi-robot", ControllerMode::MultiRobot},
                   {"single-robot", ControllerMode::SingleRobot}},
                  {.doc = "the objects' dynamics in the QP, or left out (the paper's baseline)"})
          .choice("object_state", &O::objectState,
                  {{"planned", ObjectState::Planned}, {"sensed", ObjectState::Sensed}},
                  {.doc = "planned: the objects follow the QP's own integration of its plan; "
                          "sensed: each tick they start from the simulated world (the closed "
                          "loop, docs/closed_loop.md)"})
          .field("dt", &O::dt,
                 {.doc = "control period, a whole multiple of sim.dt",
                  .unit = "s",
                  .min = 1e-6,
                  .max = 1.0})
          .declare(pluginField("solver", ValueKind::Plugin, "solver",
                               {.doc = "the QP solver (docs/solvers.md)",
                                .defaultText = "{type: dense-active-set}"}))
          .inlineSection("regularization", regularization, {.doc = "regularization"})
          .declare(pluginField("tasks", ValueKind::PluginList, "task",
                               {.doc = "the QP's tasks (replace the default list)",
                                .defaultText = "a com task (weight 1000, stiffness 50) and a "
                                               "posture task (weight 1, stiffness 10)"}))
          .declare(pluginField("constraints", ValueKind::PluginList, "constraint",
                               {.doc = "the QP's constraints (replace the default list)",
                                .defaultText = "dynamics, torque_limits, contact, "
                                               "friction_cone, joint_limits"})));
  return b;
}

const Binding<ObjectSection>& objectBinding() {
  using O = ObjectSection;
  static const Binding<O> b = [] {
    Binding<O> s("object", "an object: its kind and where it is");
    s.field("kind", &O::kind,
            {.doc = "box, bag, door, table, urdf, or a kind a plugin adds", .required = true});
    addPoseFields(s)
        .field("on", &O::on,
               reference("free objects: rest the object's Bottom on this surface's centre"))
        .field("friction", &O::friction, positive("friction of its contact with `on`"))
        .field("controller_mass", &O::controllerMass,
               {.doc = "free objects: the mass the controller believes (the simulator keeps the "
                       "true one; an estimator may correct it, docs/estimators.md); its "
                       "rotational inertia is scaled with it",
                .unit = "kg",
                .min = 0.0,
                .exclusiveMin = true,
                .defaultText = "the object's mass"})
        .field("controller_com", &O::controllerCom,
               {.doc = "free objects: the centre of mass the controller believes, in the "
                       "object's frame",
                .unit = "m",
                .defaultText = "the object's own"});
    return s;
  }();
  return b;
}

}  // namespace mrqp
