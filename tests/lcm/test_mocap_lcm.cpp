// Mocap over LCM: the reorder buffer, the `lcm` source fed in one process (memq://) with
// loss, duplicates, reordering and malformed messages, the plugin, and `mrqp mocap-play`.

#include <gtest/gtest.h>

#include <cmath>
#include <lcm/lcm-cpp.hpp>
#include <mrqp_lcm/com_t.hpp>
#include <random>
#include <regex>
#include <set>

#include "lcm_test_util.hpp"
#include "mrqp/lcm/lcm_log.hpp"
#include "mrqp/lcm/lcm_mocap_source.hpp"
#include "mrqp/mocap/bvh.hpp"
#include "mrqp/mocap/mvnx.hpp"
#include "mrqp/plugin/registry.hpp"

namespace mrqp {
namespace {

using testing::TempDir;

HumanFrame frameAt(long index) {
  HumanFrame f;
  f.index = index;
  f.time = index / 60.0;
  for (std::size_t s = 0; s < kNumSegments; ++s) {
    f.poses[s] =
        SE3(Eigen::AngleAxisd(0.01 * index + 0.1 * s, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
            Eigen::Vector3d(0.001 * index, 0.01 * s, 1.0));
    f.valid.set(s, s != 6);  // no head
  }
  return f;
}

std::vector<long> drain(MocapReorderBuffer& b, double now) {
  std::vector<long> out;
  while (auto f = b.pop(now)) out.push_back(f->index);
  return out;
}

TEST(MocapReorderBuffer, InOrderFramesPassStraightThrough) {
  MocapReorderBuffer b;
  for (long i = 0; i < 5; ++i) b.push(frameAt(i), 0.0);
  EXPECT_EQ(drain(b, 0.0), (std::vector<long>{0, 1, 2, 3, 4}));
  EXPECT_EQ(b.stats().received, 5);
  EXPECT_EQ(b.stats().delivered, 5);
  EXPECT_EQ(b.stats().missing + b.stats().duplicates + b.stats().reordered + b.stats().late, 0);
}

TEST(MocapReorderBuffer, PutsSwappedFramesBackAndDropsDuplicates) {
  MocapReorderBuffer b;
  for (long i : {0L, 2L, 1L, 1L, 3L, 5L, 4L, 5L}) b.push(frameAt(i), 0.0);
  EXPECT_EQ(drain(b, 0.0), (std::vector<long>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(b.stats().reordered, 2);
  EXPECT_EQ(b.stats().duplicates, 2);
  EXPECT_EQ(b.stats().missing, 0);
}

// A bit-flipped frame index (7998392938210000893 in the report) or source time, and a stream
// end with a corrupt count: counted implausible and dropped; the stream goes on around them.
TEST(MocapReorderBuffer, ImplausibleIndicesTimesAndEndCountsAreDropped) {
  MocapReorderBuffer b;
  for (long i = 0; i < 4; ++i) b.push(frameAt(i), 0.0);
  HumanFrame flipped = frameAt(4);
  flipped.index = 7998392938210000893L;
  b.push(flipped, 0.0);
  HumanFrame negative = frameAt(4);
  negative.index = -3;
  b.push(negative, 0.0);
  HumanFrame farTime = frameAt(4);
  farTime.time = 1e300;
  b.push(farTime, 0.0);
  for (long i = 4; i < 8; ++i) b.push(frameAt(i), 0.0);
  EXPECT_EQ(drain(b, 0.0), (std::vector<long>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(b.stats().implausible, 3);
  EXPECT_EQ(b.stats().missing, 0);
  b.end(7998392938210000893L, 0.0);
  EXPECT_EQ(b.stats().implausible, 4);
  EXPECT_EQ(b.stats().missing, 0) << "the end is taken after the newest frame";
  EXPECT_TRUE(b.finished());
  // The first frame has nothing to be compared with but a sane range.
  MocapReorderBuffer first;
  first.push(flipped, 0.0);
  EXPECT_EQ(first.stats().implausible, 1);
  first.push(frameAt(0), 0.0);
  EXPECT_EQ(drain(first, 0.0), (std::vector<long>{0}));
}

TEST(MocapReorderBuffer, GivesAGapUpAfterTheWindowAndCountsALateArrival) {
  MocapBufferOptions o;
  o.window = 3;
  o.gapTimeout = 100;
  MocapReorderBuffer b(o);
  b.push(frameAt(0), 0);
  for (long i = 2; i <= 4; ++i) b.push(frameAt(i), 0);
  EXPECT_EQ(drain(b, 0), (std::vector<long>{0})) << "frames 2..4 wait for 1";
  b.push(frameAt(5), 0);  // a fourth waiting frame: 1 is given up
  EXPECT_EQ(drain(b, 0), (std::vector<long>{2, 3, 4, 5}));
  EXPECT_EQ(b.stats().missing, 1);
  b.push(frameAt(1), 0);
  EXPECT_EQ(b.stats().late, 1);
  EXPECT_TRUE(drain(b, 0).empty());
}

TEST(MocapReorderBuffer, GivesAGapUpAfterTheTimeout) {
  MocapBufferOptions o;
  o.gapTimeout = 0.1;
  MocapReorderBuffer b(o);
  b.push(frameAt(0), 0);
  b.push(frameAt(2), 1.0);
  EXPECT_EQ(drain(b, 1.05), (std::vector<long>{0}));
  ASSERT_TRUE(b.releaseTime());
  EXPECT_DOUBLE_EQ(*b.releaseTime(), 1.1);
  EXPECT_EQ(drain(b, 1.1), (std::vector<long>{2}));
  EXPECT_EQ(b.stats().missing, 1);
}

TEST(MocapReorderBuffer, AStreamNotStartingAtZeroWaitsForItsFirstFrames) {
  MocapBufferOptions o;
  o.gapTimeout = 0.1;
  MocapReorderBuffer b(o);
  b.push(frameAt(11), 0);
  b.push(frameAt(10), 0.01);
  EXPECT_TRUE(drain(b, 0.05).empty());
  EXPECT_EQ(drain(b, 0.2), (std::vector<long>{10, 11}));
  EXPECT_EQ(b.stats().missing, 0);
  EXPECT_EQ(b.stats().reordered, 1);
}

TEST(MocapReorderBuffer, EndFlushesAndCountsFramesLostAtTheEnd) {
  MocapBufferOptions o;
  o.gapTimeout = 100;
  MocapReorderBuffer b(o);
  for (long i : {0L, 1L, 3L}) b.push(frameAt(i), 0);
  EXPECT_FALSE(b.finished());
  b.end(6, 0);  // 4 and 5 never came
  EXPECT_EQ(drain(b, 0), (std::vector<long>{0, 1, 3}));
  EXPECT_TRUE(b.finished());
  EXPECT_EQ(b.stats().missing, 3);
  b.push(frameAt(5), 0);
  EXPECT_EQ(b.stats().late, 1);
}

TEST(MocapReorderBuffer, HoldsFramesForAPausedConsumerUpToItsCapacity) {
  MocapBufferOptions o;
  o.capacity = 50;
  MocapReorderBuffer b(o);
  for (long i = 0; i < 60; ++i) b.push(frameAt(i), 0);
  EXPECT_EQ(b.readyCount(), 50u);
  EXPECT_EQ(b.overflowed(), 10);
  EXPECT_EQ(b.stats().missing, 10);
  EXPECT_EQ(drain(b, 0).back(), 49);
}

TEST(MocapMessages, RoundTripKeepsPosesAndTheValidMask) {
  const HumanFrame f = frameAt(7);
  mrqp_lcm::mocap_frame_t msg, scratch;
  toMocapMessage(f, "walk", 60, 123, msg);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  HumanFrame g;
  ASSERT_EQ(decodeMocap(bytes.data(), static_cast<int>(bytes.size()), scratch, g),
            MocapDecode::Frame);
  EXPECT_EQ(g.index, 7);
  EXPECT_EQ(g.time, f.time);
  EXPECT_EQ(g.valid, f.valid);
  for (std::size_t s = 0; s < kNumSegments; ++s) {
    if (!f.valid.test(s)) continue;
    EXPECT_EQ(g.poses[s].translation(), f.poses[s].translation());
    EXPECT_LT((g.poses[s].rotation() - f.poses[s].rotation()).norm(), 1e-14);
  }
}

// Encodes a message into bytes.
template <class M>
std::vector<std::uint8_t> encode(const M& m) {
  std::vector<std::uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

TEST(LcmMocapSource, DeliversInOrderAndCountsLossDuplicatesReorderingAndMalformed) {
  LcmMocapOptions o;
  o.url = "memq://";
  o.channel = "MOCAP_T";
  LcmMocapSource source(o);
  lcm::LCM& lcm = source.connection();
  auto publish = [&](const std::vector<std::uint8_t>& b) {
    lcm.publish("MOCAP_T", b.data(), static_cast<unsigned>(b.size()));
  };
  mrqp_lcm::mocap_frame_t msg;
  auto frameBytes = [&](long i) {
    toMocapMessage(frameAt(i), "synthetic", 60, wallMicros(), msg);
    return encode(msg);
  };

  // 200 frames: some dropped, some repeated, some sent after their successor.
  const long n = 200;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  long dropped = 0, duplicated = 0, swapped = 0, messages = 0;
  std::set<long> sent;
  std::optional<long> held;
  for (long i = 0; i < n; ++i) {
    if (i == 50) {
      // Malformed: truncated, another type, another schema, NaN, and four stray bytes.
      std::vector<std::uint8_t> cut = frameBytes(1000);
      cut.resize(cut.size() / 2);
      publish(cut);
      mrqp_lcm::com_t com{};
      publish(encode(com));
      toMocapMessage(frameAt(1001), "synthetic", 60, 0, msg);
      msg.schema_version = 99;
      publish(encode(msg));
      toMocapMessage(frameAt(1002), "synthetic", 60, 0, msg);
      msg.position[3][1] = std::nan("");
      publish(encode(msg));
      publish({1, 2, 3, 4});
    }
    if (i > 0 && u(rng) < 0.05) {
      ++dropped;
      continue;
    }
    auto send = [&](long k) {
      publish(frameBytes(k));
      ++messages;
      sent.insert(k);
      if (u(rng) < 0.05) {
        publish(frameBytes(k));
        ++messages;
        ++duplicated;
      }
    };
    if (held) {
      send(i);
      send(*held);
      held.reset();
      ++swapped;
    } else if (i + 1 < n && u(rng) < 0.05) {
      held = i;
    } else {
      send(i);
    }
  }
  if (held) {
    publish(frameBytes(*held));
    ++messages;
    sent.insert(*held);
  }
  toMocapEndMessage("synthetic", n, wallMicros(), msg);
  publish(encode(msg));
  publish(encode(msg));  // a repeated end changes nothing

  // The consumer only starts now: everything waited in the buffer.
  std::vector<long> delivered;
  while (!source.finished()) {
    auto f = source.next(2.0);
    if (!f) break;
    delivered.push_back(f->index);
    if (f->index == 10) {
      EXPECT_FALSE(f->has(Segment::Head));
    }
  }
  EXPECT_TRUE(source.finished());
  EXPECT_FALSE(source.next(0.01)) << "finished: nothing more";
  EXPECT_TRUE(std::is_sorted(delivered.begin(), delivered.end()));
  EXPECT_EQ(std::set<long>(delivered.begin(), delivered.end()), sent);
  EXPECT_EQ(static_cast<long>(delivered.size()), n - dropped);
  const MocapStreamStats st = source.stats();
  EXPECT_EQ(st.received, messages);
  EXPECT_EQ(st.delivered, n - dropped);
  EXPECT_EQ(st.duplicates, duplicated);
  EXPECT_EQ(st.reordered, swapped);
  EXPECT_EQ(st.missing, dropped);
  EXPECT_EQ(st.late, 0);
  EXPECT_EQ(st.malformed, 5);
  const auto why = source.malformedByReason();
  EXPECT_EQ(why.at("truncated"), 1);
  EXPECT_EQ(why.at("foreign"), 2);
  EXPECT_EQ(why.at("schema mismatch"), 1);
  EXPECT_EQ(why.at("not finite"), 1);
  EXPECT_GT(dropped, 0);
  EXPECT_GT(duplicated, 0);
  EXPECT_GT(swapped, 0);
}

TEST(LcmMocapSource, NextWaitsUpToItsTimeout) {
  LcmMocapOptions o;
  o.url = "memq://";
  LcmMocapSource source(o);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(source.next(0.2));
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(waited, 0.19);
  EXPECT_LT(waited, 2.0);
  EXPECT_TRUE(source.isLive());
  EXPECT_EQ(source.info().name, "lcm:MRQP_MOCAP");
}

ConfigNode yaml(const std::string& text) {
  return ConfigNode::loadString(text, "mocap.yaml");
}

TEST(LcmMocapPlugin, RegistryBuildsTheSourceAndLocatesBadParameters) {
  PluginRegistry registry;
  registry.load("mocap_lcm");
  auto src = registry.createMocapSource(
      yaml("type: lcm\nurl: memq://\nchannel: HUMAN\nwindow: 4\nname: xsens\n"));
  EXPECT_TRUE(src->isLive());
  EXPECT_EQ(src->info().name, "xsens");
  EXPECT_NE(src->info().origin.find("HUMAN"), std::string::npos);
  auto error = [&](const std::string& text) -> std::string {
    try {
      registry.createMocapSource(yaml(text));
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(error("type: lcm\nwindow: 2.5\n").find("mocap.yaml:2"), std::string::npos);
  EXPECT_NE(error("type: lcm\nchanel: X\n").find("chanel"), std::string::npos);
  const std::string route = error("type: lcm\nurl: udpm://10.0.0.1:7667\n");
  EXPECT_NE(route.find("ip route add"), std::string::npos) << route;
}

const std::string kMrqp = std::string(MRQP_BINARY_DIR) + "/bin/mrqp";
const std::string kDemo = std::string(MRQP_SOURCE_DIR) + "/demos/box_lift.bvh";

struct PlayReport {
  long sent = 0, dropped = 0, duplicated = 0, reordered = 0;
};

PlayReport parsePlay(const std::string& out) {
  std::smatch m;
  static const std::regex re(
      R"(sent (\d+) frames .* dropped (\d+), duplicated (\d+), reordered (\d+))");
  PlayReport r;
  if (std::regex_search(out, m, re)) {
    r.sent = std::stol(m[1]);
    r.dropped = std::stol(m[2]);
    r.duplicated = std::stol(m[3]);
    r.reordered = std::stol(m[4]);
  } else {
    ADD_FAILURE() << "no summary line in: " << out;
  }
  return r;
}

TEST(MocapPlay, OverUdpMulticastWithInjectedFaultsTheSourceCountsThemExactly) {
  if (auto why = testing::multicastUnavailable()) GTEST_SKIP() << *why;
  const std::string url = testing::uniqueUdpmUrl(3);
  LcmMocapOptions o;
  o.url = url;
  o.channel = "PLAY_T";
  LcmMocapSource source(o);
  // 5 s of the demonstration (300 frames at 60 Hz) at 10x.
  const auto r = testing::runCommand(
      {kMrqp,   "mocap-play", kDemo,     "--url",  url,      "--channel", "PLAY_T",
       "--end", "4.99",       "--speed", "10",     "--drop", "0.05",      "--duplicate",
       "0.05",  "--reorder",  "0.05",    "--seed", "11",     "--quiet"},
      30);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const PlayReport p = parsePlay(r.out);
  std::vector<long> delivered;
  while (auto f = source.next(2.0)) delivered.push_back(f->index);
  EXPECT_TRUE(source.finished());
  const MocapStreamStats st = source.stats();
  EXPECT_EQ(p.sent + p.dropped, 300);
  EXPECT_GT(p.dropped + p.duplicated + p.reordered, 0);
  EXPECT_EQ(st.delivered, p.sent);
  EXPECT_EQ(st.missing, p.dropped);
  EXPECT_EQ(st.duplicates, p.duplicated);
  EXPECT_EQ(st.reordered, p.reordered);
  EXPECT_EQ(st.late, 0);
  EXPECT_EQ(st.malformed, 0);
  EXPECT_TRUE(std::is_sorted(delivered.begin(), delivered.end()));
  EXPECT_EQ(std::adjacent_find(delivered.begin(), delivered.end()), delivered.end())
      << "no repeats";
}

TEST(MocapPlay, RecordsIntoALogAndReplaysThatLog) {
  TempDir tmp;
  const std::string first = (tmp / "first.lcmlog").string(),
                    second = (tmp / "second.lcmlog").string();
  auto r = testing::runCommand({kMrqp, "mocap-play", kDemo, "--url", "file://" + first + "?mode=w",
                                "--no-realtime", "--end", "2"},
                               30);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_EQ(parsePlay(r.out).sent, 121);
  EXPECT_NE(r.err.find("mocap-play: frame 121/121"), std::string::npos)
      << "progress line: " << r.err;
  r = testing::runCommand(
      {kMrqp, "mocap-play", first, "--url", "file://" + second + "?mode=w", "--no-realtime"}, 30);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_EQ(parsePlay(r.out).sent, 121);

  // The replayed frames are the BVH's, through the mapping beside it.
  const HumanMotion motion = toHumanMotion(
      readBvh(kDemo), loadBvhMapping(std::string(MRQP_SOURCE_DIR) + "/demos/xsens23.mapping.yaml"),
      "box_lift");
  LcmLogReader reader(second);
  LcmLogEvent e;
  mrqp_lcm::mocap_frame_t msg;
  HumanFrame f;
  long frames = 0, ends = 0;
  while (reader.next(e)) {
    const MocapDecode d = decodeMocap(e.data, e.size, msg, f);
    if (d == MocapDecode::End) {
      ++ends;
      EXPECT_EQ(f.index, 121);
      continue;
    }
    ASSERT_EQ(d, MocapDecode::Frame);
    EXPECT_EQ(e.channel, kDefaultMocapChannel);
    EXPECT_EQ(msg.stream, "box_lift");
    EXPECT_EQ(f.index, frames);
    const HumanFrame& ref = motion.frames()[static_cast<std::size_t>(frames)];
    EXPECT_EQ(f.time, ref.time);
    EXPECT_EQ(f.valid, ref.valid);
    EXPECT_LT(
        (f.pose(Segment::RightHand).translation() - ref.pose(Segment::RightHand).translation())
            .norm(),
        1e-12);
    EXPECT_LT((f.pose(Segment::Pelvis).rotation() - ref.pose(Segment::Pelvis).rotation()).norm(),
              1e-12);
    ++frames;
  }
  EXPECT_EQ(frames, 121);
  EXPECT_EQ(ends, 3);
}

TEST(MocapPlay, PlaysAnXsensMvnxExport) {
  const std::filesystem::path mvnx =
      std::filesystem::path(MRQP_SHARED_DIR) / "data/mocap/xsens/Meri-020.mvnx";
  if (!std::filesystem::exists(mvnx))
    GTEST_SKIP() << mvnx << " is absent (../shared is not part of a clone)";
  TempDir tmp;
  const std::string log = (tmp / "mvnx.lcmlog").string();
  const auto r = testing::runCommand(
      {kMrqp, "mocap-play", mvnx.string(), "--url", "file://" + log + "?mode=w"}, 30);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const MvnxData data = readMvnx(mvnx);
  LcmLogReader reader(log);
  LcmLogEvent e;
  mrqp_lcm::mocap_frame_t msg;
  HumanFrame f;
  std::size_t frames = 0;
  while (reader.next(e)) {
    if (decodeMocap(e.data, e.size, msg, f) != MocapDecode::Frame) continue;
    ASSERT_LT(frames, data.motion.frames().size());
    const HumanFrame& ref = data.motion.frames()[frames];
    EXPECT_EQ(f.valid, ref.valid);
    EXPECT_LT((f.pose(Segment::LeftFoot).translation() - ref.pose(Segment::LeftFoot).translation())
                  .norm(),
              1e-12);
    EXPECT_EQ(msg.frame_rate, data.frameRate);
    ++frames;
  }
  EXPECT_EQ(frames, data.motion.frames().size());
}

TEST(MocapPlay, RejectsABadProbabilityAndAnUnknownFileType) {
  auto r =
      testing::runCommand({kMrqp, "mocap-play", kDemo, "--drop", "1.5", "--url", "memq://"}, 30);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--drop"), std::string::npos) << r.err;
  r = testing::runCommand(
      {kMrqp, "mocap-play", std::string(MRQP_SOURCE_DIR) + "/demos/box_lift.events.yaml", "--url",
       "memq://"},
      30);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("expected a .bvh, .mvnx or .lcmlog"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace mrqp
