// The ODE backend of the simulator interface (ODE 0.16, double precision).
//
// Mapping (docs/simulation.md, "## ODE"):
// - every moving mrqp body is one dBody whose reference point is the body's centre of mass
//   and whose axes are the mrqp body axes: the two frames differ by the constant body-frame
//   offset `com`, converted exactly in both directions;
// - revolute joints are hinges and prismatic joints sliders, attached as (child, parent) at
//   the initial pose; ODE measures their position from that pose, so the mrqp coordinate is
//   the ODE reading plus the initial joint value (hinges are unwrapped across ±π);
// - Position control is an implicit PD servo inside the joint motor row (see servoRow()).

#include <fmt/format.h>
#include <ode/ode.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "mrqp/error.hpp"
#include "mrqp/model/algorithms.hpp"
#include "mrqp/model/data.hpp"
#include "mrqp/sim/mesh_bounds.hpp"
#include "mrqp/sim/simulator.hpp"
#include "ode_handles.hpp"

namespace mrqp {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

// Joint constraints: drift correction rate and a tiny regularization, so that the direct
// LCP factorization stays well posed when loops close through the ground (two feet).
constexpr double kWorldErp = 0.2;
constexpr double kWorldCfm = 1e-9;
// Contacts: ERP 0.2 and CFM 1e-6 are, at 1 ms, a spring of 2e8 N/m with 8e5 N s/m of
// damping (ERP = h k / (h k + d), CFM = 1 / (h k + d)): rigid for a 40 kg robot (2 µm of
// penetration) yet regularized enough for redundant contact sets.
constexpr double kContactErp = 0.2;
constexpr double kContactCfm = 1e-6;
// Penetration allowed before correction: stops resting contacts from chattering.
constexpr double kSurfaceLayer = 1e-4;
// Bounds the velocity used to push penetrating bodies apart (no explosive separation).
constexpr double kMaxCorrectingVelocity = 1.0;
constexpr int kMaxContactsPerPair = 8;
// Bodies without mass (placeholder links moved by a joint) still need one in ODE.
constexpr double kMinMass = 1e-3;
constexpr double kMinInertia = 1e-7;
// Default servo: saturate the effort limit at 10 mrad of error, damping time 20 ms.
constexpr double kDefaultSaturationError = 0.01;
constexpr double kDefaultDampingTime = 0.02;
// Default servo of joints without an effort limit: 10 Hz on the subtree inertia.
constexpr double kDefaultBandwidth = 2 * std::numbers::pi * 10;
// A mesh that cannot be read collides as a cube of this side.
constexpr double kPlaceholderSide = 0.05;

Vector3d toEigen(const dReal* v) {
  return Vector3d(v[0], v[1], v[2]);
}

Matrix3d rotationFromOde(const dReal* m) {
  Matrix3d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = m[4 * i + j];
  return R;
}

void rotationToOde(const Matrix3d& R, dMatrix3 m) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m[4 * i + j] = R(i, j);
    m[4 * i + 3] = 0;
  }
}

double odeBound(double x) {
  return std::isfinite(x) ? x : dInfinity;
}

/// One mrqp joint (revolute or prismatic) as an ODE hinge or slider.
struct Joint {
  int body = 0;          // mrqp body the joint moves
  bool revolute = true;  // hinge, else slider
  dJointID id = nullptr;
  double offset = 0;     // mrqp joint value at ODE's zero (the initial configuration)
  double lastRaw = 0;    // last ODE hinge reading, in (-π, π]
  double unwrapped = 0;  // ODE hinge angle followed across ±π
  double q = 0, qd = 0;  // mrqp joint position and rate after the last step
  double effort = 0;     // saturation of the servo and of commanded torques
  double kp = 0, kd = 0, damping = 0;
  double springK = 0, springD = 0, springRest = 0;
  double commanded = 0;  // torque added explicitly in Torque mode, after clamping
  dJointFeedback feedback{};
  // Where the constraint acted during the last step: ODE reports joint forces on the
  // child's centre of mass, the torque about the joint axis needs the lever to the anchor.
  Vector3d anchor = Vector3d::Zero(), childCom = Vector3d::Zero(), axis = Vector3d::UnitZ();
};

