#pragma once
/// @file
/// A scenario: the world (robot, objects, ground), its initial contacts and the controller,
/// built from a YAML file (configs/*.yaml; every key in docs/scenarios.md).

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "mrqp/config/config.hpp"
#include "mrqp/config/schema.hpp"
#include "mrqp/control/controller.hpp"
#include "mrqp/control/world.hpp"
#include "mrqp/plugin/registry.hpp"

namespace mrqp {

/// Position servos (YAML `sim.servo:`): kp = effort limit / saturation (the error at which a
/// joint gives its full torque), kd critically damped on the joint's inertia; the same in
/// both backends.
struct ServoSettings {
  double saturation = 0.004;  ///< rad (or m)
  /// Per-joint saturation by glob pattern, in file order (the last match wins; e.g.
  /// "*WRIST*": 0.05 for compliant wrists).
  std::vector<std::pair<std::string, double>> joints;
};

/// Closed grippers (YAML `sim.grip:`): the simulators have no gripper mechanism, so a grasp
/// contact the controller makes (a robot point-set surface on an object, which the QP lets
/// pull) is held in the simulator by a spring-damper between the two bodies, latched where
/// they are when it is made and let go when the contact is removed. A stiffness of 0 (the
/// default) leaves grasps to the simulated geometry alone.
struct GripSettings {
  double stiffness = 0, damping = 0;                // N/m, N s/m
  double angularStiffness = 0, angularDamping = 0;  // N m/rad, N m s/rad
};

/// Simulator settings (YAML `sim:`).
struct SimSettings {
  std::string backend = "bullet";  ///< bullet or ode.
  double dt = 0.001;               ///< Physics step (s); the controller period is a multiple.
  double groundFriction = 0.8;
  /// Contact patch radius (m): torsional friction at every contact point (SimOptions).
  double contactPatchRadius = 0.0;
  bool feedforward = true;  ///< Send the QP's torques as feed-forward to the servos.
  int solverIterations = 50;
  ServoSettings servo;
  GripSettings grip;
};

/// A force pushed on a body during the run (YAML `disturbances:`), to test falls.
struct Disturbance {
  double time = 0, duration = 0;
  std::string entity;  ///< Empty in YAML: the robot.
  std::string body;    ///< Empty in YAML: the entity's base link.
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
};

/// A condition checked at the end of the run (YAML `goals:`).
struct Goal {
  enum class Kind { Reach, Holding, ObjectOn, Lifted, Opened };
  Kind kind = Kind::Reach;
  std::string entity, frame;  ///< Reach: entity and frame; Holding/ObjectOn/Lifted: object.
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  /// ObjectOn: where the object must rest; Lifted: the surface it must be lifted above.
  std::string surfaceEntity, surface;
  double tolerance = 0.01;
  /// Lifted: least height (m) of the object's Bottom above the plane of `surface`, and,
  /// when `gripper` is set, the robot surface that must be within `tolerance` of the
  /// object's surface `grip` (it is held there, not left lying on something else).
  double height = 0;
  std::string gripper, grip;
  /// Opened: least angle (rad) the articulated object's `joint` must reach in the simulator
  /// at some time of the run (a spring-loaded door swings shut once let go).
  double angle = 0;
  std::string joint;
  std::string text;  ///< For the summary.
};

/// Fall thresholds (YAML `checks:`).
struct CheckSettings {
  double fallDrop = 0.2;  ///< The base this far below the planned one is a fall (m).
  double fallTilt = 0.6;  ///< The base this far from the planned attitude is a fall (rad).
};

/// Snapshot settings (YAML `snapshots:`).
struct SnapshotSettings {
  std::vector<double> times;  ///< Simulated times (s) to render.
  Eigen::Vector3d eye{2.6, -2.0, 1.5}, target{0.3, 0.0, 0.75};
  int width = 640, height = 480;
  double fovY = 40;
  bool forces = true, com = true;
};

/// Video settings (YAML `video:`; `mrqp run --video`): the whole run rendered offscreen as
/// the snapshots are and encoded as H.264 into <out>/video.mp4.
struct VideoSettings {
  bool enabled = false;
  int fps = 25;
  int width = 640, height = 480;
  /// "fixed": the snapshots' camera; "follow": the same view, moved with the robot's base.
  std::string camera = "fixed";
  bool forces = true;   ///< Contact forces above 1 N as arrows.
  bool caption = true;  ///< The time, the demonstration's time and the FSM's state.
  /// Shadows and 4x antialiasing, as the snapshots have: each multiplies the frame's
  /// rendering time (3.8 ms plain, 13 ms antialiased, 32 ms with both at 640x480 here), so
  /// they are off by default to keep a video run within 25 % of a run without one.
  bool shadows = false, antialias = false;
  /// The human's demonstration as a skeleton beside the robot (demonstration runs), offset
  /// by `ghostOffset` (world, m) so that the two do not overlap.
  bool ghost = false;
  Eigen::Vector3d ghostOffset{0.0, 1.0, 0.0};
  int crf = 20;  ///< H.264 quality (0 lossless .. 51; 18-23 look clean).
};

/// Report settings (YAML `report:`): report.html in the output folder.
struct ReportSettings {
  bool enabled = true;
  double period = 0.02;  ///< Sampling period of the report's plots (s).
};

/// A loaded scenario, ready to run.
class Scenario {
 public:
  /// Builds everything from `root` (already with --set overrides applied); throws
  /// ConfigError naming the file, line and key for anything wrong.
  static std::unique_ptr<Scenario> load(const ConfigNode& root);

