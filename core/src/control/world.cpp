#include "mrqp/control/world.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "mrqp/error.hpp"
#include "mrqp/model/algorithms.hpp"

namespace mrqp {
namespace {

std::string names(const std::vector<Entity>& entities) {
  std::string out;
  for (const Entity& e : entities) out += (out.empty() ? "" : ", ") + e.name();
  return out.empty() ? "none" : out;
}

std::string surfaceNames(const Model& m) {
  std::string out;
  for (const Surface& s : m.surfaces()) out += (out.empty() ? "" : ", ") + s.name;
  return out.empty() ? "none" : out;
}

}  // namespace

int World::addEntity(Entity entity) {
  if (findEntity(entity.name()))
    throw Error(fmt::format("an entity named '{}' already exists", entity.name()));
  entities_.push_back(std::move(entity));
  ++version_;
  return numEntities() - 1;
}

std::optional<int> World::findEntity(std::string_view name) const {
  for (std::size_t i = 0; i < entities_.size(); ++i)
    if (entities_[i].name() == name) return static_cast<int>(i);
  return std::nullopt;
}

int World::entityId(std::string_view name) const {
  if (auto i = findEntity(name)) return *i;
  throw Error(fmt::format("no entity named '{}' (entities: {})", name, names(entities_)));
}

namespace {

// A's surface frame in B's body frame at the current states.
SE3 latchedAnchor(Entity& A, int frameA, Entity& B, int bodyB) {
  forwardKinematics(A.model(), A.data(), A.q());
  forwardKinematics(B.model(), B.data(), B.q());
  const Model& ma = A.model();
  const SE3 oMa = A.data().bodyPlacement(ma.frame(frameA).body) * ma.frame(frameA).placement;
  return B.data().bodyPlacement(bodyB).inverse() * oMa;
}

}  // namespace

int World::addContact(const ContactSpec& spec) {
  Contact c;
  c.entityA = entityId(spec.entityA);
  c.entityB = entityId(spec.entityB);
  if (c.entityA == c.entityB)
    throw Error(fmt::format("contact '{}': both sides are entity '{}'", spec.name, spec.entityA));
  const Model& ma = entity(c.entityA).model();
  const Model& mb = entity(c.entityB).model();
  auto sa = ma.findSurface(spec.surfaceA);
  if (!sa)
    throw Error(fmt::format("contact: entity '{}' has no surface '{}' (surfaces: {})", spec.entityA,
                            spec.surfaceA, surfaceNames(ma)));
  auto sb = mb.findSurface(spec.surfaceB);
  if (!sb)
    throw Error(fmt::format("contact: entity '{}' has no surface '{}' (surfaces: {})", spec.entityB,
                            spec.surfaceB, surfaceNames(mb)));
  if (!(spec.friction > 0))
    throw Error(
        fmt::format("contact '{}': friction must be positive, got {}", spec.name, spec.friction));
  if (spec.minNormalForce < 0)
    throw Error(fmt::format("contact '{}': min_normal_force must be non-negative", spec.name));
  c.surfaceA = *sa;
  c.surfaceB = *sb;
  c.friction = spec.friction;
  c.minNormalForce = spec.minNormalForce;
  c.points = static_cast<int>(ma.surface(*sa).points.size());
  c.kind = spec.kind != ContactKind::Auto                    ? spec.kind
           : ma.surface(*sa).shape == Surface::Shape::Points ? ContactKind::Grasp
                                                             : ContactKind::Unilateral;
  c.bodyB = mb.frame(mb.surface(*sb).frame).body;
  // Default name "surfaceA/entityB" ("LeftHand/box"); when that is taken (two objects on the
  // ground both rest by their Bottom), "entityA:surfaceA/entityB".
  c.name = spec.name.empty() ? fmt::format("{}/{}", spec.surfaceA, spec.entityB) : spec.name;
  if (spec.name.empty() && findContact(c.name))
    c.name = fmt::format("{}:{}/{}", spec.entityA, spec.surfaceA, spec.entityB);
  if (findContact(c.name)) throw Error(fmt::format("a contact named '{}' already exists", c.name));

  // Latch the anchor from the current state: the contact holds A where it is now.
  Entity& A = entity(c.entityA);
  Entity& B = entity(c.entityB);
  c.anchor = latchedAnchor(A, ma.surface(*sa).frame, B, c.bodyB);

  ContactKinematics k;
  const int ng = c.numGenerators();
  k.JA.setZero(6, A.nv());
  k.JB.setZero(6, B.nv());
  k.Gw.setZero(6, ng);
  k.points.setZero(3, c.points);
  k.generators.setZero(3, ng);
  k.JAtG.setZero(A.nv(), ng);
  k.JBtG.setZero(B.nv(), ng);
  k.biasA.setZero();
  k.biasB.setZero();
  k.velocityA.setZero();
  k.velocityB.setZero();
  k.drift.setZero();
  contacts_.push_back(c);
  kinematics_.push_back(std::move(k));
  ++version_;
  return static_cast<int>(contacts_.size()) - 1;
}

void World::removeContact(int index) {
  contacts_.erase(contacts_.begin() + index);
  kinematics_.erase(kinematics_.begin() + index);
  ++version_;
}

bool World::removeContact(std::string_view name) {
  auto i = findContact(name);
  if (!i) return false;
  removeContact(*i);
  return true;
}

std::optional<int> World::findContact(std::string_view name) const {
  for (std::size_t i = 0; i < contacts_.size(); ++i)
    if (contacts_[i].name == name) return static_cast<int>(i);
  return std::nullopt;
}

void World::shiftContactAnchor(int i, const Eigen::Vector3d& offset) {
  Contact& c = contacts_[static_cast<std::size_t>(i)];
  const SE3 shift(Eigen::Matrix3d::Identity(), offset);
  c.anchor = c.anchor * shift;
  c.anchorOffset = c.anchorOffset * shift;
}

void World::relatchContact(int i) {
  Contact& c = contacts_[static_cast<std::size_t>(i)];
  Entity& A = entity(c.entityA);
  c.anchor = latchedAnchor(A, A.model().surface(c.surfaceA).frame, entity(c.entityB), c.bodyB) *
             c.anchorOffset;
}

void World::setContactMinNormalForce(int i, double force) {
  if (force < 0)
    throw Error(
        fmt::format("contact '{}': min_normal_force must be non-negative", contact(i).name));
  contacts_[static_cast<std::size_t>(i)].minNormalForce = force;
  contacts_[static_cast<std::size_t>(i)].minForceRamp.active = false;
  ++version_;
}

double ContactRamp::at(double t) const {
  const double s = duration > 0 ? std::clamp((t - start) / duration, 0.0, 1.0) : 1.0;
  if (s >= 1.0 && uncap) return std::numeric_limits<double>::infinity();
  return from + s * (to - from);
}

void World::rampContactWeights(int i, double from, double to, double duration, bool uncap) {
  Contact& c = contacts_[static_cast<std::size_t>(i)];
  if (!(from >= 0) || !(to >= 0) || !std::isfinite(to) || !(duration >= 0))
    throw Error(
        fmt::format("contact '{}': a force ramp needs finite non-negative bounds and "
                    "duration (got {} -> {} over {} s)",
                    c.name, from, to, duration));
  c.weightRamp = {from, to, time_, duration, true, uncap};
  c.maxGeneratorWeight = c.weightRamp.at(time_);
}

void World::rampContactMinNormalForce(int i, double force, double duration) {
  Contact& c = contacts_[static_cast<std::size_t>(i)];
  if (!(force >= 0) || !std::isfinite(force) || !(duration >= 0))
    throw Error(
        fmt::format("contact '{}': min_normal_force must be finite and non-negative, and "
                    "its ramp's duration too (got {} over {} s)",
                    c.name, force, duration));
  // The friction cone adds the least-force row only for a contact with a minimum: growing
  // one from none changes the rows.
  if (c.minNormalForce == 0 && force > 0 && !c.minForceRamp.active) ++version_;
  c.minForceRamp = {c.minNormalForce, force, time_, duration, true, false};
  c.minNormalForce = c.minForceRamp.at(time_);
}

bool World::contactRamping(int i) const {
  const Contact& c = contact(i);
  return c.weightRamp.active || c.minForceRamp.active;
}

std::vector<std::string> World::endLoadRamps() {
  std::vector<std::string> ended;
  for (Contact& c : contacts_) {
    if (!c.weightRamp.active || !c.weightRamp.uncap) continue;
    c.weightRamp.active = false;
    c.maxGeneratorWeight = std::numeric_limits<double>::infinity();
    ended.push_back(c.name);
  }
  return ended;
}

void World::freeContactWeights(int i) {
  Contact& c = contacts_[static_cast<std::size_t>(i)];
  c.weightRamp.active = false;
  c.maxGeneratorWeight = std::numeric_limits<double>::infinity();
}

void World::applyContactRamps() {
  for (Contact& c : contacts_) {
    for (auto [ramp, value] :
         {std::pair{&c.weightRamp, &c.maxGeneratorWeight}, {&c.minForceRamp, &c.minNormalForce}}) {
      if (!ramp->active) continue;
      *value = ramp->at(time_);
      if (time_ >= ramp->start + ramp->duration) ramp->active = false;
    }
  }
}

bool World::contactInQp(int i) const {
  const Contact& c = contact(i);
  auto in = [&](int e) { return entity(e).inQp() || entity(e).nv() == 0; };
  return in(c.entityA) && in(c.entityB);
}

bool World::contactOneSided(int i) const {
  const Contact& c = contact(i);
  auto planned = [&](int e) { return entity(e).inQp() && entity(e).nv() > 0; };
  auto leftOut = [&](int e) { return !entity(e).inQp() && entity(e).nv() > 0; };
  return (planned(c.entityA) && leftOut(c.entityB)) || (leftOut(c.entityA) && planned(c.entityB));
}

bool World::restsOnEnvironment(int e) const {
  for (const Contact& c : contacts_) {
    const int other = c.entityA == e ? c.entityB : c.entityB == e ? c.entityA : -1;
    if (other >= 0 && other != e && entity(other).kind() == EntityKind::Environment) return true;
  }
  return false;
}

void World::updateDynamics() {
  applyContactRamps();
  for (Entity& e : entities_)
    if (e.nv() > 0) computeAllTerms(e.model(), e.data(), e.q(), e.v());
  carryHeldObjects();
  for (int i = 0; i < static_cast<int>(contacts_.size()); ++i) updateContact(i);
}

// Nothing integrates an object the QP leaves out, yet a robot surface holding it carries it
// along: its state follows the holding surface through the grasp's anchor, so that contacts
// and collision pairs see it where the hands take it.
void World::carryHeldObjects() {
  for (int i = 0; i < static_cast<int>(contacts_.size()); ++i) {
    const Contact& c = contacts_[static_cast<std::size_t>(i)];
    if (!contactOneSided(i) || !entity(c.entityA).inQp()) continue;
    Entity& o = entity(c.entityB);
    const Model& om = o.model();
    if (!om.hasFloatingBase() || c.bodyB != 1) continue;
    // The first holding contact decides (later ones of the same object are skipped).
    bool first = true;
    for (int k = 0; k < i && first; ++k)
      first = !(contactOneSided(k) && contacts_[static_cast<std::size_t>(k)].entityB == c.entityB);
    // Not while it still rests on the environment: the hands close on it where it lies.
    if (!first || restsOnEnvironment(c.entityB)) continue;
    const Entity& a = entity(c.entityA);
    const int fa = a.model().surface(c.surfaceA).frame;
    const SE3 base = a.data().framePlacement(fa) * c.anchor.inverse();
    const Vector6d twist =
        pointVelocity(a.model(), a.data(), a.model().frame(fa).body, base.translation());
    carryQ_ = o.q();
    carryV_ = o.v();
    const Eigen::Quaterniond quat(base.rotation());
    carryQ_.head<3>() = base.translation();
    carryQ_.segment<4>(3) << quat.x(), quat.y(), quat.z(), quat.w();
    carryV_.head<3>() = base.rotation().transpose() * twist.head<3>();
    carryV_.segment<3>(3) = base.rotation().transpose() * twist.tail<3>();
    o.assignState(carryQ_, carryV_);
    computeAllTerms(om, o.data(), o.q(), o.v());
  }
}

const SE3& World::surfacePlacement(int entityIndex, int surface) const {
  const Entity& e = entity(entityIndex);
  return e.data().framePlacement(e.model().surface(surface).frame);
}

void World::updateContact(int i) {
  const Contact& c = contacts_[static_cast<std::size_t>(i)];
  ContactKinematics& k = kinematics_[static_cast<std::size_t>(i)];
  const Entity& A = entity(c.entityA);
  const Entity& B = entity(c.entityB);
  const Model& ma = A.model();
  const int fa = ma.surface(c.surfaceA).frame;
  k.frameA = A.data().framePlacement(fa);
  const Eigen::Vector3d o = k.frameA.translation();
  if (A.nv() > 0) {
    frameJacobian(ma, A.data(), fa, ReferenceFrame::LocalWorldAligned, k.JA);
    k.biasA = frameClassicalAcceleration(ma, A.data(), fa, ReferenceFrame::LocalWorldAligned);
    k.velocityA = frameVelocity(ma, A.data(), fa, ReferenceFrame::LocalWorldAligned);
  }
  if (B.nv() > 0) {
    pointJacobian(B.model(), B.data(), c.bodyB, o, k.JB);
    k.biasB = pointClassicalAcceleration(B.model(), B.data(), c.bodyB, o);
    k.velocityB = pointVelocity(B.model(), B.data(), c.bodyB, o);
  }
  const SE3 expected = B.data().bodyPlacement(c.bodyB) * c.anchor;
  k.drift.head<3>() = k.frameA.translation() - expected.translation();
  k.drift.tail<3>() = log3(k.frameA.rotation() * expected.rotation().transpose());

  const Eigen::Matrix3d& R = k.frameA.rotation();
  const Eigen::Vector3d n = -R.col(2), tx = R.col(0), ty = R.col(1);
  const auto& pts = ma.surface(c.surfaceA).points;
  const double mu = c.friction;
  const double scale = 1.0 / std::sqrt(1.0 + mu * mu);
  const int per = c.generatorsPerPoint();
  const bool grasp = c.kind == ContactKind::Grasp;
  for (int p = 0; p < c.points; ++p) {
    k.points.col(p) = k.frameA.actPoint(pts[static_cast<std::size_t>(p)]);
    const Eigen::Vector3d r = k.points.col(p) - o;
    const Eigen::Vector3d cone[4] = {(n + mu * tx) * scale, (n - mu * tx) * scale,
                                     (n + mu * ty) * scale, (n - mu * ty) * scale};
    const Eigen::Vector3d axes[6] = {n, -n, tx, -tx, ty, -ty};
    for (int g = 0; g < per; ++g) {
      const int col = per * p + g;
      // Unit generators, so a weight is the force magnitude along that direction.
      const Eigen::Vector3d d = grasp ? axes[g] : cone[g];
      k.generators.col(col) = d;
      k.Gw.col(col).head<3>() = d;
      k.Gw.col(col).tail<3>() = r.cross(d);
    }
  }
  if (A.nv() > 0) k.JAtG.noalias() = k.JA.transpose() * k.Gw;
  if (B.nv() > 0) k.JBtG.noalias() = k.JB.transpose() * k.Gw;
}

void World::combinedCom(const std::vector<int>& ids, Eigen::Vector3d& com, Eigen::Vector3d* vel,
                        Eigen::Vector3d* bias) const {
  double m = 0;
  com.setZero();
  if (vel) vel->setZero();
  if (bias) bias->setZero();
  for (int id : ids) {
    const Entity& e = entity(id);
    const double me = e.mass();
    m += me;
    com += me * e.data().com();
    if (vel) *vel += me * e.data().comVelocity();
    if (bias) *bias += me * e.data().comAcceleration();
  }
  if (m > 0) {
    com /= m;
    if (vel) *vel /= m;
    if (bias) *bias /= m;
  }
}

}  // namespace mrqp
