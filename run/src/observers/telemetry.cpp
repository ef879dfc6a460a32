// Telemetry sinks (YAML `telemetry:`): the run's description once, then every tick's state,
// solution and state-machine records, captured before integration (the state the QP solved
// for).

#include <ostream>

#include "mrqp/control/telemetry.hpp"
#include "mrqp/fsm/retargeting_fsm.hpp"
#include "observers.hpp"

namespace mrqp::observers {
namespace {

class Telemetry final : public RunObserver {
 public:
  void begin(Run& run) override {
    Scenario& sc = run.scenario();
    for (const ConfigNode& node : sc.telemetry()) {
      sinks_.push_back(
          sc.registry().createTelemetrySink(node, TelemetryContext{run.options().out}));
      if (run.log()) *run.log() << "telemetry: " << sinks_.back()->describe() << "\n";
    }
    if (sinks_.empty()) return;
    for (const auto& e : sc.estimators())
      frame_.estimates.push_back({.object = run.world().entity(e->object()).name()});
    const TelemetryInfo info = describeRun(run.world(), run.robot(), run.dt(), sc.name());
    for (auto& sink : sinks_) sink->begin(info);
  }

  void afterSolve(Run& run) override {
    if (sinks_.empty()) return;
    captureTelemetry(run.qp(), run.robot(), run.tick(), frame_);
    // What the simulator measured over the last tick (its mean force), next to what the QP
    // plans now.
    for (std::size_t c = 0; c < frame_.contacts.size(); ++c) {
      frame_.contacts[c].sensed = true;
      frame_.contacts[c].sensedForce =
          sensedContactForce(run, static_cast<int>(c), run.tickContacts());
    }
    const RetargetingFsm* fsm = run.fsm();
    frame_.demoTime = fsm ? fsm->demoTime() : 0.0;
    frame_.fsmState = fsm ? fsm->state() : std::string();
    frame_.transitions = run.tickLines();
    for (std::size_t i = 0; i < frame_.estimates.size(); ++i)
      frame_.estimates[i].estimate = run.scenario().estimators()[i]->belief();
    frame_.records = run.tickRecords();
    for (auto& sink : sinks_) sink->publish(frame_);
  }

  void end(Run&, RunSummary&) override {
    for (auto& sink : sinks_) sink->end();
  }

 private:
  std::vector<std::unique_ptr<TelemetrySink>> sinks_;
  TelemetryFrame frame_;
};

}  // namespace

std::unique_ptr<RunObserver> makeTelemetry() {
  return std::make_unique<Telemetry>();
}

}  // namespace mrqp::observers
