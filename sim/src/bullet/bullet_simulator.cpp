// The Bullet backend of mrqp::Simulator: one btMultiBody per entity in a
// btMultiBodyDynamicsWorld, double precision, stepped at a fixed rate. docs/simulation.md
// ("Bullet") explains the choices; the comments here say why the code looks the way it does.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "bullet_includes.hpp"
#include "collision_shapes.hpp"
#include "joint_servo.hpp"
#include "mrqp/error.hpp"
#include "mrqp/model/algorithms.hpp"
#include "mrqp/model/data.hpp"
#include "mrqp/sim/simulator.hpp"
#include "multibody_builder.hpp"

namespace mrqp {
namespace {

using bullet::BodyMap;
using bullet::JointServo;
using bullet::toBt;
using bullet::toEigen;
using bullet::toSE3;

/// Joint deflection (rad, or m for prismatic joints) at which a default position servo
/// reaches its joint's effort limit: kp = effort / kServoDeflection.
constexpr double kServoDeflection = 2e-3;
/// Effort used to derive default gains for joints without an effort limit (N·m or N).
constexpr double kUnlimitedEffortForGains = 500;
/// Stands for "no bound" in solver rows (Bullet compares impulses with these).
constexpr double kNoBound = 1e30;

// Collision-object tags, in the objects' user indices: entity (-1 the ground), Model body,
// flags. The filter and the contact report read them back.
constexpr int kGroundEntity = -1;
constexpr int kFlagPlaceholder = 1;  // stand-in sphere of a body without geometry
constexpr int kFlagStatic = 2;       // never moves (ground, static entities, fixed bases)

void tag(btCollisionObject& o, int entity, int body, int flags) {
  o.setUserIndex(entity);
  o.setUserIndex2(body);
  o.setUserIndex3(flags);
}

/// Friction coefficients: per entity (and the ground), with per-pair overrides.
struct FrictionTable {
  double ground = 0.8;
  double patchRadius = 0.0;  // contact patch radius: torsional friction (SimOptions)
  std::vector<double> entity;
  std::map<std::pair<int, int>, double> pairs;

  double of(int e) const { return e < 0 ? ground : entity[static_cast<std::size_t>(e)]; }
  double between(int a, int b) const {
    if (auto it = pairs.find(std::minmax(a, b)); it != pairs.end()) return it->second;
    return of(a) * of(b);
  }
};

// Bullet calls this for every contact point the narrow phase reports (new or refreshed),
// which is where a pair's friction can be chosen; there is no per-pair material table.
// The function is global in Bullet, so it finds the table through the objects.
bool onContactAdded(btManifoldPoint& cp, const btCollisionObjectWrapper* w0, int, int,
                    const btCollisionObjectWrapper* w1, int, int) {
  const btCollisionObject* a = w0->getCollisionObject();
  const btCollisionObject* b = w1->getCollisionObject();
  const void* owner = a->getUserPointer() ? a->getUserPointer() : b->getUserPointer();
  if (owner) {
    const auto& table = *static_cast<const FrictionTable*>(owner);
    cp.m_combinedFriction = table.between(a->getUserIndex(), b->getUserIndex());
    cp.m_combinedSpinningFriction = torsionalFriction(cp.m_combinedFriction, table.patchRadius);
    cp.m_combinedRestitution = 0;
  }
  return true;
}

/// Which pairs of collision objects may touch: never placeholders, never two static
/// objects, never two parts of the same entity (no self-collision).
struct CollisionFilter : btOverlapFilterCallback {
  bool needBroadphaseCollision(btBroadphaseProxy* p0, btBroadphaseProxy* p1) const override {
    const auto* a = static_cast<const btCollisionObject*>(p0->m_clientObject);
    const auto* b = static_cast<const btCollisionObject*>(p1->m_clientObject);
    const int fa = a->getUserIndex3(), fb = b->getUserIndex3();
    if ((fa | fb) & kFlagPlaceholder) return false;
    if ((fa & kFlagStatic) && (fb & kFlagStatic)) return false;
    return a->getUserIndex() != b->getUserIndex();
  }
};

/// One simulated entity.
struct Entity {
  std::string name;
  std::shared_ptr<const Model> model;
  SimEntityOptions options;
  bool isStatic = false;
  int numJoints = 0;
  Eigen::VectorXd q0, v0;  // a static entity's state

