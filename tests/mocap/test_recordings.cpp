// Recordings nobody here wrote: mappings by calibration frame, heading and floor from the
// recording, mappings proposed from a rig's joint names, and clear errors where a wrong
// mapping used to give frames with no segment or no contact at all. The CMU recordings of
// ../shared/data/mocap/cmu are used when present.

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "mocap_test_util.hpp"
#include "mrqp/mocap/bvh.hpp"
#include "mrqp/mocap/demo_scene.hpp"
#include "mrqp/mocap/event_detector.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

using ::testing::AllOf;
using testing::demosDir;
using testing::fixture;
using ::testing::HasSubstr;
using testing::messageOf;

BvhMapping mappingOf(const std::string& yaml) {
  return parseBvhMapping(ConfigNode::loadString(yaml, "mapping.yaml"));
}

// The fixture's mapping without its hand-written arm rotations.
std::string namesOnly(const std::string& extra) {
  return "up_axis: y\nunits: cm\n" + extra +
         "segments:\n  Pelvis: Hips\n  L5: Spine\n  T8: Spine1\n  Neck: Neck\n  Head: Head\n"
         "  LeftUpperArm: LeftArm\n  LeftForeArm: LeftForeArm\n  LeftHand: LeftHand\n"
         "  RightUpperArm: RightArm\n  RightForeArm: RightForeArm\n  RightHand: RightHand\n"
         "  LeftUpperLeg: LeftUpLeg\n  LeftLowerLeg: LeftLeg\n  LeftFoot: LeftFoot\n"
         "  RightUpperLeg: RightUpLeg\n  RightLowerLeg: RightLeg\n  RightFoot: RightFoot\n";
}

void expectSamePoses(const HumanMotion& a, const HumanMotion& b, double tol) {
  ASSERT_EQ(a.frames().size(), b.frames().size());
  for (std::size_t i = 0; i < a.frames().size(); ++i)
    for (Segment s : allSegments()) {
      ASSERT_EQ(a.frames()[i].has(s), b.frames()[i].has(s)) << segmentName(s);
      if (!a.frames()[i].has(s)) continue;
      const SE3 &p = a.frames()[i].pose(s), &q = b.frames()[i].pose(s);
      EXPECT_LE((p.translation() - q.translation()).norm(), tol) << segmentName(s) << " " << i;
      EXPECT_LE((p.rotation() - q.rotation()).norm(), tol) << segmentName(s) << " " << i;
    }
}

// The fixture's zero pose (its frame 0) is a T-pose: calibrated on it, the names-only mapping
// gives the arm rotations its hand-written mapping has, on every frame.
TEST(Recordings, TPoseCalibrationFrameGivesTheHandWrittenOffsets) {
  const BvhData d = readBvh(fixture("cmu_like.bvh"));
  const HumanMotion written =
      toHumanMotion(d, loadBvhMapping(fixture("cmu_like.mapping.yaml")), "a");
  const HumanMotion calibrated =
      toHumanMotion(d, mappingOf(namesOnly("calibration: {frame: 0, pose: t-pose}\n")), "b");
  expectSamePoses(written, calibrated, 1e-9);
  EXPECT_THAT(
      messageOf<ConfigError>([&] {
        toHumanMotion(d, mappingOf(namesOnly("calibration: {frame: 7, pose: n-pose}\n")), "c");
      }),
      AllOf(HasSubstr("mapping.yaml:3"), HasSubstr("calibration frame 7"), HasSubstr("3 frames")));
}