/// One entity: its model, ODE bodies (per mrqp body, null for the universe and for static
/// entities), joints in actuated velocity order and control inputs.
struct Entity {
  std::string name;
  std::shared_ptr<const Model> model;
  SimEntityOptions options;
  int firstJointDof = 0;
  std::vector<dBodyID> bodies;
  std::vector<Vector3d> com;  // centre of mass of each body in its frame (the ODE offset)
  std::vector<Joint> joints;
  VectorXd qTarget, vTarget, tau;
  std::vector<Vector6d> wrench;
  bool hasWrench = false;
  VectorXd q0;  // the configuration of a static entity (never changes)
  VectorXd applied;
};

/// What a collider belongs to.
struct GeomOwner {
  int entity = -1;
  int body = 0;
};

/// A contact found this step and the mrqp entities and bodies it joins.
struct PendingContact {
  dContact contact;
  int entityA, bodyA, entityB, bodyB;
};

/// The Simulator on one ODE world, one collision space and one contact joint group.
class OdeSimulator final : public Simulator {
 public:
  explicit OdeSimulator(const SimOptions& options) : options_(options) {
    checkSimOptions(options);
    world_.reset(dWorldCreate());
    space_.reset(dSimpleSpaceCreate(nullptr));
    contactGroup_.reset(dJointGroupCreate(0));
    dWorldSetGravity(world_.get(), options.gravity.x(), options.gravity.y(), options.gravity.z());
    dWorldSetERP(world_.get(), kWorldErp);
    dWorldSetCFM(world_.get(), kWorldCfm);
    dWorldSetContactSurfaceLayer(world_.get(), kSurfaceLayer);
    dWorldSetContactMaxCorrectingVel(world_.get(), kMaxCorrectingVelocity);
    if (options.ground) groundGeom_ = dCreatePlane(space_.get(), 0, 0, 1, 0);
  }
  // A world left mid-step by a divergence cannot be destroyed (see ode_handles.cpp): it is
  // leaked with its space and joints, and the library stays open.
  ~OdeSimulator() override {
    if (!diverged_) return;
    ode::LibraryRef::keepOpen({world_.release(), contactGroup_.release(), space_.release()});
  }

  int addEntity(const std::string& name, std::shared_ptr<const Model> model, const VectorXd& q0In,
                const VectorXd& v0In, const SimEntityOptions& options) override;
  void setPairFriction(int entityA, int entityB, double mu) override;
  void setJointTargets(int entity, const VectorXd& q, const VectorXd& v) override;
  void setJointTorques(int entity, const VectorXd& tau) override;
  void setExternalWrench(int entity, int body, const Vector6d& wrench) override;
  void step() override;
  double time() const override { return static_cast<double>(steps_) * options_.timeStep; }
  double timeStep() const override { return options_.timeStep; }
  void state(int entity, VectorXd& q, VectorXd& v) const override;
  VectorXd appliedTorques(int entity) const override { return get(entity).applied; }
  std::vector<ContactReport> contacts() const override { return reports_; }
  void contacts(std::vector<ContactReport>& out) const override { out = reports_; }
  std::string backend() const override { return "ode"; }

 private:
  Entity& get(int entity);
  const Entity& get(int entity) const;
  void buildBodies(Entity& e, const Data& data);
  void buildJoints(Entity& e, const Data& data, const VectorXd& q0);
  void buildColliders(int index, Entity& e, const Data& data);
  dGeomID makeGeom(const Geometry& g, SE3& placementInOut) const;
  void collide(dGeomID o1, dGeomID o2);
  GeomOwner owner(dGeomID g) const;
  double friction(int entityA, int entityB) const;
  void applyControls(Entity& e);
  void readJoints(Entity& e);
  static void nearCallback(void* self, dGeomID o1, dGeomID o2) {
    static_cast<OdeSimulator*>(self)->collide(o1, o2);
  }