  BodyMap map;
  std::unique_ptr<btMultiBody> body;
  std::vector<std::unique_ptr<btCollisionObject>> colliders;
  std::vector<std::unique_ptr<JointServo>> servos;  // per joint; null when not needed
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits;
  std::vector<int> jointLink;  // Bullet link of each joint
  std::vector<int> jointBody;  // Model body of each joint

  Eigen::VectorXd kp, kd, effort, qRef, vRef, tauCommand, tauApplied, tauFeedForward;
  std::vector<Vector6d> wrench;  // per Model body, world frame, moment about the body origin
  std::vector<int> wrenchBodies;
};

class BulletSimulator final : public Simulator {
 public:
  explicit BulletSimulator(const SimOptions& options);
  ~BulletSimulator() override;
  BulletSimulator(const BulletSimulator&) = delete;
  BulletSimulator& operator=(const BulletSimulator&) = delete;

  int addEntity(const std::string& name, std::shared_ptr<const Model> model,
                const Eigen::VectorXd& q0, const Eigen::VectorXd& v0,
                const SimEntityOptions& options) override;
  void setPairFriction(int entityA, int entityB, double mu) override;
  void setJointTargets(int entity, const Eigen::VectorXd& q, const Eigen::VectorXd& v) override;
  void setJointTorques(int entity, const Eigen::VectorXd& tau) override;
  void setExternalWrench(int entity, int body, const Vector6d& wrench) override;
  void step() override;
  double time() const override { return static_cast<double>(steps_) * options_.timeStep; }
  double timeStep() const override { return options_.timeStep; }
  void state(int entity, Eigen::VectorXd& q, Eigen::VectorXd& v) const override;
  Eigen::VectorXd appliedTorques(int entity) const override;
  std::vector<ContactReport> contacts() const override;
  void contacts(std::vector<ContactReport>& out) const override;
  std::string backend() const override { return "bullet"; }

 private:
  Entity& entity(int e, const char* what);
  const Entity& entity(int e, const char* what) const;
  void addStatic(Entity& e, int index);
  void addDynamic(Entity& e, int index);
  void setMultiBodyState(Entity& e, const Eigen::VectorXd& q, const Eigen::VectorXd& v);
  void configureServos(Entity& e);
  void applyInputs(Entity& e);

