// The door opening (configs/door_open.yaml) in closed loop with Bullet: the demonstration is
// retargeted, the right gripper grasps the handle (Algorithm 1's contact addition), pulls
// the leaf open on its hinge and lets go; a stiffer hinge spring takes more effort from the
// arm that pulls.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>

#include "mrqp/error.hpp"
#include "mrqp/run/run.hpp"
#include "scenario_runs.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

using ::testing::HasSubstr;

const fs::path kConfig = fs::path(MRQP_SOURCE_DIR) / "configs" / "door_open.yaml";

using testing::ExpectedTransition;
using testing::hasTransition;
using P = TransitionPhase;

RunSummary runDoor(const std::vector<std::string>& set) {
  return testing::runWithoutSnapshots(kConfig, set);
}

double peakTorque(const std::vector<TorquePeak>& torques, const std::string& joint) {
  for (const TorquePeak& t : torques)
    if (t.joint == joint) return t.peak;
  ADD_FAILURE() << "no torque reported for " << joint;
  return 0;
}

// The three runs are shared by the tests below: each takes several seconds.
const RunSummary& runAt(int stiffness) {
  static std::map<int, RunSummary> runs;
  auto it = runs.find(stiffness);
  if (it == runs.end())
    it = runs.emplace(stiffness, runDoor({"objects.door.stiffness=" + std::to_string(stiffness)}))
             .first;
  return it->second;
}

class DoorOpen : public ::testing::TestWithParam<int> {};

TEST_P(DoorOpen, TheDoorIsPulledOpenAndReleased) {
  const RunSummary& r = runAt(GetParam());
  ASSERT_TRUE(r.success) << r.reason << "\n" << r.firstFailure;
  EXPECT_EQ(r.qpFailures, 0) << r.firstFailure;
  ASSERT_EQ(r.goals.size(), 1u);
  EXPECT_TRUE(r.goals[0].met) << r.goals[0].text << " " << r.goals[0].value;
  EXPECT_GE(r.goals[0].value, 0.3);
  // The whole demonstration was played (13 s, paused at the grasp and the release).
  EXPECT_GT(r.demoTime, 12.9);
  // Algorithm 1 made the grasp after the approach and broke it with a lift-off.
  for (const ExpectedTransition& e : std::vector<ExpectedTransition>{
           {"make robot-object RightGripper/door:Handle at 4.5 s", P::Approach, "due"},
           {"make robot-object RightGripper/door:Handle at 4.5 s", P::Done},
           {"break robot-object RightGripper/door:Handle at 9.5 s", P::Retreat, "released"},
           {"break robot-object RightGripper/door:Handle at 9.5 s", P::Done}})
    EXPECT_TRUE(hasTransition(r, e)) << testing::describeMissing(r, e);
}

INSTANTIATE_TEST_SUITE_P(Stiffness, DoorOpen, ::testing::Values(0, 10, 100),
                         // (append, not "k" + to_string: GCC 12 warns falsely on that)
                         [](const auto& info) {
                           return std::string("k").append(std::to_string(info.param));
                         });

TEST(DoorOpenAdapts, AStifferDoorTakesMoreEffortFromThePullingArm) {
  // The QP plans the leaf with its spring, so a stiffer door is pulled harder (and opened
  // less far: the hand follows the human's only softly). The pull is horizontal: it loads
  // the shoulder's roll and yaw and the elbow, while the shoulder's pitch mostly carries the
  // arm. Peaks while the handle is held, so that the approach (the same in every run) and
  // the release do not hide the pull.
  double last = 0, lastAngle = 10;
  for (int k : {0, 10, 100}) {
    const RunSummary& r = runAt(k);
    ASSERT_TRUE(r.success) << "k = " << k << ": " << r.reason;
    const double arm = peakTorque(r.torquesHolding, "R_SHOULDER_R") +
                       peakTorque(r.torquesHolding, "R_SHOULDER_Y") +
                       peakTorque(r.torquesHolding, "R_ELBOW_P");
    std::cout << "door k = " << k << ": opened to " << r.goals[0].value
              << " rad; right shoulder roll + yaw + elbow peak torque while holding " << arm
              << " N m (whole run: shoulder pitch " << peakTorque(r.torques, "R_SHOULDER_P")
              << ", roll " << peakTorque(r.torques, "R_SHOULDER_R") << ", yaw "
              << peakTorque(r.torques, "R_SHOULDER_Y") << ", elbow "
              << peakTorque(r.torques, "R_ELBOW_P") << " N m)\n";
    EXPECT_GT(arm, last) << "k = " << k;
    EXPECT_LE(r.goals[0].value, lastAngle + 1e-9) << "k = " << k;
    last = arm;
    lastAngle = r.goals[0].value;
  }
}

// The closed loop (controller.object_state: sensed): the plan's hinge angle starts each tick
// from the simulated one and stays within 0.02 rad of it; the door opens at least 0.6 rad
// (the human: 0.70). The open-loop ablation's plan of a spring-loaded door drifts by tenths
// of a radian (the planned leaf swings freely; the simulated one is held back by its spring
// and the hand's compliance). k = 100 in closed loop is not tested: the robot falls (see
// docs/closed_loop.md).
TEST(DoorClosedLoop, ThePlannedHingeFollowsTheSimulatedOne) {
  for (int k : {0, 10}) {
    const RunSummary r =
        runDoor({"objects.door.stiffness=" + std::to_string(k), "controller.object_state=sensed"});
    ASSERT_TRUE(r.success) << "k = " << k << ": " << r.reason;
    ASSERT_EQ(r.objectTracking.count("door"), 1u);
    const RunSummary::ObjectTracking& t = r.objectTracking.at("door");
    std::cout << "door k = " << k << ", sensed: opened " << r.goals[0].value << " rad; plan within "
              << t.maxJointError << " rad of the simulated hinge over " << t.seconds << " s\n";
    EXPECT_GT(t.seconds, 4.0);
    EXPECT_LT(t.maxJointError, 0.02) << "k = " << k;
    EXPECT_GE(r.goals[0].value, 0.6) << "k = " << k;
  }
  const RunSummary& open = runAt(100);
  ASSERT_EQ(open.objectTracking.count("door"), 1u);
  EXPECT_GT(open.objectTracking.at("door").maxJointError, 0.2);
}

TEST(DoorOpenConfig, BadGoalsAreNamed) {
  try {
    runDoor({"goals=[{opened: {object: door, angel: 0.3}}]"});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("angel"));
  }
  try {
    runDoor({"goals=[{opened: {object: door, joint: door_hinj, angle: 0.3}}]"});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("door_hinj"));
  }
}

}  // namespace
}  // namespace mrqp
