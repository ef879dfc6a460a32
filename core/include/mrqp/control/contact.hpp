#pragma once
/// @file
/// Contacts between surfaces of two entities, and their per-tick kinematics.

#include <Eigen/Core>
#include <limits>
#include <string>

#include "mrqp/model/spatial.hpp"

namespace mrqp {

/// How a contact transmits forces.
enum class ContactKind {
  Auto,        ///< Grasp when A's surface is a point set (a gripper), else Unilateral.
  Unilateral,  ///< Pushing only, inside linearized friction cones (soles, palms, a box on a table).
  Grasp,       ///< A closed gripper: forces in any direction at every point (it can pull).
};

/// A contact as configured: surface `surfaceA` of `entityA` touches `surfaceB` of
/// `entityB`. Forces act at A's contact points: for a unilateral contact inside friction
/// cones around −z of A's surface frame (pushing into A), for a grasp in any direction;
/// B receives the opposite forces.
struct ContactSpec {
  std::string entityA, surfaceA;
  std::string entityB, surfaceB;
  double friction = 0.7;        ///< Coulomb coefficient of the linearized cones.
  double minNormalForce = 0.0;  ///< Lower bound of the total normal force (N, unilateral).
  std::string name;             ///< Default "surfaceA/entityB" (e.g. "LeftFoot/ground").
  ContactKind kind = ContactKind::Auto;
};

/// A linear change of one of a contact's force bounds over time (World::rampContact*): from
/// `from` at world time `start` to `to` after `duration`; `uncap` makes the bound infinite
/// once it is reached (a contact being added: its force grows in, then is free).
struct ContactRamp {
  double from = 0, to = 0, start = 0, duration = 0;
  bool active = false, uncap = false;
  /// The bound at world time `t`.
  double at(double t) const;
};

/// A contact resolved against a world.
struct Contact {
  std::string name;
  int entityA = -1, surfaceA = -1;
  int entityB = -1, surfaceB = -1;
  double friction = 0.7;
  double minNormalForce = 0.0;
  /// Upper bound of each force-generator weight (N): infinite but while the contact's load is
  /// ramped in after it is made or out before it is removed (TSID's contact transitions), so
  /// that its force, and the torques it takes, change over a duration rather than in a tick.
  double maxGeneratorWeight = std::numeric_limits<double>::infinity();
  ContactRamp weightRamp;    ///< Drives maxGeneratorWeight while active.
  ContactRamp minForceRamp;  ///< Drives minNormalForce while active (a squeeze grown in).
  /// A's surface frame in the frame of the B body it touches, latched when the contact was
  /// made: the no-slip constraint holds it there.
  SE3 anchor;
  /// Where the anchor was moved from the latched pose (World::shiftContactAnchor), kept when
  /// the contact is latched again: a squeeze's few mm into the object survive re-sensing.
  SE3 anchorOffset;
  int bodyB = 0;                               ///< B's body carrying surfaceB.
  ContactKind kind = ContactKind::Unilateral;  ///< Resolved: Unilateral or Grasp.
  int points = 0;
  int numPoints() const { return points; }
  /// Generators per point: 4 cone edges (unilateral) or ±x, ±y, ±z (grasp).
  int generatorsPerPoint() const { return kind == ContactKind::Grasp ? 6 : 4; }
  int numGenerators() const { return generatorsPerPoint() * points; }
};

/// Per-tick kinematics of one contact (world axes, at the origin of A's surface frame).
struct ContactKinematics {
  SE3 frameA;                     ///< A's surface frame in the world.
  Matrix6Xd JA, JB;               ///< Point Jacobians of A and of B's body (6 × nv).
  Vector6d biasA, biasB;          ///< Jdot qdot of those points.
  Vector6d velocityA, velocityB;  ///< Their twists.
  Vector6d drift;                 ///< log of A's frame relative to the anchor (pose error).
  Eigen::Matrix<double, 6, Eigen::Dynamic> Gw;  ///< Wrench on A per unit generator weight.
  Matrix3Xd points;                             ///< Contact points in the world.
  Matrix3Xd generators;                         ///< Unit force direction of each generator.
  Eigen::MatrixXd JAtG, JBtG;                   ///< J_Aᵀ Gw and J_Bᵀ Gw (nv × generators).
};

}  // namespace mrqp
