#include "mrqp/run/run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ostream>

#include "mrqp/control/support_polygon.hpp"
#include "mrqp/error.hpp"
#include "mrqp/fsm/retargeting_fsm.hpp"
#include "mrqp/model/algorithms.hpp"
#include "mrqp/run/state_source.hpp"
#include "mrqp/sim/simulator.hpp"
#include "sim_mirror.hpp"

namespace mrqp {
namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

}  // namespace

void RunObserver::begin(Run&) {}
void RunObserver::beforeTick(Run&) {}
void RunObserver::afterSolve(Run&) {}
void RunObserver::beforePhysicsStep(Run&) {}
void RunObserver::afterPhysicsStep(Run&) {}
void RunObserver::afterStep(Run&) {}
void RunObserver::end(Run&, RunSummary&) {}

Run::Run(Scenario& scenario, RunOptions options)
    : scenario_(scenario),
      options_(std::move(options)),
      simData_(scenario.world().entity(scenario.robot()).model()) {
  points_.reserve(256);
  hull_.reserve(257);
  stepContacts_.reserve(512);
  tickContacts_.reserve(4096);
}

Run::~Run() = default;

void Run::add(std::unique_ptr<RunObserver> observer) {
  observers_.push_back(std::move(observer));
}

Simulator& Run::sim() {
  return *sim_;
}

StateSource& Run::simState() {
  return *simState_;
}

const Model& Run::robotModel() const {
  return scenario_.world().entity(scenario_.robot()).model();
}

void Run::stop(std::string reason, bool overriding) {
  if (stopped_ && !overriding) return;
  stopped_ = true;
  summary_.reason = std::move(reason);
}

template <class Hook>
void Run::notify(Hook hook) {
  for (auto& o : observers_) ((*o).*hook)(*this);
}

bool Run::setUp() {
  summary_.scenario = scenario_.name();
  summary_.backend = scenario_.sim().backend;
  for (const PluginRegistry::LoadFailure& f : scenario_.registry().loadFailures())
    summary_.events.push_back("plugin library skipped (plugin_errors: skip): " + f.message);
  const World& world = scenario_.world();
  for (int e = 0; e < world.numEntities(); ++e)
    for (const std::string& w : world.entity(e).model().loadWarnings())
      summary_.events.push_back(fmt::format("{}: model warning: {}", world.entity(e).name(), w));
  try {
    if (!options_.out.empty()) {
      std::error_code ec;
      std::filesystem::create_directories(options_.out, ec);
      if (ec)
        throw Error(fmt::format("cannot create the output folder {}: {}", options_.out.string(),
                                ec.message()));
    }
    scenario_.runSetup(options_.log);
  } catch (const Error& e) {
    summary_.reason = e.what();
    summary_.events.push_back(summary_.reason);
    return false;
  }
  dt_ = qp().options().dt;
  substeps_ = static_cast<int>(std::lround(dt_ / scenario_.sim().dt));
  duration_ = scenario_.duration();
  if (options_.stopAt) duration_ = std::min(duration_, *options_.stopAt);
  steps_ = static_cast<int>(std::lround(duration_ / dt_));
  solveTimes_.reserve(static_cast<std::size_t>(steps_));
  tickTimes_.reserve(static_cast<std::size_t>(steps_));
  return true;
}

void Run::startFsm() {
  if (!scenario_.config().has("demonstration")) return;
  fsm_ = loadRetargeting(scenario_.config()["demonstration"], world(), qp(), scenario_.registry(),
                         robot());
  fsm_->start();
  // Before an object is set down, its pose is re-estimated from the simulator (the sensed
  // pose, in the controller's frame through the robot's base), at rest.
  fsm_->setObjectEstimator([this](int e, Eigen::VectorXd& q, Eigen::VectorXd& v) {
    const Entity& o = world().entity(e);
    if (o.kind() != EntityKind::Object || !o.model().hasFloatingBase() || !simState().read(e, q, v))
      return false;
    v.setZero();
    return true;
  });
  // The touch sensor: the simulated normal force between two entities.
  fsm_->setTouchSensor([this](int a, int b) {
    const int sa = simIndex(a), sb = simIndex(b);
    double force = 0;
    for (const ContactReport& c : sim().contacts())
      if ((c.entityA == sa && c.entityB == sb) || (c.entityA == sb && c.entityB == sa))
        force += std::abs(c.force.dot(c.normal));
    return force;
  });
}

