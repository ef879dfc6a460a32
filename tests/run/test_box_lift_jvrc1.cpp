// The box lift (configs/box_lift_jvrc1.yaml) on JVRC-1 in closed loop with Bullet: the same
// demonstration and contact events as configs/box_lift.yaml, retargeted through
// configs/jvrc1/retarget.yaml onto the real robot model of ../shared/data/robots/jvrc1. The
// model is not part of a user's clone, so the tests skip when it is absent.
//
// The whole lift does NOT succeed on JVRC-1 yet: every JVRC-1 joint stops at 100 N m, and its
// waist pitch carries 30 kg (16 kg of arms). Squatting with the human so that the palms reach
// the faces of the box on the floor bends the chest 75-100 deg and needs 80-95 N m there
// against gravity alone; the plan sits at its 85 N m limit from 3.75 s. The left grasp is
// made (6.5 s), the right one mostly too, but the simulated palms hardly touch the box and it
// is dropped, or the robot falls, at 9-10 s (configs/box_lift_jvrc1.yaml, Status). These tests
// assert what works: the model stands in Bullet (its Collada meshes collide where the URDF
// puts them), the demonstration is followed without QP failures up to the grasp, and
// Algorithm 1 completes the left hand's grasp of the box without a fall.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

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

// The whole demonstration: asserts the part that works (see the file comment). When the
// lift succeeds, the goal and the remaining transitions of test_box_lift.cpp belong here.
TEST(BoxLiftJvrc1, MakesTheLeftGraspOfTheBox) {
  if (!fs::exists(kUrdf)) GTEST_SKIP() << skipReason();
  const RunSummary r = runJvrc1({});
  EXPECT_EQ(r.qpFailures, 0) << r.firstFailure;
  // Measured: the left grasp is made at 6.53 s; the run ends at 9-10 s (a fall or the box
  // dropped: past 8 s the outcome swings with the last bits of the arithmetic).
  EXPECT_TRUE(hasEvent(r, "make robot-object LeftHand/box:Left at 4.5 s: done"));
  EXPECT_GT(r.simulatedTime, 7.0) << r.reason;
  ASSERT_EQ(r.goals.size(), 1u);
  if (r.success) {
    EXPECT_TRUE(r.goals[0].met) << r.goals[0].text << " " << r.goals[0].value;
  }
}

}  // namespace
}  // namespace mrqp
