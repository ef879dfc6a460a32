#include "mrqp/fsm/fsm_options.hpp"

namespace mrqp {
namespace {

Binding<FsmComOptions> comBinding() {
  using C = FsmComOptions;
  return std::move(
      Binding<C>("com", "the CoM task on the multi-robot CoM")
          .field("weight", &C::weight, nonNegative("weight of the CoM task"))
          .field("stiffness", &C::stiffness, nonNegative("kappa of eq. (7)", "1/s^2"))
          .field("filter_time", &C::filterTime,
                 nonNegative("first-order low-pass time constant of the CoM reference", "s"))
          .field(
              "feedback", &C::feedback,
              nonNegative("stabilizer gain on the simulated minus planned CoM error; 0: open loop"))
          .field("vertical_weight", &C::verticalWeight,
                 nonNegative("weight of the CoM height relative to the horizontal"))
          .field("approach_vertical_weight", &C::approachVerticalWeight,
                 nonNegative("the same while a contact is being added"))
          .field("height_from_human", &C::heightFromHuman,
                 {.doc = "the reference's height follows the human's CoM height"}));
}

Binding<FsmTrackingOptions> trackingBinding() {
  using T = FsmTrackingOptions;
  return std::move(
      Binding<T>("tracking", "the tasks that make free robot surfaces follow the human's")
          .field("weight", &T::weight, nonNegative("weight of each tracking task"))
          .field("stiffness", &T::stiffness, nonNegative("kappa of eq. (7)", "1/s^2"))
          .field("orientation_weight", &T::orientationWeight,
                 nonNegative("relative weight of their orientation (position: 1)"))
          .field(
              "weights", &T::weights,
              nonNegative("robot surface -> weight, overriding `weight` (e.g. {RightFoot: 100})"))
          .field(
              "clearance", &T::clearance,
              nonNegative("a lifted link stays this high above where it left its support", "m")));
}

Binding<FsmApproachOptions> approachBinding() {
  using A = FsmApproachOptions;
  return std::move(
      Binding<A>("approach", "contact additions: a foot put down, a grasp, a set-down")
          .field("weight", &A::weight, nonNegative("weight of the approach tasks"))
          .field("stiffness", &A::stiffness, nonNegative("kappa of the approach", "1/s^2"))
          .field("environment_stiffness", &A::environmentStiffness,
                 {.doc = "kappa of a robot link coming down on the environment (a foot); < 0: "
                         "`stiffness`",
                  .unit = "1/s^2"})
          .field("tolerance", &A::tolerance,
                 positive("gap along the normal below which the contact is made", "m"))
          .field("slide_tolerance", &A::slideTolerance,
                 positive("offset within the surface that still makes it", "m"))
          .field("angle_tolerance", &A::angleTolerance,
                 positive("tilt between the normals that still makes it", "rad"))
          .field(
              "timeout", &A::timeout,
              positive(
                  "an approach longer than this fails the run, naming the joints at their limits",
                  "s"))
          .field("standoff", &A::standoff,
                 nonNegative("pre-contact stop (and retreat) distance along the normal", "m"))
          .field("touch_force", &A::touchForce,
                 positive("sensed force that completes an object's set-down", "N"))
          .field(
              "hold_weight", &A::holdWeight,
              nonNegative("weight holding a link's world x y while it is put on the environment"))
          .choice("placement", &A::placement,
                  {{"whole", Placement::Whole}, {"centre", Placement::Centre}},
                  {.doc = "a set-down object lies wholly on the surface, or its centre the "
                          "margin inside it"})
          .field(
              "placement_margin", &A::placementMargin,
              nonNegative(
                  "`centre` placement: how far inside the target's edges the centre must be", "m"))
          .field("load_time", &A::loadTime,
                 nonNegative("a contact just made takes its load over this long: its force "
                             "bound grows from zero (0: at once)",
                             "s")));
}

Binding<FsmRemovalOptions> removalBinding() {
  using R = FsmRemovalOptions;
  return std::move(
      Binding<R>("removal", "contact removals: a foot lifted, a grasp let go of, a lift-off")
          .field(
              "margin", &R::margin,
              nonNegative("the CoM (or its capture point) this far inside the next support polygon",
                          "m"))
          .field("speed", &R::speed,
                 positive("CoM speed below which it has settled (or its capture point is inside)",
                          "m/s"))
          .field("timeout", &R::timeout,
                 positive("a CoM shift before a removal longer than this fails", "s"))
          .field("unload_torque", &R::unloadTorque,
                 nonNegative("a sprung object is eased back until its spring torque is below "
                             "this before it is let go of (inf: at once)",
                             "N m"))
          .field("unload_weight", &R::unloadWeight, nonNegative("weight of the easing task"))
          .field("unload_stiffness", &R::unloadStiffness,
                 nonNegative("kappa of the easing task", "1/s^2"))
          .field("unload_time", &R::unloadTime,
                 nonNegative("a contact's load is driven to zero over this long before it is "
                             "removed (0: removed at once)",
                             "s")));
}

Binding<FsmOptions> makeBinding() {
  using O = FsmOptions;
  SchemaField source = pluginField(
      "source", ValueKind::Plugin, "mocap source",
      {.doc = "mocap source: bvh, mvnx, synthetic, or lcm live (`mrqp run --live` sets it)",
       .required = true});
  return std::move(
      Binding<O>("demonstration", "a human demonstration retargeted by the contact-event FSM")
          .declare(std::move(source))
          .field("events", &O::events,
                 {.doc = "contact-event file (demos/*.events.yaml, docs/mocap.md)",
                  .required = true,
                  .format = "path"})
          .field("retargeting", &O::retargeting,
                 {.doc = "retargeting map of the robot (models/<robot>/retarget.yaml, "
                         "docs/retargeting.md)",
                  .required = true,
                  .format = "path"})
          .field("speed", &O::speed, positive("demonstration playback speed"))
          .choice("com_reference", &O::comReference,
                  {{"support_polygon", O::ComReference::SupportPolygon},
                   {"human", O::ComReference::Human}},
                  {.doc = "the CoM goes to h(E1), or follows the human's (eqs. 31-33)"})
          .section("com", &O::com, comBinding(), {.doc = "the CoM task"})
          .section("tracking", &O::tracking, trackingBinding(), {.doc = "link tracking"})
          .section("approach", &O::approach, approachBinding(), {.doc = "contact additions"})
          .section("removal", &O::removal, removalBinding(), {.doc = "contact removals"})
          .field(
              "friction", &O::friction,
              positive(
                  "friction the QP assumes for the contacts it makes (keep below the simulator's)"))
          .field("grip_force", &O::gripForce,
                 nonNegative("least normal force of each hand holding an object", "N"))
          .field(
              "grip_depth", &O::gripDepth,
              nonNegative("how far inside the object a palm's contact anchor sits (servos squeeze)",
                          "m"))
          .field("settle_time", &O::settleTime,
                 nonNegative("after the last frame, keep tracking it this long", "s"))
          .field("live_timeout", &O::liveTimeout,
                 {.doc = "live sources: longest wait for the first frame, and between frames",
                  .unit = "s",
                  .min = 0.0,
                  .max = 3600.0,
                  .exclusiveMin = true}));
}

}  // namespace

const Binding<FsmOptions>& fsmOptionsBinding() {
  static const Binding<FsmOptions> binding = makeBinding();
  return binding;
}

}  // namespace mrqp
