#pragma once
/// @file
/// The contact-event state machine of the paper's Algorithm 1: a human demonstration is
/// tracked by the multi-robot QP while the robot's links move between the support set E1,
/// the free-tracking set E2 and the manipulation set E3 at contact events.

#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mrqp/control/controller.hpp"
#include "mrqp/control/retargeting.hpp"
#include "mrqp/control/world.hpp"
#include "mrqp/mocap/contact_events.hpp"
#include "mrqp/mocap/human_motion.hpp"
#include "mrqp/mocap/mocap_source.hpp"
#include "mrqp/plugin/registry.hpp"

namespace mrqp {

/// Settings of the state machine (YAML `demonstration:`; docs/retargeting.md).
struct FsmOptions {
  double speed = 1.0;  ///< Demonstration playback speed.
  /// CoM reference: the centre of the support polygon h(E1), or the human's CoM through
  /// normalized offsets between support points (eqs. 31–33).
  enum class ComReference { SupportPolygon, Human } comReference = ComReference::SupportPolygon;
  double comWeight = 1000, comStiffness = 30, comFilterTime = 0.3;
  double comFeedback = 0.0;                ///< Gain on the measured CoM error (0: open loop).
  double comVerticalWeight = 1.0;          ///< Relative weight of the CoM height (horizontal: 1).
  double comApproachVerticalWeight = 0.1;  ///< The same while a contact is being added.
  bool comHeightFromHuman = true;          ///< z of the CoM reference follows the human's CoM.
  double trackWeight = 100, trackStiffness = 30, trackOrientationWeight = 0.3;
  std::map<std::string, double> trackWeights;  ///< Per robot surface, overriding trackWeight.
  /// A link that left a support (a lifted foot) is kept at least this high above where it
  /// left it until its next contact: the human's swing skims the floor, and a robot foot
  /// lagging it by centimetres would scuff.
  double trackClearance = 0.05;
  double approachWeight = 3000, approachStiffness = 25;
  /// Stiffness of a robot link's approach to the environment (a foot coming down): a swing
  /// leg moved fast makes a stance foot slip; negative means approachStiffness.
  double approachEnvironmentStiffness = -1;
  /// A contact is made when the gap along the target's normal is below `approachTolerance`,
  /// the offset within the surface below `approachSlideTolerance` and the tilt below
  /// `approachAngleTolerance`.
  double approachTolerance = 0.005, approachSlideTolerance = 0.03, approachAngleTolerance = 0.05;
  double approachTimeout = 5.0;
  /// When an object set down on the environment is placed: `Whole`, its surface lies within
  /// the target surface (to within approachSlideTolerance), drawn towards the middle on the
  /// way down; `Centre`, its surface's centre (a box's CoM) is at least `placementMargin`
  /// inside the target surface's edges, drawn only as far as that (a robot near its torque
  /// limits sets the box down by the edge it reaches instead of carrying it to the middle).
  enum class Placement { Whole, Centre } placement = Placement::Whole;
  double placementMargin = 0.03;
  /// Weight holding a robot link's horizontal position (world x y) where it is while it is
  /// brought onto an environment surface: a hand put on a table must land where the human's
  /// did, not drift off the edge (0: free, fine on a floor).
  double approachHoldWeight = 0.0;
  double approachTouchForce = 10.0;  ///< Sensed force (N) that completes a closing approach.
  /// First stop this far along the target's normal (pre-contact), then close in (m); a
  /// released link likewise first moves this far away along the normal before tracking.
  double approachStandoff = 0.04;
  double removalMargin = 0.02, removalSpeed = 0.05, removalTimeout = 5.0;
  /// Letting go of an articulated object on a spring (a door held open): first ease it back
  /// towards the spring's rest until the spring's torque is below `removalUnloadTorque`
  /// (N m), so that no sprung load is on the hand when the QP stops planning it (a hooked
  /// finger would otherwise be yanked). Infinite (the default): let go at once.
  double removalUnloadTorque = std::numeric_limits<double>::infinity();
  double removalUnloadWeight = 3000, removalUnloadStiffness = 9;
  double friction =
      0.5;  ///< Friction the QP assumes for contacts it makes (keep below the real one).
  double gripForce = 15.0;  ///< Least normal force of each robot-object contact (N).
  /// How far inside the object a palm's contact anchor sits (m): position-controlled hands
  /// squeeze by their servo stiffness times this depth.
  double gripDepth = 0.0;
  double settleTime = 1.0;  ///< After the last frame, keep tracking it this long.
  /// Live sources: how long to wait for the first frame, and for the next one before the
  /// run gives up (s).
  double liveTimeout = 10.0;
};

/// Statistics of one phase (between two contact events) for the report.
struct FsmPhase {
  std::string name;  ///< e.g. "after make robot-object LeftHand/box:Left".
  double start = 0, end = 0;
  struct LinkError {
    std::string surface;
    double rms = 0, max = 0;
    int samples = 0;
  };
  std::vector<LinkError> tracking;  ///< E2/E3 position errors against the retargeted references.
};

/// Algorithm 1. Owns the tasks it creates (tracking, approach, the CoM task) and the contacts
/// of contact events; the scenario's other tasks and constraints are left alone.
class RetargetingFsm {
 public:
  RetargetingFsm(World& world, MultiRobotQp& controller, const PluginRegistry& registry, int robot,
                 HumanMotion motion, ContactEventFile events, RetargetMap map, FsmOptions options);

