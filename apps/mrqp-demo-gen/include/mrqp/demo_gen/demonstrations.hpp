#pragma once
/// @file
/// Built-in human demonstrations generated from the kinematic human (human_poser.hpp):
/// procedural motions for tests (stand, wave, squat) and the three task demonstrations the
/// project ships in demos/ (box_lift, door_open, bag_retrieval) with their contact events
/// and scene descriptions. mrqp-demo-gen writes them out, the synthetic mocap source
/// streams them. Everything is in the human's world frame: x forward, y left,
/// z up, metres, seconds; the human starts standing with the pelvis above the origin.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "mrqp/demo_gen/human_poser.hpp"
#include "mrqp/mocap/contact_events.hpp"
#include "mrqp/mocap/demo_scene.hpp"
#include "mrqp/mocap/human_motion.hpp"

namespace mrqp::demo_gen {

/// A procedural demonstration: the human's pose as a function of time.
class DemoScript {
 public:
  virtual ~DemoScript() = default;
  /// Its name ("box_lift", ...).
  virtual const std::string& name() const = 0;
  /// Natural length (s); frameAt holds the last pose afterwards.
  virtual double duration() const = 0;
  /// The human at time t (clamped to [0, duration]); sets poses and valid, not time/index.
  virtual void frameAt(double t, HumanFrame& out) const = 0;
  /// Its contact events (the procedural motions: both feet on the ground, no events).
  virtual ContactEventFile contactEvents() const;
  /// Its scene (the procedural motions: the ground only).
  virtual DemoScene scene() const;
  /// The kinematic human it animates.
  const HumanPoser& human() const { return human_; }

 protected:
  HumanPoser human_;
};

/// Names of the built-in demonstrations: stand, wave, squat, box_lift, door_open, bag_retrieval.
const std::vector<std::string>& demoNames();
/// The demonstration named `name`; throws Error listing the names for an unknown one.
std::unique_ptr<DemoScript> makeDemoScript(std::string_view name);
/// Samples `script` at `rate` Hz from 0 to its duration (inclusive).
HumanMotion sampleDemo(const DemoScript& script, double rate);

}  // namespace mrqp::demo_gen
