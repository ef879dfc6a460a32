#pragma once
/// @file
/// What a run reports: the outcome and its reason, the state machine's records, and the
/// figures the observers measured (torques, loads, tracking, margins, goals), as text
/// (printSummary) and as summary.json (writeSummary).

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "mrqp/control/estimator.hpp"
#include "mrqp/fsm/transition_record.hpp"
#include "mrqp/mocap/mocap_source.hpp"
#include "mrqp/run/series.hpp"

namespace mrqp {

/// Peak torque of one joint against its limit.
struct TorquePeak {
  std::string joint;
  double peak = 0, limit = 0;
};

/// Per-task tracking statistics over the run.
struct TaskTracking {
  std::string name;
  double rms = 0, max = 0, final = 0;
};

/// What happened.
struct RunSummary {
  std::string scenario, backend;
  std::vector<std::string> overrides;  ///< The run's --set KEY=VALUE, in order (mrqp run).
  bool success = false;
  std::string reason;  ///< Why not, or "completed".
  double simulatedTime = 0, wallSeconds = 0;
  double baseHeightStart = 0, baseHeightEnd = 0, maxTilt = 0;
  double maxBaseError = 0;  ///< Largest distance of the simulated base from the planned one (m).
  double minSupportMargin = 0;  ///< Of the simulated robot's CoM (m; negative outside).
  int qpFailures = 0;
  std::vector<TaskTracking> tracking;
  std::vector<TorquePeak> torques;  ///< Sorted by peak / limit, largest first.
  /// The same, over the ticks in which a robot surface holds an object or an articulated
  /// one (a door's handle): the effort of the manipulation, without the approach's.
  std::vector<TorquePeak> torquesHolding;
  /// The largest change of a joint torque the QP plans (the feed-forward, when sent) from
  /// one solved tick to the next: where contact changes are steps rather than ramps.
  struct TorqueStep {
    std::string joint;  ///< "" when no two consecutive ticks solved.
    double nm = 0;      ///< |tau(t) - tau(t - dt)| (N m).
    double time = 0;    ///< t (s), the later tick.
  };
  TorqueStep maxTorqueStep;
  double solveP50 = 0, solveP90 = 0, solveP99 = 0, solveMax = 0;  ///< Seconds.
  double tickP50 = 0, tickP99 = 0;
  struct GoalResult {
    std::string text;
    bool met = false;
    double value = 0;
    /// `on` and `lifted`: where the object's Bottom ends in the surface's frame (m).
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
  };
  std::vector<GoalResult> goals;
  std::vector<std::string> snapshots;  ///< PNG files written.
  std::vector<std::string> events;     ///< Timeline (setup, disturbances, failures, FSM).
  /// The state machine's structured records, in order (what tests and tools read).
  std::vector<TransitionRecord> transitions;
  std::string firstFailure;  ///< First QP failure message.
  /// Demonstration runs: per-phase tracking of the E2/E3 links against the retargeted human.
  struct Phase {
    std::string name;
    double start = 0, end = 0;
    std::vector<std::pair<std::string, std::pair<double, double>>>
        tracking;  ///< surface, (rms, max)
  };
  std::vector<Phase> phases;
  /// Free excursion along x of each robot surface that left its support (Fig. 7): (min, max).
  std::map<std::string, std::pair<double, double>> freeExcursionX;
  /// How far a grasp of a carried object slipped in the simulator, from the robot surface's
  /// pose on the object when the object left the environment (largest values).
  struct GraspSlip {
    double translation = 0;  ///< m
    double rotation = 0;     ///< rad
    double time = 0;         ///< when the translation was largest (s)
  };
  std::map<std::string, GraspSlip> graspSlip;  ///< by contact name
  double demoTime = 0;                         ///< Demonstration time reached.
  /// A live demonstration (mrqp run --live): what the stream did, and the control ticks the
  /// demonstration waited for frames.
  bool live = false;
  MocapStreamStats liveStats;
  long liveWaitTicks = 0;
  /// Normal load of each robot contact over the run, by contact name ("LeftHand/table"): what
  /// the QP planned and what the simulator measured between that surface's link and the
  /// other entity. A support the QP plans but leaves unloaded is no support at all, so the
  /// load is also kept for the ticks in which the robot holds an object.
  struct ContactLoad {
    double seconds = 0;                           ///< Time the contact existed (s).
    double plannedMean = 0, plannedMax = 0;       ///< QP normal force on the robot (N).
    double simMean = 0, simMax = 0;               ///< Simulated normal force on the link (N).
    double heldSeconds = 0;                       ///< Of `seconds`, while holding an object.
    double plannedMeanHeld = 0, simMeanHeld = 0;  ///< Means over those ticks (N).
    /// Mean of |planned - simulated| over those ticks (N): a grasp or support that does not
    /// carry the load the QP planned for it shows here, tick by tick, not only on average.
    double errorMeanHeld = 0;
  };
  std::map<std::string, ContactLoad> contactLoads;
  /// How far the controller's plan of each object was from the simulated object at the end
  /// of a tick, over the ticks the QP planned it (run/src/observers/object_tracking.cpp).
  struct ObjectTracking {
    double seconds = 0;            ///< Time the QP planned the object (s).
    double maxPositionError = 0;   ///< Floating objects: of the base (m).
    double maxAngleError = 0;      ///< Floating objects: of the base attitude (rad).
    double maxJointError = 0;      ///< Articulated objects: largest joint error (rad or m).
    double maxJointErrorTime = 0;  ///< When it was largest (s).
  };
  std::map<std::string, ObjectTracking> objectTracking;  ///< by object name
  /// What an estimator (`estimators:`) made of an object's inertia: its final estimate and
  /// its history (run/src/observers/estimators.cpp).
  struct Estimate {
    InertiaEstimate final;      ///< The estimator's belief at the end.
    int published = 0;          ///< Times the QP took a new estimate.
    double believedMassKg = 0;  ///< What the controller was told at the start.
    /// The QP's belief every 0.05 s while the object was held: t (s), mass, its std (kg),
    /// CoM x y z (m).
    std::vector<std::array<double, 6>> history;
  };
  std::map<std::string, Estimate> estimates;  ///< by object name
  std::string video;                          ///< The video written (video.mp4), or "".
  /// The signals report.html draws (report_series.cpp); not written to summary.json.
  RunSeries series;
};

/// Writes `summary` as JSON.
void writeSummary(const std::filesystem::path& file, const RunSummary& summary);
/// Prints the human-readable summary.
void printSummary(std::ostream& out, const RunSummary& summary);

}  // namespace mrqp