  /// Latches the calibration and creates the initial tasks from the world's contacts.
  void start();
  /// One control tick, before the QP: advances or pauses the demonstration, handles contact
  /// events, sets task targets. Throws nothing; a stuck event sets failure().
  void update(double dt);

  /// Takes the demonstration from a live source (LCM): frames are appended as they arrive
  /// and buffered while a contact event pauses the demonstration; the demonstration time
  /// never runs past the last frame received (the robot holds while it waits), and the
  /// run ends when the sender ends the stream. `startTime`: the source time of the first
  /// frame (already in the motion, at 0).
  void setLiveSource(std::unique_ptr<MocapSource> source, double startTime);
  /// The live source's counts (received, duplicates, reordered, late, missing, malformed),
  /// and the ticks spent waiting for frames.
  MocapStreamStats liveStats() const;
  long liveWaitTicks() const { return liveWaits_; }
  bool isLive() const { return static_cast<bool>(live_); }

  bool finished() const { return finished_; }
  /// Non-empty when an event could not complete (approach or removal timed out).
  const std::string& failure() const { return failure_; }
  double demoTime() const { return demoTime_; }
  /// Duration of the demonstration (s of demonstration time).
  double demoDuration() const { return motion_.duration(); }
  /// "tracking", "adding LeftHand/box:Left", "removing RightFoot/ground", "finished".
  const std::string& state() const { return stateName_; }
  /// Every transition with its time, in order.
  const std::vector<std::string>& timeline() const { return timeline_; }
  /// Transitions since the last call (for telemetry).
  std::vector<std::string> takeTransitions();
  const std::vector<FsmPhase>& phases() const { return phases_; }
  /// Robot surfaces currently in E1, E2, E3.
  const std::vector<std::string>& supports() const { return e1_; }
  const std::vector<std::string>& freeLinks() const { return e2_; }
  const std::vector<std::string>& manipulating() const { return e3_; }
  /// A measured CoM error (simulated or real robot minus the controller's own, xy) to
  /// compensate: the CoM reference is shifted by −gain · error (a CoM stabilizer).
  void setComError(const Eigen::Vector2d& error) { comError_ = error; }
  /// A touch sensor: the measured normal force (N) between two world entities (a wrist
  /// force sensor, or the simulator's contacts). While a contact is being closed in, a
  /// measured force above `approach.touch_force` makes it: a heavy box sagging in the hands
  /// reaches the table before the controller's own model says so.
  void setTouchSensor(std::function<double(int, int)> sensor) { touch_ = std::move(sensor); }
  /// An object pose estimator (vision, mocap, or the simulator): fills the measured q and v
  /// of a world entity, false when it has none. Before an object is set down, its pose in
  /// the controller is re-estimated and the grasps re-latched: an object that slipped in
  /// the hands while carried is placed where it really is.
  using ObjectEstimator = std::function<bool(int, Eigen::VectorXd&, Eigen::VectorXd&)>;
  void setObjectEstimator(ObjectEstimator estimator) { estimate_ = std::move(estimator); }
  /// The current CoM reference (world).
  const Eigen::Vector3d& comReference() const { return comRef_; }
  /// Most backward and forward x reached by a robot surface while it was free (E2), relative
  /// to where it left its support: the paper's Fig. 7 measure for the free foot.
  std::pair<double, double> freeExcursionX(const std::string& surface) const;
  const RetargetMap& map() const { return map_; }

  /// The human frame being tracked (after the last update).
  const HumanFrame& humanFrame() const { return frame_; }