// A heading turns the whole motion about the vertical: every pose is Rz(h) times the
// unturned one (the joints' rotations are not conjugated by it).
TEST(Recordings, HeadingTurnsPositionsAndOrientationsAlike) {
  const BvhData d = readBvh(fixture("cmu_like.bvh"));
  const HumanMotion plain = toHumanMotion(d, loadBvhMapping(fixture("cmu_like.mapping.yaml")), "a");
  BvhMapping turned = loadBvhMapping(fixture("cmu_like.mapping.yaml"));
  turned.heading = 0.7;
  const HumanMotion m = toHumanMotion(d, turned, "b");
  const SE3 H(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
              Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < m.frames().size(); ++i)
    for (Segment s : allSegments()) {
      if (!m.frames()[i].has(s)) continue;
      const SE3 expected = H * plain.frames()[i].pose(s);
      EXPECT_LE((m.frames()[i].pose(s).translation() - expected.translation()).norm(), 1e-12);
      EXPECT_LE((m.frames()[i].pose(s).rotation() - expected.rotation()).norm(), 1e-12)
          << segmentName(s);
    }
}

// A demonstration turned and lifted (as a recording's actor faces anywhere and its floor is
// anywhere) comes back facing +x on the floor with `heading: auto` and `floor: auto`.
TEST(Recordings, AutomaticHeadingAndFloorUndoATurnAndALift) {
  const BvhData demo = readBvh(demosDir() / "box_lift.bvh");
  const BvhMapping identity = loadBvhMapping(demosDir() / "xsens23.mapping.yaml");
  const HumanMotion original = toHumanMotion(demo, identity, "demo");
  // Turned by 1.1 rad about z and lifted 0.25 m, written back as a BVH.
  BvhMapping turn = identity;
  turn.heading = 1.1;
  const HumanMotion turned = toHumanMotion(demo, turn, "turned");
  std::array<std::optional<Eigen::Vector3d>, kNumSegments> ends{};
  std::vector<HumanFrame> frames = turned.frames();
  for (HumanFrame& f : frames)
    for (Segment s : allSegments())
      f.poses[static_cast<std::size_t>(s)] =
          SE3(f.pose(s).rotation(), f.pose(s).translation() + Eigen::Vector3d(0, 0, 0.25));
  const BvhData moved =
      toBvh(HumanMotion("lifted", turned.frameRate(), frames), ends,
            {BvhChannel::Zrotation, BvhChannel::Xrotation, BvhChannel::Yrotation});
  BvhMapping automatic = identity;
  automatic.autoHeading = true;
  automatic.autoFloor = true;
  const HumanMotion back = toHumanMotion(moved, automatic, "back");
  // The demonstration faces +x at its start to within its hips' line (a few mrad) and its
  // soles rest on z = 0 when standing: the undone motion matches to 5 mm and 0.01 rad.
  expectSamePoses(original, back, 0.01);
  // On the demonstration itself both are (nearly) nothing.
  const HumanMotion same = toHumanMotion(demo, automatic, "same");
  expectSamePoses(original, same, 0.005);
}

// A skeleton of other names than the mapping's used to give frames with no segment (and a
// silent mocap-play); now it is an error naming the file, its joints and the way out.
// Two joints of a rig of its own names.
BvhData otherRig() {
  return parseBvh(
      "HIERARCHY\nROOT CC_Base_Hip\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition "
      "Zposition Zrotation Xrotation Yrotation\n  JOINT CC_Base_L_Thigh\n  {\n    OFFSET 9 0 0\n"
      "    CHANNELS 3 Zrotation Xrotation Yrotation\n    End Site\n    {\n      OFFSET 0 -40 0\n"
      "    }\n  }\n}\nMOTION\nFrames: 1\nFrame Time: 0.01\n0 90 0 0 0 0 0 0 0\n",
      "other_rig.bvh");
}

TEST(Recordings, AFileWithNoMappedJointIsADataErrorWithTheWayOut) {
  const BvhData d = otherRig();
  EXPECT_THAT(
      messageOf<DataError>([&] { toHumanMotion(d, xsensBvhMapping(), "x"); }),
      AllOf(HasSubstr("other_rig.bvh"), HasSubstr("no joint of the file"),
            HasSubstr("CC_Base_Hip, CC_Base_L_Thigh"), HasSubstr("mrqp mapping --propose")));
}