  SimOptions options_;
  // Declaration order is destruction order reversed: geoms and contact joints go before
  // the world that owns the bodies, and the library reference outlives them all.
  ode::LibraryRef library_;
  ode::WorldHandle world_;
  ode::JointGroupHandle contactGroup_;
  ode::SpaceHandle space_;
  dGeomID groundGeom_ = nullptr;
  std::vector<std::unique_ptr<Entity>> entities_;
  std::vector<GeomOwner> geomOwners_;
  std::map<std::pair<int, int>, double> pairFriction_;
  std::vector<PendingContact> pending_;
  std::vector<dJointFeedback> contactFeedback_;
  std::vector<ContactReport> reports_;
  long long steps_ = 0;
  bool diverged_ = false;  // a step threw (ODE internal error): never stepped again
};

const Entity& OdeSimulator::get(int entity) const {
  if (entity < 0 || entity >= static_cast<int>(entities_.size())) {
    throw ConfigError(fmt::format("ode: no entity {} (there are {})", entity, entities_.size()));
  }
  return *entities_[static_cast<std::size_t>(entity)];
}

Entity& OdeSimulator::get(int entity) {
  return const_cast<Entity&>(std::as_const(*this).get(entity));
}

int OdeSimulator::addEntity(const std::string& name, std::shared_ptr<const Model> model,
                            const VectorXd& q0In, const VectorXd& v0In,
                            const SimEntityOptions& options) {
  checkSimEntity(name, model.get(), q0In, v0In, options);
  const Model& m = *model;
  auto e = std::make_unique<Entity>();
  e->name = name;
  e->model = model;
  e->options = options;
  e->firstJointDof = m.firstActuatedDof();
  const int nj = m.nv() - e->firstJointDof;
  for (int i = 1; i < m.numBodies(); ++i) {
    if (m.body(i).jointType == JointType::FreeFlyer && i != 1) {
      throw ModelError(
          fmt::format("ode: entity '{}': free flyer on body '{}' (only the root floats)", name,
                      m.body(i).name));
    }
  }

  VectorXd q0 = q0In;
  normalize(m, q0);
  const VectorXd v0 = v0In.size() ? v0In : VectorXd::Zero(m.nv());
  Data data(m);
  forwardKinematics(m, data, q0, v0);

  e->q0 = q0;
  e->qTarget = q0.tail(nj);
  e->vTarget = VectorXd::Zero(nj);
  e->tau = VectorXd::Zero(nj);
  e->applied = VectorXd::Zero(nj);
  e->wrench.assign(static_cast<std::size_t>(m.numBodies()), Vector6d::Zero());
  e->bodies.assign(static_cast<std::size_t>(m.numBodies()), nullptr);
  e->com.resize(static_cast<std::size_t>(m.numBodies()));
  for (int i = 0; i < m.numBodies(); ++i)
    e->com[static_cast<std::size_t>(i)] = m.body(i).inertia.com();

  if (!options.isStatic) {
    buildBodies(*e, data);
    buildJoints(*e, data, q0);
  }
  const int index = static_cast<int>(entities_.size());
  buildColliders(index, *e, data);
  entities_.push_back(std::move(e));
  return index;
}

void OdeSimulator::buildBodies(Entity& e, const Data& data) {
  const Model& m = *e.model;
  for (int i = 1; i < m.numBodies(); ++i) {
    const Inertia& I = m.body(i).inertia;
    double mass = I.mass();
    Matrix3d Ic = I.inertiaAboutCom();
    if (!(mass > 0)) {
      mass = kMinMass;
      Ic = Matrix3d::Identity() * kMinInertia;
    }
    // Degenerate (rod-like, point) inertias make ODE's mass check fail; a tiny isotropic
    // term keeps them positive definite without changing the dynamics measurably.
    Ic += Matrix3d::Identity() * kMinInertia;
    dMass dm;
    dMassSetParameters(&dm, mass, 0, 0, 0, Ic(0, 0), Ic(1, 1), Ic(2, 2), Ic(0, 1), Ic(0, 2),
                       Ic(1, 2));
    dBodyID b = dBodyCreate(world_.get());
    dBodySetMass(b, &dm);
    const SE3& oMi = data.bodyPlacement(i);
    const Vector3d& c = e.com[static_cast<std::size_t>(i)];
    const Vector3d pos = oMi.actPoint(c);
    dBodySetPosition(b, pos.x(), pos.y(), pos.z());
    dMatrix3 R;
    rotationToOde(oMi.rotation(), R);
    dBodySetRotation(b, R);
    // Body twist (at the body origin, body axes) to ODE's COM velocity in world axes.
    const Vector6d& twist = data.bodyVelocity(i);
    const Vector3d w = oMi.rotation() * twist.tail<3>();
    const Vector3d vCom = oMi.rotation() * twist.head<3>() + w.cross(oMi.rotation() * c);
    dBodySetLinearVel(b, vCom.x(), vCom.y(), vCom.z());
    dBodySetAngularVel(b, w.x(), w.y(), w.z());
    e.bodies[static_cast<std::size_t>(i)] = b;
  }
}

