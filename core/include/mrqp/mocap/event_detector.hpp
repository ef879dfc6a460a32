#pragma once
/// @file
/// The interface of contact-event detector plugins: they propose the contact events of a
/// demonstration (what demos/*.events.yaml annotate by hand) from the motion and its scene.

#include "mrqp/mocap/contact_events.hpp"
#include "mrqp/mocap/demo_scene.hpp"
#include "mrqp/mocap/human_motion.hpp"

namespace mrqp {

/// Proposes contact events from a recorded motion and the scene it was recorded in.
/// Detectors are stateless between calls: detect() may be called on several motions.
class ContactEventDetector {
 public:
  virtual ~ContactEventDetector() = default;
  /// The contacts holding at the first frame (`initial`) and the events after it, in the
  /// contact-event file format, times in the motion's own clock from its first frame.
  /// `motion` and `scene` are left empty in the result; callers name the files.
  /// Throws DataError when the motion has no frame or lacks a segment the detector needs.
  virtual ContactEventFile detect(const HumanMotion& motion, const DemoScene& scene) const = 0;
};

}  // namespace mrqp
