#pragma once
/// @file
/// The physics simulator interface: entities built from core Models, stepped at a fixed
/// rate, read back in mrqp's own state convention. Backends: Bullet (reference), ODE.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "mrqp/model/model.hpp"
#include "mrqp/model/spatial.hpp"

namespace mrqp {

/// How an entity's joints are driven.
enum class JointControl {
  Position,  ///< PD servo on a setpoint, saturated at the joint's effort limit (HRP-2/HRP-4 style).
  Torque,    ///< Commanded torques (saturated at the effort limit).
  Passive,   ///< No actuation: joints follow their spring and damper (door), or swing freely.
};

/// Per-entity simulation options.
struct SimEntityOptions {
  JointControl control = JointControl::Passive;
  /// PD gains per joint (size nv minus the base's 6, or empty for defaults derived from the
  /// joint's effort limit and the link inertia).
  Eigen::VectorXd kp, kd;
  /// Passive joint spring stiffness, damping and rest position (size: joints; empty = none).
  Eigen::VectorXd springStiffness, springDamping, springRest;
  double friction = 0.8;  ///< Coulomb friction of this entity's colliders.
  bool isStatic = false;  ///< Fixed in the world and never moves (table, ground).
};

/// Options of a simulator.
struct SimOptions {
  double timeStep = 1e-3;  ///< Physics step (s).
  Eigen::Vector3d gravity{0, 0, -9.81};
  bool ground = true;  ///< An infinite static plane z = 0.
  double groundFriction = 0.8;
  int solverIterations = 50;  ///< Constraint solver iterations per step.
  /// Radius (m) of the contact patch each contact point stands for. Point contacts resist
  /// no twist about their normal, so a palm's grip would let a box turn freely in the hands;
  /// a disc of radius a under uniform pressure resists a twist up to (2/3) mu a times its
  /// normal force, which both backends apply at every contact point (0: none).
  double contactPatchRadius = 0.0;
};

/// Torsional friction coefficient (m) of a contact patch of radius `radius` with Coulomb
/// friction `mu`: the largest twisting moment per newton of normal force.
inline double torsionalFriction(double mu, double radius) {
  return 2.0 / 3.0 * mu * radius;
}

/// One contact point reported by the simulator (world frame).
struct ContactReport {
  int entityA = -1;  ///< Entity of the first body (-1: the ground plane).
  int linkA = -1;    ///< Body index in entityA's Model (1: a floating base; 0: the universe of a
                     ///< fixed base; -1: the ground plane).
  int entityB = -1;
  int linkB = -1;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< From B towards A.
  Eigen::Vector3d force = Eigen::Vector3d::Zero();    ///< Applied on A (B gets the opposite).
};

/// A physics simulator. Not copyable; one per run; deterministic for the same inputs.
class Simulator {
 public:
  virtual ~Simulator() = default;

  /// Adds an entity at configuration q0 (mrqp convention: quaternion base [x y z qx qy qz qw],
  /// body-twist base velocity v0, empty for at rest) and returns its index; bad arguments
  /// throw ConfigError (checkSimEntity). Colliders come from the Model's
  /// collision geometry (boxes, cylinders, spheres; meshes as their bounding boxes).
  virtual int addEntity(const std::string& name, std::shared_ptr<const Model> model,
                        const Eigen::VectorXd& q0, const Eigen::VectorXd& v0,
                        const SimEntityOptions& options) = 0;
  /// Friction coefficient used between two entities (overrides the product rule).
  virtual void setPairFriction(int entityA, int entityB, double mu) = 0;

  /// Position setpoints (and velocity feed-forward) of a Position-controlled entity, one
  /// value per joint (the nv minus base DoFs, in Model velocity order).
  virtual void setJointTargets(int entity, const Eigen::VectorXd& q, const Eigen::VectorXd& v) = 0;
  /// Feed-forward torques added to the servo (Position) or the commanded torques (Torque).
  virtual void setJointTorques(int entity, const Eigen::VectorXd& tau) = 0;
  /// A world-frame force and moment (about the body origin) on body `body` of `entity`,
  /// applied at every step until changed (zero removes it): used to push robots in tests.
  virtual void setExternalWrench(int entity, int body, const Vector6d& wrench) = 0;

  /// Advances one physics step.
  virtual void step() = 0;
  /// Simulated time (s) and step (s).
  virtual double time() const = 0;
  virtual double timeStep() const = 0;

  /// State of an entity in mrqp's convention (size nq and nv of its Model).
  virtual void state(int entity, Eigen::VectorXd& q, Eigen::VectorXd& v) const = 0;
  /// Torques the joints actually applied during the last step (after saturation).
  virtual Eigen::VectorXd appliedTorques(int entity) const = 0;
  /// Contact points of the last step.
  virtual std::vector<ContactReport> contacts() const = 0;
  /// The same into `out` (replaced), reusing its storage: no allocation once it has grown to
  /// the number of contact points (what is read at every physics step).
  virtual void contacts(std::vector<ContactReport>& out) const = 0;
  /// Name of the backend ("bullet", "ode").
  virtual std::string backend() const = 0;
};

/// Checks the options of a simulator before a backend builds anything, the same for every
/// backend: throws ConfigError naming the field (timeStep, groundFriction,
/// contactPatchRadius) and the value.
void checkSimOptions(const SimOptions& options);
/// Checks the arguments of Simulator::addEntity, the same for every backend: a model, q0 of
/// size nq, v0 of size nv or empty (at rest), per-joint options of size 0 or one per joint,
/// a non-negative friction. Throws ConfigError naming the entity and the field.
void checkSimEntity(const std::string& name, const Model* model, const Eigen::VectorXd& q0,
                    const Eigen::VectorXd& v0, const SimEntityOptions& options);
/// Checks the friction coefficient of Simulator::setPairFriction: ConfigError unless >= 0.
void checkPairFriction(int entityA, int entityB, double mu);

/// The Bullet backend (double precision btMultiBody).
std::unique_ptr<Simulator> makeBulletSimulator(const SimOptions& options);
/// The ODE backend.
std::unique_ptr<Simulator> makeOdeSimulator(const SimOptions& options);
/// A backend by name: "bullet" or "ode"; throws ConfigError otherwise.
std::unique_ptr<Simulator> makeSimulator(const std::string& backend, const SimOptions& options);

}  // namespace mrqp
