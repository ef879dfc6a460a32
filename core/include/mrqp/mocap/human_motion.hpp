#pragma once
/// @file
/// The human motion model: the 23 Xsens MVN segments with world poses over time.
///
/// Conventions: world frame Z up, metres, seconds. A segment's pose is its frame in the
/// world: origin at the segment's proximal joint (the pelvis origin between the hips), and
/// orientation equal to the world's when the person stands in the source's reference pose
/// (N-pose for Xsens, the skeleton's zero pose for BVH): x forward, y left, z up.

#include <array>
#include <bitset>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mrqp/model/spatial.hpp"

namespace mrqp {

// clang-format off
/// The 23 segments of Xsens MVN, in MVNX order.
enum class Segment : std::uint8_t {
  Pelvis, L5, L3, T12, T8, Neck, Head,
  RightShoulder, RightUpperArm, RightForeArm, RightHand,
  LeftShoulder, LeftUpperArm, LeftForeArm, LeftHand,
  RightUpperLeg, RightLowerLeg, RightFoot, RightToe,
  LeftUpperLeg, LeftLowerLeg, LeftFoot, LeftToe,
};
// clang-format on
/// Number of segments.
inline constexpr std::size_t kNumSegments = 23;
/// The MVNX name of a segment ("Pelvis", "RightUpperArm", ...).
const char* segmentName(Segment segment);
/// The segment named `name` (MVNX spelling), if any.
std::optional<Segment> segmentFromName(std::string_view name);
/// The segment a segment hangs from in the Xsens tree (nullopt for the pelvis).
std::optional<Segment> segmentParent(Segment segment);
/// Every segment, in MVNX order (for range-for loops).
const std::array<Segment, kNumSegments>& allSegments();

/// Poses of every segment at one instant.
struct HumanFrame {
  double time = 0;                        ///< Source time (s).
  long index = 0;                         ///< Frame number in the source.
  std::array<SE3, kNumSegments> poses{};  ///< World pose of each segment.
  std::bitset<kNumSegments> valid;        ///< Which segments the source provides.
  const SE3& pose(Segment s) const { return poses[static_cast<std::size_t>(s)]; }
  bool has(Segment s) const { return valid.test(static_cast<std::size_t>(s)); }
};

/// A recorded motion: frames at increasing times.
class HumanMotion {
 public:
  HumanMotion() = default;
  HumanMotion(std::string name, double frameRate, std::vector<HumanFrame> frames);

  const std::string& name() const { return name_; }
  double frameRate() const { return frameRate_; }
  const std::vector<HumanFrame>& frames() const { return frames_; }
  /// Duration from the first to the last frame (s).
  double duration() const;
  /// The pose at time t (clamped to the recording), interpolated between frames
  /// (linear in position, slerp in orientation). Allocation-free.
  void sample(double t, HumanFrame& out) const;
  /// Appends a frame that arrived from a live stream; false (and nothing added) when it
  /// does not come after the last one. Throws DataError on non-finite poses.
  bool append(const HumanFrame& frame);
  /// Reserves room for `frames` frames, so that a live stream appends without allocating.
  void reserve(std::size_t frames) { frames_.reserve(frames); }

 private:
  std::string name_;
  double frameRate_ = 0;
  std::vector<HumanFrame> frames_;
};

/// The human's centre of mass from segment poses and a published anthropometric table
/// (de Leva 1996, adjusting Zatsiorsky–Seluyanov); see docs/mocap.md. Needs the segments
/// that the table uses; missing ones are skipped and the rest renormalized.
/// Throws DataError when the frame has no segment the table needs.
Eigen::Vector3d humanCenterOfMass(const HumanFrame& frame);

/// One row of the anthropometric table as this project maps it onto the Xsens segments.
struct AnthropometricSegment {
  const char* name;       ///< de Leva's segment name ("Upper arm", ...).
  const char* endpoints;  ///< de Leva's endpoints, origin first ("SJC-EJC").
  const char* segments;   ///< The Xsens segments it covers and the points used as endpoints.
  double massFraction;    ///< Fraction of the body mass (male).
  double comFraction;     ///< CoM distance from the origin endpoint, fraction of the length.
};
/// The table humanCenterOfMass uses (de Leva 1996, Table 4, male), for docs and tests.
const std::vector<AnthropometricSegment>& anthropometricTable();

/// Throws DataError naming `origin` and the frame when a provided segment pose or the time
/// is not finite: mocap sources call it on every frame so that NaN never passes silently.
void checkFrameFinite(const HumanFrame& frame, std::string_view origin);

}  // namespace mrqp