void OdeSimulator::buildJoints(Entity& e, const Data& data, const VectorXd& q0) {
  const Model& m = *e.model;
  const int nj = m.nv() - e.firstJointDof;
  e.joints.resize(static_cast<std::size_t>(nj));

  // Default gains need the inertia each joint drives: the CRBA diagonal at q0.
  Data work(m);
  const Eigen::MatrixXd& M = crba(m, work, q0);

  for (int i = 1; i < m.numBodies(); ++i) {
    const Body& body = m.body(i);
    if (body.jointType == JointType::FreeFlyer) continue;
    const int j = body.idxV - e.firstJointDof;
    Joint& jt = e.joints[static_cast<std::size_t>(j)];
    jt.body = i;
    jt.revolute = isRevolute(body.jointType);
    jt.offset = q0[body.idxQ];
    jt.q = jt.offset;
    jt.qd = 0;

    // The joint frame in the world at the initial pose: the parent's placement times the
    // joint placement (the child frame only adds a motion along the axis).
    const SE3 oMj = data.bodyPlacement(body.parent) * body.jointPlacement;
    const Vector3d axis = (oMj.rotation() * body.axis).normalized();
    const Vector3d& anchor = oMj.translation();
    dBodyID child = e.bodies[static_cast<std::size_t>(i)];
    dBodyID parent = e.bodies[static_cast<std::size_t>(body.parent)];  // null: the world
    if (jt.revolute) {
      jt.id = dJointCreateHinge(world_.get(), nullptr);
      dJointAttach(jt.id, child, parent);
      dJointSetHingeAnchor(jt.id, anchor.x(), anchor.y(), anchor.z());
      dJointSetHingeAxis(jt.id, axis.x(), axis.y(), axis.z());
      jt.lastRaw = dJointGetHingeAngle(jt.id);
      jt.unwrapped = jt.lastRaw;
      jt.qd = dJointGetHingeAngleRate(jt.id);
    } else {
      jt.id = dJointCreateSlider(world_.get(), nullptr);
      dJointAttach(jt.id, child, parent);
      dJointSetSliderAxis(jt.id, axis.x(), axis.y(), axis.z());
      jt.qd = dJointGetSliderPositionRate(jt.id);
    }
    dJointSetFeedback(jt.id, &jt.feedback);

    // Position limits as stops, relative to ODE's zero. ODE hinge stops only work inside
    // [-π, π] of the attachment pose; wider ranges are left unlimited.
    const double lo = m.lowerPositionLimit()[body.idxQ] - jt.offset;
    const double hi = m.upperPositionLimit()[body.idxQ] - jt.offset;
    const double reach = jt.revolute ? std::numbers::pi : std::numeric_limits<double>::infinity();
    auto setParam = [&](int p, double value) {
      if (jt.revolute) {
        dJointSetHingeParam(jt.id, p, value);
      } else {
        dJointSetSliderParam(jt.id, p, value);
      }
    };
    if (std::isfinite(lo) && std::isfinite(hi) && lo >= -reach && hi <= reach && lo <= hi) {
      setParam(dParamLoStop, lo);
      setParam(dParamHiStop, hi);
    }

    // Gains and springs.
    jt.effort = m.effortLimit()[body.idxV];
    jt.damping = m.damping()[body.idxV];
    const SimEntityOptions& o = e.options;
    const double inertia = std::max(M(body.idxV, body.idxV), kMinInertia);
    if (o.kp.size()) {
      jt.kp = o.kp[j];
    } else if (std::isfinite(jt.effort) && jt.effort > 0) {
      jt.kp = jt.effort / kDefaultSaturationError;
    } else {
      jt.kp = inertia * kDefaultBandwidth * kDefaultBandwidth;
    }
    if (o.kd.size()) {
      jt.kd = o.kd[j];
    } else if (std::isfinite(jt.effort) && jt.effort > 0) {
      jt.kd = std::max(kDefaultDampingTime * jt.kp, 2 * std::sqrt(jt.kp * inertia));
    } else {
      jt.kd = 2 * std::sqrt(jt.kp * inertia);
    }
    if (o.springStiffness.size()) jt.springK = o.springStiffness[j];
    if (o.springDamping.size()) jt.springD = o.springDamping[j];
    jt.springRest = o.springRest.size() ? o.springRest[j] : jt.offset;
  }
}

