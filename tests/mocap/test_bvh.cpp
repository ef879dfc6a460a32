// BVH: any skeleton through a mapping, channel orders, Y-up and centimetres, located errors
// for malformed files, the writer and the round trip of the shipped demonstrations.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "mocap_test_util.hpp"
#include "mrqp/mocap/bvh.hpp"
#include "mrqp/mocap/human_model.hpp"

namespace mrqp {
namespace {

using testing::createSource;
using testing::demosDir;
using testing::fixture;
using testing::messageOf;

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Matrix3d rotX(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix();
}
Eigen::Matrix3d rotY(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
}
Eigen::Matrix3d rotZ(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

TEST(Bvh, EulerDecompositionInvertsEveryOrder) {
  using C = BvhChannel;
  const std::vector<std::array<C, 3>> orders{
      {C::Xrotation, C::Yrotation, C::Zrotation}, {C::Xrotation, C::Zrotation, C::Yrotation},
      {C::Yrotation, C::Xrotation, C::Zrotation}, {C::Yrotation, C::Zrotation, C::Xrotation},
      {C::Zrotation, C::Xrotation, C::Yrotation}, {C::Zrotation, C::Yrotation, C::Xrotation}};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0), mid(-1.5, 1.5);
  for (const auto& order : orders) {
    for (int k = 0; k < 50; ++k) {
      const Eigen::Vector3d a(u(rng), mid(rng), u(rng));
      const Eigen::Matrix3d R = eulerToMatrix(order, a);
      EXPECT_TRUE(eulerToMatrix(order, matrixToEuler(order, R)).isApprox(R, 1e-12));
      EXPECT_TRUE(matrixToEuler(order, R).isApprox(a, 1e-9));
    }
    // Gimbal lock: still a valid decomposition.
    const Eigen::Matrix3d G =
        eulerToMatrix(order, Eigen::Vector3d(0.3, std::numbers::pi / 2, -0.4));
    EXPECT_TRUE(eulerToMatrix(order, matrixToEuler(order, G)).isApprox(G, 1e-9));
  }
}

TEST(Bvh, ReadsTheHierarchyAndMotion) {
  const BvhData d = readBvh(fixture("tiny.bvh"));
  ASSERT_EQ(d.joints.size(), 2u);
  EXPECT_EQ(d.joints[1].name, "L5");
  EXPECT_EQ(d.joints[1].parent, 0);
  EXPECT_EQ(d.joints[1].line, 6);
  ASSERT_TRUE(d.joints[1].endSite.has_value());
  EXPECT_EQ(d.numChannels, 9);
  EXPECT_EQ(d.numFrames(), 3u);
  EXPECT_DOUBLE_EQ(d.frameTime, 0.1);
  std::vector<SE3> g;
  d.globalTransforms(2, g);
  EXPECT_TRUE(g[1].rotation().isApprox(rotZ(20 * kDeg), 1e-12));
  EXPECT_TRUE(g[1].translation().isApprox(Eigen::Vector3d(0, 0, 1.0), 1e-12));
}

// A CMU-like skeleton (Hips, Spine, LeftUpLeg, ...; Y up, centimetres, ZXY order, T-pose arms)
// read through its mapping; the expected poses are worked out by hand in the comments.
TEST(Bvh, DifferentSkeletonThroughItsMapping) {
  const BvhData d = readBvh(fixture("cmu_like.bvh"));
  const BvhMapping map = loadBvhMapping(fixture("cmu_like.mapping.yaml"));
  const HumanMotion m = toHumanMotion(d, map, "cmu_like");
  ASSERT_EQ(m.frames().size(), 3u);
  EXPECT_NEAR(m.frameRate(), 30.0, 1e-3);
  const HumanFrame& f0 = m.frames()[0];
  EXPECT_FALSE(f0.has(Segment::L3));  // not mapped
  EXPECT_FALSE(f0.has(Segment::LeftToe));
  // Frame 0: Hips at (0, 93, 0) cm, Y up -> world (0, 0, 0.93).
  EXPECT_TRUE(f0.pose(Segment::Pelvis).translation().isApprox(Eigen::Vector3d(0, 0, 0.93), 1e-12));
  EXPECT_TRUE(f0.pose(Segment::Pelvis).rotation().isIdentity(1e-12));
  // Left shoulder: Spine (0,10,0) + Spine1 (0,29,0) + LeftArm (19,11,0) cm = file (19, 50, 0)
  // above the hips; file x (left) is world y, file y (up) is world z.
  EXPECT_TRUE(
      f0.pose(Segment::LeftUpperArm).translation().isApprox(Eigen::Vector3d(0, 0.19, 1.43), 1e-12));
  EXPECT_TRUE(
      f0.pose(Segment::LeftForeArm).translation().isApprox(Eigen::Vector3d(0, 0.49, 1.43), 1e-12));
  // T-pose arm: the mapping's offset rotates the N-pose frame by +90 degrees about x, so the
  // arm's -z axis (toward the elbow) points to the left (+y).
  EXPECT_TRUE(
      f0.pose(Segment::LeftUpperArm).rotation().isApprox(rotX(std::numbers::pi / 2), 1e-12));
  EXPECT_TRUE((-f0.pose(Segment::LeftUpperArm).rotation().col(2))
                  .isApprox(Eigen::Vector3d::UnitY(), 1e-12));

  // Frame 1: Hips at file (10, 90, 20) cm -> world (0.20, 0.10, 0.90); Yrotation 90 about the
  // file's up axis is Rz(90) in the world. The left hip offset (8.5, 0, 0) cm is world
  // (0, 0.085, 0), turned by Rz(90) to (-0.085, 0, 0): hip (0.115, 0.10, 0.90); the knee is
  // 0.43 below it. LeftLeg Xrotation 30 turns about the file x = world y: the knee frame is
  // Rz(90) Ry(30), and the ankle is knee + Rz(90) Ry(30) (0, 0, -0.43)
  // = knee + Rz(90) (-0.215, 0, -0.372391) = knee + (0, -0.215, -0.372391).
  const HumanFrame& f1 = m.frames()[1];
  EXPECT_TRUE(
      f1.pose(Segment::Pelvis).translation().isApprox(Eigen::Vector3d(0.20, 0.10, 0.90), 1e-12));
  EXPECT_TRUE(f1.pose(Segment::Pelvis).rotation().isApprox(rotZ(std::numbers::pi / 2), 1e-12));
  EXPECT_TRUE(f1.pose(Segment::LeftUpperLeg)
                  .translation()
                  .isApprox(Eigen::Vector3d(0.115, 0.10, 0.90), 1e-12));
  EXPECT_TRUE(f1.pose(Segment::LeftLowerLeg)
                  .translation()
                  .isApprox(Eigen::Vector3d(0.115, 0.10, 0.47), 1e-12));
  EXPECT_TRUE(f1.pose(Segment::LeftLowerLeg)
                  .rotation()
                  .isApprox(rotZ(std::numbers::pi / 2) * rotY(30 * kDeg), 1e-12));
  EXPECT_TRUE((f1.pose(Segment::LeftFoot).translation() -
               Eigen::Vector3d(0.115, -0.115, 0.47 - 0.43 * std::cos(30 * kDeg)))
                  .norm() < 1e-12);

  // Frame 2: Zrotation 10, Xrotation 20, Yrotation 30 in ZXY order is Rz Rx Ry about the file
  // axes, i.e. Rx(10) Ry(20) Rz(30) about the world's (file z, x, y = world x, y, z).
  const HumanFrame& f2 = m.frames()[2];
  EXPECT_TRUE(f2.pose(Segment::Pelvis)
                  .rotation()
                  .isApprox(rotX(10 * kDeg) * rotY(20 * kDeg) * rotZ(30 * kDeg), 1e-12));
}

TEST(Bvh, MappingErrorsAreLocated) {
  const BvhData d = readBvh(fixture("cmu_like.bvh"));
  const auto bad = [&](const std::string& yaml) {
    return messageOf<ConfigError>(
        [&] { toHumanMotion(d, parseBvhMapping(ConfigNode::loadString(yaml, "map.yaml")), "x"); });
  };
  std::string msg = bad("up_axis: y\nsegments:\n  Pelvis: Hips\n  LeftUpperArm: LArm\n");
  EXPECT_NE(msg.find("map.yaml:4"), std::string::npos) << msg;
  EXPECT_NE(msg.find("LArm"), std::string::npos) << msg;
  msg = bad("segments:\n  Hips: Hips\n");
  EXPECT_NE(msg.find("map.yaml:2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown segment"), std::string::npos) << msg;
  msg = bad("up_axis: x\nsegments: {Pelvis: Hips}\n");
  EXPECT_NE(msg.find("map.yaml:1"), std::string::npos) << msg;
  msg = bad("units: inch\nsegments: {Pelvis: Hips}\n");
  EXPECT_NE(msg.find("map.yaml:1"), std::string::npos) << msg;
  msg = bad("segments: {Pelvis: {joint: Hips, rpy: [0, 0]}}\n");
  EXPECT_NE(msg.find("map.yaml:1"), std::string::npos) << msg;
  msg = bad("segmants: {Pelvis: Hips}\n");
  EXPECT_NE(msg.find("unknown key"), std::string::npos) << msg;
}

struct Malformed {
  const char* file;
  int line;
  const char* what;  // part of the message
};

class MalformedBvh : public ::testing::TestWithParam<Malformed> {};

TEST_P(MalformedBvh, IsADataErrorNamingFileAndLine) {
  const Malformed& c = GetParam();
  const std::string path = fixture(c.file).string();
  const std::string msg = messageOf<DataError>([&] { readBvh(path); });
  EXPECT_NE(msg.find(path + ":" + std::to_string(c.line) + ":"), std::string::npos) << msg;
  EXPECT_NE(msg.find(c.what), std::string::npos) << msg;
}

// Each fixture is tiny.bvh with one defect (fixtures/README.md).
INSTANTIATE_TEST_SUITE_P(
    Fixtures, MalformedBvh,
    ::testing::Values(Malformed{"bad_hierarchy.bvh", 7, "expected '{' after 'L5', got 'OFFSET'"},
                      Malformed{"unbalanced_braces.bvh", 15, "got 'MOTION'"},
                      Malformed{"unknown_keyword.bvh", 9, "got 'CHANNELZ'"},
                      Malformed{"bad_channel_count.bvh", 9, "3 or 6"},
                      Malformed{"wrong_value_count.bvh", 20, "frame 1 has 8 values, expected 9"},
                      Malformed{"nan_value.bvh", 21, "expected a finite number"},
                      Malformed{"truncated.bvh", 22, "ends after 3 frames, expected 4"},
                      Malformed{"bad_frame_time.bvh", 18, "expected a positive number"}),
    [](const auto& info) {
      std::string n = info.param.file;
      return n.substr(0, n.find('.'));
    });

TEST(Bvh, NanInAStreamIsADataErrorThroughThePlugin) {
  const std::string yaml = "type: bvh\nfile: " + fixture("nan_value.bvh").string() + "\n";
  const std::string msg = messageOf<DataError>([&] { createSource(yaml); });
  EXPECT_NE(msg.find("nan_value.bvh:21"), std::string::npos) << msg;
}

TEST(Bvh, PluginPlaysAWindowAtASpeed) {
  const std::string yaml =
      "type: bvh\nfile: " + fixture("tiny.bvh").string() + "\nstart: 0.1\nend: 0.2\nspeed: 0.5\n";
  auto source = createSource(yaml);
  EXPECT_DOUBLE_EQ(source->info().frameRate, 5.0);
  EXPECT_DOUBLE_EQ(streamTime(source->info(), 0.2), 0.2);
  const HumanMotion m = readAll(*source);
  ASSERT_EQ(m.frames().size(), 2u);
  EXPECT_NEAR(m.frames()[0].time, 0.0, 1e-12);
  EXPECT_NEAR(m.frames()[1].time, 0.2, 1e-12);
  EXPECT_EQ(m.frames()[0].index, 1);
  // L5 is mapped by the default (Xsens names) mapping: its rotation is frame 1's 10 degrees.
  EXPECT_TRUE(m.frames()[0].pose(Segment::L5).rotation().isApprox(rotZ(10 * kDeg), 1e-12));
  EXPECT_FALSE(m.frames()[0].has(Segment::Head));
  const std::string late = "type: bvh\nfile: " + fixture("tiny.bvh").string() + "\nstart: 3\n";
  const std::string msg = messageOf<ConfigError>([&] { createSource(late); });
  EXPECT_NE(msg.find("test.yaml:3"), std::string::npos) << msg;
  EXPECT_THROW(createSource("type: bvh\n"), ConfigError);  // file is required
}

void expectSameMotion(const HumanMotion& a, const HumanMotion& b, double tol) {
  ASSERT_EQ(a.frames().size(), b.frames().size());
  for (std::size_t i = 0; i < a.frames().size(); ++i) {
    const HumanFrame& fa = a.frames()[i];
    const HumanFrame& fb = b.frames()[i];
    ASSERT_EQ(fa.valid, fb.valid);
    ASSERT_NEAR(fa.time, fb.time, 1e-12);
    for (std::size_t s = 0; s < kNumSegments; ++s) {
      ASSERT_LE((fa.poses[s].translation() - fb.poses[s].translation()).norm(), tol)
          << "frame " << i << " segment " << segmentName(static_cast<Segment>(s));
      ASSERT_LE((fa.poses[s].rotation() - fb.poses[s].rotation()).norm(), tol)
          << "frame " << i << " segment " << segmentName(static_cast<Segment>(s));
    }
  }
}

class ShippedDemo : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedDemo, RoundTripsThroughTheWriter) {
  const auto path = demosDir() / (GetParam() + ".bvh");
  const BvhData raw = readBvh(path);
  const BvhMapping map = loadBvhMapping(demosDir() / "xsens23.mapping.yaml");
  const HumanMotion m = toHumanMotion(raw, map, GetParam());
  ASSERT_GT(m.frames().size(), 100u);
  EXPECT_NEAR(m.frameRate(), 60.0, 1e-9);
  // The raw data prints back to the same values.
  const BvhData again = parseBvh(formatBvh(raw), "again.bvh");
  ASSERT_EQ(again.values.size(), raw.values.size());
  for (std::size_t i = 0; i < raw.values.size(); ++i)
    ASSERT_EQ(again.values[i], raw.values[i]) << i;
  // The human motion written as a new BVH (offsets and Euler angles recomputed) reads back
  // to the same poses.
  const BvhData written = toBvh(m);
  const HumanMotion back =
      toHumanMotion(parseBvh(formatBvh(written), "written.bvh"), xsensBvhMapping(), "back");
  expectSameMotion(m, back, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Demos, ShippedDemo,
                         ::testing::Values("box_lift", "door_open", "bag_retrieval"));

}  // namespace
}  // namespace mrqp

