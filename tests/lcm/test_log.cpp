// The lcm-log sink's file is a real LCM log: lcm-logplayer replays it (into another log,
// and over UDP multicast when available) and the generated Java types decode it.

#include <gtest/gtest.h>

#include <lcm/lcm-cpp.hpp>
#include <map>
#include <sstream>

#include "lcm_test_util.hpp"
#include "mrqp/lcm/lcm_log.hpp"
#include "mrqp/lcm/lcm_sinks.hpp"
#include "scenes.hpp"

namespace mrqp {
namespace {

using testing::TempDir;

constexpr double kDt = 0.005;
constexpr int kTicks = 200;

struct LoggedRun {
  std::map<std::string, long> counts;
  double firstComZ = 0;
};

LoggedRun writeLog(const std::filesystem::path& file) {
  auto s = testing::standingScene(kDt);
  LcmLogSink sink(file);
  sink.begin(describeRun(s->world, s->robot, kDt, "standing"));
  TelemetryFrame f;
  LoggedRun run;
  for (int k = 0; k < kTicks; ++k) {
    s->qp->tick();
    captureTelemetry(*s->qp, s->robot, k, f);
    f.fsmState = "tracking";
    if (k == 0) run.firstComZ = f.com.z();
    sink.publish(f);
    s->qp->integrate(kDt);
  }
  sink.end();
  run.counts = sink.encoder().counts();
  return run;
}

std::map<std::string, long> channelCounts(const std::filesystem::path& file) {
  LcmLogReader reader(file);
  LcmLogEvent e;
  std::map<std::string, long> counts;
  while (reader.next(e)) ++counts[e.channel];
  return counts;
}

TEST(LcmLogPlayer, ReplaysTheLogIntoAnotherLog) {
  TempDir tmp;
  const LoggedRun run = writeLog(tmp / "run.lcmlog");
  const auto r = testing::runCommand(
      {"lcm-logplayer", "-s", "50", "-l", "file://" + (tmp / "replay.lcmlog").string() + "?mode=w",
       (tmp / "run.lcmlog").string()},
      30);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_EQ(channelCounts(tmp / "replay.lcmlog"), run.counts);
}

struct Counter {
  std::map<std::string, long> counts;
  long failures = 0;
  static void handle(const lcm::ReceiveBuffer* rb, const std::string& channel, Counter* c) {
    ++c->counts[channel];
    if (checkLcmMessage(rb->data, static_cast<int>(rb->data_size)).result !=
        LcmMessageCheck::Result::Ok)
      ++c->failures;
  }
};

TEST(LcmLogPlayer, ReplaysTheLogOverUdpMulticast) {
  if (auto why = testing::multicastUnavailable()) GTEST_SKIP() << *why;
  TempDir tmp;
  const LoggedRun run = writeLog(tmp / "run.lcmlog");
  const std::string url = testing::uniqueUdpmUrl(2);
  lcm::LCM lcm(url);
  ASSERT_TRUE(lcm.good());
  Counter c;
  lcm.subscribeFunction("MRQP_.*", &Counter::handle, &c)->setQueueCapacity(1000000);
  lcm.handleTimeout(1);
  long expected = 0;
  for (const auto& [ch, n] : run.counts) expected += n;
  // 1 s of controller time at speed 2: paced enough for loopback UDP.
  testing::ChildProcess player(
      {"lcm-logplayer", "-s", "2", "-l", url, (tmp / "run.lcmlog").string()});
  long total = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (total < expected && std::chrono::steady_clock::now() < deadline) {
    if (lcm.handleTimeout(100) > 0) ++total;
  }
  const auto r = player.wait(20);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(c.counts, run.counts);
  EXPECT_EQ(c.failures, 0);
}

TEST(LcmJavaTypes, GeneratedJavaTypesDecodeTheLog) {
  TempDir tmp;
  const LoggedRun run = writeLog(tmp / "run.lcmlog");
  const std::string cp =
      std::string(MRQP_LCM_JAR) + ":" + MRQP_LCMTYPES_JAR + ":" + MRQP_JAVA_TEST_CLASSES;
  const auto r =
      testing::runCommand({MRQP_JAVA, "-cp", cp, "DecodeLog", (tmp / "run.lcmlog").string()}, 40);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  std::map<std::string, std::string> out;
  std::istringstream in(r.out);
  for (std::string key, value; in >> key >> value;) out[key] = value;
  EXPECT_EQ(out["failures"], "0");
  EXPECT_EQ(out["unknown"], "0");
  EXPECT_EQ(out["entity_state_t"], std::to_string(kTicks));
  EXPECT_EQ(out["com_t"], std::to_string(run.counts.at("MRQP_COM")));
  EXPECT_EQ(out["solver_stats_t"], std::to_string(kTicks));
  EXPECT_EQ(out["run_info_t"], std::to_string(run.counts.at("MRQP_RUN_INFO")));
  EXPECT_EQ(out["fsm_state_t"], std::to_string(kTicks));
  EXPECT_EQ(out["last_state_tick"], std::to_string(kTicks - 1));
  EXPECT_EQ(out["scenario"], "standing");
  EXPECT_EQ(std::strtod(out["first_com_z"].c_str(), nullptr), run.firstComZ)
      << "Java reads the same double";
}

}  // namespace
}  // namespace mrqp