 private:
  enum class Mode { Tracking, Adding, Removing, Retreating, Finished };
  void log(const std::string& what);
  void beginEvent(const ContactEvent& e);
  void stepEvent();
  void finishEvent();
  void endEvent();
  void setTracking(const std::string& surface, bool on);
  void rebuildComTask();
  std::vector<int> comEntities(bool robotOnly) const;
  // True while the environment still carries `object` (it then stays out of the balance CoM).
  bool restsOnEnvironment(int object) const;
  // What an event moves onto or off its surface: the robot's link, or the object.
  static std::string movingName(const ContactEvent& e);
  std::string entityOf(const ContactEvent& e, bool second) const;
  SE3 robotSurfacePose(const std::string& surface) const;
  Eigen::Vector3d robotFramePosition(const std::string& frame) const;
  std::string jointsAtLimits() const;
  /// Says so when holding the current posture at rest on `supports` alone would take a
  /// joint near or past its effort limit (staticTorques): a removal the robot may not bear.
  void checkStatics(const ContactEvent& e, const std::vector<std::string>& supports);
  Eigen::Vector3d comNow(const std::vector<int>& entities, Eigen::Vector3d* vel) const;
  /// Convex hull of the ground projections of `supports`' points into `hull`; returns the
  /// points' mean height.
  double supportPolygonOf(const std::vector<std::string>& supports,
                          std::vector<Eigen::Vector2d>& hull) const;
  Eigen::Vector2d humanComOffsetReference() const;
  Task& addTask(const std::string& yaml);
  void erase(std::vector<std::string>& v, const std::string& s);
  /// Summed |torque| of an entity's joint springs at its current configuration (N m).
  double springTorque(int entity) const;

  World& world_;
  MultiRobotQp& qp_;
  const PluginRegistry& registry_;
  int robot_;
  HumanMotion motion_;
  ContactEventFile events_;
  RetargetMap map_;
  FsmOptions opt_;
  std::size_t nextEvent_ = 0;
  Mode mode_ = Mode::Tracking;
  std::optional<ContactEvent> current_;
  double eventStart_ = 0, time_ = 0, demoTime_ = 0;
  bool finished_ = false;
  double afterEnd_ = 0;
  std::string failure_, stateName_ = "tracking";
  std::vector<std::string> timeline_, pending_;
  std::vector<std::string> e1_, e2_, e3_;
  std::vector<int> comObjects_;
  HumanFrame frame_, ahead_;
  Eigen::Vector3d comRef_ = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector2d> comOverride_;
  Eigen::Vector2d comError_ = Eigen::Vector2d::Zero();
  bool removalRobotOnly_ = false;
  bool closing_ = false;                   // approach past its standoff stage
  double bestGap_ = 0, lastProgress_ = 0;  // closing: least gap so far, and when it was reached
  bool onEnvironment_ = false;  // approaching an environment surface (in-plane position free)
  std::map<std::string, SE3> trackOffset_;  // latched when tracking (re)starts
  std::map<std::string, double> trackSince_;
  std::map<std::string, Eigen::Vector3d> breakPosition_;
  std::map<std::string, std::pair<double, double>> excursion_;
  std::vector<FsmPhase> phases_;
  mutable std::vector<Eigen::Vector2d> pts_, hull_;
  std::optional<Data> staticsData_;  // checkStatics' workspace (the controller's is in use)
  std::function<double(int, int)> touch_;
  double nextTouchCheck_ = 0;      // a touch short of its place is judged again from then (s)
  bool touchShortLogged_ = false;  // said once per event
  ObjectEstimator estimate_;
  std::unique_ptr<MocapSource> live_;
  double liveT0_ = 0, liveSilent_ = 0;
  long liveWaits_ = 0;
  void pollLive(double dt);
  Eigen::VectorXd estQ_, estV_;
  void reestimateObject(int object, bool report = true);
  // Whether `e` sets an object down by its centre (FsmOptions::placement).
  bool placedByCentre(const ContactEvent& e) const;
  // Where an object's surface is on the environment surface it is set down on, from the
  // world's current state: in-plane offset (in the latter's frame) and gap.
  struct SurfaceOffset {
    Eigen::Vector2d offset;
    double gap;
  };
  SurfaceOffset placementNow(const ContactEvent& e) const;
  // How far (m) an in-plane offset is from placing the moving surface on the target's
  // rectangle (the rule of FsmOptions::placement); 0 when in place.
  double placementExcess(const ContactEvent& e, const Eigen::Vector2d& offset) const;
};

/// Loads the `demonstration:` section of a scenario (source, events, retargeting map,
/// options) and builds the state machine; throws ConfigError with file and line.
std::unique_ptr<RetargetingFsm> loadRetargeting(const ConfigNode& node, World& world,
                                                MultiRobotQp& controller, PluginRegistry& registry,
                                                int robot);

}  // namespace mrqp
