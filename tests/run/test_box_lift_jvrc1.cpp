// The box lift (configs/box_lift_jvrc1.yaml) on JVRC-1 in closed loop with Bullet: the same
// demonstration and contact events as configs/box_lift.yaml, retargeted through
// configs/jvrc1/retarget.yaml onto the real robot model of ../shared/data/robots/jvrc1. The
// model is not part of a user's clone, so the tests skip when it is absent.
//
// The whole lift does NOT succeed on JVRC-1 yet (configs/box_lift_jvrc1.yaml, Status). Its
// palms grasp the box where the human's did (above and behind the side faces' centres) and
// it squats with its legs, its waist kept straight: both grasps are made, the box is lifted
// off the floor, the robot stands up with it, shifts onto its left leg and pushes the right
// one back, sets the box down on its table (JVRC-1's own, lower and nearer than the scaled
// demonstration's: see the config) and lets go of it. Leaning over the table on one leg, its
// stance hip and waist pitch at their torque limits, it falls 0.07 s after the right hand's
// contact is removed. These tests assert what works; when the lift succeeds, the goal and
// the remaining transitions of test_box_lift.cpp belong here.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "mrqp/run/runner.hpp"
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

using testing::hasEvent;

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

// The whole demonstration: asserts the part that works (see the file comment).
TEST(BoxLiftJvrc1, LiftsTheBoxCarriesItOnOneLegAndSetsItDownOnTheTable) {
  if (!fs::exists(kUrdf)) GTEST_SKIP() << skipReason();
  const RunSummary r = runJvrc1({});
  EXPECT_EQ(r.qpFailures, 0) << r.firstFailure;
  // Measured: grasps at 6.4 and 8.3 s, lift-off done at 9.6 s, the right foot up at 15.7 s,
  // the box on the table at 19.3 s, the left hand off it at 20.3 s, the right hand's contact
  // removed at 20.3 s; the fall at 20.4 s.
  for (const char* e : {"make robot-object LeftHand/box:Left at 4.5 s: done",
                        "make robot-object RightHand/box:Right at 4.5 s: done",
                        "break object-environment box:Bottom/ground:Ground at 5 s: done",
                        "break robot-environment RightFoot/ground:Ground at 9.5 s: done",
                        "make object-environment box:Bottom/table:Top at 12 s: done",
                        "break robot-object LeftHand/box:Left at 12.5 s: done",
                        "break robot-object RightHand/box:Right at 12.5 s: contact removed"})
    EXPECT_TRUE(testing::hasEvent(r, e)) << "missing transition: " << e;
  // The simulated robot stayed over its foot while it carried the box (the fall comes after).
  EXPECT_GT(r.minSupportMargin, 0.0);
  // With torsional friction in the palms the grip held: at most 11 mm and 6 deg of slip
  // (with point contacts, 104 mm and 36 deg, the box turning in the hands).
  for (const char* hand : {"LeftHand/box", "RightHand/box"}) {
    ASSERT_TRUE(r.graspSlip.count(hand)) << hand;
    EXPECT_LT(r.graspSlip.at(hand).translation, 0.02) << hand;
    EXPECT_LT(r.graspSlip.at(hand).rotation, 0.15) << hand;
  }
  // The box ends on the top, whatever the robot does after letting go.
  ASSERT_EQ(r.goals.size(), 1u);
  EXPECT_LT(r.goals[0].value, 0.03) << r.goals[0].text;
  EXPECT_LT(std::abs(r.goals[0].position.x()), 0.15);
  if (r.success) {
    EXPECT_TRUE(r.goals[0].met) << r.goals[0].text << " " << r.goals[0].value;
  }
}

}  // namespace
}  // namespace mrqp
