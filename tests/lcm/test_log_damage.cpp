// Damaged LCM logs and corrupt messages: every event header and every array length is checked
// against the bytes that remain before anything is allocated or decoded; a damaged log is read
// up to the damage and says where; `mrqp inspect` exits 2 naming the byte.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "lcm_test_util.hpp"
#include "mrqp/error.hpp"
#include "mrqp/lcm/lcm_log.hpp"
#include "mrqp/lcm/lcm_sinks.hpp"
#include "mrqp/lcm/telemetry_log.hpp"
#include "scenes.hpp"

namespace mrqp {
namespace {

using ::testing::HasSubstr;
using testing::TempDir;

const std::string kMrqp = std::string(MRQP_BINARY_DIR) + "/bin/mrqp";

// A real telemetry log of a standing robot (every message type the run publishes).
void writeLog(const std::filesystem::path& file, int ticks = 40) {
  auto s = testing::standingScene(0.005);
  LcmLogSink sink(file);
  sink.begin(describeRun(s->world, s->robot, 0.005, "standing"));
  TelemetryFrame f;
  for (int k = 0; k < ticks; ++k) {
    s->qp->tick();
    captureTelemetry(*s->qp, s->robot, k, f);
    f.fsmState = "tracking";
    sink.publish(f);
    s->qp->integrate(0.005);
  }
  sink.end();
}

std::string bytesOf(const std::filesystem::path& p) {
  return testing::readFile(p);
}
void writeBytes(const std::filesystem::path& p, const std::string& b) {
  std::ofstream(p, std::ios::binary) << b;
}

struct Event {
  std::int64_t offset;
  std::string channel;
  std::string data;
};
std::vector<Event> eventsOf(const std::filesystem::path& p) {
  LcmLogReader r(p);
  LcmLogEvent e;
  std::vector<Event> v;
  while (r.next(e))
    v.push_back(
        {e.offset, e.channel,
         std::string(reinterpret_cast<const char*>(e.data), static_cast<std::size_t>(e.size))});
  EXPECT_FALSE(r.damage()) << r.damage()->message(p);
  return v;
}

void putBigEndian32(std::string& b, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k)
    b[at + static_cast<std::size_t>(k)] = static_cast<char>(v >> (24 - 8 * k));
}

// The schemas compiled from the .lcm files walk every real message to its exact end: the
// check and lcm-gen's encoders agree on every type the run publishes.
TEST(LcmWire, EveryMessageOfARealLogChecksToItsExactSize) {
  TempDir tmp;
  writeLog(tmp / "run.lcmlog");
  std::map<std::string, int> types;
  for (const Event& e : eventsOf(tmp / "run.lcmlog")) {
    const LcmMessageCheck c = checkLcmMessage(e.data.data(), static_cast<int>(e.data.size()));
    ASSERT_EQ(c.result, LcmMessageCheck::Result::Ok) << e.channel << ": " << c.problem;
    ++types[c.type];
  }
  EXPECT_GE(types.size(), 7u);
}

// Every 4-byte word of one message of each type overwritten with huge, negative and random
// lengths: checked, refused with a byte offset or decoded, never a crash or an allocation
// beyond the message (the generated decoder read past the buffer or grew to 18 GB).
TEST(LcmWire, CorruptLengthsAreRefusedBeforeDecoding) {
  TempDir tmp;
  writeLog(tmp / "run.lcmlog", 3);
  std::map<std::string, Event> firstOfType;
  for (const Event& e : eventsOf(tmp / "run.lcmlog")) {
    const LcmMessageCheck c = checkLcmMessage(e.data.data(), static_cast<int>(e.data.size()));
    if (c.type) firstOfType.emplace(c.type, e);
  }
  std::mt19937 rng(3);
  long refused = 0, checks = 0;
  for (const auto& [type, e] : firstOfType)
    for (std::size_t at = 8; at + 4 <= e.data.size(); ++at)
      for (std::uint32_t v : {0x7fffffffu, 0x40000000u, 0xffffffffu, 0x00010000u,
                              static_cast<std::uint32_t>(rng())}) {
        std::string b = e.data;
        putBigEndian32(b, at, v);
        const LcmMessageCheck c = checkLcmMessage(b.data(), static_cast<int>(b.size()));
        ++checks;
        if (c.result == LcmMessageCheck::Result::Truncated) {
          ++refused;
          EXPECT_THAT(c.problem, HasSubstr("byte ")) << type;
        }
      }
  EXPECT_GT(checks, 5000);
  EXPECT_GT(refused, checks / 20);
  // The corrupt run_info_t of the report: its entity count made huge.
  const Event& info = firstOfType.at("run_info_t");
  const auto problem = checkLcmWire("run_info_t", info.data.data(), 3);
  ASSERT_TRUE(problem);
  EXPECT_THAT(*problem, HasSubstr("needs"));
}

class DamagedLog : public ::testing::Test {
 protected:
  void SetUp() override {
    writeLog(tmp_ / "run.lcmlog");
    good_ = bytesOf(tmp_ / "run.lcmlog");
    events_ = eventsOf(tmp_ / "run.lcmlog");
    ASSERT_GT(events_.size(), 20u);
  }
  // Reads `bytes` as a log: the events read and the damage.
  std::pair<long, std::optional<LcmLogDamage>> read(const std::string& bytes) {
    writeBytes(tmp_ / "bad.lcmlog", bytes);
    LcmLogReader r(tmp_ / "bad.lcmlog");
    LcmLogEvent e;
    long n = 0;
    while (r.next(e)) ++n;
    return {n, r.damage()};
  }
  TempDir tmp_;
  std::string good_;
  std::vector<Event> events_;
};

// An event declaring a huge data length segfaulted the tools inside liblcm's reader.
TEST_F(DamagedLog, HugeDataLengthStopsAtThatEventNamingItsOffset) {
  std::string b = good_;
  const auto at = static_cast<std::size_t>(events_[10].offset);
  putBigEndian32(b, at + 24, 0x7ffffff0u);
  const auto [n, damage] = read(b);
  EXPECT_EQ(n, 10);
  ASSERT_TRUE(damage);
  EXPECT_EQ(damage->offset, events_[10].offset);
  EXPECT_EQ(damage->eventsRead, 10);
  EXPECT_THAT(damage->what, HasSubstr("truncated log"));
}

TEST_F(DamagedLog, TruncatedLogIsReadUpToTheCut) {
  const auto cut = static_cast<std::size_t>(events_[15].offset) + 30;
  const auto [n, damage] = read(good_.substr(0, cut));
  EXPECT_EQ(n, 15);
  ASSERT_TRUE(damage);
  EXPECT_EQ(damage->offset, events_[15].offset);
}

TEST_F(DamagedLog, FlippedBitsInHeadersAreDamageNotAnEndOfLog) {
  // a timestamp bit (the 68 398 419 340 s span of the report), the sync word, a channel length
  for (const std::size_t field : {12u, 0u, 20u}) {
    std::string b = good_;
    const auto at = static_cast<std::size_t>(events_[13].offset) + field;
    b[at] = static_cast<char>(b[at] ^ 0x40);
    const auto [n, damage] = read(b);
    EXPECT_EQ(n, 13) << field;
    ASSERT_TRUE(damage) << field;
    EXPECT_EQ(damage->offset, events_[13].offset) << field;
  }
}

TEST_F(DamagedLog, ShorterThanAHeaderIsNotALogAndForeignBytesAreNotALog) {
  writeBytes(tmp_ / "short.lcmlog", good_.substr(0, 10));
  EXPECT_THROW(LcmLogReader(tmp_ / "short.lcmlog"), DataError);
  writeBytes(tmp_ / "text.lcmlog", "hello, I am not a log\n");
  EXPECT_THROW(LcmLogReader(tmp_ / "text.lcmlog"), DataError);
  // A whole first event, then a cut inside the second event's header: damage after one event.
  const auto [n, damage] = read(good_.substr(0, static_cast<std::size_t>(events_[1].offset) + 10));
  EXPECT_EQ(n, 1);
  ASSERT_TRUE(damage);
  EXPECT_THAT(damage->what, HasSubstr("an event header takes 28 bytes, 10 remain"));
}

// `mrqp inspect` prints what precedes the damage, names the byte, and exits 2.
TEST_F(DamagedLog, InspectSaysWhereAndExitsTwo) {
  std::string b = good_;
  putBigEndian32(b, static_cast<std::size_t>(events_[10].offset) + 24, 0x7ffffff0u);
  writeBytes(tmp_ / "bad.lcmlog", b);
  const auto r = testing::runCommand({kMrqp, "inspect", (tmp_ / "bad.lcmlog").string()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_THAT(r.out, HasSubstr("10 messages"));
  EXPECT_THAT(
      r.err, HasSubstr(fmt::format("damaged at byte {} after 10 good events", events_[10].offset)));
  const auto ok = testing::runCommand({kMrqp, "inspect", (tmp_ / "run.lcmlog").string()});
  EXPECT_EQ(ok.status, 0) << ok.err;
  writeBytes(tmp_ / "text.lcmlog", "hello, I am not a log\n");
  const auto text = testing::runCommand({kMrqp, "inspect", (tmp_ / "text.lcmlog").string()});
  EXPECT_EQ(text.status, 2);
  EXPECT_THAT(text.err, HasSubstr("not an LCM log"));
}

// mocap-play segfaulted on such a log: it now plays the frames before the damage and says so.
TEST(DamagedMocapLog, MocapPlayPlaysWhatPrecedesTheDamage) {
  TempDir tmp;
  const std::string good =
      bytesOf(std::filesystem::path(MRQP_SOURCE_DIR) / "tests/fuzz/corpus/mocap.lcmlog");
  writeBytes(tmp / "mocap.lcmlog", good);
  const std::vector<Event> events = eventsOf(tmp / "mocap.lcmlog");
  ASSERT_GE(events.size(), 4u);
  std::string b = good;
  putBigEndian32(b, static_cast<std::size_t>(events[3].offset) + 24, 0x7ffffff0u);
  writeBytes(tmp / "bad.lcmlog", b);
  const auto r = testing::runCommand(
      {kMrqp, "mocap-play", (tmp / "bad.lcmlog").string(), "--url", "memq://", "--no-realtime"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("mocap-play: warning: "));
  EXPECT_THAT(r.err,
              HasSubstr(fmt::format("damaged at byte {} after 3 good events", events[3].offset)));
}

}  // namespace
}  // namespace mrqp
