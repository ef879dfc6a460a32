// The balance constraint in closed loop with Bullet: a CoM task pulling the robot's CoM
// 0.25 m in front of its feet topples it (the QP turns infeasible once the CoM is past the
// toes); with `balance` the robot stands, its CoM held the margin inside the support.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "scenario_runs.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

// configs/stand.yaml with its CoM target in front of the feet, `extra` appended to the
// constraints; written beside the shipped config's models (absolute paths).
fs::path leaningStand(const std::string& name, const std::string& extra) {
  std::stringstream in;
  in << std::ifstream(fs::path(MRQP_SOURCE_DIR) / "configs" / "stand.yaml").rdbuf();
  std::string text = in.str();
  auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("reference: support_polygon, weight: 1000, stiffness: 50",
          "reference: [0.25, 0.0, 0.72], weight: 1000, stiffness: 20");
  replace("    - {type: joint_limits}\n", "    - {type: joint_limits}\n" + extra);
  replace("../models/", (fs::path(MRQP_SOURCE_DIR) / "models").string() + "/");
  const fs::path p =
      fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(p) << text;
  return p;
}

TEST(Balance, KeepsTheCapturePointInsideTheFeetAgainstALeaningTask) {
  const fs::path without = leaningStand("lean", "");
  const RunSummary falls = testing::runWithoutSnapshots(without, {"duration=4"});
  EXPECT_FALSE(falls.success);
  EXPECT_LT(falls.minSupportMargin, 0.0);  // measured: -0.42 m, the robot on the floor

  const fs::path with = leaningStand("lean_balance", "    - {type: balance, margin: 0.02}\n");
  const RunSummary stands = testing::runWithoutSnapshots(with, {"duration=4"});
  ASSERT_TRUE(stands.success) << stands.reason;
  EXPECT_EQ(stands.qpFailures, 0) << stands.firstFailure;
  // The simulated CoM stays about the margin inside (measured 21 mm) and the CoM task is
  // left its error (the target is 0.25 m out).
  EXPECT_GT(stands.minSupportMargin, 0.01);
  EXPECT_LT(stands.minSupportMargin, 0.04);
  EXPECT_LT(stands.maxTilt, 0.1);
  fs::remove(without);
  fs::remove(with);
}

}  // namespace
}  // namespace mrqp
