#pragma once
/// @file
/// The human segment model the runtime needs: the sizes of a 23-segment human (about
/// 1.75 m, 70 kg) and the human contact frames (soles, palms, grips) that contact events
/// and retargeting maps refer to. Posing this human (forward kinematics of joint rotations,
/// limb IK, the quasi-static posture solver) is the demonstration generators' business:
/// mrqp/demo_gen/human_poser.hpp in apps/mrqp-demo-gen.
///
/// Segment frames follow mrqp/mocap/human_motion.hpp: origin at the proximal joint, all
/// frames equal to the world's in the N-pose (standing, arms hanging, palms facing the thighs).

#include <array>
#include <string_view>
#include <utility>

#include "mrqp/mocap/human_motion.hpp"

namespace mrqp {

/// Segment sizes (m) of the kinematic human in the N-pose; the defaults are an adult of
/// 1.75 m and 70 kg with standard proportions (hip joints at 0.53 of the height, thigh and
/// shank 0.245 each, shoulders at 0.82, upper arm 0.17, forearm 0.15). Vectors are for the
/// left side; the right side mirrors y.
struct HumanDimensions {
  double height = 1.75;         ///< Standing height (vertex), m.
  double mass = 70.0;           ///< Body mass, kg (for scenes; the CoM needs fractions only).
  double hipHeight = 0.93;      ///< Pelvis origin (mid-hip) above the ground.
  double hipHalfWidth = 0.085;  ///< Hip joint centre from the mid-sagittal plane.
  double thigh = 0.43;          ///< Hip to knee joint.
  double shank = 0.43;          ///< Knee to ankle joint (ankle height = hip - thigh - shank).
  Eigen::Vector3d ankleToBall{0.14, 0.0, -0.05};    ///< Toe segment origin in the foot frame.
  Eigen::Vector3d ballToToeTip{0.065, 0.0, -0.02};  ///< Toe tip in the toe frame.
  Eigen::Vector3d ankleToHeel{-0.06, 0.0, -0.07};   ///< Heel in the foot frame.
  double footWidth = 0.10;                          ///< Width of the sole.
  std::array<double, 4> lumbar{0.10, 0.10, 0.095, 0.095};  ///< Pelvis-L5, L5-L3, L3-T12, T12-T8.
  double t8ToNeck = 0.16;                                  ///< T8 origin to the neck's (C7/T1).
  double neck = 0.10;                                      ///< Neck origin to the head's (C1).
  double headTop = 0.17;                                   ///< Head origin to the vertex.
  Eigen::Vector3d t8ToShoulder{0.0, 0.03, 0.10};           ///< Shoulder (clavicle) segment origin.
  Eigen::Vector3d shoulderToArm{0.0, 0.16, 0.01};  ///< Shoulder joint in the shoulder segment.
  double upperArm = 0.30;                          ///< Shoulder to elbow joint.
  double forearm = 0.26;                           ///< Elbow to wrist joint.
  double handLength = 0.19;                        ///< Wrist to finger tip.
  /// Palm centre (on the palm skin) and grip centre (where a handle sits in the closed hand)
  /// in the RIGHT hand's frame; the left hand mirrors y.
  Eigen::Vector3d palm{0.0, 0.015, -0.07};
  Eigen::Vector3d grip{0.0, 0.025, -0.09};
};

/// The human's sizes and contact frames (no state: a HumanFrame from a mocap source or a
/// generator holds the segment poses).
class HumanModel {
 public:
  explicit HumanModel(const HumanDimensions& dimensions = {});
  /// The sizes it was built with.
  const HumanDimensions& dimensions() const { return dims_; }

  /// The contact frame of a robot surface name on the human (LeftFoot/RightFoot: sole centre,
  /// z down out of the sole, x forward; LeftHand/RightHand: palm centre, z out of the palm,
  /// x toward the fingers; LeftGripper/RightGripper: grip centre, axes as the palm) and the
  /// segment it is fixed to. Throws Error for another name.
  std::pair<Segment, SE3> contactInSegment(std::string_view robotSurface) const;
  /// World pose of that contact frame in `frame`.
  SE3 contactFrame(const HumanFrame& frame, std::string_view robotSurface) const;

 private:
  HumanDimensions dims_;
};

}  // namespace mrqp
