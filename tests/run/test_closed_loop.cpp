// The closed loop on the objects (controller.object_state: sensed): each tick the QP's
// objects start from the simulated world, so the plan cannot drift from it; the open-loop
// ablation (planned) lets it drift. Measured by the object_tracking observer: the plan at the
// end of a tick against the simulated object after the physics steps. Both simulators.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "mrqp/lcm/telemetry_log.hpp"
#include "mrqp/run/run.hpp"
#include "scenario_runs.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

const fs::path kBoxHold = fs::path(MRQP_SOURCE_DIR) / "configs" / "box_hold.yaml";

RunSummary holdBox(const std::string& backend, const std::string& objectState) {
  return testing::runWithoutSnapshots(
      kBoxHold, {"sim.backend=" + backend, "controller.object_state=" + objectState});
}

class SensedObjects : public ::testing::TestWithParam<std::string> {};

// The 3 kg box turns in the palms in the simulator (its weight against the squeeze): the open
// loop's plan keeps it level and drifts by centimetres; the closed loop's stays within one
// tick's prediction of the simulated box.
TEST_P(SensedObjects, TheHeldBoxIsPlannedWhereItIs) {
  const RunSummary sensed = holdBox(GetParam(), "sensed");
  const RunSummary planned = holdBox(GetParam(), "planned");
  ASSERT_TRUE(sensed.success) << sensed.reason;
  ASSERT_TRUE(planned.success) << planned.reason;
  ASSERT_EQ(sensed.objectTracking.count("box"), 1u);
  ASSERT_EQ(planned.objectTracking.count("box"), 1u);
  const RunSummary::ObjectTracking& s = sensed.objectTracking.at("box");
  const RunSummary::ObjectTracking& p = planned.objectTracking.at("box");
  std::cout << GetParam() << ": plan of the box against the simulated one, sensed "
            << 1000 * s.maxPositionError << " mm / " << s.maxAngleError << " rad, planned "
            << 1000 * p.maxPositionError << " mm / " << p.maxAngleError << " rad\n";
  // Planned the whole run (5 s at 5 ms).
  EXPECT_NEAR(s.seconds, 5.0, 0.01);
  EXPECT_NEAR(p.seconds, 5.0, 0.01);
  EXPECT_LT(s.maxPositionError, 0.005);
  EXPECT_LT(s.maxAngleError, 0.02);
  EXPECT_GT(p.maxPositionError, 0.02);
  EXPECT_GT(p.maxAngleError, 0.2);
  // Each palm's load error over the hold: the mean of |planned - simulated| is at least the
  // difference of the means, and is reported for both palms.
  for (const char* palm : {"LeftHand/box", "RightHand/box"}) {
    ASSERT_EQ(sensed.contactLoads.count(palm), 1u) << palm;
    const RunSummary::ContactLoad& l = sensed.contactLoads.at(palm);
    EXPECT_GT(l.heldSeconds, 4.9) << palm;
    EXPECT_GE(l.errorMeanHeld + 1e-9, std::abs(l.plannedMeanHeld - l.simMeanHeld)) << palm;
  }
}

// Telemetry carries, for every contact and every tick, the force the QP plans and the one the
// simulator measured: the palms' planned squeeze against what the simulated palms carry.
class PalmForces final : public TelemetryLogVisitor {
 public:
  void onContactWrenches(const LcmLogEvent&, const mrqp_lcm::contact_wrenches_t& m) override {
    for (const mrqp_lcm::contact_wrench_t& c : m.contacts) {
      if (c.name != "LeftHand/box") continue;
      ++ticks;
      sensed += c.sensed ? 1 : 0;
      const Eigen::Vector3d s(c.sensed_force[0], c.sensed_force[1], c.sensed_force[2]);
      const Eigen::Vector3d p(c.force[0], c.force[1], c.force[2]);
      sensedNorm += s.norm();
      plannedNorm += p.norm();
    }
  }
  int ticks = 0, sensed = 0;
  double sensedNorm = 0, plannedNorm = 0;
};

