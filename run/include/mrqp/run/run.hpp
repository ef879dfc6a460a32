#pragma once
/// @file
/// The run loop: a scenario's controller in closed loop with its simulator, one control tick
/// at a time in explicit phases — sense (the simulated state), FSM (the demonstration and
/// its contact events), QP (solve, integrate), command (setpoints and feed-forward to the
/// servos), step (physics) — with everything else (metrics, goals, failure checks,
/// snapshots, telemetry, progress) as observers registered on it.

#include <Eigen/Core>
#include <atomic>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mrqp/control/controller.hpp"
#include "mrqp/fsm/transition_record.hpp"
#include "mrqp/model/data.hpp"
#include "mrqp/run/scenario.hpp"
#include "mrqp/run/summary.hpp"
#include "mrqp/sim/simulator.hpp"

namespace mrqp {

class RetargetingFsm;
class StateSource;
class Simulator;

/// How to run.
struct RunOptions {
  std::filesystem::path out;     ///< Output folder (snapshots, summary.json, logs); empty: none.
  std::ostream* log = nullptr;   ///< Progress and summary text; null: silent.
  std::optional<double> stopAt;  ///< Stop early at this simulated time (s).
  bool snapshots = true;         ///< Render the configured snapshots.
  std::vector<double> extraSnapshots;  ///< Additional snapshot times (s).
  bool dumpQpOnFailure = true;         ///< Write the first failing QP to out/failed_qp.json.
  std::optional<double> dumpQpAt;      ///< Also write the QP of the tick at this time.
  /// Checked every tick: once true the run stops with reason "interrupted" (observers end,
  /// sinks flush). A signal handler may set it.
  const std::atomic<bool>* interrupt = nullptr;
};

class Run;

/// Something that watches a run (and may stop it, saying why). Every hook does nothing by
/// default; hooks are called in the order the observers were added.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  /// Once, after setup, with the simulator built and before the first tick.
  virtual void begin(Run& run);
  /// At the start of each tick, before the FSM (pushes on bodies are applied here).
  virtual void beforeTick(Run& run);
  /// After the QP solved, before its accelerations are integrated (the state is the one the
  /// QP solved for: telemetry, QP dumps).
  virtual void afterSolve(Run& run);
  /// Before each physics step of a tick (forces that follow the bodies, e.g. grips).
  virtual void beforePhysicsStep(Run& run);
  /// After each physics step of a tick (what must be measured at every step, not only the
  /// last: an estimator's contact forces, averaged over the tick).
  virtual void afterPhysicsStep(Run& run);
  /// After the physics steps of a tick, the simulated state sensed (measures, failure
  /// checks, snapshots, progress).
  virtual void afterStep(Run& run);
  /// Once at the end: what the observer measured goes into the summary.
  virtual void end(Run& run, RunSummary& summary);
};

/// One run of a scenario. Observers read it through the accessors below.
class Run {
 public:
  Run(Scenario& scenario, RunOptions options);
  ~Run();
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  /// Registers an observer (before execute()).
  void add(std::unique_ptr<RunObserver> observer);
  /// Runs to the end of the scenario, the demonstration, a failure or options.stopAt. Never
  /// throws for a failing scenario (the summary says); throws Error for bad input found late.
  RunSummary execute();

  Scenario& scenario() { return scenario_; }
  World& world() { return scenario_.world(); }
  MultiRobotQp& qp() { return scenario_.controller(); }
  /// The retargeting state machine, when the scenario has a demonstration.
  RetargetingFsm* fsm() { return fsm_.get(); }
  Simulator& sim();
  /// The simulator's state of the world's entities in the controller's frame (what
  /// `controller.object_state: sensed` starts the objects from; SimStateSource).
  StateSource& simState();
  /// The simulator's index of world entity `entity` (-1 for the ground).
  int simIndex(int entity) const { return mirror_[static_cast<std::size_t>(entity)]; }
  int robot() const { return scenario_.robot(); }
  const Model& robotModel() const;
  const RunOptions& options() const { return options_; }
  std::ostream* log() const { return options_.log; }

