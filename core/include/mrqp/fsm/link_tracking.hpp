#pragma once
/// @file
/// The state machine's link tracking: the tasks that make the robot's free and
/// manipulating surfaces (E2, E3) and its body links follow the retargeted human, and the
/// statistics of how well they did, per phase between contact events.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "mrqp/control/task_handle.hpp"
#include "mrqp/mocap/human_motion.hpp"
#include "mrqp/model/spatial.hpp"
#include "mrqp/tasks/transform_task.hpp"

namespace mrqp {

class FsmContext;

/// Statistics of one phase (between two contact events) for the report.
struct FsmPhase {
  std::string name;  ///< e.g. "after make robot-object LeftHand/box:Left at 4.5 s".
  double start = 0, end = 0;
  struct LinkError {
    std::string surface;
    double rms = 0, max = 0;
    int samples = 0;
  };
  std::vector<LinkError> tracking;  ///< E2/E3 position errors against the retargeted references.
};

/// Tracking tasks of mapped robot surfaces and body links.
class LinkTracking {
 public:
  /// Adds the body-orientation tasks (pelvis, chest) of the retargeting map.
  void addBodies(FsmContext& ctx);
  /// Starts tracking `surface` (when it is mapped and not tracked yet), from where it is:
  /// the offset to the human reference fades out (free links) or stays (links holding an
  /// object keep the grasp they have). `on` false: stops tracking it. With `fade` (s) the
  /// task's weight ramps in from zero, or out to zero before it goes (ctx.fades).
  void set(FsmContext& ctx, const std::string& surface, bool on, double fade = 0.0);
  /// A surface left its support: it is kept `tracking.clearance` above where it left, and
  /// its excursion along x is measured from there.
  void markBreak(FsmContext& ctx, const std::string& surface);
  /// Adds `extra` to the start offset of a tracked surface (a palm pressed into an object
  /// the QP does not plan).
  void shiftOffset(const std::string& surface, const SE3& extra);
  /// Sets every tracking target for this tick from the human frames at demoTime and just
  /// ahead (ctx.frame, ctx.ahead; `moving`: the demonstration advances), and accumulates
  /// the statistics.
  void update(FsmContext& ctx, bool moving, double dt);

  /// Per-phase statistics; the last one is the current phase.
  std::vector<FsmPhase> phases;
  /// Most backward and forward x reached by a robot surface while it was free (E2),
  /// relative to where it left its support: the paper's Fig. 7 measure for the free foot.
  std::pair<double, double> freeExcursionX(const std::string& surface) const;

 private:
  void accumulate(const std::string& surface, const TransformTask& task);

  std::map<std::string, TaskHandle<TransformTask>> tasks_;
  std::vector<std::pair<std::size_t, TaskHandle<TransformTask>>> bodies_;
  std::map<std::string, SE3> offset_;  // latched when tracking (re)starts
  std::map<std::string, double> since_;
  std::map<std::string, Eigen::Vector3d> breakPosition_;
  std::map<std::string, std::pair<double, double>> excursion_;
};

}  // namespace mrqp
