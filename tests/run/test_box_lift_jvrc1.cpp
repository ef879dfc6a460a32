// The box lift (configs/box_lift_jvrc1.yaml) on JVRC-1 in closed loop with Bullet: the same
// demonstration as configs/box_lift.yaml, retargeted through configs/jvrc1/retarget.yaml onto
// the real robot model of ../shared/data/robots/jvrc1, with JVRC-1's own contact events
// (configs/jvrc1/box_lift.events.yaml: the right foot is put down before the hands let go
// of the box, where the human lets go on one leg). The model is not part of a user's clone,
// so the tests skip when it is absent.
//
// Its palms grasp the box where the human's did (above and behind the side faces' centres),
// it squats with its legs, its waist kept straight, and it sets the box down on its own
// table (lower and nearer than the scaled demonstration's: see the config).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "mrqp/run/run.hpp"
#include "scenario_runs.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

const fs::path kConfig = fs::path(MRQP_SOURCE_DIR) / "configs" / "box_lift_jvrc1.yaml";
const fs::path kUrdf = fs::path(MRQP_SHARED_DIR) / "data" / "robots" / "jvrc1" /
                       "jvrc_description" / "urdf" / "jvrc1.urdf";

std::string skipReason() {
  return fs::path(MRQP_SHARED_DIR).lexically_normal().string() +
         "/data/robots/jvrc1 is absent: JVRC-1 comes from ../shared/data, which only a "
         "development machine has, not a user's clone";
}

using testing::ExpectedTransition;
using testing::hasTransition;
using P = TransitionPhase;

RunSummary runJvrc1(const std::vector<std::string>& set) {
  return testing::runWithoutSnapshots(kConfig, set);
}

// Up to the grasp (4.5 s of demonstration) the robot follows the human while standing: the
// simulated base stays on the planned one (with JVRC-1's meshes turned a quarter turn, as
// assimp's Y-up conversion of Collada files did, it sank and fell within 2.4 s).
TEST(BoxLiftJvrc1, FollowsTheDemonstrationUpToTheGrasp) {
  if (!fs::exists(kUrdf)) GTEST_SKIP() << skipReason();
  const RunSummary r = runJvrc1({"duration=4.5"});
  // Cut at 4.5 s the run is not a success (the demonstration did not finish), but the
  // robot neither fell nor had a failing QP.
  EXPECT_EQ(r.reason.find("fell"), std::string::npos) << r.reason;
  EXPECT_EQ(r.qpFailures, 0) << r.firstFailure;
  EXPECT_LT(r.maxBaseError, 0.01);
  EXPECT_GT(r.minSupportMargin, 0.05);
  EXPECT_GT(r.demoTime, 4.4);
}

// The whole demonstration, as for the project's humanoid (test_box_lift.cpp): the box ends
// on the table and the robot never falls.
TEST(BoxLiftJvrc1, BoxEndsOnTheTableAndTheRobotNeverFalls) {
  if (!fs::exists(kUrdf)) GTEST_SKIP() << skipReason();
  const RunSummary r = runJvrc1({});
  ASSERT_TRUE(r.success) << r.reason << "\n" << r.firstFailure;
  EXPECT_EQ(r.qpFailures, 0) << r.firstFailure;
  ASSERT_EQ(r.goals.size(), 1u);
  EXPECT_TRUE(r.goals[0].met) << r.goals[0].text << " " << r.goals[0].value;
  EXPECT_GT(r.demoTime, 16.9);
  // Measured: grasps done at 6.4 and 8.3 s, lift-off at 9.6 s, the right foot up at 15.7 s,
  // the box on the table at 19.2 s, the foot down at 23.1 s, the hands off the box at 23.2
  // and 23.9 s, the end at 27.9 s.
  for (const ExpectedTransition& e : testing::boxLiftTransitionsToOneLeg())
    EXPECT_TRUE(hasTransition(r, e)) << testing::describeMissing(r, e);
  for (const ExpectedTransition& e : std::vector<ExpectedTransition>{
           {"make object-environment box:Bottom/table:Top at 12 s", P::Done},
           {"make robot-environment RightFoot/ground:Ground at 14.5 s", P::Done},
           {"break robot-object LeftHand/box:Left at 14.6 s",
            P::ShiftCom,
            "due",
            {"LeftFoot", "RightFoot"},
            "robot"},
           {"break robot-object LeftHand/box:Left at 14.6 s", P::Done},
           {"break robot-object RightHand/box:Right at 14.6 s", P::Done}})
    EXPECT_TRUE(hasTransition(r, e)) << testing::describeMissing(r, e);
  // On both feet the posture it lets go in needs 87 N m at the waist pitch at rest (the
  // FSM's static check; on the left foot alone, in the human's order, 120 and 137 N m at the
  // hip pitch, past its 100 N m).
  const ExpectedTransition statics{"break robot-object RightHand/box:Right at 14.6 s",
                                   P::Release,
                                   "statics",
                                   {"LeftFoot", "RightFoot"}};
  EXPECT_TRUE(hasTransition(r, statics)) << testing::describeMissing(r, statics);
  // The simulated robot stayed over its feet throughout (measured: at least 23 mm inside)
  // and on its planned base (at most 18 mm off).
  EXPECT_GT(r.minSupportMargin, 0.01);
  EXPECT_LT(r.maxBaseError, 0.05);
  // While on one leg the free foot went back behind where it left the floor (measured:
  // 0.76 m).
  ASSERT_TRUE(r.freeExcursionX.count("RightFoot"));
  EXPECT_LT(r.freeExcursionX.at("RightFoot").first, -0.25);
  // With torsional friction in the palms the grip held: at most 11 mm and 6 deg of slip
  // (with point contacts, 104 mm and 36 deg, the box turning in the hands).
  for (const char* hand : {"LeftHand/box", "RightHand/box"}) {
    ASSERT_TRUE(r.graspSlip.count(hand)) << hand;
    EXPECT_LT(r.graspSlip.at(hand).translation, 0.02) << hand;
    EXPECT_LT(r.graspSlip.at(hand).rotation, 0.15) << hand;
  }
  // Set down by its centre near the top's front edge (0.15 m from the top's centre, which
  // JVRC-1 does not reach on one leg): measured 7.7 cm inside it.
  EXPECT_LT(r.goals[0].position.x(), -0.03);
  EXPECT_GT(r.goals[0].position.x(), -0.15 + 0.02);
  EXPECT_LT(std::abs(r.goals[0].position.y()), 0.05);
  EXPECT_GE(r.phases.size(), 8u);
}

}  // namespace
}  // namespace mrqp