  SimOptions options_;
  long long steps_ = 0;
  FrictionTable friction_;
  CollisionFilter filter_;
  // Declaration order is destruction order in reverse: the world goes before the pieces it
  // uses; everything in it is removed by the destructor first.
  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btMultiBodyConstraintSolver> solver_;
  std::unique_ptr<btMultiBodyDynamicsWorld> world_;
  bullet::ShapeFactory shapes_;
  std::unique_ptr<btCollisionObject> ground_;
  std::vector<Entity> entities_;
  btAlignedObjectArray<btQuaternion> scratchRot_;
  btAlignedObjectArray<btVector3> scratchPos_;
};

BulletSimulator::BulletSimulator(const SimOptions& options) : options_(options) {
  checkSimOptions(options);
  config_ = std::make_unique<btDefaultCollisionConfiguration>();
  // Several contact points at once between a flat face and the plane, instead of one per
  // step gathered over a few steps: a foot set down flat is supported from its first step.
  config_->setPlaneConvexMultipointIterations(3, 3);
  dispatcher_ = std::make_unique<btCollisionDispatcher>(config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btMultiBodyConstraintSolver>();
  world_ = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                      solver_.get(), config_.get());
  world_->setGravity(toBt(options.gravity));
  btContactSolverInfo& info = world_->getSolverInfo();
  info.m_numIterations = std::max(1, options.solverIterations);
  info.m_timeStep = options.timeStep;
  // Two friction directions: a friction cone, not a single direction recomputed from the
  // sliding velocity. (Articulated warm starting was tried: no measurable effect on the
  // standing humanoid, whose joint errors come from the servo stiffness, so it stays off.)
  info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  info.m_solverMode &= ~SOLVER_RANDMIZE_ORDER;
  world_->getPairCache()->setOverlapFilterCallback(&filter_);
  gContactAddedCallback = &onContactAdded;
  friction_.ground = options.groundFriction;
  friction_.patchRadius = options.contactPatchRadius;
  if (options.ground) {
    ground_ = std::make_unique<btCollisionObject>();
    ground_->setCollisionShape(shapes_.groundPlane());
    ground_->setCollisionFlags(btCollisionObject::CF_STATIC_OBJECT |
                               btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
    ground_->setFriction(options.groundFriction);
    ground_->setRestitution(0);
    ground_->setUserPointer(&friction_);
    tag(*ground_, kGroundEntity, -1, kFlagStatic);
    world_->addCollisionObject(ground_.get(), btBroadphaseProxy::StaticFilter,
                               btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
  }
}

BulletSimulator::~BulletSimulator() {
  // Bullet does not own what it simulates, and removing an object cleans its contact pairs:
  // take everything out of the world before any of it is deleted.
  for (auto it = entities_.rbegin(); it != entities_.rend(); ++it) {
    for (auto& s : it->servos)
      if (s) world_->removeMultiBodyConstraint(s.get());
    for (auto& l : it->limits) world_->removeMultiBodyConstraint(l.get());
    for (auto& c : it->colliders) world_->removeCollisionObject(c.get());
    if (it->body) world_->removeMultiBody(it->body.get());
  }
  if (ground_) world_->removeCollisionObject(ground_.get());
  entities_.clear();
  ground_.reset();
  world_.reset();
}

Entity& BulletSimulator::entity(int e, const char* what) {
  if (e < 0 || e >= static_cast<int>(entities_.size()))
    throw Error(fmt::format("bullet simulator: {}: no entity {} (there are {})", what, e,
                            entities_.size()));
  return entities_[static_cast<std::size_t>(e)];
}

const Entity& BulletSimulator::entity(int e, const char* what) const {
  return const_cast<BulletSimulator*>(this)->entity(e, what);
}

int BulletSimulator::addEntity(const std::string& name, std::shared_ptr<const Model> model,
                               const Eigen::VectorXd& q0, const Eigen::VectorXd& v0,
                               const SimEntityOptions& options) {
  checkSimEntity(name, model.get(), q0, v0, options);
  const int index = static_cast<int>(entities_.size());
  Entity e;
  e.name = name;
  e.model = std::move(model);
  e.options = options;
  e.numJoints = e.model->nv() - e.model->firstActuatedDof();
  e.isStatic = options.isStatic || e.model->nv() == 0;
  e.q0 = q0;
  e.v0 = e.isStatic || v0.size() == 0 ? Eigen::VectorXd::Zero(e.model->nv()) : v0;
  const auto nj = static_cast<Eigen::Index>(e.numJoints);
  e.tauCommand = Eigen::VectorXd::Zero(nj);
  e.tauApplied = Eigen::VectorXd::Zero(nj);
  e.tauFeedForward = Eigen::VectorXd::Zero(nj);
  e.vRef = Eigen::VectorXd::Zero(nj);
  e.qRef = q0.tail(nj);
  e.wrench.assign(static_cast<std::size_t>(e.model->numBodies()), Vector6d::Zero());
  friction_.entity.push_back(options.friction);
  entities_.push_back(std::move(e));
  Entity& added = entities_.back();
  try {
    if (added.isStatic)
      addStatic(added, index);
    else
      addDynamic(added, index);
  } catch (...) {
    for (auto& c : added.colliders) world_->removeCollisionObject(c.get());
    entities_.pop_back();
    friction_.entity.pop_back();
    throw;
  }
  return index;
}

void BulletSimulator::addStatic(Entity& e, int index) {
  // Static entities are plain collision objects (one per body with geometry) frozen at q0:
  // Bullet then treats them like the ground, with no dynamics to integrate.
  const Model& model = *e.model;
  Data data(model);
  forwardKinematics(model, data, e.q0);
  for (int b = 0; b < model.numBodies(); ++b) {
    btCompoundShape* shape = shapes_.bodyShape(model, b, SE3());
    if (!shape) continue;
    auto obj = std::make_unique<btCollisionObject>();
    obj->setCollisionShape(shape);
    obj->setWorldTransform(toBt(data.bodyPlacement(b)));
    obj->setCollisionFlags(btCollisionObject::CF_STATIC_OBJECT |
                           btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
    obj->setFriction(e.options.friction);
    obj->setRestitution(0);
    obj->setUserPointer(&friction_);
    tag(*obj, index, b, kFlagStatic);
    world_->addCollisionObject(obj.get(), btBroadphaseProxy::StaticFilter,
                               btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
    e.colliders.push_back(std::move(obj));
  }
}

void BulletSimulator::addDynamic(Entity& e, int index) {
  const Model& model = *e.model;
  e.map = bullet::mapBodies(model);
  e.body = bullet::buildMultiBody(model, e.map);
  btMultiBody& mb = *e.body;
  for (int j = 0; j < e.numJoints; ++j) {
    const int b = model.dofBody(model.firstActuatedDof() + j);
    e.jointBody.push_back(b);
    e.jointLink.push_back(e.map.linkOfBody[static_cast<std::size_t>(b)]);
  }

  // A collider on every link, a never-colliding sphere where there is no geometry: Bullet
  // drops the joint constraints of links without one (their island is unknown).
  for (int b = 0; b < model.numBodies(); ++b) {
    const int link = e.map.linkOfBody[static_cast<std::size_t>(b)];
    if (link == BodyMap::kWorld) continue;
    auto col = std::make_unique<btMultiBodyLinkCollider>(&mb, link);
    btCollisionShape* shape =
        shapes_.bodyShape(model, b, e.map.bodyToLink[static_cast<std::size_t>(b)]);
    int flags = 0;
    if (!shape) {
      shape = shapes_.placeholder();
      flags |= kFlagPlaceholder;
    }
    if (link < 0 && !e.map.floating) flags |= kFlagStatic;
    col->setCollisionShape(shape);
    col->setCollisionFlags(col->getCollisionFlags() |
                           btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
    col->setFriction(e.options.friction);
    col->setRestitution(0);
    col->setActivationState(DISABLE_DEACTIVATION);
    col->setUserPointer(&friction_);
    tag(*col, index, b, flags);
    if (link < 0)
      mb.setBaseCollider(col.get());
    else
      mb.getLink(link).m_collider = col.get();
    e.colliders.push_back(std::move(col));
  }
  setMultiBodyState(e, e.q0, e.v0);
  for (auto& c : e.colliders) {
    const bool fixedPart = (c->getUserIndex3() & kFlagStatic) != 0;
    world_->addCollisionObject(
        c.get(), fixedPart ? btBroadphaseProxy::StaticFilter : btBroadphaseProxy::DefaultFilter,
        btBroadphaseProxy::AllFilter);
  }
  world_->addMultiBody(&mb);

  // Joint limits: Bullet's unilateral rows act once a limit is passed, pushing back with the
  // solver's ERP.
  const Eigen::VectorXd& lo = model.lowerPositionLimit();
  const Eigen::VectorXd& hi = model.upperPositionLimit();
  for (int j = 0; j < e.numJoints; ++j) {
    const Body& b = model.body(e.jointBody[static_cast<std::size_t>(j)]);
    const double l = lo[b.idxQ], u = hi[b.idxQ];
    if (b.continuous || (!std::isfinite(l) && !std::isfinite(u))) continue;
    auto limit = std::make_unique<btMultiBodyJointLimitConstraint>(
        &mb, e.jointLink[static_cast<std::size_t>(j)], std::isfinite(l) ? l : -kNoBound,
        std::isfinite(u) ? u : kNoBound);
    limit->setMaxAppliedImpulse(kNoBound);
    world_->addMultiBodyConstraint(limit.get());
    e.limits.push_back(std::move(limit));
  }
  configureServos(e);
}

void BulletSimulator::configureServos(Entity& e) {
  const Model& model = *e.model;
  const auto nj = static_cast<Eigen::Index>(e.numJoints);
  const int first = model.firstActuatedDof();
  e.effort = model.effortLimit().tail(nj);
  e.kp = Eigen::VectorXd::Zero(nj);
  e.kd = Eigen::VectorXd::Zero(nj);
  const Eigen::VectorXd damping = model.damping().tail(nj);
  if (e.options.control == JointControl::Position) {
    // Defaults: the servo reaches the effort limit at kServoDeflection of error, critically
    // damped against the joint's own inertia (the diagonal of M at q0).
    Data data(model);
    const Eigen::MatrixXd& M = crba(model, data, e.q0);
    for (Eigen::Index j = 0; j < nj; ++j) {
      const double effort = std::isfinite(e.effort[j]) ? e.effort[j] : kUnlimitedEffortForGains;
      e.kp[j] = e.options.kp.size() ? e.options.kp[j] : effort / kServoDeflection;
      e.kd[j] =
          e.options.kd.size() ? e.options.kd[j] : 2 * std::sqrt(e.kp[j] * M(first + j, first + j));
    }
  }
  e.servos.resize(static_cast<std::size_t>(nj));
  for (Eigen::Index j = 0; j < nj; ++j) {
    double kp = 0, kd = damping[j], qRef = 0;
    switch (e.options.control) {
      case JointControl::Position:
        // The model's viscous damping is folded into the servo: the same implicit row.
        kp = e.kp[j];
        kd += e.kd[j];
        break;
      case JointControl::Passive:
        if (e.options.springStiffness.size()) kp = e.options.springStiffness[j];
        if (e.options.springDamping.size()) kd += e.options.springDamping[j];
        // Without a rest position the spring holds the joint where it started.
        qRef = e.options.springRest.size()
                   ? e.options.springRest[j]
                   : e.q0[model.body(e.jointBody[static_cast<std::size_t>(j)]).idxQ];
        break;
      case JointControl::Torque:
        break;  // only the model's damping
    }
    // Position servos always exist (their bounds and targets change every step).
    if (kp == 0 && kd == 0 && e.options.control != JointControl::Position) continue;
    auto servo =
        std::make_unique<JointServo>(e.body.get(), e.jointLink[static_cast<std::size_t>(j)]);
    servo->setGains(kp, kd);
    servo->setTarget(qRef, 0);
    servo->setEffortBounds(-kNoBound, kNoBound);
    world_->addMultiBodyConstraint(servo.get());
    e.servos[static_cast<std::size_t>(j)] = std::move(servo);
  }
}

void BulletSimulator::setMultiBodyState(Entity& e, const Eigen::VectorXd& q,
                                        const Eigen::VectorXd& v) {
  const Model& model = *e.model;
  btMultiBody& mb = *e.body;
  if (e.map.floating) {
    const SE3& bodyToLink = e.map.bodyToLink[1];
    const Eigen::Quaterniond qB = Eigen::Quaterniond(q[6], q[3], q[4], q[5]).normalized();
    const Eigen::Matrix3d R = qB.toRotationMatrix();
    const Eigen::Quaterniond qL = qB * Eigen::Quaterniond(bodyToLink.rotation());
    mb.setBasePos(toBt(Eigen::Vector3d(q.head<3>() + R * bodyToLink.translation())));
    // Bullet stores the base orientation as the world-to-base rotation.
    mb.setWorldToBaseRot(btQuaternion(qL.x(), qL.y(), qL.z(), qL.w()).inverse());
    // mrqp: body twist at the body origin in body axes; Bullet: COM velocity, world axes.
    const Eigen::Vector3d w = R * v.segment<3>(3);
    const Eigen::Vector3d vCom = R * v.head<3>() + w.cross(R * bodyToLink.translation());
    mb.setBaseVel(toBt(vCom));
    mb.setBaseOmega(toBt(w));
  } else {
    mb.setBaseWorldTransform(btTransform::getIdentity());
    mb.setBaseVel(btVector3(0, 0, 0));
    mb.setBaseOmega(btVector3(0, 0, 0));
  }
  for (int j = 0; j < e.numJoints; ++j) {
    const Body& b = model.body(e.jointBody[static_cast<std::size_t>(j)]);
    const int link = e.jointLink[static_cast<std::size_t>(j)];
    mb.setJointPos(link, q[b.idxQ]);
    mb.setJointVel(link, v[b.idxV]);
  }
  const auto n = static_cast<int>(mb.getNumLinks()) + 1;
  scratchRot_.resize(n);
  scratchPos_.resize(n);
  mb.forwardKinematics(scratchRot_, scratchPos_);
  mb.updateCollisionObjectWorldTransforms(scratchRot_, scratchPos_);
  for (auto& c : e.colliders) c->setInterpolationWorldTransform(c->getWorldTransform());
}

void BulletSimulator::setPairFriction(int entityA, int entityB, double mu) {
  for (int x : {entityA, entityB})
    if (x != kGroundEntity) entity(x, "setPairFriction");
  checkPairFriction(entityA, entityB, mu);
  friction_.pairs[std::minmax(entityA, entityB)] = mu;
}

void BulletSimulator::setJointTargets(int index, const Eigen::VectorXd& q,
                                      const Eigen::VectorXd& v) {
  Entity& e = entity(index, "setJointTargets");
  if (q.size() != e.numJoints || (v.size() != 0 && v.size() != e.numJoints))
    throw Error(
        fmt::format("bullet simulator: setJointTargets on '{}': sizes {} and {}, "
                    "expected {} (one per joint)",
                    e.name, q.size(), v.size(), e.numJoints));
  e.qRef = q;
  if (v.size())
    e.vRef = v;
  else
    e.vRef.setZero();
}

void BulletSimulator::setJointTorques(int index, const Eigen::VectorXd& tau) {
  Entity& e = entity(index, "setJointTorques");
  if (tau.size() != e.numJoints)
    throw Error(fmt::format("bullet simulator: setJointTorques on '{}': size {}, expected {}",
                            e.name, tau.size(), e.numJoints));
  e.tauCommand = tau;
}

void BulletSimulator::setExternalWrench(int index, int body, const Vector6d& wrench) {
  Entity& e = entity(index, "setExternalWrench");
  if (body < 0 || body >= e.model->numBodies())
    throw Error(
        fmt::format("bullet simulator: setExternalWrench on '{}': no body {}", e.name, body));
  e.wrench[static_cast<std::size_t>(body)] = wrench;
  auto& list = e.wrenchBodies;
  const bool listed = std::find(list.begin(), list.end(), body) != list.end();
  if (wrench.isZero(0)) {
    if (listed) list.erase(std::find(list.begin(), list.end(), body));
  } else if (!listed) {
    list.push_back(body);
  }
}

void BulletSimulator::applyInputs(Entity& e) {
  btMultiBody& mb = *e.body;
  for (int j = 0; j < e.numJoints; ++j) {
    const auto js = static_cast<std::size_t>(j);
    const double effort = std::isfinite(e.effort[j]) ? e.effort[j] : kNoBound;
    const double tau = std::clamp(e.tauCommand[j], -effort, effort);
    switch (e.options.control) {
      case JointControl::Position:
        // The servo gets what the feed-forward leaves of the effort limit.
        e.tauFeedForward[j] = tau;
        e.servos[js]->setTarget(e.qRef[j], e.vRef[j]);
        e.servos[js]->setEffortBounds(-effort - tau, effort - tau);
        if (tau != 0) mb.addJointTorque(e.jointLink[js], tau);
        break;
      case JointControl::Torque:
        e.tauFeedForward[j] = tau;
        if (tau != 0) mb.addJointTorque(e.jointLink[js], tau);
        break;
      case JointControl::Passive:
        break;
    }
  }
  for (int b : e.wrenchBodies) {
    const Vector6d& w = e.wrench[static_cast<std::size_t>(b)];
    const int link = e.map.linkOfBody[static_cast<std::size_t>(b)];
    if (link == BodyMap::kWorld) continue;
    // Bullet applies forces at the link's COM: move the moment there from the body origin.
    const btCollisionObject* col = link < 0
                                       ? static_cast<const btCollisionObject*>(mb.getBaseCollider())
                                       : mb.getLink(link).m_collider;
    const SE3 oMl = toSE3(col->getWorldTransform());
    const Eigen::Vector3d com = oMl.translation();
    const Eigen::Vector3d origin =
        (oMl * e.map.bodyToLink[static_cast<std::size_t>(b)].inverse()).translation();
    const Eigen::Vector3d f = w.head<3>();
    const Eigen::Vector3d n = w.tail<3>() + (origin - com).cross(f);
    if (link < 0) {
      mb.addBaseForce(toBt(f));
      mb.addBaseTorque(toBt(n));
    } else {
      mb.addLinkForce(link, toBt(f));
      mb.addLinkTorque(link, toBt(n));
    }
  }
}

void BulletSimulator::step() {
  for (Entity& e : entities_)
    if (!e.isStatic) applyInputs(e);
  // maxSubSteps = 0: exactly one step of exactly timeStep (no interpolation, no
  // accumulator that could skip or double a step through rounding).
  world_->stepSimulation(options_.timeStep, 0, options_.timeStep);
  ++steps_;
  const double dt = options_.timeStep;
  for (Entity& e : entities_) {
    if (e.isStatic) continue;
    for (int j = 0; j < e.numJoints; ++j) {
      JointServo* servo = e.servos[static_cast<std::size_t>(j)].get();
      if (servo) servo->collectImpulse();
      switch (e.options.control) {
        case JointControl::Position:
          e.tauApplied[j] = servo->lastEffort(dt) + e.tauFeedForward[j];
          break;
        case JointControl::Torque:
          e.tauApplied[j] = e.tauFeedForward[j];
          break;
        case JointControl::Passive:
          e.tauApplied[j] = servo ? servo->lastEffort(dt) : 0.0;
          break;
      }
    }
  }
}

void BulletSimulator::state(int index, Eigen::VectorXd& q, Eigen::VectorXd& v) const {
  const Entity& e = entity(index, "state");
  if (e.isStatic) {
    q = e.q0;
    v = e.v0;
    return;
  }
  const Model& model = *e.model;
  const btMultiBody& mb = *e.body;
  q.resize(model.nq());
  v.resize(model.nv());
  if (e.map.floating) {
    const SE3& bodyToLink = e.map.bodyToLink[1];
    const btQuaternion worldToBase = mb.getWorldToBaseRot();
    // Composing quaternions (not rebuilding one from a matrix) keeps the sign continuous.
    const Eigen::Quaterniond qL(worldToBase.w(), -worldToBase.x(), -worldToBase.y(),
                                -worldToBase.z());
    Eigen::Quaterniond qB = qL * Eigen::Quaterniond(bodyToLink.rotation().transpose());
    qB.normalize();
    const Eigen::Matrix3d R = qB.toRotationMatrix();
    const Eigen::Vector3d comOffset = R * bodyToLink.translation();
    q.head<3>() = toEigen(mb.getBasePos()) - comOffset;
    q.segment<4>(3) << qB.x(), qB.y(), qB.z(), qB.w();
    const Eigen::Vector3d w = toEigen(mb.getBaseOmega());
    const Eigen::Vector3d vOrigin = toEigen(mb.getBaseVel()) - w.cross(comOffset);
    v.head<3>() = R.transpose() * vOrigin;
    v.segment<3>(3) = R.transpose() * w;
  }
  for (int j = 0; j < e.numJoints; ++j) {
    const Body& b = model.body(e.jointBody[static_cast<std::size_t>(j)]);
    const int link = e.jointLink[static_cast<std::size_t>(j)];
    q[b.idxQ] = mb.getJointPos(link);
    v[b.idxV] = mb.getJointVel(link);
  }
}

Eigen::VectorXd BulletSimulator::appliedTorques(int index) const {
  return entity(index, "appliedTorques").tauApplied;
}

std::vector<ContactReport> BulletSimulator::contacts() const {
  std::vector<ContactReport> out;
  contacts(out);
  return out;
}

void BulletSimulator::contacts(std::vector<ContactReport>& out) const {
  out.clear();
  const double dt = options_.timeStep;
  btDispatcher* dispatcher = world_->getDispatcher();
  for (int m = 0; m < dispatcher->getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* b = manifold->getBody1();
    // A is the moving side whenever there is one (as the ODE backend reports), so that the
    // ground and static entities are always B; Bullet's own order follows its pair cache.
    const double sign =
        (a->getUserIndex3() & kFlagStatic) && !(b->getUserIndex3() & kFlagStatic) ? -1.0 : 1.0;
    if (sign < 0) std::swap(a, b);
    for (int k = 0; k < manifold->getNumContacts(); ++k) {
      const btManifoldPoint& p = manifold->getContactPoint(k);
      // Points kept for warm starting that are apart and pushed nothing are not contacts.
      if (p.getDistance() > 0 && p.m_appliedImpulse == 0) continue;
      ContactReport r;
      r.entityA = a->getUserIndex();
      r.linkA = a->getUserIndex2();
      r.entityB = b->getUserIndex();
      r.linkB = b->getUserIndex2();
      r.point = 0.5 * (toEigen(p.getPositionWorldOnA()) + toEigen(p.getPositionWorldOnB()));
      // Bullet's normal points from its body 1 to its body 0 and its impulses act on body 0.
      const Eigen::Vector3d n = toEigen(p.m_normalWorldOnB);
      r.normal = sign * n;
      r.force =
          sign *
          (p.m_appliedImpulse * n + p.m_appliedImpulseLateral1 * toEigen(p.m_lateralFrictionDir1) +
           p.m_appliedImpulseLateral2 * toEigen(p.m_lateralFrictionDir2)) /
          dt;
      out.push_back(r);
    }
  }
}

}  // namespace

std::unique_ptr<Simulator> makeBulletSimulator(const SimOptions& options) {
  return std::make_unique<BulletSimulator>(options);
}

}  // namespace mrqp
