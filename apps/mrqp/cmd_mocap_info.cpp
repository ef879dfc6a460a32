// `mrqp mocap-info FILE [--mapping M]`: what a recording gives once mapped: its segments, the
// floor and heading it implies, and the human's sole and palm frames over time (height above
// the floor, speed), the numbers needed to place a scene's objects and to see why a detector
// proposes what it does.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <vector>

#include "command.hpp"
#include "motion_file.hpp"
#include "mrqp/error.hpp"
#include "mrqp/mocap/human_model.hpp"

namespace mrqp::app {
namespace {

struct InfoOptions {
  std::string file;
  std::string mapping;
  double every = 0.5;
  bool grips = false;
};

// The contact frames printed: soles and palms, and with --grips the grips (the point a hand
// holds a handle or a bar at).
std::vector<const char*> contactFrames(bool grips) {
  std::vector<const char*> f{"LeftFoot", "RightFoot", "LeftHand", "RightHand"};
  if (grips) f.insert(f.end(), {"LeftGripper", "RightGripper"});
  return f;
}

// Heading of the pelvis's x axis about the vertical (rad).
double heading(const HumanFrame& f) {
  if (!f.has(Segment::Pelvis)) return std::nan("");
  const Eigen::Vector3d x = f.pose(Segment::Pelvis).rotation().col(0);
  return std::atan2(x.y(), x.x());
}

void printSegments(const HumanMotion& m) {
  std::string have, lack;
  for (Segment s : allSegments())
    (m.frames().front().has(s) ? have : lack) += fmt::format(
        "{}{}", (m.frames().front().has(s) ? have : lack).empty() ? "" : ", ", segmentName(s));
  std::cout << fmt::format("segments: {}\n", have.empty() ? "none" : have);
  if (!lack.empty()) std::cout << fmt::format("absent:   {}\n", lack);
}

void printFrames(const HumanMotion& m, double every, bool grips) {
  const std::vector<const char*> kFrames = contactFrames(grips);
  const HumanModel human;
  std::cout << "contact frames (world: x forward, y left, z up; h = height above z = 0, v = "
               "speed, d = tilt from facing down):\n   t (s)  pelvis z  heading";
  for (const char* c : kFrames) std::cout << fmt::format("  {:>37}", c);
  std::cout << "\n";
  HumanFrame f, g;
  const double dt = 1.0 / std::max(1.0, m.frameRate());
  for (double t = 0; t <= m.duration() + 1e-9; t += every) {
    m.sample(t, f);
    m.sample(std::min(t + dt, m.duration()), g);
    std::cout << fmt::format(
        "{:8.2f}  {:8.3f}  {:7.2f}", t,
        f.has(Segment::Pelvis) ? f.pose(Segment::Pelvis).translation().z() : std::nan(""),
        heading(f));
    for (const char* c : kFrames) {
      const auto [segment, local] = human.contactInSegment(c);
      if (!f.has(segment)) {
        std::cout << fmt::format("  {:>37}", "-");
        continue;
      }
      const SE3 frame = human.contactFrame(f, c);
      const Eigen::Vector3d p = frame.translation();
      const double v = (human.contactFrame(g, c).translation() - p).norm() / dt;
      // Tilt: the angle of the sole or palm normal (its frame's z) from straight down, where it
      // lies flat on a floor or a table top.
      const double tilt =
          std::acos(std::clamp(-frame.rotation()(2, 2), -1.0, 1.0)) * 180 / std::numbers::pi;
      std::cout << fmt::format("  ({:6.3f} {:6.3f}) h {:6.3f} v {:4.2f} {:3.0f}d", p.x(), p.y(),
                               p.z(), v, tilt);
    }
    std::cout << "\n";
  }
}

int run(const InfoOptions& o) {
  auto motion = readMotionFile(o.file, o.mapping);
  if (!motion) throw ConfigError(fmt::format("{}: expected a .bvh or .mvnx file", o.file));
  const HumanMotion& m = *motion;
  std::cout << fmt::format("{}: {} frames at {:.1f} Hz, {:.2f} s\n", o.file, m.frames().size(),
                           m.frameRate(), m.duration());
  if (m.frames().empty()) return kExitSuccess;
  printSegments(m);
  printFrames(m, o.every, o.grips);
  return kExitSuccess;
}

void addMocapInfoCommand(CLI::App& app, Action& action) {
  auto o = std::make_shared<InfoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "mocap-info",
      "Print what a recording (BVH or MVNX) gives once mapped: segments, heading, and the "
      "human's soles and palms over time (position, height above the floor, speed)");
  cmd->add_option("file", o->file, "BVH or MVNX recording")->required()->check(CLI::ExistingFile);
  addMappingOption(*cmd, o->mapping);
  cmd->add_option("--every", o->every, "Time between printed rows (s)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--grips", o->grips, "Also print the grips (where a hand holds a handle or bar)");
  cmd->callback([o, &action] { action = [o] { return run(*o); }; });
}

}  // namespace

MRQP_COMMAND(56, addMocapInfoCommand);

}  // namespace mrqp::app