void Run::buildSimulator() {
  SimMirror mirror = mrqp::buildSimulator(scenario_);
  sim_ = std::move(mirror.sim);
  mirror_ = std::move(mirror.index);
  simState_ = std::make_unique<SimStateSource>(world(), *sim_, mirror_, robot());
  const int nj = robotModel().nv() - robotModel().firstActuatedDof();
  targets_.resize(nj);
  velocities_.resize(nj);
  feedforward_.resize(nj);
}

void Run::sense() {
  sim().state(simIndex(robot()), qs_, vs_);
  simCom_ = centerOfMass(robotModel(), simData_, qs_);
  supportPolygon(world(), robot(), points_, hull_);
  senseObjects();
}

// The closed loop on the objects: each starts the tick where it is sensed, so the plan
// cannot drift from the world (the robot stays on its own integration: it is position
// controlled, and the stabilizer closes its loop through the CoM). An object resting on the
// environment rests where it is now: its contacts there are latched again. Its grasps are
// not: their drift is the slip the hands must answer.
void Run::senseObjects() {
  if (qp().options().objectState != ObjectState::Sensed) return;
  World& w = world();
  for (int e = 0; e < w.numEntities(); ++e) {
    Entity& entity = w.entity(e);
    // Only what the QP plans: an object it leaves out is carried by the hands that hold it,
    // and a released door stays where it was let go of (the retreat's target is there).
    if (e == robot() || entity.nv() == 0 || !entity.inQp() || !simState_->read(e, qo_, vo_))
      continue;
    if (qo_.size() != entity.nq() || vo_.size() != entity.nv() || !qo_.allFinite() ||
        !vo_.allFinite()) {
      if (unsensed_++ == 0)
        summary_.events.push_back(fmt::format(
            "t = {:.3f} s: the sensed state of {} is not finite; its plan carries on open loop "
            "until it is",
            time(), entity.name()));
      continue;
    }
    entity.assignState(qo_, vo_);
    for (int i = 0; i < static_cast<int>(w.contacts().size()); ++i)
      if (w.contact(i).entityA == e && w.entity(w.contact(i).entityB).nv() == 0)
        w.relatchContact(i);
  }
}

// The FSM phase: the demonstration advances (or a transition runs); false when the run ends
// here (the FSM failed or the demonstration finished).
bool Run::runFsm() {
  tickRecords_.clear();
  tickLines_.clear();
  if (!fsm_) return true;
  // The simulated robot's CoM against the controller's own: the stabilizer's input.
  Entity& r = world().entity(robot());
  const Eigen::Vector3d ctrlCom = centerOfMass(r.model(), r.data(), r.q());
  fsm_->setComError((simCom_ - ctrlCom).head<2>());
  fsm_->update(dt_);
  tickRecords_ = fsm_->takeRecords();
  for (; shownLines_ < fsm_->timeline().size(); ++shownLines_) {
    const std::string& line = fsm_->timeline()[shownLines_];
    summary_.events.push_back(line);
    tickLines_.push_back(line);
    if (log()) *log() << "  " << line << "\n";
  }
  // Each line as it comes, also when the output is a file or a pipe.
  if (log() && !tickLines_.empty()) log()->flush();
  if (!fsm_->failure().empty()) {
    stop(fsm_->failure());
    return false;
  }
  return !fsm_->finished();
}

void Run::solve() {
  const auto t0 = Clock::now();
  report_ = &qp().tick();
  // The state machine may give way where it was only being gentle (a contact unloading or
  // loading over time): then this tick's QP is solved again without that.
  if (report_->status != QpStatus::Optimal && fsm_ && fsm_->relax()) report_ = &qp().tick();
  solved_ = report_->status == QpStatus::Optimal;
  notify(&RunObserver::afterSolve);
  if (solved_) {
    consecutiveFailures_ = 0;
    qp().integrate(dt_);
  } else {
    ++summary_.qpFailures;
    ++consecutiveFailures_;
    if (summary_.firstFailure.empty()) {
      summary_.firstFailure = report_->failure;
      summary_.events.push_back(
          fmt::format("t = {:.3f} s: {} (holding the last setpoints)", time(), report_->failure));
    }
    if (consecutiveFailures_ >= 20)
      stop(fmt::format("QP failure: {} consecutive failed ticks from t = {:.3f} s: {}",
                       consecutiveFailures_, time() - (consecutiveFailures_ - 1) * dt_,
                       report_->failure));
  }
  tickTimes_.push_back(seconds(t0, Clock::now()));
  solveTimes_.push_back(report_->solveSeconds);
}

