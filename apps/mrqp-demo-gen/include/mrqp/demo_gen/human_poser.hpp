#pragma once
/// @file
/// Poses the human segment model (mrqp/mocap/human_model.hpp) for the scripted
/// demonstrations: joint rotations to segment poses by forward kinematics, analytic two-link
/// IK for legs and arms, and a posture solver that keeps the centre of mass over a target
/// (the demonstrations are quasi-static). The runtime never poses a human, it reads one, so
/// this lives with the generators and not in libmrqp_core.

#include <array>
#include <optional>
#include <string_view>

#include "mrqp/mocap/human_model.hpp"
#include "mrqp/mocap/human_motion.hpp"

namespace mrqp::demo_gen {

/// Left or right limb; also the index in per-side arrays.
enum class Side : std::uint8_t { Left = 0, Right = 1 };
/// Index of a side in a std::array<T, 2>.
inline std::size_t sideIndex(Side s) {
  return static_cast<std::size_t>(s);
}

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

/// A posture described by goals; HumanPoser::solve() finds the joint rotations.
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

/// The kinematic human: a HumanModel with its N-pose segment offsets, posed by IK.
class HumanPoser {
 public:
  /// Throws Error when the legs do not fit under the hip height.
  explicit HumanPoser(const HumanDimensions& dimensions = {});
  /// The segment model (sizes and contact frames) it poses.
  const HumanModel& model() const { return model_; }
  /// Its sizes.
  const HumanDimensions& dimensions() const { return model_.dimensions(); }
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

  /// The Hand segment pose that puts the contact frame `robotSurface`
  /// (HumanModel::contactInSegment) at `contact`.
  SE3 segmentForContact(std::string_view robotSurface, const SE3& contact) const;

 private:
  HumanModel model_;
  std::array<Eigen::Vector3d, kNumSegments> offsets_;
};

}  // namespace mrqp::demo_gen