dGeomID OdeSimulator::makeGeom(const Geometry& g, SE3& placement) const {
  switch (g.shape) {
    case Geometry::Shape::Box:
      return dCreateBox(nullptr, g.size.x(), g.size.y(), g.size.z());
    case Geometry::Shape::Cylinder:
      return dCreateCylinder(nullptr, g.radius, g.length);
    case Geometry::Shape::Sphere:
      return dCreateSphere(nullptr, g.radius);
    case Geometry::Shape::Mesh:
      break;
  }
  // Meshes collide as their bounding box: contacts on convex hulls or trimeshes would cost
  // far more for the boxy links this project simulates.
  const std::string& file = g.meshFile.empty() ? g.meshUri : g.meshFile;
  if (auto box = mrqp::meshBounds(file, g.scale)) {
    const Vector3d size = box->sizes().cwiseMax(1e-4);
    placement = placement * SE3(Matrix3d::Identity(), box->center());
    return dCreateBox(nullptr, size.x(), size.y(), size.z());
  }
  std::fprintf(stderr, "ode: cannot read mesh '%s' of link '%s': colliding as a %.0f mm cube\n",
               file.c_str(), g.link.c_str(), kPlaceholderSide * 1000);
  return dCreateBox(nullptr, kPlaceholderSide, kPlaceholderSide, kPlaceholderSide);
}

void OdeSimulator::buildColliders(int index, Entity& e, const Data& data) {
  const Model& m = *e.model;
  for (const Geometry& g : m.collisions()) {
    const Frame& frame = m.frame(g.frame);
    SE3 bMg = frame.placement * g.origin;  // geometry in its body frame
    dGeomID geom = makeGeom(g, bMg);
    dSpaceAdd(space_.get(), geom);
    geomOwners_.push_back({index, frame.body});
    dGeomSetData(geom, reinterpret_cast<void*>(static_cast<std::uintptr_t>(geomOwners_.size())));
    dBodyID body = e.bodies[static_cast<std::size_t>(frame.body)];
    dMatrix3 R;
    if (body) {
      dGeomSetBody(geom, body);
      const Vector3d offset = bMg.translation() - e.com[static_cast<std::size_t>(frame.body)];
      dGeomSetOffsetPosition(geom, offset.x(), offset.y(), offset.z());
      rotationToOde(bMg.rotation(), R);
      dGeomSetOffsetRotation(geom, R);
    } else {
      // The universe of a fixed-base entity, or any body of a static one.
      const SE3 oMg = data.bodyPlacement(frame.body) * bMg;
      dGeomSetPosition(geom, oMg.translation().x(), oMg.translation().y(), oMg.translation().z());
      rotationToOde(oMg.rotation(), R);
      dGeomSetRotation(geom, R);
    }
  }
}

GeomOwner OdeSimulator::owner(dGeomID g) const {
  const auto tag = reinterpret_cast<std::uintptr_t>(dGeomGetData(g));
  if (tag == 0) return {};  // the ground plane
  return geomOwners_[tag - 1];
}

void OdeSimulator::setPairFriction(int entityA, int entityB, double mu) {
  if (entityA != -1) get(entityA);
  if (entityB != -1) get(entityB);
  checkPairFriction(entityA, entityB, mu);
  pairFriction_[{std::min(entityA, entityB), std::max(entityA, entityB)}] = mu;
}