TEST(SensedContactForces, TelemetryCarriesPlannedAndSimulatedForcesOfEachContact) {
  const fs::path out = fs::temp_directory_path() / "mrqp_test_closed_loop_telemetry";
  fs::remove_all(out);
  auto scenario = loadScenario(kBoxHold, {"controller.object_state=sensed",
                                          "telemetry=[{type: lcm-log, background: false}]"});
  RunOptions o;
  o.snapshots = false;
  o.out = out;
  const RunSummary r = runScenario(*scenario, o);
  ASSERT_TRUE(r.success) << r.reason;
  PalmForces forces;
  EXPECT_FALSE(readTelemetryLog(out / "run.lcmlog", forces));
  ASSERT_GT(forces.ticks, 900);  // 5 s at 5 ms
  EXPECT_EQ(forces.sensed, forces.ticks);
  const RunSummary::ContactLoad& load = r.contactLoads.at("LeftHand/box");
  // The simulated palm carries several times its planned squeeze (docs/closed_loop.md): the
  // log's forces say so as the summary's normal loads do.
  EXPECT_GT(forces.sensedNorm / forces.ticks, 0.8 * load.simMeanHeld);
  EXPECT_GT(forces.sensedNorm, 2 * forces.plannedNorm);
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Backends, SensedObjects, ::testing::Values("bullet", "ode"),
                         [](const auto& info) { return info.param; });

// summary.json's max_torque_step is the largest tick-to-tick change of a joint torque the QP
// plans: the same figure as the robot's entity_state_t torques in the telemetry give, over the
// door's grasp.
struct PlannedTorques final : TelemetryLogVisitor {
  void onEntityState(const LcmLogEvent&, const mrqp_lcm::entity_state_t& m) override {
    if (m.entity != "robot") return;
    const std::vector<double> tau(m.tau.begin() + 6, m.tau.end());  // the joints, not the base
    if (!previous.empty())
      for (std::size_t j = 0; j < tau.size(); ++j)
        if (std::abs(tau[j] - previous[j]) > largest) {
          largest = std::abs(tau[j] - previous[j]);
          time = m.time;
        }
    previous = tau;
  }
  std::vector<double> previous;
  double largest = 0, time = 0;
};

// The door's first 7 s (up to and through the grasp at 6.01 s), with the contact and task
// ramps (approach.load_time, removal.unload_time: the defaults) and without (0: steps).
RunSummary doorGrasp(const fs::path& out, std::vector<std::string> sets) {
  fs::remove_all(out);
  sets.insert(sets.end(), {"duration=7", "telemetry=[{type: lcm-log, background: false}]"});
  auto scenario = loadScenario(fs::path(MRQP_SOURCE_DIR) / "configs" / "door_open.yaml", sets);
  RunOptions o;
  o.snapshots = false;
  o.out = out;
  return runScenario(*scenario, o);
}

TEST(TorqueSteps, TheSummarysLargestStepIsThePlannedTorquesOwn) {
  const fs::path out = fs::temp_directory_path() / "mrqp_test_torque_steps";
  const RunSummary r = doorGrasp(out, {});
  PlannedTorques log;
  EXPECT_FALSE(readTelemetryLog(out / "run.lcmlog", log));
  ASSERT_FALSE(r.maxTorqueStep.joint.empty());
  EXPECT_NEAR(r.maxTorqueStep.nm, log.largest, 1e-9);
  EXPECT_NEAR(r.maxTorqueStep.time, log.time, 1e-9);
  fs::remove_all(out);
}

// The gripper's contact made at once stepped CHEST_P by 46.6 N m in one tick; its load ramped
// in over 0.2 s (and the approach's tasks faded out, the tracking faded in) the largest step
// is 23.2 N m (R_HIP_P, 35 ms later, as the feet's loads shift). Issue 17 asks for 5 N m: the
// torque_rate task gets the door there (4.3 N m) but the k = 100 door then falls.
TEST(TorqueSteps, RampedContactsHalveTheStepAtTheDoorsGrasp) {
  const fs::path out = fs::temp_directory_path() / "mrqp_test_torque_ramps";
  const RunSummary ramped = doorGrasp(out, {});
  const RunSummary stepped =
      doorGrasp(out, {"demonstration.approach.load_time=0", "demonstration.removal.unload_time=0"});
  std::cout << "largest torque step: " << ramped.maxTorqueStep.nm << " N m ramped ("
            << ramped.maxTorqueStep.joint << ", " << ramped.maxTorqueStep.time << " s), "
            << stepped.maxTorqueStep.nm << " N m stepped (" << stepped.maxTorqueStep.joint << ", "
            << stepped.maxTorqueStep.time << " s)\n";
  EXPECT_GT(stepped.maxTorqueStep.nm, 40.0);
  EXPECT_LT(ramped.maxTorqueStep.nm, 0.6 * stepped.maxTorqueStep.nm);
  fs::remove_all(out);
}

}  // namespace
}  // namespace mrqp
