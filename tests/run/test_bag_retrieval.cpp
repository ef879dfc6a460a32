// The bag retrieval (configs/bag_retrieval.yaml) in closed loop with Bullet: the robot leans
// on the table with its left hand, grasps the bag's handle with its right gripper, lifts it
// off the table and takes the hand off again, every contact change through Algorithm 1.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "mrqp/run/run.hpp"
#include "scenario_runs.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

const fs::path kConfig = fs::path(MRQP_SOURCE_DIR) / "configs" / "bag_retrieval.yaml";

using testing::ExpectedTransition;
using testing::hasTransition;
using P = TransitionPhase;

RunSummary runBagRetrieval(const std::vector<std::string>& set) {
  return testing::runWithoutSnapshots(kConfig, set);
}

TEST(BagRetrieval, LeansOnTheTableAndLiftsTheBag) {
  const RunSummary r = runBagRetrieval({});
  ASSERT_TRUE(r.success) << r.reason << "\n" << r.firstFailure;
  EXPECT_EQ(r.qpFailures, 0) << r.firstFailure;
  // The whole demonstration was played (15 s, paused at every event).
  EXPECT_GT(r.demoTime, 14.9);
  ASSERT_EQ(r.goals.size(), 1u);
  EXPECT_TRUE(r.goals[0].met) << r.goals[0].text << " " << r.goals[0].value;
  // The bag's bottom ends well clear of the table top (the goal's value, in m).
  EXPECT_GT(r.goals[0].value, 0.05);
  // Algorithm 1 went through every phase: the hand support made, the grasp, the lift-off and
  // the support removed again.
  for (const ExpectedTransition& e : std::vector<ExpectedTransition>{
           {"make robot-environment LeftHand/table:Top at 4.5 s", P::Done},
           {"make robot-object RightGripper/bag:Handle at 7 s", P::Done},
           {"break object-environment bag:Bottom/table:Top at 7.5 s", P::Done},
           {"break robot-environment LeftHand/table:Top at 11 s", P::ShiftCom, "due"},
           {"break robot-environment LeftHand/table:Top at 11 s", P::Done}})
    EXPECT_TRUE(hasTransition(r, e)) << testing::describeMissing(r, e);
  // The hand support was used: while the bag was in the gripper the QP leaned on the table
  // with a real share of the robot's weight, and the simulated hand pressed on it too.
  ASSERT_TRUE(r.contactLoads.count("LeftHand/table"));
  const RunSummary::ContactLoad& hand = r.contactLoads.at("LeftHand/table");
  EXPECT_GT(hand.heldSeconds, 2.0);
  EXPECT_GT(hand.plannedMeanHeld, 20.0);
  EXPECT_GT(hand.simMeanHeld, 10.0);
  // The grasp carried the bag once it left the table: the QP planned the gripper to pull
  // (a negative normal force) for most of the time it held it.
  ASSERT_TRUE(r.contactLoads.count("RightGripper/bag"));
  EXPECT_LT(r.contactLoads.at("RightGripper/bag").plannedMeanHeld, -5.0);
  EXPECT_LT(r.maxBaseError, 0.1);
  // Smooth through its contact changes (issue 17): the hand's support and the grasp ramped in
  // and out, the torques kept near the last tick's (torque_rate): 4.7 N m at most per tick
  // (47 N m at the hand's release with the contacts made and removed at once).
  EXPECT_LT(r.maxTorqueStep.nm, 5.0) << r.maxTorqueStep.joint << " at " << r.maxTorqueStep.time;
}

}  // namespace
}  // namespace mrqp
