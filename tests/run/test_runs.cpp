// Scenarios in closed loop with Bullet and ODE: they succeed, a push is reported as a fall,
// bad input exits 2, the same config gives bit-identical results.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <unistd.h>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "mrqp/error.hpp"
#include "mrqp/run/run.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

using ::testing::HasSubstr;

const fs::path kConfigs = fs::path(MRQP_SOURCE_DIR) / "configs";

RunSummary runConfig(const std::string& name, std::vector<std::string> set,
                     std::unique_ptr<Scenario>* keep = nullptr) {
  auto s = loadScenario(kConfigs / (name + ".yaml"), set);
  RunOptions o;
  o.snapshots = false;
  RunSummary r = runScenario(*s, o);
  if (keep) *keep = std::move(s);
  return r;
}

struct Case {
  std::string config, backend;
};
class Runs : public ::testing::TestWithParam<Case> {};

TEST_P(Runs, SucceedsForThreeSimulatedSeconds) {
  const Case c = GetParam();
  const RunSummary r = runConfig(c.config, {"sim.backend=" + c.backend, "duration=3"});
  EXPECT_TRUE(r.success) << r.reason << "\n" << r.firstFailure;
  EXPECT_NEAR(r.simulatedTime, 3.0, 1e-9);
  EXPECT_EQ(r.qpFailures, 0) << r.firstFailure;
  EXPECT_GT(r.minSupportMargin, 0.0);
  EXPECT_NEAR(r.baseHeightEnd, r.baseHeightStart, 0.01);
  for (const auto& g : r.goals) {
    EXPECT_TRUE(g.met) << g.text << " (" << g.value << ")";
    if (c.config == "reach") {
      EXPECT_LT(g.value, 0.01);
    }
  }
  if (c.config == "box_hold") {
    ASSERT_EQ(r.goals.size(), 1u);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenarios, Runs,
                         ::testing::Values(Case{"stand", "bullet"}, Case{"stand", "ode"},
                                           Case{"reach", "bullet"}, Case{"reach", "ode"},
                                           Case{"box_hold", "bullet"}, Case{"box_hold", "ode"}),
                         [](const auto& info) {
                           return info.param.config + "_" + info.param.backend;
                         });

TEST(Runs, AHardPushIsReportedAsAFall) {
  for (const char* backend : {"bullet", "ode"}) {
    const RunSummary r =
        runConfig("stand", {std::string("sim.backend=") + backend, "duration=3",
                            "disturbances=[{time: 0.5, duration: 0.3, force: [450, 0, 0]}]"});
    EXPECT_FALSE(r.success) << backend;
    EXPECT_THAT(r.reason, HasSubstr("fell at t = ")) << backend;
  }
}

TEST(Runs, AMildPushIsSurvived) {
  // The same check passes a push the robot can take: it tells the two apart.
  const RunSummary r = runConfig(
      "stand", {"duration=3", "disturbances=[{time: 0.5, duration: 0.3, force: [60, 0, 0]}]"});
  EXPECT_TRUE(r.success) << r.reason;
  EXPECT_EQ(r.events.size(), 1u);
}

TEST(Runs, SameConfigGivesBitIdenticalResults) {
  std::unique_ptr<Scenario> a, b;
  const RunSummary ra = runConfig("reach", {"duration=1"}, &a);
  const RunSummary rb = runConfig("reach", {"duration=1"}, &b);
  ASSERT_EQ(ra.tracking.size(), rb.tracking.size());
  for (std::size_t i = 0; i < ra.tracking.size(); ++i) {
    EXPECT_EQ(ra.tracking[i].rms, rb.tracking[i].rms);
    EXPECT_EQ(ra.tracking[i].final, rb.tracking[i].final);
  }
  EXPECT_EQ(ra.baseHeightEnd, rb.baseHeightEnd);
  EXPECT_EQ(ra.minSupportMargin, rb.minSupportMargin);
  const Entity& ea = a->world().entity(a->robot());
  const Entity& eb = b->world().entity(b->robot());
  EXPECT_EQ(ea.q(), eb.q());
  EXPECT_EQ(ea.tau(), eb.tau());
}

TEST(Runs, SetOverridesAreAppliedAndChecked) {
  auto s = loadScenario(kConfigs / "box_hold.yaml", {"objects.box.mass=8"});
  EXPECT_DOUBLE_EQ(s->world().entity(s->world().entityId("box")).mass(), 8.0);
  try {
    loadScenario(kConfigs / "box_hold.yaml", {"objects.box.mas=8"});
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("objects.box.mas: unknown key 'mas'"));
  }
  EXPECT_THROW(loadScenario(kConfigs / "stand.yaml", {"sim.backend=mujoco"}), ConfigError);
  EXPECT_THROW(loadScenario(kConfigs / "stand.yaml", {"nonsense"}), ConfigError);
}

