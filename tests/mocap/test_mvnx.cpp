// Xsens MVNX: the real export in ../shared (skipped without it), and located errors.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>

#include "mocap_test_util.hpp"
#include "mrqp/mocap/mvnx.hpp"
#include "test_models.hpp"

namespace mrqp {
namespace {

using testing::createSource;
using testing::messageOf;

std::filesystem::path meri() {
  return std::filesystem::path(MRQP_SHARED_DIR) / "data/mocap/xsens/Meri-020.mvnx";
}

TEST(Mvnx, RealExportLoads) {
  if (!std::filesystem::exists(meri())) GTEST_SKIP() << mrqp::testing::sharedDataSkipReason();
  const MvnxData d = readMvnx(meri());
  EXPECT_EQ(d.version, 3);
  EXPECT_DOUBLE_EQ(d.frameRate, 240.0);
  ASSERT_EQ(d.segments.size(), 23u);
  for (const MvnxSegment& s : d.segments) EXPECT_TRUE(s.segment.has_value()) << s.label;
  EXPECT_EQ(d.motion.frames().size(), 4u);
  EXPECT_NEAR(d.motion.duration(), 3.0 / 240.0, 1e-12);
  EXPECT_TRUE(d.calibration.count("npose"));
  EXPECT_TRUE(d.calibration.count("tpose"));
  // Named points in segment frames, e.g. the right hip joint in the pelvis.
  bool hip = false;
  for (const auto& [label, p] : d.segments[0].points)
    if (label == "jRightHip") hip = std::abs(p.y() + 0.079215) < 1e-9;
  EXPECT_TRUE(hip);

  for (std::size_t i = 0; i < d.motion.frames().size(); ++i) {
    const HumanFrame& f = d.motion.frames()[i];
    ASSERT_TRUE(f.valid.all());
    const double pelvis = f.pose(Segment::Pelvis).translation().z();
    EXPECT_GT(pelvis, 0.8);
    EXPECT_LT(pelvis, 1.05);
    // The human CoM: a little above the pelvis, horizontally between the feet.
    const Eigen::Vector3d com = humanCenterOfMass(f);
    EXPECT_GT(com.z(), pelvis - 0.05);
    EXPECT_LT(com.z(), pelvis + 0.15);
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e9), hi = Eigen::Vector2d::Constant(-1e9);
    for (Segment s : {Segment::LeftFoot, Segment::RightFoot, Segment::LeftToe, Segment::RightToe}) {
      lo = lo.cwiseMin(f.pose(s).translation().head<2>());
      hi = hi.cwiseMax(f.pose(s).translation().head<2>());
    }
    EXPECT_TRUE((com.head<2>().array() > lo.array() - 0.05).all()) << com.transpose();
    EXPECT_TRUE((com.head<2>().array() < hi.array() + 0.05).all()) << com.transpose();
    // MVN exports its own CoM estimate: ours, from de Leva's table, agrees within a few cm.
    ASSERT_TRUE(d.centerOfMass[i].has_value());
    std::cout << "frame " << i << ": CoM " << com.transpose() << ", MVN's "
              << d.centerOfMass[i]->transpose() << ", difference "
              << (com - *d.centerOfMass[i]).norm() << " m\n";
    EXPECT_LT((com - *d.centerOfMass[i]).norm(), 0.04)
        << com.transpose() << " vs MVN " << d.centerOfMass[i]->transpose();
  }
}

TEST(Mvnx, RealExportThroughThePlugin) {
  if (!std::filesystem::exists(meri())) GTEST_SKIP() << mrqp::testing::sharedDataSkipReason();
  auto source = createSource("type: mvnx\nfile: " + meri().string() + "\n");
  EXPECT_DOUBLE_EQ(source->info().frameRate, 240.0);
  EXPECT_EQ(readAll(*source).frames().size(), 4u);
}

// A small MVNX document: Pelvis and a prop, frames as given.
std::string mvnx(const std::string& frames) {
  return fmt::format(R"(<?xml version="1.0" encoding="UTF-8"?>
<mvnx version="4">
  <subject label="test" frameRate="100" segmentCount="2">
    <segments>
      <segment label="Pelvis" id="1"/>
      <segment label="Prop1" id="2"/>
    </segments>
    <frames segmentCount="2">
{}
    </frames>
  </subject>
</mvnx>
)",
                     frames);
}
const char* kIdentity = R"(      <frame time="0" index="-1" type="identity">
        <orientation>1 0 0 0 1 0 0 0</orientation>
        <position>0 0 0 0 0 0</position>
      </frame>)";
