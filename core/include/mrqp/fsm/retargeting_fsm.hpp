#pragma once
/// @file
/// The contact-event state machine of the paper's Algorithm 1: a human demonstration is
/// tracked by the multi-robot QP while the robot's links move between the support set E1,
/// the free-tracking set E2 and the manipulating set E3 at contact events. An event
/// scheduler plays the demonstration and hands each due event to a Transition (make,
/// break, set-down), which pauses the demonstration until it is done.

#include <memory>
#include <string>
#include <vector>

#include "mrqp/config/config.hpp"
#include "mrqp/fsm/event_scheduler.hpp"
#include "mrqp/fsm/fsm_context.hpp"
#include "mrqp/fsm/transition.hpp"

namespace mrqp {

/// Algorithm 1. Owns the tasks it creates (tracking, approach, the CoM task) and the contacts
/// of contact events; the scenario's other tasks and constraints are left alone.
class RetargetingFsm {
 public:
  RetargetingFsm(World& world, MultiRobotQp& controller, const PluginRegistry& registry, int robot,
                 HumanMotion motion, ContactEventFile events, RetargetMap map, FsmOptions options);
  ~RetargetingFsm();

  /// Latches the calibration and creates the initial tasks from the world's contacts.
  void start();
  /// One control tick, before the QP: advances or pauses the demonstration, hands due
  /// events to transitions, sets task targets. Throws nothing; a stuck event sets failure().
  void update(double dt);
  /// This tick's QP failed: gives way where the machine is only being gentle (a contact being
  /// unloaded is let go of now, loading ramps end now), saying so in the timeline. True when
  /// something gave way and the QP should be solved again.
  bool relax();

  /// Takes the demonstration from a live source (EventScheduler::setLiveSource).
  void setLiveSource(std::unique_ptr<MocapSource> source, double startTime);
  MocapStreamStats liveStats() const { return scheduler_.liveStats(); }
  long liveWaitTicks() const { return scheduler_.liveWaitTicks(); }
  bool isLive() const { return scheduler_.isLive(); }

  bool finished() const { return finished_; }
  /// Non-empty when an event could not complete (approach or removal timed out).
  const std::string& failure() const { return ctx_.failure(); }
  double demoTime() const { return ctx_.demoTime; }
  /// Duration of the demonstration (s of demonstration time).
  double demoDuration() const { return scheduler_.motion().duration(); }
  /// "tracking", "adding LeftHand/box:Left", "removing RightFoot/ground", "finished".
  const std::string& state() const;
  /// Every record so far, in order.
  const std::vector<TransitionRecord>& records() const { return ctx_.records(); }
  /// The records as prose lines with their times, for display.
  const std::vector<std::string>& timeline() const { return ctx_.timeline(); }
  /// Records since the last call (for telemetry).
  std::vector<TransitionRecord> takeRecords() { return ctx_.takePending(); }
  const std::vector<FsmPhase>& phases() const { return ctx_.tracking.phases; }
  /// Robot surfaces currently in E1, E2, E3.
  const std::vector<std::string>& supports() const { return ctx_.e1; }
  const std::vector<std::string>& freeLinks() const { return ctx_.e2; }
  const std::vector<std::string>& manipulating() const { return ctx_.e3; }
  /// A measured CoM error (simulated or real robot minus the controller's own, xy) to
  /// compensate: the CoM reference is shifted by −gain · error (a CoM stabilizer).
  void setComError(const Eigen::Vector2d& error) { ctx_.balance.measuredError = error; }
  /// A touch sensor (a wrist force sensor, or the simulator's contacts). While an object is
  /// being set down, a measured force above `approach.touch_force` makes the contact: a
  /// heavy box sagging in the hands reaches the table before the controller's model says so.
  void setTouchSensor(TouchSensor sensor) { ctx_.touch = std::move(sensor); }
  /// An object pose estimator: before an object is set down, its pose in the controller is
  /// re-estimated and the grasps re-latched.
  void setObjectEstimator(ObjectEstimator estimator) { ctx_.estimate = std::move(estimator); }
  /// The current CoM reference (world).
  const Eigen::Vector3d& comReference() const { return ctx_.balance.reference; }
  /// Fig. 7's measure for a surface that left its support (LinkTracking::freeExcursionX).
  std::pair<double, double> freeExcursionX(const std::string& surface) const {
    return ctx_.tracking.freeExcursionX(surface);
  }
  const RetargetMap& map() const { return ctx_.map; }
  /// The human frame being tracked (after the last update).
  const HumanFrame& humanFrame() const { return ctx_.frame; }

 private:
  void beginDue();
  void endTransition();
  void play(double dt);

  FsmContext ctx_;
  EventScheduler scheduler_;
  std::unique_ptr<Transition> transition_;
  bool finished_ = false;
};

/// Loads the `demonstration:` section of a scenario (source, events, retargeting map,
/// options: fsmOptionsBinding) and builds the state machine; throws ConfigError with file
/// and line.
std::unique_ptr<RetargetingFsm> loadRetargeting(const ConfigNode& node, World& world,
                                                MultiRobotQp& controller, PluginRegistry& registry,
                                                int robot);

}  // namespace mrqp