TEST(Runs, GoalDefaultsAreTheDocumentedOnes) {
  // reach: the robot when no entity is named; holding: within 0.5 m of the robot, or the
  // tolerance given.
  auto reach = loadScenario(kConfigs / "reach.yaml",
                            {"goals=[{reach: {frame: RightHand, target: [0.4, -0.2, 0.93]}}]"});
  ASSERT_EQ(reach->goals().size(), 1u);
  EXPECT_EQ(reach->goals()[0].entity, "robot");
  EXPECT_DOUBLE_EQ(reach->goals()[0].tolerance, 0.01);
  auto hold = loadScenario(kConfigs / "box_hold.yaml", {});
  ASSERT_EQ(hold->goals().size(), 1u);
  EXPECT_DOUBLE_EQ(hold->goals()[0].tolerance, 0.5);
  auto hold2 = loadScenario(kConfigs / "box_hold.yaml",
                            {"goals=[{holding: {object: box, tolerance: 0.3}}]"});
  EXPECT_THAT(hold2->goals()[0].text, HasSubstr("within 0.3 m of the robot"));
  // Keys that used to be accepted and ignored are errors now.
  try {
    loadScenario(kConfigs / "stand.yaml", {"robot.base=fixed"});
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("robot.base: unknown key 'base'"));
  }
}

TEST(Runs, BoxGripOffsetMovesTheSideSurfacesWithinTheirFaces) {
  // box_hold's box is 0.22 × 0.30 × 0.22 m: its side faces are 0.22 long (x) and 0.22 high (z).
  auto s = loadScenario(kConfigs / "box_hold.yaml", {"objects.box.grip_offset=[-0.03, 0.05]"});
  const Model& m = s->world().entity(s->world().entityId("box")).model();
  for (const char* name : {"Left", "Right"}) {
    const Surface& f = m.surface(m.surfaceId(name));
    const Eigen::Vector3d p = m.frame(f.frame).placement.translation();
    EXPECT_NEAR(p.x(), -0.03, 1e-12) << name;
    EXPECT_NEAR(std::abs(p.y()), 0.15, 1e-12) << name;
    EXPECT_NEAR(p.z(), 0.05, 1e-12) << name;
    // Shrunk so that the moved rectangle stays on the face.
    EXPECT_NEAR(f.size.x(), 0.22 - 0.06, 1e-12) << name;
    EXPECT_NEAR(f.size.y(), 0.22 - 0.10, 1e-12) << name;
  }
  try {
    loadScenario(kConfigs / "box_hold.yaml", {"objects.box.grip_offset=[0.0, 0.12]"});
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("objects.box.grip_offset: expected [x, z] offsets (m) "
                                    "within the box's side faces"));
  }
}

// A camera that cannot see (eye at its target, or looking straight down the vertical) is an
// error naming the key; snapshot times the run never reaches are said in the summary.
TEST(Snapshots, ABlindCameraIsNamedAndUnreachedTimesAreSaid) {
  for (const auto& [set, expected] : std::vector<std::pair<std::string, std::string>>{
           {"snapshots.camera.eye=[0.0, 0.0, 0.7]",
            "snapshots.camera.eye: the camera's eye is at "
            "its target"},
           {"snapshots.camera.eye=[0.0, 0.0, 3.0]",
            "snapshots.camera.eye: the camera looks "
            "straight along the vertical"},
           {"snapshots.times=[-1]", "snapshots.times[0]: expected a non-negative number"}}) {
    try {
      loadScenario(kConfigs / "stand.yaml", {set});
      ADD_FAILURE() << set << ": no error";
    } catch (const ConfigError& e) {
      EXPECT_THAT(e.what(), HasSubstr(expected)) << set;
    }
  }
  const fs::path out = fs::temp_directory_path() / ("mrqp_snapshots_" + std::to_string(::getpid()));
  fs::remove_all(out);
  auto s = loadScenario(kConfigs / "stand.yaml", {"duration=0.5", "snapshots.times=[0, 5, 7]"});
  RunOptions o;
  o.out = out;
  const RunSummary r = runScenario(*s, o);
  ASSERT_TRUE(r.success) << r.reason;
  EXPECT_TRUE(fs::exists(out / "snapshot_000.00s.png"));
  EXPECT_THAT(
      r.events,
      ::testing::Contains(HasSubstr("snapshots at 5, 7 s not rendered: the run ended at 0.500 s")));
  fs::remove_all(out);
}