double OdeSimulator::friction(int entityA, int entityB) const {
  auto it = pairFriction_.find({std::min(entityA, entityB), std::max(entityA, entityB)});
  if (it != pairFriction_.end()) return it->second;
  auto mu = [&](int e) {
    return e < 0 ? options_.groundFriction
                 : entities_[static_cast<std::size_t>(e)]->options.friction;
  };
  return mu(entityA) * mu(entityB);  // the product rule, as Bullet combines frictions
}

void OdeSimulator::collide(dGeomID o1, dGeomID o2) {
  GeomOwner a = owner(o1), b = owner(o2);
  // No self-collision: a robot's links overlap at their joints by construction.
  if (a.entity == b.entity) return;
  // The contact joint reports forces on its first body: put the moving side first.
  if (!dGeomGetBody(o1)) {
    std::swap(o1, o2);
    std::swap(a, b);
  }
  if (!dGeomGetBody(o1)) return;  // two static colliders
  dContactGeom found[kMaxContactsPerPair];
  const int n = dCollide(o1, o2, kMaxContactsPerPair, found, sizeof(dContactGeom));
  if (n <= 0) return;
  const double mu = friction(a.entity, b.entity);
  for (int k = 0; k < n; ++k) {
    PendingContact pc{};
    pc.contact.geom = found[k];
    pc.contact.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
    pc.contact.surface.mu = mu;
    if (const double spin = torsionalFriction(mu, options_.contactPatchRadius); spin > 0) {
      // Without dContactAxisDep ODE applies one rolling coefficient to all three axes; with
      // it, mu2 must repeat mu (the second friction direction would be frictionless).
      pc.contact.surface.mode |= dContactRolling | dContactAxisDep;
      pc.contact.surface.mu2 = mu;
      pc.contact.surface.rho = pc.contact.surface.rho2 = 0;
      pc.contact.surface.rhoN = spin;
    }
    pc.contact.surface.soft_erp = kContactErp;
    pc.contact.surface.soft_cfm = kContactCfm;
    pc.entityA = a.entity;
    pc.bodyA = a.body;
    pc.entityB = b.entity;
    pc.bodyB = b.entity < 0 ? -1 : b.body;
    pending_.push_back(pc);
  }
}

void OdeSimulator::setJointTargets(int entity, const VectorXd& q, const VectorXd& v) {
  Entity& e = get(entity);
  const auto nj = e.qTarget.size();
  if (q.size() != nj || (v.size() != 0 && v.size() != nj)) {
    throw ConfigError(fmt::format("ode: entity '{}': joint targets of size {} / {}, expected {}",
                                  e.name, q.size(), v.size(), nj));
  }
  e.qTarget = q;
  if (v.size()) {
    e.vTarget = v;
  } else {
    e.vTarget.setZero();
  }
}

void OdeSimulator::setJointTorques(int entity, const VectorXd& tau) {
  Entity& e = get(entity);
  if (tau.size() != e.tau.size()) {
    throw ConfigError(fmt::format("ode: entity '{}': torques of size {}, expected {}", e.name,
                                  tau.size(), e.tau.size()));
  }
  e.tau = tau;
}

void OdeSimulator::setExternalWrench(int entity, int body, const Vector6d& wrench) {
  Entity& e = get(entity);
  if (body < 0 || body >= e.model->numBodies()) {
    throw ConfigError(fmt::format("ode: entity '{}' has no body {}", e.name, body));
  }
  e.wrench[static_cast<std::size_t>(body)] = wrench;
  e.hasWrench =
      std::any_of(e.wrench.begin(), e.wrench.end(), [](const Vector6d& w) { return !w.isZero(0); });
}

