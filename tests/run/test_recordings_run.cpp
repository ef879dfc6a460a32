// A real recording through the whole pipeline, as a user brings one: a mapping proposed from
// the rig (mrqp mapping --propose), the events detected (mrqp detect-events), the project
// humanoid retargeting it in Bullet. CMU's 002_04 (a jump) is refused at its flight phase,
// cleanly, before it: never a fall. Skipped without ../shared/data/mocap/cmu.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mrqp/mocap/bvh.hpp"
#include "mrqp/mocap/contact_events.hpp"
#include "mrqp/mocap/demo_scene.hpp"
#include "mrqp/mocap/event_detector.hpp"
#include "mrqp/plugin/registry.hpp"
#include "scenario_runs.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

using ::testing::HasSubstr;

const fs::path kCmu = fs::path(MRQP_SHARED_DIR) / "data/mocap/cmu";

TEST(RecordingRuns, CmuJumpIsRefusedAtItsFlightPhaseNeverAFall) {
  if (!fs::exists(kCmu / "002_04.bvh"))
    GTEST_SKIP() << kCmu.lexically_normal().string() << " is absent (development machines only)";
  const fs::path dir = fs::temp_directory_path() / ("mrqp_cmu_run_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // The mapping proposed from 002_10, which starts in an N-pose (002_04 starts with its arms
  // swinging), and the floor-only scene: configs/cmu's.
  const fs::path configs = fs::path(MRQP_SOURCE_DIR) / "configs/cmu";
  fs::copy_file(configs / "cc.mapping.yaml", dir / "cc.mapping.yaml");
  fs::copy_file(configs / "ground.scene.yaml", dir / "ground.scene.yaml");
  PluginRegistry registry;
  registry.load("event_detector");
  const HumanMotion motion = toHumanMotion(readBvh(kCmu / "002_04.bvh"),
                                           loadBvhMapping(dir / "cc.mapping.yaml"), "002_04");
  ContactEventFile events =
      registry.createEventDetector(ConfigNode::loadString("type: kinematic\n", "d.yaml"))
          ->detect(motion, loadDemoScene(dir / "ground.scene.yaml"));
  ASSERT_FALSE(events.notes.empty());
  EXPECT_THAT(events.notes.front(), HasSubstr("flight phase"));
  events.motion = (kCmu / "002_04.bvh").string();
  events.scene = (dir / "ground.scene.yaml").string();
  std::ofstream(dir / "002_04.events.yaml") << formatContactEvents(events, "002_04");
  std::ofstream(dir / "jump.yaml")
      << "scenario: cmu_jump\nduration: 10\nrobot:\n  module: " << MRQP_SOURCE_DIR
      << "/models/mrqp_humanoid/robot.yaml\n  posture: half_sitting\n  stance: [LeftFoot, "
         "RightFoot]\ncontroller:\n  mode: multi-robot\n  dt: 0.005\n  solver: {type: "
         "dense-active-set}\n  constraints:\n    - {type: dynamics}\n    - {type: torque_limits, "
         "scale: 0.85}\n    - {type: contact}\n    - {type: friction_cone}\n    - {type: "
         "joint_limits}\n    - {type: balance}\n  tasks:\n    - {type: posture, entity: robot, "
         "posture: half_sitting, weight: 1, stiffness: 10}\ndemonstration:\n  source: {type: bvh, "
         "file: "
      << (kCmu / "002_04.bvh").string()
      << ", mapping: cc.mapping.yaml}\n  events: 002_04.events.yaml\n"
      << "  retargeting: " << MRQP_SOURCE_DIR
      << "/models/mrqp_humanoid/retarget.yaml\n  com_reference: support_polygon\n"
         "sim:\n  backend: bullet\n  dt: 0.001\n";
  const RunSummary r = testing::runWithoutSnapshots(dir / "jump.yaml", {});
  EXPECT_FALSE(r.success);
  EXPECT_THAT(r.reason, HasSubstr("would leave the robot without support")) << r.reason;
  EXPECT_THAT(r.reason, ::testing::Not(HasSubstr("fell")));
  // Refused at the take-off (the flight starts at 0.82 s of the recording), standing.
  EXPECT_NEAR(r.demoTime, 0.82, 0.1);
  EXPECT_GT(r.minSupportMargin, 0.0);
  fs::remove_all(dir);
}

// CMU's 002_01 (a walk) starts mid-stride, its left foot in the air: the robot, starting on
// both feet, lifts it first (the demonstration's start reconciled with the robot's stance),
// then follows the steps: the left foot down at 0.17 s, the right one up (the run measured
// here stops at 4 s of simulated time; further on the robot falls at its third step, 7.6 s).
TEST(RecordingRuns, CmuWalkStartingMidStrideLiftsTheFootTheHumanHasUp) {
  if (!fs::exists(kCmu / "002_01.bvh"))
    GTEST_SKIP() << kCmu.lexically_normal().string() << " is absent (development machines only)";
  const fs::path configs = fs::path(MRQP_SOURCE_DIR) / "configs/cmu";
  PluginRegistry registry;
  registry.load("event_detector");
  ContactEventFile events =
      registry.createEventDetector(ConfigNode::loadString("type: kinematic\n", "d.yaml"))
          ->detect(toHumanMotion(readBvh(kCmu / "002_01.bvh"),
                                 loadBvhMapping(configs / "cc.mapping.yaml"), "002_01"),
                   loadDemoScene(configs / "ground.scene.yaml"));
  ASSERT_EQ(events.initial.size(), 1u);  // the right foot only
  events.motion = (kCmu / "002_01.bvh").string();
  events.scene = (configs / "ground.scene.yaml").string();
  const fs::path file =
      fs::temp_directory_path() / ("mrqp_walk_" + std::to_string(::getpid()) + ".events.yaml");
  std::ofstream(file) << formatContactEvents(events, "002_01");
  const RunSummary r = testing::runWithoutSnapshots(
      configs / "wash.yaml",
      {"duration=4.0", "demonstration.source.file=" + (kCmu / "002_01.bvh").string(),
       "demonstration.events=" + file.string()});
  fs::remove(file);
  using P = TransitionPhase;
  for (const testing::ExpectedTransition& e : std::vector<testing::ExpectedTransition>{
           {"break robot-environment LeftFoot/ground:Ground at 0 s", P::Done},
           {"make robot-environment LeftFoot/ground:Ground at 0.167 s", P::Done},
           {"break robot-environment RightFoot/ground:Ground at 0.167 s", P::Retreat}})
    EXPECT_TRUE(testing::hasTransition(r, e)) << testing::describeMissing(r, e);
  EXPECT_EQ(r.reason.find("fell"), std::string::npos) << r.reason;
}

// CMU's 002_10 (wash self) on the project humanoid at full speed with configs/cmu/wash.yaml:
// the whole 23 s recording, standing, the hands following.
TEST(RecordingRuns, CmuWashSelfIsRetargetedAtFullSpeedWithoutFalling) {
  if (!fs::exists(kCmu / "002_10.bvh"))
    GTEST_SKIP() << kCmu.lexically_normal().string() << " is absent (development machines only)";
  const RunSummary r =
      testing::runWithoutSnapshots(fs::path(MRQP_SOURCE_DIR) / "configs/cmu/wash.yaml", {});
  ASSERT_TRUE(r.success) << r.reason;
  EXPECT_EQ(r.qpFailures, 0) << r.firstFailure;
  EXPECT_GT(r.demoTime, 21.9);          // the recording is 22.0 s
  EXPECT_GT(r.minSupportMargin, 0.05);  // measured 99 mm
  EXPECT_LT(r.maxBaseError, 0.03);      // the simulated base on the plan (measured 8 mm)
  for (const TaskTracking& t : r.tracking) {
    if (t.name == "track_LeftHand" || t.name == "track_RightHand") {
      EXPECT_LT(t.rms, 0.2) << t.name;  // measured 0.06 / 0.12 m
    }
  }
}

}  // namespace
}  // namespace mrqp