// Runs the mrqp command; returns its exit status and output.
std::pair<int, std::string> mrqp(const std::string& args) {
  const std::string cmd = std::string(MRQP_BIN) + " " + args + " 2>&1";
  std::array<char, 4096> buf{};
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  while (p && fgets(buf.data(), static_cast<int>(buf.size()), p)) out += buf.data();
  const int status = p ? pclose(p) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

TEST(RunCommand, ExitStatusSaysSuccessFailureOrBadInput) {
  const fs::path tmp = fs::temp_directory_path() / ("mrqp_runcmd_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  auto [ok, okOut] = mrqp("run " + (kConfigs / "stand.yaml").string() + " --out " +
                          (tmp / "ok").string() + " --no-snapshots --set duration=0.5");
  EXPECT_EQ(ok, 0) << okOut;
  EXPECT_TRUE(fs::exists(tmp / "ok/summary.json"));
  auto [fell, fellOut] =
      mrqp("run " + (kConfigs / "stand.yaml").string() + " --out " + (tmp / "fell").string() +
           " --no-snapshots --set duration=2 --set 'disturbances=[{time: 0.2, duration: 0.4, "
           "force: [500, 0, 0]}]'");
  EXPECT_EQ(fell, 1) << fellOut;
  EXPECT_THAT(fellOut, HasSubstr("FAILURE (fell at t = "));
  const fs::path bad = tmp / "bad.yaml";
  std::ofstream(bad) << "scenario: bad\nrobot:\n  module: "
                     << (kConfigs / "../models/mrqp_humanoid/robot.yaml").string()
                     << "\n  postur: half_sitting\n";
  auto [badRc, badOut] = mrqp("run " + bad.string());
  EXPECT_EQ(badRc, 2) << badOut;
  EXPECT_THAT(badOut, HasSubstr(bad.string() + ":4:3: robot.postur: unknown key 'postur'"));
  fs::remove_all(tmp);
}

// The mrqp executable links the core and the simulator libraries together: a type defined
// twice under one name (the demonstration scene's and the renderer's SceneEntity) crashed
// `mrqp detect-events` in a destructor taken from the wrong library.
TEST(DetectEventsCommand, ProposesTheBoxLiftEventsAndRejectsOtherFiles) {
  const fs::path demos = fs::path(MRQP_SOURCE_DIR) / "demos";
  auto [rc, out] = mrqp("detect-events " + (demos / "box_lift.bvh").string() + " --scene " +
                        (demos / "box_lift.scene.yaml").string());
  EXPECT_EQ(rc, 0) << out;
  EXPECT_THAT(out, HasSubstr("proposed by the 'kinematic' event detector"));
  EXPECT_THAT(out, HasSubstr("LeftHand"));
  auto [badRc, badOut] = mrqp("detect-events " + (demos / "README.md").string() + " --scene " +
                              (demos / "box_lift.scene.yaml").string());
  EXPECT_EQ(badRc, 2) << badOut;
  EXPECT_THAT(badOut, HasSubstr("README.md: expected a .bvh or .mvnx file"));
}

// A mapping that leaves out LeftHand silently dropped that hand's events: now said, on stderr
// and in the written file's header.
TEST(DetectEventsCommand, SaysWhichHandsAndFeetTheMotionLacks) {
  const fs::path demos = fs::path(MRQP_SOURCE_DIR) / "demos";
  const fs::path tmp = fs::temp_directory_path() / ("mrqp_detect_" + std::to_string(getpid()));
  fs::create_directories(tmp);
  std::ifstream in(demos / "xsens23.mapping.yaml");
  std::ofstream mapping(tmp / "no_left_hand.mapping.yaml");
  for (std::string line; std::getline(in, line);)
    if (line != "  LeftHand: LeftHand") mapping << line << "\n";
  mapping.close();
  auto [rc, out] = mrqp("detect-events " + (demos / "box_lift.bvh").string() + " --scene " +
                        (demos / "box_lift.scene.yaml").string() + " --mapping " +
                        (tmp / "no_left_hand.mapping.yaml").string());
  EXPECT_EQ(rc, 0) << out;
  EXPECT_THAT(out, HasSubstr("detect-events: note: LeftHand: the motion lacks segment LeftHand in "
                             "1021 of 1021 frames (is it in the mapping?)"));
  EXPECT_THAT(out, HasSubstr("# note: LeftHand:"));
  EXPECT_THAT(out, ::testing::Not(HasSubstr("link: LeftHand")));
  EXPECT_THAT(out, HasSubstr("link: RightHand"));
  fs::remove_all(tmp);
}

}  // namespace
}  // namespace mrqp
