// TALOS (PAL Robotics' humanoid, example-robot-data's talos_reduced.urdf in ../shared/data) run
// with the project's own configs/talos/: a robot nobody here wrote, brought as a user brings
// one (docs/robots.md). The model is not part of a user's clone, so the tests skip when it is
// absent.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "scenario_runs.hpp"
#include "test_models.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

const fs::path kConfigs = fs::path(MRQP_SOURCE_DIR) / "configs" / "talos";

bool mentions(const RunSummary& r, const std::string& text) {
  return std::any_of(r.events.begin(), r.events.end(),
                     [&](const std::string& e) { return e.find(text) != std::string::npos; });
}

// Its half-sitting comes from the SRDF; it stands 10 s on the QP's balance without drifting,
// and the run says how the loader found its meshes (example-robot-data's package folder is
// not there: the meshes are found by the rest of their path).
TEST(Talos, StandsAtItsSrdfHalfSitting) {
  if (!testing::talosUrdf()) GTEST_SKIP() << testing::sharedDataSkipReason();
  const RunSummary r = testing::runWithoutSnapshots(kConfigs / "stand.yaml", {});
  ASSERT_TRUE(r.success) << r.reason;
  EXPECT_EQ(r.qpFailures, 0) << r.firstFailure;
  EXPECT_NEAR(r.baseHeightStart, 1.019, 0.005);  // the SRDF's root height
  EXPECT_NEAR(r.baseHeightEnd, r.baseHeightStart, 0.01);
  EXPECT_LT(r.maxTilt, 0.035);  // measured 1.0 deg
  EXPECT_GT(r.minSupportMargin, 0.05);
  EXPECT_TRUE(mentions(r, "robot: model warning: ")) << "the loader's warning is not in events";
  EXPECT_TRUE(mentions(r, "package 'example-robot-data' not found"));
}

// A 3 kg box held in front of its chest by the outer faces of its grippers (talos.surfaces.yaml)
// for 5 s: not dropped, every QP solved. Measured: 20 mm and 11 deg of slip in the first
// half second, as the physics starts (the project humanoid's box_hold turns its box 42 deg:
// grasps held by friction are issue 16's), the wrists at their 3 and 6.6 N m limits.
TEST(Talos, HoldsAThreeKilogramBox) {
  if (!testing::talosUrdf()) GTEST_SKIP() << testing::sharedDataSkipReason();
  const RunSummary r = testing::runWithoutSnapshots(kConfigs / "box_hold.yaml", {});
  ASSERT_TRUE(r.success) << r.reason;
  EXPECT_EQ(r.qpFailures, 0) << r.firstFailure;
  ASSERT_EQ(r.goals.size(), 1u);
  EXPECT_TRUE(r.goals[0].met) << r.goals[0].text;
  for (const char* hand : {"LeftHand/box", "RightHand/box"}) {
    ASSERT_TRUE(r.graspSlip.count(hand)) << hand;
    EXPECT_LT(r.graspSlip.at(hand).translation, 0.03) << hand;
    EXPECT_LT(r.graspSlip.at(hand).rotation, 0.25) << hand;
  }
  ASSERT_TRUE(r.contactLoads.count("LeftHand/box"));
  EXPECT_GT(r.contactLoads.at("LeftHand/box").simMean, 10.0);  // the simulated squeeze
  EXPECT_GT(r.minSupportMargin, 0.03);
}

}  // namespace
}  // namespace mrqp
