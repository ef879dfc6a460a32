// The "kinematic" contact-event detector: on the shipped demonstrations it proposes the
// annotated events (same sequence, times within 0.3 s), bad parameters name their key, and
// a foot held in the air proposes nothing.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "mocap_test_util.hpp"
#include "mrqp/demo_gen/demonstrations.hpp"
#include "mrqp/demo_gen/human_poser.hpp"
#include "mrqp/mocap/demo_scene.hpp"
#include "mrqp/mocap/event_detector.hpp"

namespace mrqp {
namespace {

using demo_gen::HumanPose;
using demo_gen::HumanPoser;
using demo_gen::makeDemoScript;
using demo_gen::Side;
using testing::demosDir;
using testing::messageOf;

constexpr double kTolerance = 0.3;  // s

PluginRegistry& detectorRegistry() {
  static PluginRegistry registry;
  static const bool loaded = [] {
    registry.load("event_detector");
    registry.load("mocap_bvh");
    return true;
  }();
  (void)loaded;
  return registry;
}

std::unique_ptr<ContactEventDetector> makeDetector(const std::string& yaml) {
  return detectorRegistry().createEventDetector(ConfigNode::loadString(yaml, "detector.yaml"));
}

// Everything of an event but its time: what must agree with the annotation.
std::string key(const ContactEvent& e) {
  ContactEvent k = e;
  k.time = 0;
  return k.describe();
}

const HumanMotion& demoMotion(const std::string& name) {
  static std::map<std::string, HumanMotion> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  auto source = detectorRegistry().createMocapSource(ConfigNode::loadString(
      fmt::format("type: bvh\nfile: {}\nmapping: {}\n", (demosDir() / (name + ".bvh")).string(),
                  (demosDir() / "xsens23.mapping.yaml").string()),
      "test.yaml"));
  return cache.emplace(name, readAll(*source)).first->second;
}

class DetectShippedDemos : public ::testing::TestWithParam<std::string> {};

TEST_P(DetectShippedDemos, ProposesTheAnnotatedEvents) {
  const std::string name = GetParam();
  const ContactEventFile annotated = loadContactEventFile(demosDir() / (name + ".events.yaml"));
  const DemoScene scene = loadDemoScene(demosDir() / (name + ".scene.yaml"));
  const ContactEventFile detected =
      makeDetector("type: kinematic\n")->detect(demoMotion(name), scene);

  // What the detector proposes is a valid contact-event file.
  EXPECT_NO_THROW(parseContactEvents(
      ConfigNode::loadString(formatContactEvents(detected, "proposed"), "proposed.yaml")));

  std::vector<std::string> wantInitial, gotInitial;
  for (const ContactEvent& e : annotated.initial) wantInitial.push_back(key(e));
  for (const ContactEvent& e : detected.initial) gotInitial.push_back(key(e));
  std::sort(wantInitial.begin(), wantInitial.end());
  std::sort(gotInitial.begin(), gotInitial.end());
  EXPECT_EQ(gotInitial, wantInitial);

  std::string listing;
  for (const ContactEvent& e : detected.events) listing += "\n  " + e.describe();
  ASSERT_EQ(detected.events.size(), annotated.events.size()) << "detected:" << listing;
  // Each annotated event has its own detected event with the same key, near in time; the
  // matched events keep the annotated order except among events annotated at one time.
  std::vector<bool> used(detected.events.size(), false);
  std::vector<std::size_t> match(annotated.events.size());
  double worst = 0;
  for (std::size_t a = 0; a < annotated.events.size(); ++a) {
    const ContactEvent& want = annotated.events[a];
    std::size_t best = detected.events.size();
    for (std::size_t d = 0; d < detected.events.size(); ++d)
      if (!used[d] && key(detected.events[d]) == key(want) &&
          (best == detected.events.size() || std::abs(detected.events[d].time - want.time) <
                                                 std::abs(detected.events[best].time - want.time)))
        best = d;
    ASSERT_LT(best, detected.events.size()) << "not detected: " << want.describe() << listing;
    used[best] = true;
    match[a] = best;
    const double error = std::abs(detected.events[best].time - want.time);
    EXPECT_LE(error, kTolerance) << want.describe() << " detected at " << detected.events[best].time
                                 << " s";
    worst = std::max(worst, error);
  }
  for (std::size_t a = 1; a < annotated.events.size(); ++a)
    if (annotated.events[a].time > annotated.events[a - 1].time) {
      EXPECT_GT(match[a], match[a - 1])
          << annotated.events[a].describe() << " comes out of order:" << listing;
    }
  std::cout << fmt::format("{}: {} of {} events matched, largest time error {:.3f} s\n", name,
                           annotated.events.size(), annotated.events.size(), worst);
}

INSTANTIATE_TEST_SUITE_P(Demos, DetectShippedDemos,
                         ::testing::Values("box_lift", "door_open", "bag_retrieval"));

TEST(KinematicDetector, BadParametersNameTheirKey) {
  EXPECT_NE(messageOf<ConfigError>([] {
              makeDetector("type: kinematic\nheight: -0.1\n");
            }).find("height"),
            std::string::npos);
  EXPECT_NE(messageOf<ConfigError>([] {
              makeDetector("type: kinematic\nhysteresis: 0.5\n");
            }).find("hysteresis"),
            std::string::npos);
  EXPECT_NE(messageOf<ConfigError>([] {
              makeDetector("type: kinematic\nmax_tilt: 2\n");
            }).find("max_tilt"),
            std::string::npos);
  EXPECT_NE(
      messageOf<ConfigError>([] { makeDetector("type: kinematic\nspeeed: 1\n"); }).find("speeed"),
      std::string::npos);
  EXPECT_NE(messageOf<ConfigError>([] { makeDetector("type: kinematical\n"); }).find("kinematic"),
            std::string::npos);
}

// The N-pose with the right foot lifted by `lift`, resting there for the whole recording.
HumanMotion footInTheAir(double lift, double duration) {
  const HumanPoser model;
  HumanPose pose = model.nPose();
  SE3 foot = model.standingFoot(Side::Right);
  foot.translation().z() += lift;
  model.solveLeg(Side::Right, pose, foot);
  std::vector<HumanFrame> frames;
  for (int i = 0; i <= static_cast<int>(duration * 60); ++i) {
    HumanFrame f;
    model.forwardKinematics(pose, f);
    f.index = i;
    f.time = i / 60.0;
    // A slow sway a few millimetres high: still, but not frozen.
    f.poses[static_cast<std::size_t>(Segment::RightFoot)].translation().z() +=
        0.003 * std::sin(f.time);
    frames.push_back(f);
  }
  return HumanMotion("foot_in_the_air", 60, std::move(frames));
}

TEST(KinematicDetector, AFootHeldInTheAirMakesNoContact) {
  DemoScene scene = makeDemoScript("stand")->scene();
  const ContactEventFile f =
      makeDetector("type: kinematic\n")->detect(footInTheAir(0.10, 5), scene);
  EXPECT_TRUE(f.events.empty());
  ASSERT_EQ(f.initial.size(), 1u);
  EXPECT_EQ(f.initial.front().link, "LeftFoot");
  // Just above the contact height it is still in the air; on the ground it is a contact.
  EXPECT_TRUE(
      makeDetector("type: kinematic\n")->detect(footInTheAir(0.035, 5), scene).events.empty());
  EXPECT_EQ(makeDetector("type: kinematic\n")->detect(footInTheAir(0.0, 5), scene).initial.size(),
            2u);
}

}  // namespace
}  // namespace mrqp
