#pragma once
/// @file
/// What the retargeting state machine's parts share: the world and the controller, the
/// robot's link partition (E1 supports, E2 free links, E3 manipulating links), the balance
/// (CoM task) and link tracking, the clocks, and the records of what happened. Transitions
/// act through it.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mrqp/control/controller.hpp"
#include "mrqp/control/retargeting.hpp"
#include "mrqp/control/task_handle.hpp"
#include "mrqp/control/world.hpp"
#include "mrqp/fsm/balance.hpp"
#include "mrqp/fsm/fsm_options.hpp"
#include "mrqp/fsm/link_tracking.hpp"
#include "mrqp/fsm/task_fades.hpp"
#include "mrqp/fsm/transition_record.hpp"
#include "mrqp/mocap/contact_events.hpp"
#include "mrqp/model/data.hpp"
#include "mrqp/plugin/registry.hpp"

namespace mrqp {

/// A touch sensor: the measured normal force (N) between two world entities.
using TouchSensor = std::function<double(int, int)>;
/// An object pose estimator (vision, mocap, the simulator): fills the measured q and v of a
/// world entity; false when it has none.
using ObjectEstimator = std::function<bool(int, Eigen::VectorXd&, Eigen::VectorXd&)>;

/// The state machine's shared state and the operations its parts need.
class FsmContext {
 public:
  FsmContext(World& world, MultiRobotQp& qp, const PluginRegistry& registry, int robot,
             RetargetMap map, FsmOptions options);

  World& world;
  MultiRobotQp& qp;
  const PluginRegistry& registry;
  const int robot;
  RetargetMap map;
  const FsmOptions options;

  double time = 0;      ///< Controller time (s).
  double demoTime = 0;  ///< Demonstration time (s).
  /// The human at demoTime, and a step ahead of it (for reference velocities).
  HumanFrame frame, ahead;
  /// The robot's surfaces in E1 (supports), E2 (free) and E3 (manipulating).
  std::vector<std::string> e1, e2, e3;
  /// Objects a robot surface holds (in the balance's multi-robot CoM unless they rest on
  /// the environment).
  std::vector<int> comObjects;
  /// The event a transition is handling (resolved surfaces), null between events.
  const ContactEvent* current = nullptr;
  Balance balance;
  LinkTracking tracking;
  /// Task weights being ramped in or out at contact transitions.
  TaskFades fades;
  TouchSensor touch;
  ObjectEstimator estimate;

  /// Creates a task through its typed handle in the controller.
  template <class T>
  TaskHandle<T> addTask(const typename T::Config& config) {
    return mrqp::addTask<T>(qp, registry, config);
  }

  /// Adds a record (its time, demoTime and the prose prefix are filled in) to the records,
  /// the timeline and the pending list.
  void record(TransitionRecord r);
  /// Records `r` as a failure: the run stops with r.text as its reason.
  void fail(TransitionRecord r);
  bool failed() const { return !failure_.empty(); }
  const std::string& failure() const { return failure_; }
  const std::vector<TransitionRecord>& records() const { return records_; }
  const std::vector<std::string>& timeline() const { return timeline_; }
  /// Records since the last call (for telemetry).
  std::vector<TransitionRecord> takePending();

  const std::string& robotName() const;
  /// A robot surface's world pose at the controller's state.
  SE3 robotSurfacePose(const std::string& surface) const;
  /// The entity an event moves (first) or moves onto/off (second).
  std::string entityOf(const ContactEvent& e, bool second) const;
  /// Entities of the balance CoM: the robot, with the held objects unless `robotOnly`.
  std::vector<int> comEntities(bool robotOnly) const;
  /// True while the environment carries `object` (it then stays out of the balance CoM).
  bool restsOnEnvironment(int object) const;
  Eigen::Vector3d comNow(const std::vector<int>& entities, Eigen::Vector3d* vel) const;
  /// Convex hull of the ground projections of `supports`' points into `hull`; returns the
  /// points' mean height.
  double supportPolygonOf(const std::vector<std::string>& supports,
                          std::vector<Eigen::Vector2d>& hull) const;
  /// `e1` without `surface`.
  std::vector<std::string> supportsWithout(const std::string& surface) const;
  /// Contact `contact`, just made, takes its load over approach.load_time: its generator
  /// weights' bound grows from zero to what the planned entities' weight needs (then none).
  void loadContactIn(int contact);
  /// Sets contact `contact`'s least normal force, grown in over approach.load_time (a
  /// squeeze) or let go of over removal.unload_time when it decreases.
  void setLeastForce(int contact, double force);
  /// Summed |torque| of an entity's joint springs at its current configuration (N m).
  double springTorque(int entity) const;
  /// "; joints at their limits: ..." for failure messages, or "".
  std::string jointsAtLimits() const;
  /// The worst joint's static torque (at rest on `supports` alone) against its effort limit:
  /// the joint's index (or -1) and the ratio.
  std::pair<int, double> staticsWorst(const std::vector<std::string>& supports,
                                      Eigen::VectorXd& tau);
  /// Re-estimates an object's pose from the estimator and re-latches the robot's contacts
  /// on it (an object that slipped in the hands is placed where it really is); returns how
  /// far it moved (m), or nullopt without an estimate.
  std::optional<double> reestimateObject(int object);

  /// Moves `s` from one partition set to another (either may be null).
  static void move(const std::string& s, std::vector<std::string>* from,
                   std::vector<std::string>* to);
  static bool contains(const std::vector<std::string>& v, const std::string& s);

 private:
  std::string failure_;
  std::vector<TransitionRecord> records_, pending_;
  std::vector<std::string> timeline_;
  mutable std::vector<Eigen::Vector2d> pts_;
  std::optional<Data> staticsData_;  // the statics check's workspace
  Eigen::VectorXd estQ_, estV_;
};

}  // namespace mrqp