const char* kFrame0 = R"(      <frame time="0" index="0" type="normal">
        <orientation>1 0 0 0 1 0 0 0</orientation>
        <position>0 0 0.9 1 1 1</position>
      </frame>)";
const char* kFrame1 = R"(      <frame time="10" index="1" type="normal">
        <orientation>0.7071068 0 0 0.7071068 1 0 0 0</orientation>
        <position>0.1 0 0.9 1 1 1</position>
      </frame>)";

std::filesystem::path writeTemp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p;
}

TEST(Mvnx, SmallDocumentWithPropsAndCalibration) {
  const MvnxData d =
      parseMvnx(mvnx(std::string(kIdentity) + "\n" + kFrame0 + "\n" + kFrame1), "small.mvnx");
  EXPECT_EQ(d.version, 4);
  ASSERT_EQ(d.segments.size(), 2u);
  EXPECT_FALSE(d.segments[1].segment.has_value());  // a prop: kept in the layout, not a segment
  ASSERT_EQ(d.motion.frames().size(), 2u);
  EXPECT_TRUE(d.calibration.count("identity"));
  const HumanFrame& f1 = d.motion.frames()[1];
  EXPECT_NEAR(f1.time, 0.01, 1e-12);
  EXPECT_TRUE(f1.has(Segment::Pelvis));
  EXPECT_FALSE(f1.has(Segment::Head));
  EXPECT_TRUE(
      f1.pose(Segment::Pelvis)
          .rotation()
          .isApprox(
              Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
              1e-6));
  EXPECT_TRUE(f1.pose(Segment::Pelvis).translation().isApprox(Eigen::Vector3d(0.1, 0, 0.9)));
}

TEST(Mvnx, MalformedXmlIsADataErrorWithItsLine) {
  // Line 12 closes <frames> while the <frame> of line 9 is still open.
  const std::string broken = mvnx(R"(      <frame time="0" index="0" type="normal">
        <orientation>1 0 0 0 1 0 0 0</orientation>
        <position>0 0 0.9 1 1 1</position>)");
  const auto path = writeTemp("mrqp_broken.mvnx", broken);
  std::string msg = messageOf<DataError>([&] { readMvnx(path); });
  EXPECT_NE(msg.find(path.string() + ":"), std::string::npos) << msg;
  EXPECT_NE(msg.find("malformed XML"), std::string::npos) << msg;
  // TinyXML stops at the end tag that does not match.
  EXPECT_NE(msg.find(path.string() + ":12:"), std::string::npos) << msg;
  // Through the plugin too.
  msg = messageOf<DataError>([&] { createSource("type: mvnx\nfile: " + path.string() + "\n"); });
  EXPECT_NE(msg.find("malformed XML"), std::string::npos) << msg;
}

TEST(Mvnx, WrongValueCountsAndNonFiniteValuesAreLocated) {
  // <position> of frame 0 is on line 11 and lacks a value.
  std::string msg = messageOf<DataError>([] {
    parseMvnx(mvnx(R"(      <frame time="0" index="0" type="normal">
        <orientation>1 0 0 0 1 0 0 0</orientation>
        <position>0 0 0.9 1 1</position>
      </frame>)"),
              "count.mvnx");
  });
  EXPECT_NE(msg.find("count.mvnx:11:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("has 5 values, expected 6"), std::string::npos) << msg;
  msg = messageOf<DataError>([] {
    parseMvnx(mvnx(R"(      <frame time="0" index="0" type="normal">
        <orientation>1 0 0 0 1 0 0 0</orientation>
        <position>0 0 nan 1 1 1</position>
      </frame>)"),
              "nan.mvnx");
  });
  EXPECT_NE(msg.find("nan.mvnx:11:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("finite"), std::string::npos) << msg;
  msg = messageOf<DataError>([] { parseMvnx("<mvnx><subject/></mvnx>", "empty.mvnx"); });
  EXPECT_NE(msg.find("empty.mvnx:1:"), std::string::npos) << msg;
}

}  // namespace
}  // namespace mrqp
