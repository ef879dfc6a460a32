#pragma once
/// @file
/// Estimators: plugins that refine what the controller believes about an object (its mass,
/// centre of mass and rotational inertia) from what is sensed while the robot holds it —
/// the wrenches its hands apply and the object's motion. The run feeds each estimator one
/// observation per control tick and publishes its estimate into the object's entity, so the
/// next QP plans with it (docs/estimators.md).

#include <Eigen/Core>
#include <span>
#include <string>

#include "mrqp/model/spatial.hpp"

namespace mrqp {

class World;

/// A force sensed on the object at a point (world frame): a contact of a holding hand.
struct SensedForce {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  ///< On the object (N).
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< Where it acts (m).
};

/// What is sensed of one object at the end of a control tick.
struct ObjectObservation {
  double time = 0;  ///< s.
  /// Pose of the object's frame in the world and its twist in that frame (body frame
  /// [v; w], as a floating base's velocity).
  SE3 pose;
  Vector6d twist = Vector6d::Zero();
  /// The forces the robot applies on it (its holding contacts); empty when not held.
  std::span<const SensedForce> forces;
  /// Whether the controller holds the object (a robot-object contact is active).
  bool held = false;
  /// Whether the controller's plan still rests the object on the environment.
  bool plannedSupported = false;
  /// Whether the object is sensed touching anything but the robot (the floor, a table):
  /// forces the robot does not measure act on it, so its weight is not what the hands carry.
  bool sensedSupported = false;
};

/// An estimate of an object's inertial parameters with its uncertainty.
struct InertiaEstimate {
  Inertia inertia;                                   ///< In the object's frame.
  double massStd = 0;                                ///< kg (one standard deviation).
  Eigen::Vector3d comStd = Eigen::Vector3d::Zero();  ///< m, per axis of the object frame.
  bool inertiaEstimated = false;                     ///< The rotational inertia was excited.
  long samples = 0;                                  ///< Observations used so far.
};

/// Refines the controller's belief about one object. Created per scenario entry
/// (`estimators: [{type: ..., object: box}]`); observe() is called every control tick, in
/// the run's thread, and must not allocate.
class InertiaEstimator {
 public:
  virtual ~InertiaEstimator() = default;
  /// The world entity it estimates.
  virtual int object() const = 0;
  /// Takes one tick's observation. Returns true when the estimate changed enough that the
  /// controller should take it now (belief() then gives it).
  virtual bool observe(const ObjectObservation& observation) = 0;
  /// What the controller should believe now: the prior until the data say otherwise.
  virtual const InertiaEstimate& belief() const = 0;
  /// A one-line state for logs ("mass 7.9 ± 0.1 kg from 120 samples").
  virtual std::string describe() const = 0;
};

/// What an estimator's factory gets besides its YAML node: the world (its object's entity,
/// whose current model is the prior) and the control period.
struct EstimatorContext {
  const World* world = nullptr;
  double dt = 0.005;  ///< s.
};

}  // namespace mrqp
