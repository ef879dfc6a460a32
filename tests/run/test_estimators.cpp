// Online identification of a carried object (estimators: object_inertia) in closed loop: the
// controller is told a wrong mass (objects.box.controller_mass) while the simulator carries
// the true one; the estimator fits the box's mass and CoM from the hands' simulated forces
// and the box's sensed motion, and the QP takes it. Without it the same run drops the box.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "mrqp/error.hpp"
#include "mrqp/lcm/telemetry_log.hpp"
#include "mrqp/run/run.hpp"
#include "scenario_runs.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

const fs::path kConfig = fs::path(MRQP_SOURCE_DIR) / "configs" / "box_lift.yaml";
const std::string kEstimator = "estimators=[{type: object_inertia, object: box}]";

RunSummary run(std::vector<std::string> set) {
  return testing::runWithoutSnapshots(kConfig, set);
}

// When the plan let go of the box's floor contact and began lifting it (the lift-off).
double liftOffTime(const RunSummary& r) {
  for (const TransitionRecord& t : r.transitions)
    if (t.kind == TransitionKind::LiftOff && t.phase == TransitionPhase::Retreat) return t.time;
  return NAN;
}

// When the QP's belief first came within `tolerance` of `mass` (NaN: never).
double firstWithin(const RunSummary::Estimate& e, double mass, double tolerance) {
  for (const auto& h : e.history)
    if (std::abs(h[1] - mass) <= tolerance * mass) return h[0];
  return NAN;
}

class UnknownMass : public ::testing::TestWithParam<std::string> {};

// Acceptance 1 of issue 20: 8 kg in the simulator, 0.35 kg told to the controller.
TEST_P(UnknownMass, TheEstimatorFindsTheHeavyBoxAndTheLiftSucceeds) {
  const std::string backend = "sim.backend=" + GetParam();
  const RunSummary r =
      run({backend, "objects.box.mass=8", "objects.box.controller_mass=0.35", kEstimator});
  ASSERT_TRUE(r.success) << r.reason << "\n" << r.firstFailure;
  ASSERT_EQ(r.goals.size(), 1u);
  EXPECT_TRUE(r.goals[0].met) << r.goals[0].text;
  ASSERT_TRUE(r.estimates.count("box"));
  const RunSummary::Estimate& e = r.estimates.at("box");
  EXPECT_NEAR(e.believedMassKg, 0.35, 1e-12);
  EXPECT_NEAR(e.final.inertia.mass(), 8.0, 0.4) << "final estimate";
  EXPECT_GT(e.published, 0);
  // Within 5 % within 1.5 s of the lift-off (measured: 0.135 s in Bullet, 0.14 s in ODE).
  const double lift = liftOffTime(r), within = firstWithin(e, 8.0, 0.05);
  ASSERT_TRUE(std::isfinite(lift));
  ASSERT_TRUE(std::isfinite(within)) << "the estimate never came within 5 %";
  EXPECT_LT(within - lift, 1.5) << "lift-off " << lift << " s, within 5 % at " << within << " s";
  // Its uncertainty is reported and honest about the error.
  EXPECT_GT(e.final.massStd, 0);
  EXPECT_LT(std::abs(e.final.inertia.mass() - 8.0), 5 * e.final.massStd + 0.05);
}

// The same run without the estimator: the squeeze planned for 0.35 kg lets the 8 kg box slip
// out of the hands as they rise.
TEST_P(UnknownMass, WithoutTheEstimatorTheSameRunDropsTheBox) {
  const std::string backend = "sim.backend=" + GetParam();
  const RunSummary r =
      run({backend, "objects.box.mass=8", "objects.box.controller_mass=0.35", "duration=12"});
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.reason.find("dropped box"), std::string::npos) << r.reason;
  EXPECT_TRUE(r.estimates.empty());
}

INSTANTIATE_TEST_SUITE_P(Backends, UnknownMass, ::testing::Values("bullet", "ode"));

struct Case {
  const char* name;
  double mass;
  double comY;  // true CoM offset towards the left hand (m); the controller is told 0
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.name;
}

class Convergence : public ::testing::TestWithParam<Case> {};

// Acceptance 2 of issue 20: told 1 kg and a centred CoM, the estimate converges within 5 %
// of the true mass (and the CoM offset within 5 mm) by the end of the double-support carry.
TEST_P(Convergence, TheEstimateConvergesWhileTheBoxIsCarried) {
  const Case c = GetParam();
  const RunSummary r = run({"objects.box.mass=" + std::to_string(c.mass),
                            "objects.box.com_offset=[0, " + std::to_string(c.comY) + ", 0]",
                            "objects.box.controller_mass=1", "objects.box.controller_com=[0, 0, 0]",
                            kEstimator, "duration=12"});
  EXPECT_TRUE(r.reason.find("dropped") == std::string::npos &&
              r.reason.find("fell") == std::string::npos)
      << r.reason;
  ASSERT_TRUE(r.estimates.count("box"));
  const RunSummary::Estimate& e = r.estimates.at("box");
  EXPECT_NEAR(e.final.inertia.mass(), c.mass, 0.05 * c.mass);
  EXPECT_NEAR(e.final.inertia.com().y(), c.comY, 0.005);
  EXPECT_NEAR(e.final.inertia.com().x(), 0.0, 0.005);
  EXPECT_GT(e.final.samples, 200);
  const double lift = liftOffTime(r), within = firstWithin(e, c.mass, 0.05);
  EXPECT_LT(within - lift, 1.5) << "lift-off " << lift << " s, within 5 % at " << within << " s";
}

