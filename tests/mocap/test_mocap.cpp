// The human motion model: segments, interpolation, centre of mass, the kinematic human and
// its IK, the synthetic source, and the non-finite checks every source relies on.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <set>
#include <string_view>

#include "allocation_counter.hpp"
#include "mocap_test_util.hpp"
#include "mrqp/demo_gen/demonstrations.hpp"
#include "mrqp/demo_gen/human_poser.hpp"
#include "mrqp/demo_gen/track.hpp"
#include "mrqp/mocap/mocap_source.hpp"

namespace mrqp {
namespace {

using demo_gen::demoNames;
using demo_gen::HumanPose;
using demo_gen::HumanPoser;
using demo_gen::makeDemoScript;
using demo_gen::PostureGoal;
using demo_gen::sampleDemo;
using demo_gen::Side;
using demo_gen::Track;
using testing::createSource;
using testing::messageOf;

TEST(Segments, NamesRoundTripAndTreeIsConsistent) {
  EXPECT_STREQ(segmentName(Segment::RightUpperArm), "RightUpperArm");
  EXPECT_EQ(segmentFromName("LeftToe"), Segment::LeftToe);
  EXPECT_FALSE(segmentFromName("Hips").has_value());
  for (Segment s : allSegments()) {
    EXPECT_EQ(segmentFromName(segmentName(s)), s);
    // Parents come before children in MVNX order (the FK and the BVH writer rely on it).
    if (auto p = segmentParent(s)) {
      EXPECT_LT(static_cast<int>(*p), static_cast<int>(s));
    }
  }
  EXPECT_FALSE(segmentParent(Segment::Pelvis).has_value());
}

HumanFrame frameAt(double t, const Eigen::Vector3d& p, double yaw) {
  HumanFrame f;
  f.time = t;
  for (Segment s : allSegments()) {
    f.poses[static_cast<std::size_t>(s)] = SE3(rpyToMatrix(Eigen::Vector3d(0, 0, yaw)), p);
    f.valid.set(static_cast<std::size_t>(s));
  }
  return f;
}

TEST(HumanMotion, SampleInterpolatesAndClamps) {
  HumanMotion m("m", 10, {frameAt(0.0, {0, 0, 0}, 0.0), frameAt(1.0, {1, 2, 3}, 1.0)});
  EXPECT_DOUBLE_EQ(m.duration(), 1.0);
  HumanFrame out;
  m.sample(0.25, out);
  EXPECT_TRUE(
      out.pose(Segment::Head).translation().isApprox(Eigen::Vector3d(0.25, 0.5, 0.75), 1e-12));
  EXPECT_NEAR(matrixToRpy(out.pose(Segment::Head).rotation()).z(), 0.25, 1e-12);  // slerp
  EXPECT_DOUBLE_EQ(out.time, 0.25);
  m.sample(-5, out);
  EXPECT_TRUE(out.pose(Segment::Pelvis).translation().isZero());
  m.sample(7, out);
  EXPECT_TRUE(out.pose(Segment::Pelvis).translation().isApprox(Eigen::Vector3d(1, 2, 3)));
}

TEST(HumanMotion, SampleDoesNotAllocate) {
  const HumanMotion m = sampleDemo(*makeDemoScript("wave"), 30);
  HumanFrame out;
  m.sample(0.5, out);
  testing::AllocationCounter counter;
  for (int i = 0; i < 1000; ++i) m.sample(-1.0 + 0.013 * i, out);
  EXPECT_EQ(counter.count(), 0);
}

TEST(HumanMotion, RejectsNonFiniteFramesAndUnorderedTimes) {
  HumanFrame bad = frameAt(1.0, {0, 0, 0}, 0.0);
  bad.poses[3].translation().y() = std::numeric_limits<double>::quiet_NaN();
  const std::string msg = messageOf<DataError>([&] {
    HumanMotion("walk", 60, {frameAt(0, {0, 0, 0}, 0), bad});
  });
  EXPECT_NE(msg.find("walk"), std::string::npos) << msg;
  EXPECT_NE(msg.find("T12"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not finite"), std::string::npos) << msg;
  EXPECT_THROW(HumanMotion("m", 60, {frameAt(1, {0, 0, 0}, 0), frameAt(1, {0, 0, 0}, 0)}),
               DataError);
  EXPECT_THROW(checkFrameFinite(bad, "stream"), DataError);
}

TEST(HumanCom, StandingNPoseIsAtStandardHeightBetweenTheFeet) {
  const HumanPoser model;
  HumanFrame f;
  model.forwardKinematics(model.nPose(), f);
  const Eigen::Vector3d com = humanCenterOfMass(f);
  const double height = model.dimensions().height;
  EXPECT_GT(com.z() / height, 0.55);
  EXPECT_LT(com.z() / height, 0.58);
  const Eigen::Vector3d left = f.pose(Segment::LeftFoot).translation();
  const Eigen::Vector3d right = f.pose(Segment::RightFoot).translation();
  EXPECT_GT(com.y(), right.y());
  EXPECT_LT(com.y(), left.y());
  EXPECT_NEAR(com.y(), 0.0, 1e-9);  // symmetric
  const auto& d = model.dimensions();
  EXPECT_GT(com.x(), left.x() + d.ankleToHeel.x());                       // in front of the heels
  EXPECT_LT(com.x(), left.x() + d.ankleToBall.x() + d.ballToToeTip.x());  // behind the toes
}

TEST(HumanCom, TableCoversTheWholeBodyAndMissingSegmentsRenormalize) {
  // Every body part once (the whole-trunk row is the fallback of the three trunk rows),
  // limbs twice: the fractions add up to the whole body.
  const std::set<std::string_view> bilateral{"Upper arm", "Forearm", "Hand",
                                             "Thigh",     "Shank",   "Foot"};
  double mass = 0;
  for (const auto& row : anthropometricTable())
    if (std::string_view(row.name) != "Trunk")
      mass += row.massFraction * (bilateral.count(row.name) ? 2 : 1);
  EXPECT_NEAR(mass, 1.0, 1e-9);
  const HumanPoser model;
  HumanFrame f;
  model.forwardKinematics(model.nPose(), f);
  HumanFrame legsOnly = f;
  legsOnly.valid.reset();
  for (Segment s : {Segment::LeftUpperLeg, Segment::LeftLowerLeg, Segment::LeftFoot})
    legsOnly.valid.set(static_cast<std::size_t>(s));
  // Thigh, shank and foot of one leg: their CoM lies on that leg, below the hip.
  const Eigen::Vector3d c = humanCenterOfMass(legsOnly);
  EXPECT_NEAR(c.y(), model.dimensions().hipHalfWidth, 0.02);
  EXPECT_LT(c.z(), model.dimensions().hipHeight);
  HumanFrame none = f;
  none.valid.reset();
  EXPECT_THROW(humanCenterOfMass(none), DataError);
}

TEST(HumanModel, LegAndArmIkReachTheirTargetsExactly) {
  const HumanPoser model;
  HumanPose pose = model.nPose();
  pose.pelvis.translation() = Eigen::Vector3d(-0.1, 0.02, 0.6);
  pose.pelvis.rotation() = rpyToMatrix(Eigen::Vector3d(0.05, 0.3, 0.1));
  const SE3 foot(rpyToMatrix(Eigen::Vector3d(0, 0, 0.2)), Eigen::Vector3d(0.05, 0.1, 0.07));
  EXPECT_EQ(model.solveLeg(Side::Left, pose, foot), 0.0);
  HumanFrame f;
  model.forwardKinematics(pose, f);
  EXPECT_TRUE(f.pose(Segment::LeftFoot).isApprox(foot, 1e-9));
  // The knee flexes forward: the knee is in front of the hip-ankle line.
  const Eigen::Vector3d hip = f.pose(Segment::LeftUpperLeg).translation();
  const Eigen::Vector3d knee = f.pose(Segment::LeftLowerLeg).translation();
  EXPECT_GT((knee - 0.5 * (hip + foot.translation())).dot(foot.rotation().col(0)), 0.05);

  const SE3 wrist(rpyToMatrix(Eigen::Vector3d(0.3, -1.0, 0.2)), Eigen::Vector3d(0.3, -0.3, 0.9));
  EXPECT_EQ(model.solveArm(Side::Right, pose, f, wrist), 0.0);
  model.forwardKinematics(pose, f);
  EXPECT_TRUE(f.pose(Segment::RightHand).isApprox(wrist, 1e-9));
  // Out of reach: the residual says by how much.
  const SE3 far(Eigen::Matrix3d::Identity(), Eigen::Vector3d(2, 0, 0.6));
  EXPECT_GT(model.solveLeg(Side::Right, pose, far), 1.0);
}

TEST(HumanModel, PostureSolverBalancesTheCentreOfMass) {
  const HumanPoser model;
  PostureGoal g;
  g.pelvis = SE3(rpyToMatrix(Eigen::Vector3d(0, 0.4, 0)), Eigen::Vector3d(0, 0, 0.85));
  g.trunk = Eigen::Vector3d(0, 0.5, 0);
  g.feet = {model.standingFoot(Side::Left), model.standingFoot(Side::Right)};
  g.comTarget = Eigen::Vector2d(0.06, 0.03);
  HumanPose pose;
  HumanFrame f;
  model.solve(g, pose, f);
  EXPECT_TRUE(humanCenterOfMass(f).head<2>().isApprox(*g.comTarget, 1e-6));
  EXPECT_TRUE(f.pose(Segment::RightFoot).isApprox(g.feet[1], 1e-9));
  // Feet too far apart for the legs: an error, never a silently wrong posture.
  g.feet[0].translation().y() = 1.5;
  EXPECT_THROW(model.solve(g, pose, f), Error);
}

TEST(Track, MinimumJerkBetweenKeysAndHeldOutside) {
  Track t;
  t.key(1.0, Eigen::VectorXd::Constant(1, 0.0)).key(3.0, Eigen::VectorXd::Constant(1, 2.0));
  EXPECT_DOUBLE_EQ(t.at(0.0)[0], 0.0);
  EXPECT_DOUBLE_EQ(t.at(2.0)[0], 1.0);  // symmetric profile
  EXPECT_DOUBLE_EQ(t.at(9.0)[0], 2.0);
  EXPECT_NEAR(t.at(1.001)[0], 0.0, 1e-7);  // starts with zero velocity
  EXPECT_THROW(t.key(2.0, Eigen::VectorXd::Constant(1, 0.0)), Error);
}

TEST(Synthetic, ProducesFramesAtTheRequestedRate) {
  auto source = createSource("type: synthetic\ndemo: wave\nduration: 2\nrate: 50\n");
  EXPECT_FALSE(source->isLive());
  EXPECT_DOUBLE_EQ(source->info().frameRate, 50.0);
  const HumanMotion m = readAll(*source);
  ASSERT_EQ(m.frames().size(), 101u);
  for (std::size_t i = 0; i < m.frames().size(); ++i) {
    EXPECT_NEAR(m.frames()[i].time, 0.02 * static_cast<double>(i), 1e-12);
    EXPECT_TRUE(m.frames()[i].valid.all());
  }
  // The waving hand moves.
  EXPECT_GT((m.frames()[100].pose(Segment::RightHand).translation() -
             m.frames()[0].pose(Segment::RightHand).translation())
                .norm(),
            0.3);
}

TEST(Synthetic, EveryBuiltInDemoStreams) {
  for (const std::string& name : demoNames()) {
    auto source = createSource("type: synthetic\ndemo: " + name + "\nrate: 5\n");
    const HumanMotion m = readAll(*source);
    EXPECT_NEAR(m.duration(), makeDemoScript(name)->duration(), 0.2 + 1e-9) << name;
  }
}

TEST(Synthetic, UnknownDemoIsAConfigErrorWithItsLine) {
  const std::string msg =
      messageOf<ConfigError>([] { createSource("type: synthetic\ndemo: moonwalk\n"); });
  EXPECT_NE(msg.find("test.yaml:2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("moonwalk"), std::string::npos) << msg;
  EXPECT_NE(msg.find("box_lift"), std::string::npos) << msg;  // lists the known ones
  EXPECT_THROW(createSource("type: synthetic\nrate: -1\n"), ConfigError);
  EXPECT_THROW(createSource("type: synthetic\nspeed: 2\n"), ConfigError);  // unknown key
}

}  // namespace
}  // namespace mrqp
