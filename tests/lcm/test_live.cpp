// `mrqp run --live`: the box lift with its demonstration streamed by `mrqp mocap-play` from
// a second process over UDP multicast on loopback, clean and with injected loss,
// duplicates and reordering. The run must end as the file run does, and report the counts.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>

#include "lcm_test_util.hpp"

namespace mrqp {
namespace {

const std::string kMrqp = std::string(MRQP_BINARY_DIR) + "/bin/mrqp";
const std::string kDemo = std::string(MRQP_SOURCE_DIR) + "/demos/box_lift.bvh";
const std::string kConfig = std::string(MRQP_SOURCE_DIR) + "/configs/box_lift.yaml";

struct Played {
  long sent = 0, dropped = 0, duplicated = 0, reordered = 0;
};

Played parsePlayed(const std::string& out) {
  static const std::regex re(
      R"(sent (\d+) frames .* dropped (\d+), duplicated (\d+), reordered (\d+))");
  std::smatch m;
  Played p;
  if (!std::regex_search(out, m, re)) {
    ADD_FAILURE() << "no summary line in: " << out;
    return p;
  }
  p.sent = std::stol(m[1]);
  p.dropped = std::stol(m[2]);
  p.duplicated = std::stol(m[3]);
  p.reordered = std::stol(m[4]);
  return p;
}

struct LiveRun {
  testing::ProcessResult run, play;
  nlohmann::json summary;
};

// The controller first (it waits for the first frame), then the player at 2x.
LiveRun runLive(const std::string& url, const std::vector<std::string>& faults) {
  testing::TempDir tmp;
  LiveRun r;
  testing::ChildProcess controller({kMrqp, "run", kConfig, "--live", "--live-url", url,
                                    "--live-channel", "LIVE_T", "--out", (tmp / "out").string(),
                                    "--no-snapshots"});
  std::vector<std::string> play{kMrqp,       "mocap-play", kDemo,     "--url", url,
                                "--channel", "LIVE_T",     "--speed", "2",     "--quiet"};
  play.insert(play.end(), faults.begin(), faults.end());
  // Give the controller time to load and subscribe before the first frame goes out.
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  r.play = testing::runCommand(play, 60);
  r.run = controller.wait(120);
  std::ifstream in(tmp / "out" / "summary.json");
  if (in) r.summary = nlohmann::json::parse(in);
  return r;
}

TEST(LiveRun, StreamedDemonstrationGivesTheFileRunsOutcome) {
  if (auto why = testing::multicastUnavailable()) GTEST_SKIP() << *why;
  const LiveRun r = runLive(testing::uniqueUdpmUrl(5), {});
  ASSERT_EQ(r.play.status, 0) << r.play.out << r.play.err;
  ASSERT_EQ(r.run.status, 0) << r.run.out << r.run.err;
  EXPECT_THAT(r.run.out, ::testing::HasSubstr("box_lift: SUCCESS"));
  ASSERT_TRUE(r.summary.contains("live_mocap")) << r.summary.dump(2);
  const Played p = parsePlayed(r.play.out);
  const auto& live = r.summary["live_mocap"];
  EXPECT_EQ(live["received"].get<long>(), p.sent);
  EXPECT_EQ(live["delivered"].get<long>(), p.sent);
  EXPECT_EQ(live["missing"].get<long>(), 0);
  EXPECT_TRUE(r.summary["goals"][0]["met"].get<bool>()) << r.summary["goals"].dump();
  // The whole demonstration was played, as from the file.
  EXPECT_GT(r.summary["demo_time_s"].get<double>(), 16.9);
}

TEST(LiveRun, LossDuplicatesAndReorderingAreCountedAndSurvived) {
  if (auto why = testing::multicastUnavailable()) GTEST_SKIP() << *why;
  const LiveRun r = runLive(testing::uniqueUdpmUrl(6), {"--drop", "0.03", "--duplicate", "0.03",
                                                        "--reorder", "0.03", "--seed", "5"});
  ASSERT_EQ(r.play.status, 0) << r.play.out << r.play.err;
  EXPECT_EQ(r.run.status, 0) << r.run.out << r.run.err;
  EXPECT_THAT(r.run.out, ::testing::HasSubstr("box_lift: SUCCESS"));
  EXPECT_THAT(r.run.out, ::testing::HasSubstr("live mocap: "));
  ASSERT_TRUE(r.summary.contains("live_mocap")) << r.summary.dump(2);
  const Played p = parsePlayed(r.play.out);
  ASSERT_GT(p.dropped + p.duplicated + p.reordered, 0);
  const auto& live = r.summary["live_mocap"];
  EXPECT_EQ(live["delivered"].get<long>(), p.sent);
  EXPECT_EQ(live["missing"].get<long>(), p.dropped);
  EXPECT_EQ(live["duplicates"].get<long>(), p.duplicated);
  EXPECT_EQ(live["reordered"].get<long>(), p.reordered);
  EXPECT_EQ(live["malformed"].get<long>(), 0);
}

}  // namespace
}  // namespace mrqp