// The joint motor row solves J v' = c - cfm λ for the torque λ, within ±FMax, with v' the
// joint rate at the end of the step. Choosing cfm = 1 / (kd + h kp) and
// c = (τff + kp (q* - q) + kd v*) cfm gives
//   λ = τff + kp (q* - q - h v') + kd (v* - v'),
// a PD servo evaluated at the end of the step: unconditionally stable however stiff the
// gains and light the link, and the whole torque, feed-forward included, saturates.
void setMotor(const Joint& jt, double c, double cfm, double fmax) {
  if (jt.revolute) {
    dJointSetHingeParam(jt.id, dParamVel, c);
    dJointSetHingeParam(jt.id, dParamCFM, cfm);
    dJointSetHingeParam(jt.id, dParamFMax, fmax);
  } else {
    dJointSetSliderParam(jt.id, dParamVel, c);
    dJointSetSliderParam(jt.id, dParamCFM, cfm);
    dJointSetSliderParam(jt.id, dParamFMax, fmax);
  }
}

void servoRow(const Joint& jt, double h, double kp, double kd, double qRef, double vRef, double ff,
              double fmax) {
  const double denom = kd + h * kp;
  if (!(denom > 0)) {
    setMotor(jt, 0, kWorldCfm, 0);  // FMax 0 switches the motor off
    return;
  }
  setMotor(jt, (ff + kp * (qRef - jt.q) + kd * vRef) / denom, 1 / denom, fmax);
}

void OdeSimulator::applyControls(Entity& e) {
  const double h = options_.timeStep;
  const Model& m = *e.model;
  for (std::size_t j = 0; j < e.joints.size(); ++j) {
    Joint& jt = e.joints[j];
    const auto jj = static_cast<Eigen::Index>(j);
    const double effort = odeBound(jt.effort);
    switch (e.options.control) {
      case JointControl::Position:
        servoRow(jt, h, jt.kp, jt.kd, e.qTarget[jj], e.vTarget[jj], e.tau[jj], effort);
        break;
      case JointControl::Torque:
        jt.commanded = std::clamp(e.tau[jj], -jt.effort, jt.effort);
        if (jt.revolute) {
          dJointAddHingeTorque(jt.id, jt.commanded);
        } else {
          dJointAddSliderForce(jt.id, jt.commanded);
        }
        servoRow(jt, h, 0, jt.damping, 0, 0, 0, dInfinity);
        break;
      case JointControl::Passive:
        servoRow(jt, h, jt.springK, jt.springD + jt.damping, jt.springRest, 0, 0, dInfinity);
        break;
    }
    // The lever from the child's COM to the anchor, as the step will see it.
    dBodyID child = e.bodies[static_cast<std::size_t>(jt.body)];
    jt.childCom = toEigen(dBodyGetPosition(child));
    dVector3 v;
    if (jt.revolute) {
      dJointGetHingeAnchor(jt.id, v);
      jt.anchor = toEigen(v);
      dJointGetHingeAxis(jt.id, v);
    } else {
      dJointGetSliderAxis(jt.id, v);
    }
    jt.axis = toEigen(v);
  }
  if (e.hasWrench) {
    for (int i = 1; i < m.numBodies(); ++i) {
      const Vector6d& w = e.wrench[static_cast<std::size_t>(i)];
      dBodyID b = e.bodies[static_cast<std::size_t>(i)];
      if (!b || w.isZero(0)) continue;
      // The moment is given about the mrqp body origin; ODE applies it about the COM.
      const Matrix3d R = rotationFromOde(dBodyGetRotation(b));
      const Vector3d originFromCom = -(R * e.com[static_cast<std::size_t>(i)]);
      const Vector3d f = w.head<3>();
      const Vector3d n = w.tail<3>() + originFromCom.cross(f);
      dBodyAddForce(b, f.x(), f.y(), f.z());
      dBodyAddTorque(b, n.x(), n.y(), n.z());
    }
  }
}

