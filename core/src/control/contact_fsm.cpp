#include "mrqp/control/contact_fsm.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "mrqp/control/support_polygon.hpp"
#include "mrqp/error.hpp"
#include "mrqp/model/algorithms.hpp"

namespace mrqp {
namespace {

// An object placed by its centre is drawn this far past the placement margin (m), so that
// it settles inside the margin instead of tending to it.
constexpr double kPlacementInset = 0.01;
// A removal is reported when the posture it leaves needs more than this share of a joint's
// effort limit at rest: the rest of the limit is all the motion that follows has.
constexpr double kStaticsWarnRatio = 0.8;
// A touch sensed with the object not yet in place is judged again this often (s): each
// check re-estimates the object from the simulator.
constexpr double kTouchRecheckPeriod = 0.1;

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

std::string list(const std::vector<int>& ids, const World& w) {
  std::string out;
  for (int i : ids) out += (out.empty() ? "" : ", ") + w.entity(i).name();
  return out;
}

// Blends an offset transform towards identity: s = 0 keeps it, s = 1 removes it.
SE3 fade(const SE3& offset, double s) {
  const Eigen::Quaterniond q(offset.rotation());
  const Eigen::Quaterniond r = q.slerp(s, Eigen::Quaterniond::Identity());
  return SE3(r.toRotationMatrix(), (1 - s) * offset.translation());
}

}  // namespace

RetargetingFsm::RetargetingFsm(World& world, MultiRobotQp& controller,
                               const PluginRegistry& registry, int robot, HumanMotion motion,
                               ContactEventFile events, RetargetMap map, FsmOptions options)
    : world_(world),
      qp_(controller),
      registry_(registry),
      robot_(robot),
      motion_(std::move(motion)),
      events_(std::move(events)),
      map_(std::move(map)),
      opt_(std::move(options)) {
  if (motion_.frames().empty()) throw Error("retargeting: the demonstration has no frames");
  pts_.reserve(256);
  hull_.reserve(257);
}

void RetargetingFsm::log(const std::string& what) {
  const std::string line = fmt::format("t = {:.3f} s (demo {:.3f} s): {}", time_, demoTime_, what);
  timeline_.push_back(line);
  pending_.push_back(line);
}

std::vector<std::string> RetargetingFsm::takeTransitions() {
  std::vector<std::string> out;
  out.swap(pending_);
  return out;
}

void RetargetingFsm::erase(std::vector<std::string>& v, const std::string& s) {
  v.erase(std::remove(v.begin(), v.end(), s), v.end());
}

double RetargetingFsm::springTorque(int entity) const {
  const Entity& o = world_.entity(entity);
  double torque = 0;
  for (const JointSpring& sp : o.springs())
    torque +=
        std::abs(sp.stiffness * (o.q()[o.model().body(o.model().dofBody(sp.dof)).idxQ] - sp.rest));
  return torque;
}

Task& RetargetingFsm::addTask(const std::string& yaml) {
  return qp_.addTask(registry_.createTask(ConfigNode::loadString(yaml, "<retargeting>"),
                                          ControlContext{&world_, qp_.options()}));
}

std::string RetargetingFsm::jointsAtLimits() const {
  const Entity& r = world_.entity(robot_);
  const Model& m = r.model();
  std::string out;
  for (int k = m.firstActuatedDof(); k < r.nv(); ++k) {
    const int iq = m.body(m.dofBody(k)).idxQ;
    const double lo = r.q()[iq] - m.lowerPositionLimit()[iq],
                 hi = m.upperPositionLimit()[iq] - r.q()[iq];
    if (std::min(lo, hi) < 0.03)
      out += fmt::format("{}{} {} ({:.2f} rad)", out.empty() ? "" : ", ", m.dofName(k),
                         lo < hi ? "lower" : "upper", r.q()[iq]);
  }
  return out.empty() ? "" : "; joints at their limits: " + out;
}

Eigen::Vector3d RetargetingFsm::robotFramePosition(const std::string& frame) const {
  const Entity& r = world_.entity(robot_);
  // Orientation-only tasks: the position part of the target is where the frame is, so the
  // reported error is the orientation's alone.
  return r.data().framePlacement(r.model().frameId(frame)).translation();
}

SE3 RetargetingFsm::robotSurfacePose(const std::string& surface) const {
  Entity& r = world_.entity(robot_);
  const Model& m = r.model();
  forwardKinematics(m, r.data(), r.q());
  return updateFramePlacement(m, r.data(), m.surface(m.surfaceId(surface)).frame);
}

std::vector<int> RetargetingFsm::comEntities(bool robotOnly) const {
  std::vector<int> ids{robot_};
  if (!robotOnly)
    for (int o : comObjects_)
      if (world_.entity(o).inQp() && !restsOnEnvironment(o)) ids.push_back(o);
  return ids;
}

std::string RetargetingFsm::movingName(const ContactEvent& e) {
  return e.pair == ContactPair::ObjectEnvironment ? e.object : e.link;
}

bool RetargetingFsm::restsOnEnvironment(int object) const {
  // The contact being broken no longer counts: its removal is what moves the combined CoM.
  const bool lifting = current_ && current_->pair == ContactPair::ObjectEnvironment &&
                       !current_->isMake() && world_.findEntity(current_->object) == object;
  return !lifting && world_.restsOnEnvironment(object);
}

Eigen::Vector3d RetargetingFsm::comNow(const std::vector<int>& ids, Eigen::Vector3d* vel) const {
  Eigen::Vector3d c;
  world_.combinedCom(ids, c, vel);
  return c;
}

double RetargetingFsm::supportPolygonOf(const std::vector<std::string>& supports,
                                        std::vector<Eigen::Vector2d>& hull) const {
  const Entity& r = world_.entity(robot_);
  const Model& m = r.model();
  pts_.clear();
  double z = 0;
  for (const std::string& s : supports) {
    const Surface& surf = m.surface(m.surfaceId(s));
    const SE3& M = r.data().framePlacement(surf.frame);
    for (const auto& p : surf.points) {
      const Eigen::Vector3d w = M.actPoint(p);
      pts_.emplace_back(w.x(), w.y());
      z += w.z();
    }
  }
  const double height = pts_.empty() ? 0.0 : z / static_cast<double>(pts_.size());
  convexHull(pts_, hull);
  return height;
}

void RetargetingFsm::rebuildComTask() {
  const std::vector<int> ids = comEntities(removalRobotOnly_);
  qp_.removeTask("com");
  std::string names;
  for (int i : ids) names += (names.empty() ? "" : ", ") + world_.entity(i).name();
  // While a surface is being brought onto another, the CoM height is left to the approach:
  // holding it too would fight lowering a box onto a table or a foot onto the floor.
  const double vertical =
      mode_ == Mode::Adding ? opt_.comApproachVerticalWeight : opt_.comVerticalWeight;
  addTask(fmt::format(
      "type: com\nname: com\nentities: [{}]\nweight: {}\nstiffness: {}\nvertical_weight: {}\n",
      names, opt_.comWeight, opt_.comStiffness, vertical));
  qp_.findTask("com")->setTarget(comRef_, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
}

void RetargetingFsm::setTracking(const std::string& surface, bool on) {
  const std::string name = "track_" + surface;
  if (!on) {
    qp_.removeTask(name);
    return;
  }
  if (!contains(map_.tracked(), surface) || qp_.findTask(name)) return;
  const double w =
      opt_.trackWeights.count(surface) ? opt_.trackWeights.at(surface) : opt_.trackWeight;
  const double ow = opt_.trackOrientationWeight;
  addTask(
      fmt::format("type: transform\nname: {}\nentity: {}\nframe: {}\nweight: {}\nstiffness: {}\n"
                  "dimensions: [1, 1, 1, {}, {}, {}]\n",
                  name, world_.entity(robot_).name(), surface, w, opt_.trackStiffness, ow, ow, ow));
  // Start from where the surface is: the offset to the human reference fades out (free
  // links) or stays (links holding an object keep the grasp they have).
  trackOffset_[surface] =
      map_.target(surface, frame_, demoTime_).inverse() * robotSurfacePose(surface);
  trackSince_[surface] = time_;
}

void RetargetingFsm::start() {
  motion_.sample(0.0, frame_);
  ahead_ = frame_;
  Entity& r = world_.entity(robot_);
  const Model& m = r.model();
  std::map<std::string, SE3> poses;
  for (const auto& l : map_.links()) poses[l.surface] = robotSurfacePose(l.surface);
  std::vector<Eigen::Matrix3d> bodies;
  for (const auto& b : map_.bodies()) {
    forwardKinematics(m, r.data(), r.q());
    bodies.push_back(updateFramePlacement(m, r.data(), m.frameId(b.frame)).rotation());
  }
  centerOfMass(m, r.data(), r.q());
  map_.calibrate(frame_, poses, m.hasFloatingBase() ? r.q()[2] : 0.0, r.data().com().z(), bodies);
  for (const auto& b : map_.bodies())
    addTask(fmt::format(
        "type: transform\nname: body_{}\nentity: {}\nframe: {}\ncomponents: orientation\n"
        "weight: {}\nstiffness: {}\n",
        b.frame, r.name(), b.frame, b.weight, opt_.trackStiffness));
  for (const Contact& c : world_.contacts()) {
    if (c.entityA != robot_) continue;
    const std::string s = m.surface(c.surfaceA).name;
    const Entity& other = world_.entity(c.entityB);
    if (other.kind() == EntityKind::Environment)
      e1_.push_back(s);
    else {
      e3_.push_back(s);
      if (other.kind() == EntityKind::Object &&
          std::find(comObjects_.begin(), comObjects_.end(), c.entityB) == comObjects_.end())
        comObjects_.push_back(c.entityB);
    }
  }
  for (const std::string& s : map_.tracked())
    if (!contains(e1_, s) && !contains(e3_, s)) e2_.push_back(s);
  world_.updateDynamics();
  comRef_ = comNow(comEntities(false), nullptr);
  rebuildComTask();
  for (const std::string& s : e2_) setTracking(s, true);
  for (const std::string& s : e3_) setTracking(s, true);
  phases_.push_back({"start", 0, 0, {}});
  log(fmt::format("start: E1 = {{{}}}, E2 = {{{}}}, E3 = {{{}}}; scale {:.3f}; CoM of {}",
                  fmt::join(e1_, ", "), fmt::join(e2_, ", "), fmt::join(e3_, ", "), map_.scale(),
                  list(comEntities(false), world_)));
}

std::string RetargetingFsm::entityOf(const ContactEvent& e, bool second) const {
  switch (e.pair) {
    case ContactPair::RobotEnvironment:
      return second ? e.environment : world_.entity(robot_).name();
    case ContactPair::RobotObject:
      return second ? e.object : world_.entity(robot_).name();
    case ContactPair::ObjectEnvironment:
      return second ? e.environment : e.object;
  }
  return {};
}

void RetargetingFsm::beginEvent(const ContactEvent& e) {
  current_ = e;
  eventStart_ = time_;
  touchShortLogged_ = false;
  const std::string first = entityOf(e, false), second = entityOf(e, true);
  const int secondId = world_.findEntity(second).value_or(-1);
  if (secondId < 0) {
    failure_ = fmt::format("{}: contact event names entity '{}', which the scenario does not have",
                           e.location, second);
    return;
  }
  std::string secondSurface = e.secondSurface();
  if (secondSurface.empty()) {
    const Model& sm = world_.entity(secondId).model();
    if (sm.surfaces().size() != 1) {
      failure_ = fmt::format("{}: entity '{}' has several surfaces: name one", e.location, second);
      return;
    }
    secondSurface = sm.surface(0).name;
    current_->environmentSurface = current_->pair == ContactPair::ObjectEnvironment
                                       ? secondSurface
                                       : current_->environmentSurface;
    if (current_->pair == ContactPair::RobotEnvironment) current_->surface = secondSurface;
  }
  // A controller that does not plan the object (single-robot mode) has nothing to move
  // when it meets or leaves the environment: the event is only recorded.
  if (e.pair == ContactPair::ObjectEnvironment && !world_.entity(world_.entityId(first)).inQp()) {
    finishEvent();
    return;
  }
  if (e.isMake()) {
    // An articulated object let go of earlier is planned again once grasped.
    if (world_.entity(secondId).kind() == EntityKind::Articulated &&
        !world_.entity(secondId).inQp() && qp_.options().mode == ControllerMode::MultiRobot) {
      world_.entity(secondId).setInQp(true);
      world_.touch();
    }
    mode_ = Mode::Adding;
    stateName_ = fmt::format("adding {}/{}:{}", e.firstSurface(), second, secondSurface);
    // Onto the environment (floor, table) anywhere within the surface will do: only the gap
    // and the tilt are driven. Onto an object, the surfaces' centres meet.
    onEnvironment_ = world_.entity(secondId).kind() == EntityKind::Environment;
    // An object set down is also drawn gently towards the middle of the surface, so that it
    // ends wholly on it.
    const char* dims = !onEnvironment_                            ? "[1, 1, 1, 1, 1, 0.1]"
                       : e.pair == ContactPair::ObjectEnvironment ? "[0.3, 0.3, 1, 1, 1, 0]"
                                                                  : "[0, 0, 1, 1, 1, 0]";
    if (e.pair == ContactPair::ObjectEnvironment) {
      reestimateObject(world_.entityId(e.object));
      // Placed by its centre: drawn only into the rectangle where the centre is inside by
      // the margin, and a centimetre further so that it ends there rather than tending to it.
      Eigen::Vector2d region = Eigen::Vector2d::Zero();
      if (placedByCentre(e)) {
        const Model& tm = world_.entity(secondId).model();
        const Eigen::Vector2d half = 0.5 * tm.surface(tm.surfaceId(secondSurface)).size;
        region = (half.array() - opt_.placementMargin - kPlacementInset).max(0.0);
      }
      addTask(fmt::format(
          "type: surface_transform\nname: approach_{0}\nentity: {0}\nsurface: "
          "{1}\ntarget_entity: {2}\n"
          "target_surface: {3}\nweight: {4}\nstiffness: {5}\ndimensions: {6}\nregion: [{7}, "
          "{8}]\n",
          e.object, e.surface, second, secondSurface, opt_.approachWeight, opt_.approachStiffness,
          dims, region.x(), region.y()));
    } else {
      setTracking(e.link, false);
      const std::string r = world_.entity(robot_).name();
      const double stiffness =
          e.pair == ContactPair::RobotEnvironment && opt_.approachEnvironmentStiffness >= 0
              ? opt_.approachEnvironmentStiffness
              : opt_.approachStiffness;
      addTask(fmt::format(
          "type: surface_orientation\nname: align_{0}\nentity: {1}\nsurface: {0}\ntarget_entity: "
          "{2}\n"
          "target_surface: {3}\nweight: {4}\nstiffness: {5}\n",
          e.link, r, second, secondSurface, opt_.approachWeight, stiffness));
      addTask(fmt::format(
          "type: surface_transform\nname: approach_{0}\nentity: {1}\nsurface: {0}\ntarget_entity: "
          "{2}\n"
          "target_surface: {3}\nweight: {4}\nstiffness: {5}\ndimensions: {6}\n",
          e.link, r, second, secondSurface, opt_.approachWeight, stiffness, dims));
      if (e.pair == ContactPair::RobotEnvironment && opt_.approachHoldWeight > 0)
        addTask(fmt::format(
            "type: transform\nname: hold_{0}\nentity: {1}\nframe: {0}\ncomponents: position\n"
            "dimensions: [1, 1, 0, 0, 0, 0]\nweight: {2}\nstiffness: {3}\n",
            e.link, r, opt_.approachHoldWeight, stiffness));
    }
    closing_ = opt_.approachStandoff <= 0;
    if (!closing_)
      qp_.findTask("approach_" + (e.pair == ContactPair::ObjectEnvironment ? e.object : e.link))
          ->setTarget(Eigen::VectorXd::Constant(1, opt_.approachStandoff), Eigen::VectorXd(),
                      Eigen::VectorXd());
    rebuildComTask();
    log(fmt::format("{}: pause, approach", e.describe()));
    return;
  }
  mode_ = Mode::Removing;
  removalRobotOnly_ = e.pair == ContactPair::RobotObject;
  std::vector<std::string> remaining = e1_;
  if (e.pair == ContactPair::RobotEnvironment) erase(remaining, e.link);
  if (remaining.empty()) {
    failure_ =
        fmt::format("{}: removing {} would leave the robot without support", e.location, e.link);
    return;
  }
  world_.updateDynamics();
  supportPolygonOf(remaining, hull_);
  comOverride_ = polygonCentroid(hull_);
  // Lifting an object off the environment adds its mass to the balance: the combined CoM is
  // brought over the feet before the environment lets go, as for any removal.
  if (removalRobotOnly_ || e.pair == ContactPair::ObjectEnvironment) rebuildComTask();
  if (e.pair == ContactPair::RobotObject && springTorque(secondId) > opt_.removalUnloadTorque) {
    // The spring's load is on the grasp: close the object in on its rest first.
    const Entity& o = world_.entity(secondId);
    std::string joints;
    for (const JointSpring& sp : o.springs())
      joints +=
          fmt::format("{}{}: {}", joints.empty() ? "" : ", ", o.model().dofName(sp.dof), sp.rest);
    addTask(
        fmt::format("type: posture\nname: unload_{}\nentity: {}\njoints: {{{}}}\nweight: "
                    "{}\nstiffness: {}\n",
                    second, second, joints, opt_.removalUnloadWeight, opt_.removalUnloadStiffness));
    log(fmt::format("{}: easing {} back (spring torque {:.1f} N m)", e.describe(), second,
                    springTorque(secondId)));
  }
  stateName_ = fmt::format("removing {}/{}", movingName(e), second);
  log(fmt::format("{}: pause, move the {} CoM over {{{}}}", e.describe(),
                  removalRobotOnly_ ? "robot's" : "multi-robot", fmt::join(remaining, ", ")));
}

void RetargetingFsm::stepEvent() {
  const ContactEvent& e = *current_;
  const double elapsed = time_ - eventStart_;
  if (mode_ == Mode::Adding) {
    const std::string name =
        "approach_" + (e.pair == ContactPair::ObjectEnvironment ? e.object : e.link);
    const Task* t = qp_.findTask(name);
    if (!t || t->error().size() < 6) return;
    // In the target surface's frame: z is the gap along the normal, x y the offset within the
    // surface (harmless while the surfaces overlap), rx ry the tilt between the normals.
    const double gap = std::abs(t->error()[2]);
    const double slide =
        onEnvironment_ ? placementExcess(e, t->error().head<2>()) : t->error().head<2>().norm();
    // Placed by its centre, the margin is the tolerance.
    const double slideTolerance = placedByCentre(e) ? 0.001 : opt_.approachSlideTolerance;
    const double ang = t->error().segment<2>(3).norm();
    if (!closing_) {
      // Aligned in front of the surface at the standoff: now move in along the normal.
      if (gap < 2 * opt_.approachTolerance && slide < slideTolerance &&
          ang < opt_.approachAngleTolerance) {
        closing_ = true;
        bestGap_ = gap;
        lastProgress_ = elapsed;
        qp_.findTask(name)->setTarget(Eigen::VectorXd::Zero(1), Eigen::VectorXd(),
                                      Eigen::VectorXd());
        log(fmt::format("{}: aligned at {:.0f} mm, closing in", e.describe(),
                        1000 * opt_.approachStandoff));
      } else if (elapsed > opt_.approachTimeout) {
        failure_ = fmt::format(
            "{}: the pre-contact approach did not converge in {:.1f} s (gap {:.1f} mm, offset "
            "{:.1f} mm, tilt {:.3f} rad){}",
            e.describe(), opt_.approachTimeout, 1000 * gap, 1000 * slide, ang, jointsAtLimits());
      }
      return;
    }
    // Only an object set down on the environment is sensed: a hand closing on an object
    // brushes it with its fingers before the palm is on it, and a foot planned in the air
    // must not be declared down where the simulated leg has sagged onto the floor.
    const double touched =
        touch_ && e.pair == ContactPair::ObjectEnvironment
            ? touch_(world_.entityId(entityOf(e, false)), world_.entityId(entityOf(e, true)))
            : 0.0;
    if (gap < bestGap_ - 0.0005) {
      bestGap_ = gap;
      lastProgress_ = elapsed;
    }
    // An object set down that has settled just short of the tolerance (the other tasks hold
    // it a millimetre off the table) is as good as down, rather than waiting for the timeout.
    // Not for hands or feet: they close in slowly and must really touch.
    const bool settled = e.pair == ContactPair::ObjectEnvironment &&
                         gap < 1.5 * opt_.approachTolerance && elapsed - lastProgress_ > 1.0;
    if ((gap < opt_.approachTolerance || settled) && slide < slideTolerance &&
        ang < opt_.approachAngleTolerance) {
      if (gap >= opt_.approachTolerance)
        log(fmt::format("{}: settled {:.1f} mm from the surface", e.describe(), 1000 * gap));
      finishEvent();
    } else if (touched > opt_.approachTouchForce && slide < slideTolerance &&
               ang < 2 * opt_.approachAngleTolerance && time_ >= nextTouchCheck_) {
      // Touching where the plan has it in place is not enough: an object that sagged in
      // the hands may be on the surface's edge. Judge where the simulator has it (its
      // offset only: a box tilted in the hands settles flat once let go).
      reestimateObject(world_.entityId(e.object), !touchShortLogged_);
      const SurfaceOffset now = placementNow(e);
      const double real = placementExcess(e, now.offset);
      if (real < slideTolerance) {
        log(fmt::format("{}: touch sensed ({:.0f} N) {:.1f} mm before the planned contact",
                        e.describe(), touched, 1000 * now.gap));
        finishEvent();
      } else {
        if (!touchShortLogged_)
          log(fmt::format("{}: touch sensed ({:.0f} N), but {:.1f} mm short of its place: going on",
                          e.describe(), touched, 1000 * real));
        touchShortLogged_ = true;
        nextTouchCheck_ = time_ + kTouchRecheckPeriod;
      }
    } else if (elapsed > opt_.approachTimeout) {
      failure_ = fmt::format(
          "{}: the approach did not converge in {:.1f} s (gap {:.1f} mm, offset {:.1f} mm, tilt "
          "{:.3f} rad){}",
          e.describe(), opt_.approachTimeout, 1000 * gap, 1000 * slide, ang, jointsAtLimits());
    }
    return;
  }
  if (mode_ == Mode::Retreating) {
    const std::string name = "retreat_" + movingName(e);
    const Task* t = qp_.findTask(name);
    if (t && t->error().size() >= 6 && std::abs(t->error()[2]) < 0.25 * opt_.approachStandoff) {
      qp_.removeTask(name);
      qp_.removeTask("hold_" + movingName(e));
      if (e.pair != ContactPair::ObjectEnvironment) setTracking(e.link, true);
      endEvent();
    } else if (elapsed > opt_.approachTimeout) {
      failure_ = fmt::format("{}: the link did not lift off its surface in {:.1f} s{}",
                             e.describe(), opt_.approachTimeout, jointsAtLimits());
    }
    return;
  }
  std::vector<std::string> remaining = e1_;
  if (e.pair == ContactPair::RobotEnvironment) erase(remaining, e.link);
  const double supportHeight = supportPolygonOf(remaining, hull_);
  Eigen::Vector3d vel;
  const Eigen::Vector3d c = comNow(comEntities(removalRobotOnly_), &vel);
  const double margin = polygonMargin(hull_, c.head<2>());
  const double needed =
      std::min(opt_.removalMargin, 0.5 * polygonMargin(hull_, polygonCentroid(hull_)));
  // Not waiting for a CoM drifting inwards to stop: the contact being removed may be what
  // props the robot up meanwhile (a hand on a box on a table), longer than it can.
  const bool ready =
      comReadyForRemoval(hull_, c, vel, c.z() - supportHeight,
                         world_.entity(robot_).model().gravity().norm(), needed, opt_.removalSpeed);
  const int held = e.pair == ContactPair::RobotObject ? world_.entityId(e.object) : -1;
  const bool unloaded = held < 0 || !qp_.findTask("unload_" + e.object) ||
                        springTorque(held) <= opt_.removalUnloadTorque;
  if (ready && unloaded) {
    // Lifting an object off the environment leaves the robot its supports, and the check
    // knows the robot alone: only a support or a grasp let go of is checked.
    if (e.pair != ContactPair::ObjectEnvironment) checkStatics(e, remaining);
    qp_.removeTask("unload_" + e.object);
    finishEvent();
  } else if (elapsed > opt_.removalTimeout) {
    failure_ = fmt::format(
        "{}: the CoM did not reach the next support polygon in {:.1f} s (margin {:.1f} mm)",
        e.describe(), opt_.removalTimeout, 1000 * margin);
    if (!unloaded)
      failure_ += fmt::format(", or {} was not eased back (spring torque {:.1f} N m)", e.object,
                              springTorque(held));
  }
}

void RetargetingFsm::checkStatics(const ContactEvent& e, const std::vector<std::string>& supports) {
  const Entity& r = world_.entity(robot_);
  const Model& m = r.model();
  if (!staticsData_) staticsData_.emplace(m);
  std::vector<int> frames;
  for (const std::string& s : supports) frames.push_back(m.surface(m.surfaceId(s)).frame);
  const Eigen::VectorXd tau = staticTorques(m, *staticsData_, r.q(), frames);
  int worst = -1;
  double ratio = 0;
  for (int k = m.firstActuatedDof(); k < m.nv(); ++k) {
    const double limit = m.effortLimit()[k];
    if (!(limit > 0) || !std::isfinite(limit) || std::abs(tau[k]) / limit <= ratio) continue;
    ratio = std::abs(tau[k]) / limit;
    worst = k;
  }
  if (worst >= 0 && ratio > kStaticsWarnRatio)
    log(
        fmt::format("{}: on {{{}}} alone, this posture needs {:.0f} N m at {} at rest ({:.0f} % of "
                    "its {:.0f} N m limit)",
                    e.describe(), fmt::join(supports, ", "), std::abs(tau[worst]), m.dofName(worst),
                    100 * ratio, m.effortLimit()[worst]));
}

bool RetargetingFsm::placedByCentre(const ContactEvent& e) const {
  return e.pair == ContactPair::ObjectEnvironment &&
         opt_.placement == FsmOptions::Placement::Centre;
}

RetargetingFsm::SurfaceOffset RetargetingFsm::placementNow(const ContactEvent& e) const {
  const Entity& me = world_.entity(world_.entityId(entityOf(e, false)));
  const Entity& se = world_.entity(world_.entityId(entityOf(e, true)));
  const int fa = me.model().surface(me.model().surfaceId(e.firstSurface())).frame;
  const int fb = se.model().surface(se.model().surfaceId(e.environmentSurface)).frame;
  const SE3& oMa = me.data().framePlacement(fa);
  const SE3& oMb = se.data().framePlacement(fb);
  const Eigen::Vector3d p = oMb.rotation().transpose() * (oMa.translation() - oMb.translation());
  return {p.head<2>(), std::abs(p.z())};
}

double RetargetingFsm::placementExcess(const ContactEvent& e, const Eigen::Vector2d& offset) const {
  // On the target surface when the moving surface lies wholly within its rectangle (an
  // object set down half over a table's edge would topple once released), or, placed by
  // its centre, when the centre is the margin inside it.
  const Entity& se = world_.entity(world_.entityId(entityOf(e, true)));
  const Surface& ts = se.model().surface(se.model().surfaceId(
      e.pair == ContactPair::ObjectEnvironment ? e.environmentSurface : e.surface));
  const Entity& me = world_.entity(world_.entityId(entityOf(e, false)));
  const Surface& ms = me.model().surface(me.model().surfaceId(e.firstSurface()));
  const double r = placedByCentre(e)                    ? opt_.placementMargin
                   : ms.shape == Surface::Shape::Planar ? 0.5 * ms.size.maxCoeff()
                                                        : 0.0;
  const double ox = std::max(0.0, std::abs(offset.x()) + r - ts.size.x() / 2);
  const double oy = std::max(0.0, std::abs(offset.y()) + r - ts.size.y() / 2);
  return std::hypot(ox, oy);
}

void RetargetingFsm::finishEvent() {
  const ContactEvent e = *current_;
  const std::string first = entityOf(e, false), second = entityOf(e, true);
  const std::string firstSurface = e.firstSurface();
  const std::string secondSurface =
      e.pair == ContactPair::ObjectEnvironment ? e.environmentSurface : e.surface;
  const int a = world_.entityId(first), b = world_.entityId(second);
  auto findContact = [&]() -> std::optional<int> {
    for (int i = 0; i < static_cast<int>(world_.contacts().size()); ++i) {
      const Contact& c = world_.contact(i);
      if (c.entityA == a && c.entityB == b &&
          world_.entity(a).model().surface(c.surfaceA).name == firstSurface)
        return i;
    }
    return std::nullopt;
  };
  if (e.isMake()) {
    qp_.removeTask("approach_" + (e.pair == ContactPair::ObjectEnvironment ? e.object : e.link));
    qp_.removeTask("align_" + e.link);
    qp_.removeTask("hold_" + e.link);
    // Grasps are planned with margin: a lower friction than the real one, and, once two
    // robot surfaces hold the object (one alone has nothing to squeeze against), a least grip.
    world_.addContact(
        {first, firstSurface, second, secondSurface, opt_.friction, 0.0, "", ContactKind::Auto});
    if (e.pair == ContactPair::RobotObject) {
      std::vector<int> holding;
      for (int i = 0; i < static_cast<int>(world_.contacts().size()); ++i)
        if (world_.contact(i).entityA == robot_ && world_.contact(i).entityB == b &&
            world_.contact(i).kind == ContactKind::Unilateral)
          holding.push_back(i);
      if (holding.size() >= 2)
        for (int i : holding) world_.setContactMinNormalForce(i, opt_.gripForce);
      // The new contact's anchor a little inside the object: position-controlled hands
      // then squeeze it through their servos.
      if (opt_.gripDepth > 0 && world_.contacts().back().kind == ContactKind::Unilateral &&
          world_.contactInQp(static_cast<int>(world_.contacts().size()) - 1))
        world_.shiftContactAnchor(static_cast<int>(world_.contacts().size()) - 1,
                                  Eigen::Vector3d(0, 0, opt_.gripDepth));
    }
    if (e.pair == ContactPair::RobotEnvironment) {
      erase(e2_, e.link);
      e1_.push_back(e.link);
    } else if (e.pair == ContactPair::RobotObject) {
      erase(e2_, e.link);
      e3_.push_back(e.link);
      if (world_.entity(b).kind() == EntityKind::Object &&
          std::find(comObjects_.begin(), comObjects_.end(), b) == comObjects_.end()) {
        comObjects_.push_back(b);
        rebuildComTask();
      }
      setTracking(e.link, true);
      // An object the QP does not plan (single-robot mode) is held by position alone: the
      // tracked palm goes the grip depth into it, as the planned anchor would.
      if (!world_.contactInQp(static_cast<int>(world_.contacts().size()) - 1) && opt_.gripDepth > 0)
        trackOffset_[e.link] =
            trackOffset_[e.link] * SE3(Eigen::Matrix3d::Identity(), {0, 0, opt_.gripDepth});
    }
  } else {
    if (auto c = findContact())
      world_.removeContact(*c);
    else
      log(fmt::format("{}: no such contact in the world (ignored)", e.describe()));
    const bool retreat = opt_.approachStandoff > 0 && world_.entity(a).inQp();
    if (e.pair == ContactPair::RobotEnvironment) {
      erase(e1_, e.link);
      e2_.push_back(e.link);
      breakPosition_[e.link] = robotSurfacePose(e.link).translation();
      excursion_[e.link] = {0.0, 0.0};
    } else if (e.pair == ContactPair::RobotObject) {
      erase(e3_, e.link);
      e2_.push_back(e.link);
      qp_.removeTask("track_" + e.link);
    }
    if (retreat) {
      // Lift off along the normal first: dragging a sole or a palm sideways while it still
      // touches pushes the robot (or the object) around.
      // An object lifted off the floor goes straight up and level, too: in the plan it is free
      // at once, and the balance would otherwise drag it along the floor towards the feet.
      // Off the environment (floor, table) the surface keeps its place within it, not the
      // surface's centre: the sideways position is held where it lifts off.
      const bool offEnvironment = world_.entity(b).kind() == EntityKind::Environment;
      addTask(fmt::format(
          "type: surface_transform\nname: retreat_{0}\nentity: {1}\nsurface: {2}\n"
          "target_entity: {3}\ntarget_surface: {4}\noffset: {5}\nweight: {6}\nstiffness: {7}\n"
          "dimensions: {8}\n",
          movingName(e), first, firstSurface, second, secondSurface, opt_.approachStandoff,
          opt_.approachWeight, opt_.approachStiffness,
          offEnvironment ? "[0, 0, 1, 1, 1, 0]" : "[1, 1, 1, 1, 1, 0.1]"));
      if (offEnvironment)
        addTask(fmt::format(
            "type: transform\nname: hold_{0}\nentity: {1}\nframe: {2}\ncomponents: position\n"
            "dimensions: [1, 1, 0, 0, 0, 0]\nweight: {3}\nstiffness: {4}\n",
            movingName(e), first, firstSurface, opt_.approachWeight, opt_.approachStiffness));
    } else if (e.pair != ContactPair::ObjectEnvironment) {
      setTracking(e.link, true);
    }
    if (e.pair == ContactPair::RobotObject) {
      bool stillHeld = false;
      std::vector<int> remaining;
      for (int i = 0; i < static_cast<int>(world_.contacts().size()); ++i) {
        const Contact& c = world_.contact(i);
        if (c.entityA != robot_ || c.entityB != b) continue;
        stillHeld = true;
        if (c.kind == ContactKind::Unilateral) remaining.push_back(i);
      }
      // One hand left cannot squeeze: drop its least grip and its anchor depth.
      if (remaining.size() == 1) {
        world_.setContactMinNormalForce(remaining[0], 0.0);
        world_.shiftContactAnchor(remaining[0], Eigen::Vector3d(0, 0, -opt_.gripDepth));
      }
      if (!stillHeld)
        comObjects_.erase(std::remove(comObjects_.begin(), comObjects_.end(), b),
                          comObjects_.end());
      // A released articulated object (a door) leaves the plan where it is: nothing acts on
      // it there any more, and its spring would swing the planned leaf, and the retreat's
      // target on its handle, away from the real one.
      if (!stillHeld && world_.entity(b).kind() == EntityKind::Articulated &&
          world_.entity(b).inQp()) {
        Entity& o = world_.entity(b);
        o.assignState(o.q(), Eigen::VectorXd::Zero(o.nv()));
        o.setInQp(false);
        world_.touch();
      }
    }
    comOverride_.reset();
    if (removalRobotOnly_ || e.pair == ContactPair::RobotObject) {
      removalRobotOnly_ = false;
      rebuildComTask();
    }
    if (retreat) {
      mode_ = Mode::Retreating;
      stateName_ = fmt::format("retreating {}", movingName(e));
      eventStart_ = time_;
      log(fmt::format("{}: contact removed, lifting off", e.describe()));
      return;
    }
  }
  endEvent();
}

void RetargetingFsm::endEvent() {
  const ContactEvent e = *current_;
  log(fmt::format("{}: done after {:.2f} s", e.describe(), time_ - eventStart_));
  if (!phases_.empty()) phases_.back().end = time_;
  phases_.push_back({fmt::format("after {}", e.describe()), time_, time_, {}});
  current_.reset();
  ++nextEvent_;
  const bool wasAdding = mode_ == Mode::Adding;
  mode_ = Mode::Tracking;
  stateName_ = "tracking";
  if (wasAdding) rebuildComTask();
}

Eigen::Vector2d RetargetingFsm::humanComOffsetReference() const {
  // Eqs. (31)–(33): the human CoM as normalized offsets between support points, mapped onto
  // the robot's support points.
  const Entity& r = world_.entity(robot_);
  const Model& m = r.model();
  std::vector<Eigen::Vector2d> ph, pr;
  for (const std::string& s : e1_) {
    if (!map_.maps(s)) continue;
    ph.push_back(map_.scaledHumanFrame(s, frame_).translation().head<2>());
    pr.push_back(r.data().framePlacement(m.surface(m.surfaceId(s)).frame).translation().head<2>());
  }
  if (pr.empty()) {
    supportPolygonOf(e1_, hull_);
    return polygonCentroid(hull_);
  }
  const Eigen::Vector2d c = map_.scale() * humanCenterOfMass(frame_).head<2>();
  Eigen::Vector2d psi = pr[0];
  for (std::size_t i = 1; i < ph.size(); ++i) {
    const Eigen::Vector2d d = ph[i] - ph[0];
    if (d.squaredNorm() < 1e-8) continue;
    const double phi = (c - ph[0]).dot(d) / d.squaredNorm();
    psi += phi * (pr[i] - pr[0]);
  }
  return psi;
}

void RetargetingFsm::setLiveSource(std::unique_ptr<MocapSource> source, double startTime) {
  live_ = std::move(source);
  liveT0_ = startTime;
  motion_.reserve(1 << 14);
}

MocapStreamStats RetargetingFsm::liveStats() const {
  return live_ ? live_->stats() : MocapStreamStats{};
}

void RetargetingFsm::pollLive(double dt) {
  bool any = false;
  while (auto f = live_->next(0.0)) {
    f->time -= liveT0_;  // the demonstration starts at 0, like a file's
    any = motion_.append(*f) || any;
  }
  liveSilent_ = any ? 0.0 : liveSilent_ + dt;
  if (!live_->finished() && liveSilent_ > opt_.liveTimeout)
    failure_ = fmt::format("live mocap '{}': no frame for {:.1f} s (demo time {:.2f} s)",
                           live_->info().name, liveSilent_, demoTime_);
}

void RetargetingFsm::update(double dt) {
  time_ += dt;
  if (!failure_.empty()) return;
  if (live_) {
    pollLive(dt);
    if (!failure_.empty()) return;
  }

  if (!finished_) {
    if (mode_ == Mode::Tracking) {
      while (mode_ == Mode::Tracking && nextEvent_ < events_.events.size() &&
             events_.events[nextEvent_].time / opt_.speed <= demoTime_ / opt_.speed + 1e-9 &&
             failure_.empty())
        beginEvent(events_.events[nextEvent_]);
      if (mode_ == Mode::Tracking) {
        if (live_ && demoTime_ + dt * opt_.speed > motion_.duration() && !live_->finished())
          ++liveWaits_;  // the stream is behind: hold the last frame received
        demoTime_ = std::min(demoTime_ + dt * opt_.speed, motion_.duration());
        if (demoTime_ >= motion_.duration() && nextEvent_ >= events_.events.size() &&
            (!live_ || live_->finished())) {
          afterEnd_ += dt;
          if (afterEnd_ >= opt_.settleTime) {
            finished_ = true;
            stateName_ = "finished";
            if (!phases_.empty()) phases_.back().end = time_;
            log("demonstration finished");
          }
        }
      }
    } else {
      stepEvent();
    }
  }
  const bool moving = mode_ == Mode::Tracking && !finished_;
  motion_.sample(demoTime_, frame_);
  const double h = std::max(dt * opt_.speed, 1e-4);
  if (moving) motion_.sample(std::min(demoTime_ + h, motion_.duration()), ahead_);
  for (const std::string& s : map_.tracked()) {
    Task* t = qp_.findTask("track_" + s);
    if (!t) continue;
    // Free links fade their start offset out in 1 s; links holding an object keep theirs.
    const double since = time_ - trackSince_[s];
    const double fadeAmount = contains(e3_, s) ? 0.0 : std::clamp(since / 1.0, 0.0, 1.0);
    const SE3 off = fade(trackOffset_[s], fadeAmount);
    SE3 T = map_.target(s, frame_, demoTime_) * off;
    Vector6d vel = Vector6d::Zero();
    if (moving) {
      const SE3 Ta = map_.target(s, ahead_, demoTime_ + h) * off;
      vel.head<3>() = (Ta.translation() - T.translation()) / h * opt_.speed;
      vel.tail<3>() = log3(Ta.rotation() * T.rotation().transpose()) / h * opt_.speed;
    }
    if (auto b = breakPosition_.find(s); b != breakPosition_.end() && contains(e2_, s)) {
      const double floor = b->second.z() + opt_.trackClearance;
      if (T.translation().z() < floor) {
        T = SE3(T.rotation(), Eigen::Vector3d(T.translation().x(), T.translation().y(), floor));
        vel[2] = std::max(vel[2], 0.0);
      }
    }
    t->setTargetPose(T, vel, Vector6d::Zero());
    if (!phases_.empty() && t->error().size() >= 3) {
      auto& tr = phases_.back().tracking;
      auto it = std::find_if(tr.begin(), tr.end(),
                             [&](const FsmPhase::LinkError& l) { return l.surface == s; });
      if (it == tr.end()) {
        tr.push_back({s, 0, 0, 0});
        it = tr.end() - 1;
      }
      const double err = t->error().head<3>().norm();
      it->rms += err * err;
      it->max = std::max(it->max, err);
      ++it->samples;
    }
    if (breakPosition_.count(s) && contains(e2_, s)) {
      const double dx = robotSurfacePose(s).translation().x() - breakPosition_[s].x();
      auto& [lo, hi] = excursion_[s];
      lo = std::min(lo, dx);
      hi = std::max(hi, dx);
    }
  }
  for (std::size_t i = 0; i < map_.bodies().size(); ++i)
    if (Task* t = qp_.findTask("body_" + map_.bodies()[i].frame))
      t->setTargetPose(SE3(map_.bodyTarget(i, frame_), robotFramePosition(map_.bodies()[i].frame)),
                       Vector6d::Zero(), Vector6d::Zero());
  if (!phases_.empty()) phases_.back().end = time_;
  // CoM reference: where the removal needs it, else h(E1) or the human's offsets.
  Eigen::Vector3d target = comRef_;
  if (comOverride_) {
    target.head<2>() = *comOverride_;
  } else if (opt_.comReference == FsmOptions::ComReference::Human) {
    target.head<2>() = humanComOffsetReference();
  } else {
    supportPolygonOf(e1_, hull_);
    target.head<2>() = polygonCentroid(hull_);
  }
  if (opt_.comHeightFromHuman) target.z() = map_.comHeight(frame_);
  const double a = opt_.comFilterTime > 0 ? std::min(1.0, dt / opt_.comFilterTime) : 1.0;
  comRef_ += a * (target - comRef_);
  Eigen::Vector3d commanded = comRef_;
  commanded.head<2>() -= opt_.comFeedback * comError_;
  if (Task* com = qp_.findTask("com"))
    com->setTarget(commanded, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
}

void RetargetingFsm::reestimateObject(int object, bool report) {
  if (!estimate_) return;
  Entity& o = world_.entity(object);
  Eigen::VectorXd& q = estQ_;
  Eigen::VectorXd& v = estV_;
  if (!estimate_(object, q, v) || q.size() != o.q().size() || v.size() != o.v().size()) return;
  const double moved = (q.head<3>() - o.q().head<3>()).norm();
  o.setState(q, v);
  for (int i = 0; i < static_cast<int>(world_.contacts().size()); ++i) {
    const Contact& c = world_.contact(i);
    if (c.entityB != object || c.entityA != robot_) continue;
    world_.relatchContact(i);
    if (opt_.gripDepth > 0 && c.kind == ContactKind::Unilateral && c.minNormalForce > 0)
      world_.shiftContactAnchor(i, Eigen::Vector3d(0, 0, opt_.gripDepth));
  }
  world_.updateDynamics();
  if (report)
    log(fmt::format("{} re-estimated: {:.1f} mm from the controller's own", o.name(),
                    1000 * moved));
}

std::pair<double, double> RetargetingFsm::freeExcursionX(const std::string& surface) const {
  auto it = excursion_.find(surface);
  return it == excursion_.end() ? std::pair<double, double>{0, 0} : it->second;
}

}  // namespace mrqp

namespace mrqp {

std::unique_ptr<RetargetingFsm> loadRetargeting(const ConfigNode& n, World& world,
                                                MultiRobotQp& controller, PluginRegistry& registry,
                                                int robot) {
  n.checkKeys({"source", "events", "retargeting", "speed", "com_reference", "com", "tracking",
               "approach", "removal", "friction", "grip_force", "grip_depth", "settle_time",
               "live_timeout"});
  FsmOptions o;
  o.speed = n.getPositive("speed", 1.0);
  o.comReference =
      n.getChoice("com_reference", {"support_polygon", "human"}, "support_polygon") == "human"
          ? FsmOptions::ComReference::Human
          : FsmOptions::ComReference::SupportPolygon;
  const ConfigNode com = n["com"];
  com.checkKeys({"weight", "stiffness", "filter_time", "height_from_human", "feedback",
                 "vertical_weight", "approach_vertical_weight"});
  o.comVerticalWeight = com.getNonNegative("vertical_weight", o.comVerticalWeight);
  o.comApproachVerticalWeight =
      com.getNonNegative("approach_vertical_weight", o.comApproachVerticalWeight);
  o.comFeedback = com.getNonNegative("feedback", o.comFeedback);
  o.comWeight = com.getNonNegative("weight", o.comWeight);
  o.comStiffness = com.getNonNegative("stiffness", o.comStiffness);
  o.comFilterTime = com.getNonNegative("filter_time", o.comFilterTime);
  o.comHeightFromHuman = com.get<bool>("height_from_human", o.comHeightFromHuman);
  const ConfigNode tr = n["tracking"];
  tr.checkKeys({"weight", "stiffness", "orientation_weight", "weights", "clearance"});
  o.trackClearance = tr.getNonNegative("clearance", o.trackClearance);
  o.trackWeight = tr.getNonNegative("weight", o.trackWeight);
  o.trackStiffness = tr.getNonNegative("stiffness", o.trackStiffness);
  o.trackOrientationWeight = tr.getNonNegative("orientation_weight", o.trackOrientationWeight);
  for (const std::string& s : tr["weights"].keys())
    o.trackWeights[s] = tr["weights"].getNonNegative(s);
  const ConfigNode ap = n["approach"];
  ap.checkKeys({"weight", "stiffness", "tolerance", "slide_tolerance", "angle_tolerance", "timeout",
                "standoff", "environment_stiffness", "touch_force", "hold_weight", "placement",
                "placement_margin"});
  o.placement = ap.getChoice("placement", {"whole", "centre"}, "whole") == "centre"
                    ? FsmOptions::Placement::Centre
                    : FsmOptions::Placement::Whole;
  o.placementMargin = ap.getNonNegative("placement_margin", o.placementMargin);
  o.approachHoldWeight = ap.getNonNegative("hold_weight", o.approachHoldWeight);
  o.approachTouchForce = ap.getPositive("touch_force", o.approachTouchForce);
  o.approachEnvironmentStiffness =
      ap.get<double>("environment_stiffness", o.approachEnvironmentStiffness);
  o.approachStandoff = ap.getNonNegative("standoff", o.approachStandoff);
  o.approachWeight = ap.getNonNegative("weight", o.approachWeight);
  o.approachStiffness = ap.getNonNegative("stiffness", o.approachStiffness);
  o.approachTolerance = ap.getPositive("tolerance", o.approachTolerance);
  o.approachAngleTolerance = ap.getPositive("angle_tolerance", o.approachAngleTolerance);
  o.approachSlideTolerance = ap.getPositive("slide_tolerance", o.approachSlideTolerance);
  o.approachTimeout = ap.getPositive("timeout", o.approachTimeout);
  const ConfigNode rm = n["removal"];
  rm.checkKeys(
      {"margin", "speed", "timeout", "unload_torque", "unload_weight", "unload_stiffness"});
  o.removalUnloadTorque = rm.getNonNegative("unload_torque", o.removalUnloadTorque);
  o.removalUnloadWeight = rm.getNonNegative("unload_weight", o.removalUnloadWeight);
  o.removalUnloadStiffness = rm.getNonNegative("unload_stiffness", o.removalUnloadStiffness);
  o.removalMargin = rm.getNonNegative("margin", o.removalMargin);
  o.removalSpeed = rm.getPositive("speed", o.removalSpeed);
  o.removalTimeout = rm.getPositive("timeout", o.removalTimeout);
  o.friction = n.getPositive("friction", o.friction);
  o.gripForce = n.getNonNegative("grip_force", o.gripForce);
  o.gripDepth = n.getNonNegative("grip_depth", o.gripDepth);

  o.settleTime = n.getNonNegative("settle_time", o.settleTime);

  o.liveTimeout = n.getPositive("live_timeout", o.liveTimeout);
  auto source = registry.createMocapSource(n.required("source"));
  HumanMotion motion;
  double liveStart = 0;
  if (source->isLive()) {
    // The calibration needs a first frame: wait for the sender.
    auto first = source->next(o.liveTimeout);
    if (!first)
      n["source"].fail(
          fmt::format("live mocap '{}': no frame within {:.0f} s (is the sender running?)",
                      source->info().name, o.liveTimeout));
    liveStart = first->time;
    first->time = 0;
    motion = HumanMotion(source->info().name, source->info().frameRate, {*first});
  } else {
    motion = readAll(*source);
  }
  ContactEventFile events;
  try {
    events = loadContactEventFile(n.resolvePath(n.get<std::string>("events")));
  } catch (const ConfigError&) {
    throw;
  } catch (const Error& e) {
    n["events"].fail(e.what());
  }
  const Model& rmodel = world.entity(robot).model();
  RetargetMap map = RetargetMap::loadFile(n.resolvePath(n.get<std::string>("retargeting")), rmodel);
  for (const ContactEvent& e : events.events) {
    if (e.pair != ContactPair::ObjectEnvironment && !rmodel.findSurface(e.link))
      throw ConfigError(fmt::format("{}: the robot has no surface '{}' for this contact event",
                                    e.location, e.link));
    for (const std::string& ent : {e.object, e.environment})
      if (!ent.empty() && !world.findEntity(ent))
        throw ConfigError(fmt::format("{}: the scenario has no entity '{}' (add it under objects:)",
                                      e.location, ent));
  }
  auto fsm = std::make_unique<RetargetingFsm>(world, controller, registry, robot, std::move(motion),
                                              std::move(events), std::move(map), o);
  if (source->isLive()) fsm->setLiveSource(std::move(source), liveStart);
  return fsm;
}

}  // namespace mrqp