// The project's own files: the proposal recognises the 23 segment names, Z up, metres, the
// N-pose of the first frame, and its mapping gives the same motion as the shipped one: the
// same positions, the trunk's orientations, and the limbs' to the ~10 degrees by which the
// demonstration's first frame differs from a perfect N-pose (calibration takes it for one).
TEST(Recordings, ProposedMappingOfAShippedDemoReproducesIt) {
  const BvhData demo = readBvh(demosDir() / "box_lift.bvh");
  const BvhMappingProposal p = proposeBvhMapping(demo);
  EXPECT_THAT(p.rig, HasSubstr("Xsens"));
  EXPECT_EQ(p.upAxis, "z");
  EXPECT_EQ(p.units, "m");
  EXPECT_EQ(p.pose, "n-pose") << p.why;
  EXPECT_EQ(p.found, 23);
  const HumanMotion proposed = toHumanMotion(demo, mappingOf(p.yaml), "proposed");
  const HumanMotion shipped =
      toHumanMotion(demo, loadBvhMapping(demosDir() / "xsens23.mapping.yaml"), "shipped");
  for (std::size_t i = 0; i < shipped.frames().size(); i += 10)
    for (Segment s : allSegments()) {
      const SE3 &a = shipped.frames()[i].pose(s), &b = proposed.frames()[i].pose(s);
      EXPECT_LE((a.translation() - b.translation()).norm(), 0.005) << segmentName(s);
      const bool trunk = s == Segment::Pelvis || s == Segment::L5 || s == Segment::L3 ||
                         s == Segment::T12 || s == Segment::T8 || s == Segment::Neck ||
                         s == Segment::Head;
      EXPECT_LE(Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle(),
                trunk ? 0.03 : 0.25)
          << segmentName(s) << " frame " << i;
    }
  EXPECT_THAT(messageOf<DataError>([&] { proposeBvhMapping(otherRig()); }),
              AllOf(HasSubstr("other_rig.bvh"), HasSubstr("none of the rigs")));
}

// A CMU-named skeleton, Y up, centimetres, whose zero pose (frame 0) is a T-pose: proposed,
// its mapping has the arm rotations of the fixture's hand-written one.
TEST(Recordings, ProposedMappingOfATPoseSkeletonHasItsArmRotations) {
  const BvhData d = readBvh(fixture("cmu_like.bvh"));
  const BvhMappingProposal p = proposeBvhMapping(d);
  EXPECT_THAT(p.rig, HasSubstr("CMU"));
  EXPECT_EQ(p.upAxis, "y");
  EXPECT_EQ(p.units, "cm");
  EXPECT_EQ(p.pose, "t-pose") << p.why;
  BvhMapping proposed = mappingOf(p.yaml);
  proposed.autoFloor = false;  // the fixture's three frames are no standing recording
  const HumanMotion a = toHumanMotion(d, loadBvhMapping(fixture("cmu_like.mapping.yaml")), "a");
  const HumanMotion b = toHumanMotion(d, proposed, "b");
  for (Segment s : {Segment::Pelvis, Segment::LeftUpperArm, Segment::RightForeArm,
                    Segment::LeftHand, Segment::RightUpperLeg, Segment::Head})
    for (std::size_t i = 0; i < 3; ++i)
      EXPECT_LE((a.frames()[i].pose(s).rotation() - b.frames()[i].pose(s).rotation()).norm(), 1e-3)
          << segmentName(s) << " " << i;
}

// --- CMU recordings (../shared/data/mocap/cmu), skipped when absent -------------------------

const fs::path kCmu = fs::path(MRQP_SHARED_DIR) / "data/mocap/cmu";

std::string cmuSkip() {
  return kCmu.lexically_normal().string() +
         " is absent: the CMU recordings are only on a development machine";
}