namespace mrqp {
namespace {

// A few thousand nested JOINTs overflowed the stack of the recursive parser.
TEST(Bvh, DeepHierarchyIsRefusedWithTheJointAndLine) {
  std::string text =
      "HIERARCHY\nROOT r\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xrotation Yrotation Zrotation\n";
  for (int i = 0; i < 5000; ++i)
    text +=
        fmt::format("JOINT j{}\n{{\nOFFSET 0 0 1\nCHANNELS 3 Xrotation Yrotation Zrotation\n", i);
  const std::string e = testing::messageOf<DataError>([&] { parseBvh(text, "deep.bvh"); });
  EXPECT_NE(e.find("deep.bvh:"), std::string::npos) << e;
  EXPECT_NE(e.find("joint 'j255' is nested 257 levels deep"), std::string::npos) << e;
}

// A frame count the file cannot hold is refused on its line before anything is allocated.
TEST(Bvh, FrameCountBeyondTheFileIsRefusedOnItsLine) {
  const std::string head =
      "HIERARCHY\nROOT r\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xrotation Yrotation Zrotation\n"
      "  End Site\n  {\n    OFFSET 0 0 1\n  }\n}\nMOTION\nFrames: ";
  for (const std::string frames : {"99999999999999", "1e300"}) {
    const std::string e = testing::messageOf<DataError>(
        [&] { parseBvh(head + frames + "\nFrame Time: 0.01\n0 0 0\n", "huge.bvh"); });
    EXPECT_NE(e.find("huge.bvh:12: 'Frames: " + frames + "' declares more frames"),
              std::string::npos)
        << e;
  }
}

}  // namespace
}  // namespace mrqp