INSTANTIATE_TEST_SUITE_P(Boxes, Convergence,
                         ::testing::Values(Case{"kg0_35", 0.35, 0.0}, Case{"kg3", 3.0, 0.0},
                                           Case{"kg8", 8.0, 0.0}, Case{"kg3_com_5cm", 3.0, 0.05}),
                         [](const auto& info) { return std::string(info.param.name); });

// The estimate and its uncertainty go to telemetry every tick (estimate_t on MRQP_ESTIMATE),
// and `mrqp plot` draws them from the log.
struct Estimates final : TelemetryLogVisitor {
  void onEstimate(const LcmLogEvent&, const mrqp_lcm::estimate_t& e) override {
    ++count;
    EXPECT_EQ(e.object, "box");
    last = e;
  }
  long count = 0;
  mrqp_lcm::estimate_t last;
};

TEST(EstimatorTelemetry, TheLogCarriesTheEstimateAndPlotDrawsIt) {
  const fs::path out = fs::temp_directory_path() / "mrqp_test_estimator_telemetry";
  fs::remove_all(out);
  auto scenario =
      loadScenario(kConfig, {"objects.box.mass=3", "objects.box.controller_mass=0.35", kEstimator,
                             "duration=10", "telemetry=[{type: lcm-log, background: false}]"});
  RunOptions o;
  o.snapshots = false;
  o.out = out;
  const RunSummary r = runScenario(*scenario, o);
  ASSERT_TRUE(r.estimates.count("box")) << r.reason;
  Estimates log;
  EXPECT_FALSE(readTelemetryLog(out / "run.lcmlog", log));
  EXPECT_EQ(log.count, 2000);  // every tick of 10 s at 5 ms
  // The log's last message is of the last tick's solve, before its final observation.
  EXPECT_NEAR(log.last.mass, r.estimates.at("box").final.inertia.mass(), 1e-4);
  EXPECT_NEAR(log.last.mass, 3.0, 0.15);
  EXPECT_GT(log.last.mass_std, 0);
  EXPECT_GT(log.last.samples, 100);
  const std::string plot = std::string(MRQP_BIN) + " plot " + (out / "run.lcmlog").string() +
                           " --signal estimate:box.mass,estimate:box.mass_std --out " +
                           (out / "mass.png").string() + " > /dev/null";
  EXPECT_EQ(std::system(plot.c_str()), 0) << plot;
  EXPECT_GT(fs::file_size(out / "mass.png"), 1000u);
  const std::string bad = std::string(MRQP_BIN) + " plot " + (out / "run.lcmlog").string() +
                          " --signal estimate:box.weight --out " + (out / "bad.png").string() +
                          " 2> " + (out / "err.txt").string();
  EXPECT_NE(std::system(bad.c_str()), 0);
  fs::remove_all(out);
}

TEST(EstimatorConfig, BadEntriesAreNamed) {
  const auto fails = [](std::vector<std::string> set, const std::string& expected) {
    try {
      loadScenario(kConfig, set);
      ADD_FAILURE() << "no error for " << set.back();
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  fails({"estimators=[{type: object_inertia, object: crate}]"}, "crate");
  fails({"estimators=[{type: object_inertia, object: table}]"}, "not a free object");
  fails({"estimators=[{type: object_inertia}]"}, "object");
  fails({"estimators=[{type: object_inertia, object: box, force_std: -1}]"}, "force_std");
  fails({"estimators=[{type: mass_guess, object: box}]"}, "mass_guess");
  fails({"objects.table.controller_mass=3"}, "controller_mass");
  fails({"objects.box.controller_mass=0"}, "controller_mass");
  fails({"objects.box.com_offset=[0, 0.2, 0]"}, "com_offset");
}

// controller_mass changes what the QP plans with, not the simulated box.
TEST(EstimatorConfig, ControllerMassIsTheQpsAndTheSimulatorKeepsTheTrueOne) {
  auto s = loadScenario(kConfig, {"objects.box.mass=8", "objects.box.controller_mass=0.5",
                                  "objects.box.controller_com=[0.01, 0, 0]"});
  const int box = s->world().entityId("box");
  EXPECT_DOUBLE_EQ(s->world().entity(box).mass(), 0.5);
  EXPECT_DOUBLE_EQ(s->world().entity(box).model().body(1).inertia.com().x(), 0.01);
  EXPECT_DOUBLE_EQ(s->simModel(box)->totalMass(), 8.0);
  EXPECT_NEAR(s->world().entity(box).model().body(1).inertia.inertiaAboutCom()(0, 0),
              s->simModel(box)->body(1).inertia.inertiaAboutCom()(0, 0) * 0.5 / 8, 1e-12);
}

}  // namespace
}  // namespace mrqp
