#pragma once
/// @file
/// Settings of the retargeting state machine: the `demonstration:` section of a scenario,
/// one struct per sub-section. Their schema (fsmOptionsBinding) reads, checks and
/// documents them (docs/retargeting.md's key tables are generated from it).

#include <limits>
#include <map>
#include <string>

#include "mrqp/config/schema.hpp"

namespace mrqp {

/// `demonstration.com`: the CoM task the FSM drives (on the multi-robot CoM).
struct FsmComOptions {
  double weight = 1000, stiffness = 30;
  double filterTime = 0.3;              ///< Low-pass time of the CoM reference (s).
  double feedback = 0.0;                ///< Gain on the measured CoM error (0: open loop).
  double verticalWeight = 1.0;          ///< Relative weight of the CoM height (horizontal: 1).
  double approachVerticalWeight = 0.1;  ///< The same while a contact is being added.
  bool heightFromHuman = true;          ///< z of the CoM reference follows the human's CoM.
};

/// `demonstration.tracking`: the tasks that make free robot surfaces follow the human's.
struct FsmTrackingOptions {
  double weight = 100, stiffness = 30, orientationWeight = 0.3;
  std::map<std::string, double> weights;  ///< Per robot surface, overriding `weight`.
  /// A link that left a support (a lifted foot) is kept at least this high above where it
  /// left it until its next contact: the human's swing skims the floor, and a robot foot
  /// lagging it by centimetres would scuff.
  double clearance = 0.05;
};

/// Where an object set down on the environment is placed.
enum class Placement {
  Whole,  ///< Its surface lies within the target surface, drawn towards the middle.
  /// Its surface's centre is `placementMargin` inside the target's edges, drawn only as far
  /// as that (a robot near its torque limits sets a box down by the edge it reaches).
  Centre
};

/// `demonstration.approach`: contact additions (a foot put down, a grasp, a set-down).
struct FsmApproachOptions {
  double weight = 3000, stiffness = 25;
  /// Stiffness of a robot link's approach to the environment (a foot coming down): a swing
  /// leg moved fast makes a stance foot slip; negative means `stiffness`.
  double environmentStiffness = -1;
  /// A contact is made when the gap along the target's normal is below `tolerance`, the
  /// offset within the surface below `slideTolerance` and the tilt below `angleTolerance`.
  double tolerance = 0.005, slideTolerance = 0.03, angleTolerance = 0.05;
  double timeout = 5.0;
  Placement placement = Placement::Whole;
  double placementMargin = 0.03;
  /// Weight holding a robot link's horizontal position (world x y) while it is brought onto
  /// an environment surface: a hand put on a table must land where the human's did (0: free).
  double holdWeight = 0.0;
  double touchForce = 10.0;  ///< Sensed force (N) that completes a closing set-down.
  /// First stop this far along the target's normal (pre-contact), then close in (m); a
  /// released link likewise first moves this far away along the normal before tracking.
  double standoff = 0.04;
  /// A contact just made takes its load over this long (s): its force bound grows from zero
  /// (as does a squeeze's least force), so that torques ramp instead of stepping. 0: at once.
  double loadTime = 0.2;
};

/// `demonstration.removal`: contact removals (a foot lifted, a grasp let go of, a lift-off).
struct FsmRemovalOptions {
  double margin = 0.02, speed = 0.05, timeout = 5.0;
  /// Letting go of an articulated object on a spring (a door held open): first ease it back
  /// towards the spring's rest until the spring's torque is below `unloadTorque` (N m), so
  /// that no sprung load is on the hand when the QP stops planning it. Infinite: let go at once.
  double unloadTorque = std::numeric_limits<double>::infinity();
  double unloadWeight = 3000, unloadStiffness = 9;
  /// Before a contact is removed its load is driven to zero over this long (s), as TSID's
  /// removeRigidContact(name, duration): the remaining contacts take it over gradually and
  /// the removal itself changes no force. 0: removed at once.
  double unloadTime = 0.2;
};

/// The whole `demonstration:` section but its mocap `source`.
struct FsmOptions {
  std::string events;       ///< Contact-event file (path as written in the scenario).
  std::string retargeting;  ///< Retargeting map file (path as written).
  double speed = 1.0;       ///< Demonstration playback speed.
  /// CoM reference: the centre of the support polygon h(E1), or the human's CoM through
  /// normalized offsets between support points (eqs. 31–33).
  enum class ComReference { SupportPolygon, Human } comReference = ComReference::SupportPolygon;
  FsmComOptions com;
  FsmTrackingOptions tracking;
  FsmApproachOptions approach;
  FsmRemovalOptions removal;
  double friction = 0.5;    ///< Friction the QP assumes for contacts it makes (below the real).
  double gripForce = 15.0;  ///< Least normal force of each robot-object contact (N).
  /// How far inside the object a palm's contact anchor sits (m): position-controlled hands
  /// squeeze by their servo stiffness times this depth.
  double gripDepth = 0.0;
  double settleTime = 1.0;  ///< After the last frame, keep tracking it this long (s).
  /// Live sources: how long to wait for the first frame, and for the next one (s).
  double liveTimeout = 10.0;
};

/// The schema of the `demonstration:` section, reading FsmOptions (and declaring `source`,
/// a mocap-source plugin the loader creates itself).
const Binding<FsmOptions>& fsmOptionsBinding();

}  // namespace mrqp