PluginRegistry& detectors() {
  static PluginRegistry registry;
  static const bool loaded = [] {
    registry.load("event_detector");
    return true;
  }();
  (void)loaded;
  return registry;
}

// The floor-only scene of the CMU recordings (configs/cmu).
DemoScene groundOnly() {
  return loadDemoScene(fs::path(MRQP_SOURCE_DIR) / "configs/cmu/ground.scene.yaml");
}

ContactEventFile detect(const HumanMotion& m) {
  return detectors()
      .createEventDetector(ConfigNode::loadString("type: kinematic\n", "d.yaml"))
      ->detect(m, groundOnly());
}

// The CC_Base rig of the CMU conversions: Y up, centimetres; 002_10 starts standing in an
// N-pose, whose offsets are the rig's; 002_01 starts mid-stride and is said to be no
// calibration pose. Through 002_10's mapping the walk's steps alternate with always a foot
// down, the jump's flight is said with its times, and 002_10 stands on both feet.
TEST(Recordings, CmuRigIsProposedAndItsMotionsGiveTheirContacts) {
  if (!fs::exists(kCmu / "002_10.bvh")) GTEST_SKIP() << cmuSkip();
  const BvhMappingProposal p = proposeBvhMapping(readBvh(kCmu / "002_10.bvh"));
  EXPECT_THAT(p.rig, HasSubstr("CC_Base"));
  EXPECT_EQ(p.upAxis, "y");
  EXPECT_EQ(p.units, "cm");
  EXPECT_EQ(p.pose, "n-pose") << p.why;
  const BvhMappingProposal walk = proposeBvhMapping(readBvh(kCmu / "002_01.bvh"));
  EXPECT_EQ(walk.pose, "");
  EXPECT_THAT(walk.why, HasSubstr("off the vertical"));
  const BvhMapping cc = mappingOf(p.yaml);

  const HumanMotion standing = toHumanMotion(readBvh(kCmu / "002_10.bvh"), cc, "002_10");
  const ContactEventFile stand = detect(standing);
  EXPECT_EQ(stand.initial.size(), 2u);  // both feet, the whole recording
  EXPECT_TRUE(stand.events.empty());

  const ContactEventFile steps = detect(toHumanMotion(readBvh(kCmu / "002_01.bvh"), cc, "walk"));
  int makes = 0;
  std::string last;
  for (const ContactEvent& e : steps.events)
    if (e.type == ContactEventType::Make) {
      EXPECT_NE(e.link, last) << "two makes of one foot in a row at " << e.time;
      last = e.link;
      ++makes;
    }
  EXPECT_GE(makes, 4);  // measured: 5 steps in 2.8 s
  for (const std::string& n : steps.notes) EXPECT_THAT(n, ::testing::Not(HasSubstr("flight")));

  const ContactEventFile jump = detect(toHumanMotion(readBvh(kCmu / "002_04.bvh"), cc, "jump"));
  ASSERT_FALSE(jump.notes.empty());
  EXPECT_THAT(jump.notes.front(), HasSubstr("flight phase from 0.8"));  // measured 0.817-1.683
}

// A mapping that leaves the human off the floor (here lifted a metre) used to give `events:
// []`; the detector now says that nothing touched, and how near the nearest sole came.
TEST(Recordings, NoContactAtAllIsAnErrorSayingHowNearTheSolesCame) {
  const BvhData demo = readBvh(demosDir() / "box_lift.bvh");
  BvhMapping m = loadBvhMapping(demosDir() / "xsens23.mapping.yaml");
  m.floor = -1.0;  // the file's floor a metre below its z = 0: every pose a metre up
  EXPECT_THAT(messageOf<DataError>([&] { detect(toHumanMotion(demo, m, "box_lift")); }),
              AllOf(HasSubstr("no contact found"), HasSubstr("ground"), HasSubstr("mocap-info")));
}

}  // namespace
}  // namespace mrqp