// Setpoints: the controller's own integrated joint state (HRP-style position control), with
// the QP torques as feed-forward.
void Run::command() {
  const Entity& re = world().entity(robot());
  const Model& rm = re.model();
  const int first = rm.firstActuatedDof();
  for (int j = 0; j < targets_.size(); ++j) {
    targets_[j] = re.q()[rm.body(rm.dofBody(first + j)).idxQ];
    velocities_[j] = re.v()[first + j];
    feedforward_[j] = scenario_.sim().feedforward && solved_ ? re.tau()[first + j] : 0.0;
  }
  sim().setJointTargets(simIndex(robot()), targets_, velocities_);
  sim().setJointTorques(simIndex(robot()), feedforward_);
}

// False when the simulator failed (it diverged): the run stops with its message.
bool Run::step() {
  try {
    tickContacts_.clear();
    for (int s = 0; s < substeps_; ++s) {
      notify(&RunObserver::beforePhysicsStep);
      sim().step();
      sim().contacts(stepContacts_);
      for (ContactReport r : stepContacts_) {
        r.force /= substeps_;
        tickContacts_.push_back(r);
      }
      notify(&RunObserver::afterPhysicsStep);
    }
  } catch (const Error& e) {
    stop(fmt::format("the simulator failed at t = {:.3f} s: {}", sim().time(), e.what()), true);
    summary_.events.push_back(summary_.reason);
    return false;
  }
  return true;
}

RunSummary Run::execute() {
  const auto wall0 = Clock::now();
  if (!setUp()) return summary_;
  startFsm();
  buildSimulator();
  sense();
  summary_.baseHeightStart = robotModel().hasFloatingBase() ? qs_[2] : 0;
  notify(&RunObserver::begin);
  for (tick_ = 0; tick_ < steps_ && !stopped_; ++tick_) {
    if (options_.interrupt && options_.interrupt->load(std::memory_order_relaxed)) {
      stop("interrupted", true);
      summary_.events.push_back(fmt::format("t = {:.3f} s: interrupted", time()));
      break;
    }
    world().setTime(time());
    notify(&RunObserver::beforeTick);
    if (!runFsm()) break;
    solve();
    command();
    if (!step()) break;
    sense();
    notify(&RunObserver::afterStep);
    summary_.simulatedTime = endTime();
  }
  finish();
  summary_.wallSeconds = seconds(wall0, Clock::now());
  return summary_;
}

void Run::finish() {
  if (fsm_) {
    summary_.demoTime = fsm_->demoTime();
    summary_.live = fsm_->isLive();
    summary_.liveStats = fsm_->liveStats();
    summary_.liveWaitTicks = fsm_->liveWaitTicks();
    summary_.transitions = fsm_->records();
  }
  summary_.solveP50 = percentile(solveTimes_, 0.5);
  summary_.solveP90 = percentile(solveTimes_, 0.9);
  summary_.solveP99 = percentile(solveTimes_, 0.99);
  summary_.solveMax =
      solveTimes_.empty() ? 0 : *std::max_element(solveTimes_.begin(), solveTimes_.end());
  summary_.tickP50 = percentile(tickTimes_, 0.5);
  summary_.tickP99 = percentile(tickTimes_, 0.99);
  for (auto& o : observers_) o->end(*this, summary_);
  if (stopped_) return;
  bool goalsMet = true;
  for (const RunSummary::GoalResult& g : summary_.goals) goalsMet = goalsMet && g.met;
  summary_.success = goalsMet;
  summary_.reason = goalsMet ? "completed" : "goals not met";
}

RunSummary runScenario(Scenario& scenario, const RunOptions& options) {
  Run run(scenario, options);
  addStandardObservers(run);
  return run.execute();
}

}  // namespace mrqp
