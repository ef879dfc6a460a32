// The box lift (configs/box_lift.yaml) in closed loop with Bullet: the demonstration is
// retargeted and the contact-event state machine (Algorithm 1) carries the box from the
// floor onto the table while the robot stands on one leg; bad demonstration settings are
// named.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "mrqp/error.hpp"
#include "mrqp/run/run.hpp"
#include "scenario_runs.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

using ::testing::HasSubstr;

const fs::path kConfig = fs::path(MRQP_SOURCE_DIR) / "configs" / "box_lift.yaml";

using testing::ExpectedTransition;
using testing::hasTransition;
using P = TransitionPhase;

RunSummary runBoxLift(const std::vector<std::string>& set) {
  return testing::runWithoutSnapshots(kConfig, set);
}

class BoxLift : public ::testing::TestWithParam<double> {};

TEST_P(BoxLift, BoxEndsOnTheTableAndTheRobotNeverFalls) {
  const double mass = GetParam();
  const RunSummary r = runBoxLift({"objects.box.mass=" + std::to_string(mass)});
  ASSERT_TRUE(r.success) << r.reason << "\n" << r.firstFailure;
  EXPECT_EQ(r.qpFailures, 0) << r.firstFailure;
  ASSERT_EQ(r.goals.size(), 1u);
  EXPECT_TRUE(r.goals[0].met) << r.goals[0].text << " " << r.goals[0].value;
  // The whole demonstration was played (17 s of demonstration, paused at every event).
  EXPECT_GT(r.demoTime, 16.9);
  EXPECT_GT(r.simulatedTime, r.demoTime);
  // Algorithm 1 went through every phase: both grasps, the lift, the single stance, the
  // placement, the releases and the foot put down again.
  for (const ExpectedTransition& e : testing::boxLiftTransitionsToOneLeg())
    EXPECT_TRUE(hasTransition(r, e)) << testing::describeMissing(r, e);
  for (const ExpectedTransition& e : std::vector<ExpectedTransition>{
           {"make object-environment box:Bottom/table:Top at 12 s"},
           {"break robot-object LeftHand/box:Left at 12.5 s", P::Done},
           {"break robot-object RightHand/box:Right at 12.5 s", P::Done},
           {"make robot-environment RightFoot/ground:Ground at 14.5 s", P::Done}})
    EXPECT_TRUE(hasTransition(r, e)) << testing::describeMissing(r, e);
  // While on one leg the free foot went back behind where it left the floor (Fig. 7).
  ASSERT_TRUE(r.freeExcursionX.count("RightFoot"));
  EXPECT_LT(r.freeExcursionX.at("RightFoot").first, -0.25);
  // Both grasps held the box in the simulator from its lift-off to its set-down (measured:
  // at most 8 / 17 / 28 mm at 0.35 / 3 / 8 kg; a hand 0.1 m off the box is a drop).
  for (const char* hand : {"LeftHand/box", "RightHand/box"}) {
    ASSERT_TRUE(r.graspSlip.count(hand)) << hand;
    EXPECT_LT(r.graspSlip.at(hand).translation, 0.04) << hand;
  }
  // Per-phase tracking was recorded, and the carried hands stayed on the box.
  EXPECT_GE(r.phases.size(), 8u);
  EXPECT_LT(r.maxBaseError, 0.1);
}

INSTANTIATE_TEST_SUITE_P(Masses, BoxLift, ::testing::Values(0.35, 3.0, 8.0), [](const auto& info) {
  return info.param < 1 ? std::string("kg0_35")
                        : "kg" + std::to_string(static_cast<int>(info.param));
});

// The paper's Fig. 7: the heavier the box, the further back the free foot goes to keep the
// combined CoM over the stance foot (the demonstration, made with 0.35 kg, is the same).
TEST(BoxLiftAdaptation, HeavierBoxesPushTheFreeFootFurtherBack) {
  std::vector<double> back;
  for (double mass : {0.35, 3.0, 8.0}) {
    const RunSummary r = runBoxLift({"objects.box.mass=" + std::to_string(mass)});
    ASSERT_TRUE(r.success) << mass << " kg: " << r.reason;
    ASSERT_TRUE(r.freeExcursionX.count("RightFoot"));
    back.push_back(r.freeExcursionX.at("RightFoot").first);
  }
  // Measured: -0.392, -0.404 and -0.418 m behind where the foot left the floor.
  EXPECT_LT(back[1], back[0] - 0.003) << back[0] << " " << back[1];
  EXPECT_LT(back[2], back[1] - 0.005) << back[1] << " " << back[2];
  EXPECT_LT(back[2], back[0] - 0.015) << back[0] << " " << back[2];
}