  const std::string& name() const { return name_; }
  const ConfigNode& config() const { return root_; }
  World& world() { return world_; }
  MultiRobotQp& controller() { return *controller_; }
  PluginRegistry& registry() { return registry_; }
  ControlContext context() { return ControlContext{&world_, controller_->options()}; }
  int robot() const { return robot_; }
  int ground() const { return ground_; }
  double duration() const { return duration_; }
  const SimSettings& sim() const { return sim_; }
  const std::vector<Disturbance>& disturbances() const { return disturbances_; }
  const std::vector<Goal>& goals() const { return goals_; }
  const SnapshotSettings& snapshots() const { return snapshots_; }
  const VideoSettings& video() const { return video_; }
  VideoSettings& video() { return video_; }
  const ReportSettings& report() const { return report_; }
  /// Objects that must not be dropped: those named by `holding` goals.
  const std::vector<int>& heldObjects() const { return held_; }
  /// The setup phase: QP-only settling before physics starts (hands onto a box...).
  void runSetup(std::ostream* log);
  /// Telemetry sink configurations (YAML `telemetry:`).
  const std::vector<ConfigNode>& telemetry() const { return telemetry_; }
  /// The model the simulator gives world entity `entity`: its own, or for an object told
  /// `controller_mass` / `controller_com` the true one the controller's model differs from.
  std::shared_ptr<const Model> simModel(int entity) const;
  /// The estimators of `estimators:`, in file order (the run feeds them).
  const std::vector<std::unique_ptr<InertiaEstimator>>& estimators() const { return estimators_; }
  /// Fall thresholds: base drop (m) and tilt (rad).
  double fallDrop() const { return checks_.fallDrop; }
  double fallTilt() const { return checks_.fallTilt; }

 private:
  Scenario() = default;
  void loadRobot(const ConfigNode& node);
  void loadObject(const std::string& name, const ConfigNode& node);
  void addContact(const ConfigNode& node);
  void loadController(const ConfigNode& node);
  void loadDisturbances(const ConfigNode& node);
  void loadGoals(const ConfigNode& node);

  ConfigNode root_;
  std::string name_;
  World world_;
  PluginRegistry registry_;
  std::unique_ptr<MultiRobotQp> controller_;
  int robot_ = -1, ground_ = -1;
  double duration_ = 10;
  SimSettings sim_;
  std::vector<Disturbance> disturbances_;
  std::vector<Goal> goals_;
  SnapshotSettings snapshots_;
  VideoSettings video_;
  ReportSettings report_;
  std::vector<int> held_;
  std::vector<ConfigNode> telemetry_;
  CheckSettings checks_;
  std::map<int, std::shared_ptr<const Model>> simModels_;  // entity -> its true model
  std::vector<std::unique_ptr<InertiaEstimator>> estimators_;
};

/// The schema of a scenario file: every section with its keys (plugin-typed ones — solver,
/// tasks, constraints, objects, telemetry, the demonstration's source — name their plugin
/// kind). Scenario::load checks a file against it; docs/scenarios.md's key tables and
/// `mrqp schema` are generated from it.
const Schema& scenarioSchema();

/// Loads a scenario file with `key=value` overrides (each checked like the file);
/// `pluginPaths` (relative to the working directory) are searched for plugins after the
/// file's `plugin_paths:`, as if listed there (`--plugin-path` of `mrqp run`).
std::unique_ptr<Scenario> loadScenario(const std::filesystem::path& file,
                                       const std::vector<std::string>& overrides,
                                       const std::vector<std::filesystem::path>& pluginPaths = {});

}  // namespace mrqp
