#include "mrqp/control/retargeting.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "mrqp/error.hpp"
#include "mrqp/mocap/contact_events.hpp"

namespace mrqp {

RetargetMap RetargetMap::load(const ConfigNode& n, const Model& robot) {
  n.checkKeys({"robot", "scale", "blend_time", "links", "tracked", "bodies"});
  RetargetMap m;
  m.scale_ = n.getNonNegative("scale", 0.0);
  m.blendTime_ = n.getNonNegative("blend_time", 2.0);
  const ConfigNode links = n.required("links");
  for (const std::string& surface : links.keys()) {
    const ConfigNode l = links[surface];
    l.checkKeys({"human"});
    const auto& known = robotSurfaceNames();
    if (std::find(known.begin(), known.end(), surface) == known.end())
      l.fail(fmt::format(
          "'{}' is not a robot surface name of contact events (expected one of LeftFoot, "
          "RightFoot, LeftHand, RightHand, LeftGripper, RightGripper)",
          surface));
    if (!robot.findSurface(surface))
      l.fail(fmt::format("robot '{}' has no surface '{}' to retarget onto", robot.name(), surface));
    const std::string human = l.get<std::string>("human", surface);
    if (std::find(known.begin(), known.end(), human) == known.end())
      l["human"].fail(fmt::format("no human contact frame '{}'", human));
    m.links_.push_back({surface, human});
  }
  const ConfigNode bodies = n["bodies"];
  for (const std::string& frame : bodies.keys()) {
    const ConfigNode b = bodies[frame];
    b.checkKeys({"segment", "weight"});
    if (!robot.findFrame(frame))
      b.fail(fmt::format("robot '{}' has no link '{}'", robot.name(), frame));
    const std::string seg = b.get<std::string>("segment");
    auto sid = segmentFromName(seg);
    if (!sid)
      b["segment"].fail(
          fmt::format("no human segment '{}' (Xsens names: Pelvis, T8, Head, ...)", seg));
    m.bodies_.push_back({frame, *sid, b.getNonNegative("weight", 30.0)});
  }
  if (n.has("tracked")) {
    for (const ConfigNode& t : n["tracked"].elements()) {
      const std::string s = t.as<std::string>();
      if (!m.maps(s)) t.fail(fmt::format("'{}' is not in links", s));
      m.tracked_.push_back(s);
    }
  } else {
    for (const Link& l : m.links_) m.tracked_.push_back(l.surface);
  }
  return m;
}

RetargetMap RetargetMap::loadFile(const std::filesystem::path& file, const Model& robot) {
  return load(ConfigNode::loadFile(file), robot);
}

bool RetargetMap::maps(std::string_view surface) const {
  return std::any_of(links_.begin(), links_.end(),
                     [&](const Link& l) { return l.surface == surface; });
}

SE3 RetargetMap::scaledHumanFrame(std::string_view surface, const HumanFrame& f) const {
  std::string human(surface);
  for (const Link& l : links_)
    if (l.surface == surface) human = l.humanFrame;
  const SE3 h = human_.contactFrame(f, human);
  return SE3(h.rotation(), scale_ * h.translation());
}

Eigen::Matrix3d RetargetMap::bodyTarget(std::size_t i, const HumanFrame& f) const {
  const Eigen::Matrix3d& R = f.pose(bodies_[i].segment).rotation();
  return i < bodyOffset_.size() ? Eigen::Matrix3d(R * bodyOffset_[i]) : R;
}

void RetargetMap::calibrate(const HumanFrame& human,
                            const std::map<std::string, SE3>& robotSurfaces, double robotBaseHeight,
                            double robotComHeight,
                            const std::vector<Eigen::Matrix3d>& robotBodyRotations) {
  bodyOffset_.clear();
  for (std::size_t i = 0; i < bodies_.size() && i < robotBodyRotations.size(); ++i)
    bodyOffset_.push_back(human.pose(bodies_[i].segment).rotation().transpose() *
                          robotBodyRotations[i]);
  if (scale_ == 0) {
    const double pelvis = human.pose(Segment::Pelvis).translation().z();
    if (!(pelvis > 0.1))
      throw Error("retargeting: the demonstration's pelvis is not above the floor; set `scale`");
    scale_ = robotBaseHeight / pelvis;
  }
  calibration_.clear();
  for (const Link& l : links_) {
    auto it = robotSurfaces.find(l.surface);
    if (it == robotSurfaces.end()) continue;
    const SE3 h = scaledHumanFrame(l.surface, human);
    Calibration c;
    c.positionOffset = it->second.translation() - h.translation();
    c.rotationOffset = h.rotation().transpose() * it->second.rotation();
    calibration_[l.surface] = c;
  }
  comOffset_ = robotComHeight - scale_ * humanCenterOfMass(human).z();
}

SE3 RetargetMap::target(std::string_view surface, const HumanFrame& f, double t) const {
  const SE3 h = scaledHumanFrame(surface, f);
  auto it = calibration_.find(surface);
  if (it == calibration_.end()) return h;
  // Smoothstep from the robot's own start pose to the scaled human's.
  const double s = blendTime_ > 0 ? std::clamp(t / blendTime_, 0.0, 1.0) : 1.0;
  const double keep = 1.0 - s * s * (3 - 2 * s);
  return SE3(h.rotation() * it->second.rotationOffset,
             h.translation() + keep * it->second.positionOffset);
}

double RetargetMap::comHeight(const HumanFrame& f) const {
  return comOffset_ + scale_ * humanCenterOfMass(f).z();
}

}  // namespace mrqp