  int tick() const { return tick_; }
  /// Controller period (s) and the simulated time the run lasts at most.
  double dt() const { return dt_; }
  double duration() const { return duration_; }
  /// Start of the current tick (s); endTime() its end, once stepped.
  double time() const { return tick_ * dt_; }
  double endTime() const { return (tick_ + 1) * dt_; }
  /// The simulator's contact reports of every physics step of the last stepped tick, each
  /// force divided by their number: summed over a contact's reports, the tick's mean force
  /// (the last step alone is off by the servos' cycle within a tick: ~15 % on a held box).
  /// What the measuring observers read (contact loads, telemetry, the report, estimators).
  const std::vector<ContactReport>& tickContacts() const { return tickContacts_; }
  /// The reports of the physics step just taken (in afterPhysicsStep: for peaks).
  const std::vector<ContactReport>& stepContacts() const { return stepContacts_; }
  /// The current tick's QP report; whether it solved.
  const TickReport& report() const { return *report_; }
  bool solved() const { return solved_; }
  /// Per-tick solve times so far (s).
  const std::vector<double>& solveTimes() const { return solveTimes_; }
  /// Per-tick times of the QP phase so far (s).
  const std::vector<double>& tickTimes() const { return tickTimes_; }
  /// The records and prose lines the state machine gave this tick.
  const std::vector<TransitionRecord>& tickRecords() const { return tickRecords_; }
  const std::vector<std::string>& tickLines() const { return tickLines_; }

  /// The simulated robot: configuration, velocity, a Data at it (after sense), its CoM, and
  /// the controller's support polygon (convex hull of the support points, ground plane).
  const Eigen::VectorXd& simQ() const { return qs_; }
  const Eigen::VectorXd& simV() const { return vs_; }
  Data& simData() { return simData_; }
  const Eigen::Vector3d& simCom() const { return simCom_; }
  const std::vector<Eigen::Vector2d>& supportHull() const { return hull_; }

  /// Stops the run at the end of this tick's phase: it failed, for `reason` (the first
  /// reason stands, unless `overriding`: a fall says more than what led to it).
  void stop(std::string reason, bool overriding = false);
  bool stopped() const { return stopped_; }
  /// The summary being built (events may be added to it during the run).
  RunSummary& summary() { return summary_; }

 private:
  bool setUp();
  void startFsm();
  void buildSimulator();
  void sense();
  void senseObjects();
  bool runFsm();
  void solve();
  void command();
  bool step();
  void finish();
  template <class Hook>
  void notify(Hook hook);

  Scenario& scenario_;
  RunOptions options_;
  std::vector<std::unique_ptr<RunObserver>> observers_;
  std::unique_ptr<RetargetingFsm> fsm_;
  std::unique_ptr<Simulator> sim_;
  std::unique_ptr<StateSource> simState_;
  std::vector<int> mirror_;  // world entity -> simulator entity (-1 for the ground)
  RunSummary summary_;
  double dt_ = 0, duration_ = 0;
  int tick_ = 0, steps_ = 0, substeps_ = 1;
  const TickReport* report_ = nullptr;
  bool solved_ = false, stopped_ = false;
  int consecutiveFailures_ = 0;
  long unsensed_ = 0;  // ticks an object's sensed state was unusable
  std::vector<double> solveTimes_, tickTimes_;
  std::vector<TransitionRecord> tickRecords_;
  std::vector<std::string> tickLines_;
  std::size_t shownLines_ = 0;
  Eigen::VectorXd qs_, vs_, qo_, vo_, targets_, velocities_, feedforward_;
  Data simData_;
  Eigen::Vector3d simCom_ = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector2d> points_, hull_;
  std::vector<ContactReport> stepContacts_, tickContacts_;
};

/// Adds the observers every scenario run has, in their order: torque peaks, goals, contact
/// loads, task tracking, falls, held objects, grasps, snapshots, progress, telemetry, QP
/// dumps, pushes and grips (run/src/observers/).
void addStandardObservers(Run& run);

/// Runs `scenario` with the standard observers (Run + addStandardObservers).
RunSummary runScenario(Scenario& scenario, const RunOptions& options);

}  // namespace mrqp
