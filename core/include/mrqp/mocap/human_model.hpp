#pragma once
/// @file
/// A kinematic 23-segment human (about 1.75 m, 70 kg) for generating demonstrations:
/// joint rotations to segment poses by forward kinematics, analytic two-link IK for legs and
/// arms, a posture solver that keeps the centre of mass over a target, keyframe tracks, and
/// the human contact frames (soles, palms, grips) that contact events refer to.
///
/// Segment frames follow mrqp/mocap/human_motion.hpp: origin at the proximal joint, all
/// frames equal to the world's in the N-pose (standing, arms hanging, palms facing the thighs).

#include <array>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "mrqp/mocap/human_motion.hpp"

namespace mrqp {

/// Left or right limb; also the index in per-side arrays.
enum class Side : std::uint8_t { Left = 0, Right = 1 };
/// Index of a side in a std::array<T, 2>.
inline std::size_t sideIndex(Side s) {
  return static_cast<std::size_t>(s);
}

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

/// Joint-level posture: the pelvis pose and each segment's rotation in its parent's frame
/// (identity everywhere = N-pose; the pelvis entry is unused).
struct HumanPose {
  SE3 pelvis;
  std::array<Eigen::Matrix3d, kNumSegments> local;
  HumanPose() { local.fill(Eigen::Matrix3d::Identity()); }
  Eigen::Matrix3d& operator[](Segment s) { return local[static_cast<std::size_t>(s)]; }
  const Eigen::Matrix3d& operator[](Segment s) const { return local[static_cast<std::size_t>(s)]; }
};

/// What a hand should do: follow a wrist (Hand segment) pose, hang relaxed, or a blend.
struct HandGoal {
  SE3 wrist;          ///< Wanted world pose of the Hand segment.
  double weight = 0;  ///< 0: relaxed arm, 1: `wrist`; in between, interpolated.
  /// World direction the elbow moves toward when the arm bends (default: down, back, out).
  std::optional<Eigen::Vector3d> elbowHint;
};

/// A posture described by goals; HumanModel::solve() finds the joint rotations.
struct PostureGoal {
  SE3 pelvis;  ///< Pelvis pose (x, y moved by balance).
  Eigen::Vector3d trunk =
      Eigen::Vector3d::Zero();  ///< rpy of T8 over the pelvis, spread on 4 joints.
  Eigen::Vector3d neck = Eigen::Vector3d::Zero();  ///< rpy of the head over T8, on 2 joints.
  std::array<Eigen::Vector3d, 2> shoulders{Eigen::Vector3d::Zero(),
                                           Eigen::Vector3d::Zero()};  ///< rpy over T8.
  std::array<SE3, 2> feet;  ///< World poses of the Foot segments (ankles).
  std::array<HandGoal, 2> hands;
  /// Relaxed arm: upper-arm rpy in the trunk's heading frame (world vertical turned by the
  /// chest's yaw: arms hang with gravity whatever the trunk's lean), and elbow flexion (rad).
  std::array<Eigen::Vector3d, 2> relaxedArm{Eigen::Vector3d(-0.08, 0.05, 0.0),
                                            Eigen::Vector3d(0.08, 0.05, 0.0)};
  std::array<double, 2> relaxedElbow{0.15, 0.15};
  /// When set, the pelvis moves horizontally until the centre of mass (with `extraMass`)
  /// projects onto this point.
  std::optional<Eigen::Vector2d> comTarget;
  double extraMass = 0;  ///< A carried object (kg).
  Eigen::Vector3d extraMassPosition = Eigen::Vector3d::Zero();
};

/// The kinematic human.
class HumanModel {
 public:
  explicit HumanModel(const HumanDimensions& dimensions = {});
  const HumanDimensions& dimensions() const { return dims_; }
  /// Origin of `s` in its parent's frame (the N-pose offset; zero for the pelvis).
  const Eigen::Vector3d& offset(Segment s) const { return offsets_[static_cast<std::size_t>(s)]; }

  /// Segment poses of `pose` (every segment valid; time and index untouched).
  void forwardKinematics(const HumanPose& pose, HumanFrame& out) const;
  /// The N-pose standing at the origin: pelvis above (0, 0), soles on z = 0, facing +x.
  HumanPose nPose() const;
  /// The Foot segment pose of the N-pose for one side.
  SE3 standingFoot(Side side) const;

  /// Leg IK: rotations of the upper leg, lower leg and foot of `side` so that the Foot
  /// segment reaches `foot`, the knee bending toward `kneeHint` (default: the foot's forward).
  /// Pelvis pose taken from `pose`. Returns how far the target is out of reach (0 if reached;
  /// the leg then points straight at it).
  double solveLeg(Side side, HumanPose& pose, const SE3& foot,
                  const std::optional<Eigen::Vector3d>& kneeHint = std::nullopt) const;
  /// Arm IK for the Hand segment reaching `wrist`; `frame` must hold the FK of `pose` up to
  /// the shoulder segments. Returns the out-of-reach distance as solveLeg.
  double solveArm(Side side, HumanPose& pose, const HumanFrame& frame, const SE3& wrist,
                  const std::optional<Eigen::Vector3d>& elbowHint = std::nullopt) const;

  /// Solves `goal` (legs and arms by IK, balance by moving the pelvis) into `pose` and its
  /// FK `frame`. Throws Error when a limb cannot reach its goal or the balance does not converge.
  void solve(const PostureGoal& goal, HumanPose& pose, HumanFrame& frame) const;

  /// The contact frame of a robot surface name on the human (LeftFoot/RightFoot: sole centre,
  /// z down out of the sole, x forward; LeftHand/RightHand: palm centre, z out of the palm,
  /// x toward the fingers; LeftGripper/RightGripper: grip centre, axes as the palm) and the
  /// segment it is fixed to. Throws Error for another name.
  std::pair<Segment, SE3> contactInSegment(std::string_view robotSurface) const;
  /// World pose of that contact frame in `frame`.
  SE3 contactFrame(const HumanFrame& frame, std::string_view robotSurface) const;
  /// The Hand segment pose that puts the contact frame `robotSurface` at `contact`.
  SE3 segmentForContact(std::string_view robotSurface, const SE3& contact) const;

 private:
  HumanDimensions dims_;
  std::array<Eigen::Vector3d, kNumSegments> offsets_;
};

/// A keyframed vector signal: minimum-jerk blends between consecutive keys (zero velocity
/// and acceleration at each key), constant before the first key and after the last.
class Track {
 public:
  Track() = default;
  /// A track starting at `value` at time `t`.
  Track(double t, const Eigen::VectorXd& value) { key(t, value); }
  /// Adds a key; times must increase. Returns *this for chaining.
  Track& key(double t, const Eigen::VectorXd& value);
  /// Holds the last value until `t` (a key with the same value).
  Track& hold(double t);
  /// Value at `t`.
  Eigen::VectorXd at(double t) const;
  /// Time of the last key.
  double endTime() const;

 private:
  std::vector<std::pair<double, Eigen::VectorXd>> keys_;
};

/// The minimum-jerk profile 10s^3 - 15s^4 + 6s^5 of s in [0, 1] (clamped).
double minimumJerk(double s);

}  // namespace mrqp
