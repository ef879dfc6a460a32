#include "mrqp/fsm/fsm_context.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "mrqp/control/support_polygon.hpp"
#include "mrqp/model/algorithms.hpp"

namespace mrqp {

FsmContext::FsmContext(World& w, MultiRobotQp& q, const PluginRegistry& r, int robotId,
                       RetargetMap m, FsmOptions o)
    : world(w), qp(q), registry(r), robot(robotId), map(std::move(m)), options(std::move(o)) {
  pts_.reserve(256);
}

void FsmContext::record(TransitionRecord r) {
  r.time = time;
  r.demoTime = demoTime;
  timeline_.push_back(fmt::format("t = {:.3f} s (demo {:.3f} s): {}", time, demoTime, r.text));
  pending_.push_back(r);
  records_.push_back(std::move(r));
}

void FsmContext::fail(TransitionRecord r) {
  r.phase = TransitionPhase::Failed;
  failure_ = r.text;
  record(std::move(r));
}

std::vector<TransitionRecord> FsmContext::takePending() {
  std::vector<TransitionRecord> out;
  out.swap(pending_);
  return out;
}

const std::string& FsmContext::robotName() const {
  return world.entity(robot).name();
}

SE3 FsmContext::robotSurfacePose(const std::string& surface) const {
  Entity& r = world.entity(robot);
  const Model& m = r.model();
  forwardKinematics(m, r.data(), r.q());
  return updateFramePlacement(m, r.data(), m.surface(m.surfaceId(surface)).frame);
}

std::string FsmContext::entityOf(const ContactEvent& e, bool second) const {
  switch (e.pair) {
    case ContactPair::RobotEnvironment:
      return second ? e.environment : robotName();
    case ContactPair::RobotObject:
      return second ? e.object : robotName();
    case ContactPair::ObjectEnvironment:
      return second ? e.environment : e.object;
  }
  return {};
}

std::vector<int> FsmContext::comEntities(bool robotOnly) const {
  std::vector<int> ids{robot};
  if (!robotOnly)
    for (int o : comObjects)
      if (world.entity(o).inQp() && !restsOnEnvironment(o)) ids.push_back(o);
  return ids;
}

bool FsmContext::restsOnEnvironment(int object) const {
  // The contact being broken no longer counts: its removal is what moves the combined CoM.
  const bool lifting = current && current->pair == ContactPair::ObjectEnvironment &&
                       !current->isMake() && world.findEntity(current->object) == object;
  return !lifting && world.restsOnEnvironment(object);
}

Eigen::Vector3d FsmContext::comNow(const std::vector<int>& ids, Eigen::Vector3d* vel) const {
  Eigen::Vector3d c;
  world.combinedCom(ids, c, vel);
  return c;
}

double FsmContext::supportPolygonOf(const std::vector<std::string>& supports,
                                    std::vector<Eigen::Vector2d>& hull) const {
  const Entity& r = world.entity(robot);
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

std::vector<std::string> FsmContext::supportsWithout(const std::string& surface) const {
  std::vector<std::string> out = e1;
  out.erase(std::remove(out.begin(), out.end(), surface), out.end());
  return out;
}

void FsmContext::loadContactIn(int contact) {
  const double duration = options.approach.loadTime;
  if (!(duration > 0)) return;
  // Enough per generator for the contact alone to carry every planned entity's weight:
  // the bound stops binding well before the ramp ends, and none is left after it.
  double weight = 0;
  for (int i = 0; i < world.numEntities(); ++i) {
    const Entity& e = world.entity(i);
    if (e.inQp() && e.nv() > 0) weight += e.mass() * e.model().gravity().norm();
  }
  const int generators = world.contact(contact).numGenerators();
  world.rampContactWeights(contact, 0.0, weight / std::max(generators, 1), duration, true);
}

void FsmContext::setLeastForce(int contact, double force) {
  const double now = world.contact(contact).minNormalForce;
  world.rampContactMinNormalForce(
      contact, force, force > now ? options.approach.loadTime : options.removal.unloadTime);
}

double FsmContext::springTorque(int entity) const {
  const Entity& o = world.entity(entity);
  double torque = 0;
  for (const JointSpring& sp : o.springs())
    torque +=
        std::abs(sp.stiffness * (o.q()[o.model().body(o.model().dofBody(sp.dof)).idxQ] - sp.rest));
  return torque;
}

std::string FsmContext::jointsAtLimits() const {
  const Entity& r = world.entity(robot);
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

std::pair<int, double> FsmContext::staticsWorst(const std::vector<std::string>& supports,
                                                Eigen::VectorXd& tau) {
  const Entity& r = world.entity(robot);
  const Model& m = r.model();
  if (!staticsData_) staticsData_.emplace(m);
  std::vector<int> frames;
  for (const std::string& s : supports) frames.push_back(m.surface(m.surfaceId(s)).frame);
  tau = staticTorques(m, *staticsData_, r.q(), frames);
  int worst = -1;
  double ratio = 0;
  for (int k = m.firstActuatedDof(); k < m.nv(); ++k) {
    const double limit = m.effortLimit()[k];
    if (!(limit > 0) || !std::isfinite(limit) || std::abs(tau[k]) / limit <= ratio) continue;
    ratio = std::abs(tau[k]) / limit;
    worst = k;
  }
  return {worst, ratio};
}

std::optional<double> FsmContext::reestimateObject(int object) {
  if (!estimate) return std::nullopt;
  Entity& o = world.entity(object);
  if (!estimate(object, estQ_, estV_) || estQ_.size() != o.q().size() ||
      estV_.size() != o.v().size())
    return std::nullopt;
  const double moved = (estQ_.head<3>() - o.q().head<3>()).norm();
  o.setState(estQ_, estV_);
  for (int i = 0; i < static_cast<int>(world.contacts().size()); ++i) {
    const Contact& c = world.contact(i);
    if (c.entityB != object || c.entityA != robot) continue;
    world.relatchContact(i);  // keeps the grip depth it was given
  }
  world.updateDynamics();
  return moved;
}

void FsmContext::move(const std::string& s, std::vector<std::string>* from,
                      std::vector<std::string>* to) {
  if (from) from->erase(std::remove(from->begin(), from->end(), s), from->end());
  if (to) to->push_back(s);
}

bool FsmContext::contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

}  // namespace mrqp