void OdeSimulator::readJoints(Entity& e) {
  for (std::size_t j = 0; j < e.joints.size(); ++j) {
    Joint& jt = e.joints[j];
    if (jt.revolute) {
      const double raw = dJointGetHingeAngle(jt.id);
      jt.unwrapped += std::remainder(raw - jt.lastRaw, 2 * std::numbers::pi);
      jt.lastRaw = raw;
      jt.q = jt.offset + jt.unwrapped;
      jt.qd = dJointGetHingeAngleRate(jt.id);
    } else {
      jt.q = jt.offset + dJointGetSliderPosition(jt.id);
      jt.qd = dJointGetSliderPositionRate(jt.id);
    }
    double applied;
    if (e.options.control == JointControl::Torque) {
      applied = jt.commanded;
    } else if (jt.revolute) {
      // Torque on the child about the anchor: the hinge's positional rows act at the anchor
      // and its angular rows are normal to the axis, so only the motor and the stops remain.
      const Vector3d t =
          toEigen(jt.feedback.t1) + (jt.childCom - jt.anchor).cross(toEigen(jt.feedback.f1));
      applied = t.dot(jt.axis);
    } else {
      applied = toEigen(jt.feedback.f1).dot(jt.axis);
    }
    e.applied[static_cast<Eigen::Index>(j)] = applied;
  }
}

void OdeSimulator::step() {
  dJointGroupEmpty(contactGroup_.get());
  pending_.clear();
  dSpaceCollide(space_.get(), this, &OdeSimulator::nearCallback);
  // Sized before any joint points into it: feedback addresses must not move.
  contactFeedback_.assign(pending_.size(), dJointFeedback{});
  for (std::size_t k = 0; k < pending_.size(); ++k) {
    PendingContact& pc = pending_[k];
    dJointID cj = dJointCreateContact(world_.get(), contactGroup_.get(), &pc.contact);
    dJointAttach(cj, dGeomGetBody(pc.contact.geom.g1), dGeomGetBody(pc.contact.geom.g2));
    dJointSetFeedback(cj, &contactFeedback_[k]);
  }
  for (auto& e : entities_) {
    if (!e->options.isStatic) applyControls(*e);
  }

  if (diverged_) throw Error("simulator: ODE was stepped again after it diverged");
  try {
    dWorldStep(world_.get(), options_.timeStep);
  } catch (const Error&) {
    diverged_ = true;  // the world is left mid-step: it is not stepped again
    throw;
  }
  ++steps_;

  for (auto& e : entities_) {
    if (!e->options.isStatic) readJoints(*e);
  }
  reports_.resize(pending_.size());
  for (std::size_t k = 0; k < pending_.size(); ++k) {
    const PendingContact& pc = pending_[k];
    ContactReport& r = reports_[k];
    r.entityA = pc.entityA;
    r.linkA = pc.bodyA;
    r.entityB = pc.entityB;
    r.linkB = pc.bodyB;
    r.point = toEigen(pc.contact.geom.pos);
    r.normal = toEigen(pc.contact.geom.normal);  // ODE: into the first geom, i.e. from B to A
    r.force = toEigen(contactFeedback_[k].f1);
  }
}

void OdeSimulator::state(int entity, VectorXd& q, VectorXd& v) const {
  const Entity& e = get(entity);
  const Model& m = *e.model;
  if (e.options.isStatic) {
    q = e.q0;
    v = VectorXd::Zero(m.nv());
    return;
  }
  q.resize(m.nq());
  v.resize(m.nv());
  if (m.hasFloatingBase()) {
    dBodyID b = e.bodies[1];
    const Matrix3d R = rotationFromOde(dBodyGetRotation(b));
    const Vector3d comOffset = R * e.com[1];  // origin to COM, world axes
    const Vector3d origin = toEigen(dBodyGetPosition(b)) - comOffset;
    const dReal* quat = dBodyGetQuaternion(b);  // ODE order: w x y z
    q.head<3>() = origin;
    q.segment<4>(3) << quat[1], quat[2], quat[3], quat[0];
    const Vector3d w = toEigen(dBodyGetAngularVel(b));
    const Vector3d vOrigin = toEigen(dBodyGetLinearVel(b)) - w.cross(comOffset);
    v.head<3>() = R.transpose() * vOrigin;
    v.segment<3>(3) = R.transpose() * w;
  }
  for (const Joint& jt : e.joints) {
    const Body& body = m.body(jt.body);
    q[body.idxQ] = jt.q;
    v[body.idxV] = jt.qd;
  }
}

}  // namespace

std::unique_ptr<Simulator> makeOdeSimulator(const SimOptions& options) {
  return std::make_unique<OdeSimulator>(options);
}

}  // namespace mrqp