// Without the box in its dynamics (single-robot mode) the controller neither squeezes for
// its weight nor balances it: the 8 kg box that the multi-robot QP carries (above) is lost.
TEST(BoxLiftAdaptation, SingleRobotQpFailsWithTheHeavyBox) {
  const RunSummary r =
      runBoxLift({"objects.box.mass=8", "controller.mode=single-robot", "duration=14"});
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(r.reason.find("dropped box") != std::string::npos ||
              r.reason.find("fell") != std::string::npos)
      << r.reason;
  ASSERT_EQ(r.goals.size(), 1u);
  EXPECT_FALSE(r.goals[0].met);
}

// A 10 kg box's lift-off unloaded over 0.2 s: 0.19 s in, the arms cannot carry what is left
// of the box's weight (it is still held on the floor by its contact), and the tick's QP has no
// solution. Lifting it would drop it: it fell 0.9 s after lift-off when the contact was let go
// of then. The robot refuses instead, before lifting, naming the box, its weight and the limit
// the QP names; the contact is given back its load, so no tick fails.
TEST(BoxLiftRamps, ABoxTheArmsCannotCarryIsNotLifted) {
  const RunSummary r = runBoxLift({"objects.box.mass=10", "duration=11"});
  EXPECT_FALSE(r.success);
  EXPECT_THAT(r.reason, HasSubstr("the robot cannot carry box (10.0 kg, 98 N)"));
  EXPECT_THAT(r.reason, HasSubstr("not lifted"));
  const ExpectedTransition refused{"break object-environment box:Bottom/ground:Ground at 5 s",
                                   P::Failed, "cannot-lift"};
  EXPECT_TRUE(hasTransition(r, refused)) << testing::describeMissing(r, refused);
  EXPECT_FALSE(hasTransition(r, {refused.event, P::Retreat, "released"}));
  EXPECT_EQ(r.qpFailures, 0) << r.firstFailure;
  EXPECT_LT(r.simulatedTime, 10.0);  // stopped at the refusal, standing
  // The record names the first torque limit the QP gives (a wrist here) and the load carried.
  for (const TransitionRecord& t : r.transitions)
    if (t.reason == "cannot-lift") {
      EXPECT_FALSE(t.subject.empty());
      EXPECT_EQ(t.unit, "N");
      EXPECT_GT(t.value, 0.9 * 98.0);
    }
}

// Placed by its centre (approach.placement: centre), the box is set down where it is carried,
// over the table's near half, instead of being drawn towards the middle of the top as the
// default placement (wholly on the top) does: the box ends 8 cm before the middle then.
TEST(BoxLiftPlacement, PlacedByItsCentreTheBoxStaysOverTheNearHalfOfTheTop) {
  const RunSummary r = runBoxLift({"demonstration.approach.placement=centre"});
  ASSERT_TRUE(r.success) << r.reason << "\n" << r.firstFailure;
  ASSERT_EQ(r.goals.size(), 1u);
  ASSERT_TRUE(r.goals[0].met);
  // The top is 0.52 m deep: the centre is at least the margin (0.03 m) inside its near edge,
  // and nearer that edge than the default placement's -0.08 m (measured: -0.173 m).
  const double x = r.goals[0].position.x();
  EXPECT_GE(x, -0.26 + 0.03);
  EXPECT_LT(x, -0.13);
  EXPECT_LT(std::abs(r.goals[0].position.y()), 0.05);
}

TEST(BoxLiftConfig, BadDemonstrationKeysAreNamed) {
  try {
    runBoxLift({"demonstration.approach.stifness=3"});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("stifness"));
  }
  try {
    runBoxLift({"demonstration.events=../demos/nothing.events.yaml"});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("nothing.events.yaml"));
  }
  try {
    runBoxLift({"demonstration.approach.placement=middle"});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("placement"));
    EXPECT_THAT(e.what(), HasSubstr("centre"));
  }
}

}  // namespace
}  // namespace mrqp
