// The shipped demonstrations (demos/): they load through the bvh plugin, their contact
// events agree with the motion and the scene, feet stay planted, the CoM stays over the
// support, and the files are what the generator writes.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "mocap_test_util.hpp"
#include "mrqp/demo_gen/demonstrations.hpp"
#include "mrqp/mocap/bvh.hpp"
#include "mrqp/mocap/demo_scene.hpp"
#include "mrqp/mocap/human_model.hpp"

namespace mrqp {
namespace {

using demo_gen::makeDemoScript;
using demo_gen::sampleDemo;
using testing::createSource;
using testing::demosDir;

struct Demo {
  HumanMotion motion;
  ContactEventFile events;
  DemoScene scene;
};

const Demo& load(const std::string& name) {
  static std::map<std::string, Demo> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  auto source = createSource(fmt::format("type: bvh\nfile: {}\nmapping: {}\n",
                                         (demosDir() / (name + ".bvh")).string(),
                                         (demosDir() / "xsens23.mapping.yaml").string()));
  Demo d{readAll(*source), loadContactEventFile(demosDir() / (name + ".events.yaml")),
         loadDemoScene(demosDir() / (name + ".scene.yaml"))};
  return cache.emplace(name, std::move(d)).first->second;
}

const HumanModel& human() {
  static const HumanModel model;
  return model;
}

HumanFrame at(const HumanMotion& m, double t) {
  HumanFrame f;
  m.sample(t, f);
  return f;
}

// Distance from p to the rectangle of `surface` (world pose `s`).
double distanceToRectangle(const Eigen::Vector3d& p, const SE3& s, const Eigen::Vector2d& size) {
  const Eigen::Vector3d q = s.actInvPoint(p);
  const double dx = std::max(0.0, std::abs(q.x()) - size.x() / 2);
  const double dy = std::max(0.0, std::abs(q.y()) - size.y() / 2);
  return std::sqrt(dx * dx + dy * dy + q.z() * q.z());
}

// Whether `link` touches the ground at time t, from the initial contacts and the events.
bool footPlanted(const ContactEventFile& f, const std::string& link, double t) {
  bool on = false;
  for (const ContactEvent& e : f.initial)
    if (e.pair == ContactPair::RobotEnvironment && e.link == link) on = true;
  for (const ContactEvent& e : f.events)
    if (e.time <= t && e.pair == ContactPair::RobotEnvironment && e.link == link &&
        e.environment == "ground")
      on = e.isMake();
  return on;
}

class ShippedDemos : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedDemos, LoadWithSortedEventsInsideTheMotion) {
  const Demo& d = load(GetParam());
  EXPECT_NEAR(d.motion.frameRate(), 60.0, 1e-9);
  EXPECT_GE(d.motion.duration(), 10.0);
  EXPECT_LE(d.motion.duration(), 20.0);
  EXPECT_EQ(d.events.motion, GetParam() + ".bvh");
  EXPECT_EQ(d.scene.demo, GetParam());
  ASSERT_FALSE(d.events.events.empty());
  EXPECT_TRUE(
      std::is_sorted(d.events.events.begin(), d.events.events.end(),
                     [](const ContactEvent& a, const ContactEvent& b) { return a.time < b.time; }));
  for (const ContactEvent& e : d.events.events) {
    EXPECT_GT(e.time, 0.0);
    EXPECT_LT(e.time, d.motion.duration());
    if (!e.object.empty()) {
      EXPECT_NO_THROW(d.scene.entity(e.object)) << e.describe();
    }
    if (!e.environment.empty()) {
      EXPECT_NO_THROW(d.scene.entity(e.environment)) << e.describe();
    }
  }
}

TEST_P(ShippedDemos, PlantedFeetStayWithinAMillimetre) {
  const Demo& d = load(GetParam());
  for (const std::string link : {"LeftFoot", "RightFoot"}) {
    bool anchored = false;  // whether `anchor` holds the sole of the current planted phase
    Eigen::Vector3d anchor = Eigen::Vector3d::Zero();
    for (const HumanFrame& f : d.motion.frames()) {
      // Frames on an event time belong to both phases; they are checked by the events' own tests.
      bool onEvent = false;
      for (const ContactEvent& e : d.events.events) onEvent |= std::abs(e.time - f.time) < 1e-9;
      if (!footPlanted(d.events, link, f.time) || onEvent) {
        if (!footPlanted(d.events, link, f.time)) anchored = false;
        continue;
      }
      const Eigen::Vector3d sole = human().contactFrame(f, link).translation();
      if (!anchored) {
        anchor = sole;
        anchored = true;
      }
      ASSERT_LE((sole - anchor).norm(), 1e-3) << link << " at t = " << f.time;
      ASSERT_LE(std::abs(sole.z()), 1e-3) << link << " at t = " << f.time;
    }
  }
}

TEST_P(ShippedDemos, HandsReachTheSceneSurfacesAtTheMakeTimes) {
  const Demo& d = load(GetParam());
  int checked = 0;
  for (const ContactEvent& e : d.events.events) {
    if (!e.isMake()) continue;
    const HumanFrame f = at(d.motion, e.time);
    if (e.pair == ContactPair::ObjectEnvironment) {
      // The object is set down where the scene leaves it, its surface on the environment's.
      const SceneEntity& obj = d.scene.entity(e.object);
      ASSERT_TRUE(obj.finalPose.has_value()) << e.describe();
      const SceneEntity& env = d.scene.entity(e.environment);
      const SceneSurface& envSurface =
          e.environmentSurface.empty() ? env.surfaces.front() : env.surface(e.environmentSurface);
      const Eigen::Vector3d bottom = obj.surfaceInWorld(e.surface, *obj.finalPose).translation();
      EXPECT_LT(distanceToRectangle(bottom, env.pose * envSurface.pose, envSurface.size), 1e-3)
          << e.describe();
      // ... and the hands still on it are on its faces there.
      for (const ContactEvent& h : d.events.events)
        if (h.pair == ContactPair::RobotObject && h.object == e.object && h.isMake() &&
            h.time < e.time) {
          const Eigen::Vector3d p = human().contactFrame(f, h.link).translation();
          const SceneSurface& s = obj.surface(h.surface);
          EXPECT_LT(distanceToRectangle(p, *obj.finalPose * s.pose, s.size), 0.02) << h.describe();
        }
      ++checked;
      continue;
    }
    if (e.link.find("Foot") != std::string::npos) {
      EXPECT_LT(std::abs(human().contactFrame(f, e.link).translation().z()), 1e-3) << e.describe();
      ++checked;
      continue;
    }
    const SceneEntity& ent =
        d.scene.entity(e.pair == ContactPair::RobotObject ? e.object : e.environment);
    const SceneSurface& s = e.surface.empty() ? ent.surfaces.front() : ent.surface(e.surface);
    const SE3 world = ent.surfaceInWorld(s.name, ent.pose, ent.hingeInitial);
    const SE3 contact = human().contactFrame(f, e.link);
    const bool grip = e.link.find("Gripper") != std::string::npos;
    const double dist = grip ? (contact.translation() - world.translation()).norm()
                             : distanceToRectangle(contact.translation(), world, s.size);
    EXPECT_LT(dist, 0.02) << e.describe();
    // A palm presses against the surface: the normals are opposite.
    if (!grip) {
      EXPECT_LT(contact.rotation().col(2).dot(world.rotation().col(2)), -0.9) << e.describe();
    }
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

// 2-D convex hull (monotone chain) and the signed distance of a point inside it.
std::vector<Eigen::Vector2d> hull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  const auto cross = [](const auto& o, const auto& a, const auto& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}
double insideMargin(const std::vector<Eigen::Vector2d>& h, const Eigen::Vector2d& c) {
  double m = 1e9;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const Eigen::Vector2d a = h[i], b = h[(i + 1) % h.size()];
    const Eigen::Vector2d e = (b - a).normalized();
    m = std::min(m, e.x() * (c - a).y() - e.y() * (c - a).x());  // > 0 left of the edge (inside)
  }
  return m;
}

TEST_P(ShippedDemos, CentreOfMassStaysOverThePlantedFeet) {
  const Demo& d = load(GetParam());
  const auto& dim = human().dimensions();
  const double length = dim.ankleToBall.x() + dim.ballToToeTip.x() - dim.ankleToHeel.x();
  double worst = 1e9;
  for (const HumanFrame& f : d.motion.frames()) {
    std::vector<Eigen::Vector2d> corners;
    for (const std::string link : {"LeftFoot", "RightFoot"})
      if (footPlanted(d.events, link, f.time))
        for (double sx : {-0.5, 0.5})
          for (double sy : {-0.5, 0.5})
            corners.push_back(human()
                                  .contactFrame(f, link)
                                  .actPoint(Eigen::Vector3d(sx * length, sy * dim.footWidth, 0))
                                  .head<2>());
    ASSERT_FALSE(corners.empty()) << "no support at t = " << f.time;
    worst = std::min(worst, insideMargin(hull(corners), humanCenterOfMass(f).head<2>()));
  }
  // Quasi-static: the human CoM (without the light objects) stays over the feet.
  EXPECT_GT(worst, -0.005) << GetParam();
}

TEST_P(ShippedDemos, FilesAreWhatTheGeneratorWrites) {
  const Demo& d = load(GetParam());
  const auto script = makeDemoScript(GetParam());
  const HumanMotion generated = sampleDemo(*script, 60.0);
  ASSERT_EQ(generated.frames().size(), d.motion.frames().size())
      << "regenerate demos/ with mrqp-demo-gen --out demos";
  for (std::size_t i = 0; i < generated.frames().size(); i += 7)
    for (std::size_t s = 0; s < kNumSegments; ++s)
      ASSERT_LT((generated.frames()[i].poses[s].translation() -
                 d.motion.frames()[i].poses[s].translation())
                    .norm(),
                1e-5)
          << "frame " << i << ": regenerate demos/ with mrqp-demo-gen --out demos";
  const ContactEventFile events = script->contactEvents();
  ASSERT_EQ(events.events.size(), d.events.events.size());
  for (std::size_t i = 0; i < events.events.size(); ++i)
    EXPECT_EQ(events.events[i].describe(), d.events.events[i].describe());
  const DemoScene scene = script->scene();
  ASSERT_EQ(scene.entities.size(), d.scene.entities.size());
  for (std::size_t i = 0; i < scene.entities.size(); ++i) {
    EXPECT_EQ(scene.entities[i].name, d.scene.entities[i].name);
    EXPECT_TRUE(scene.entities[i].pose.isApprox(d.scene.entities[i].pose, 1e-4));
  }
}

INSTANTIATE_TEST_SUITE_P(Demos, ShippedDemos,
                         ::testing::Values("box_lift", "door_open", "bag_retrieval"));

}  // namespace
}  // namespace mrqp
