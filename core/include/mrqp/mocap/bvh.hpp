#pragma once
/// @file
/// BVH (Biovision hierarchy) motion files: a reader for any skeleton, a writer, and the
/// mapping of a skeleton's joints onto the 23 human segments (docs/mocap.md).
///
/// Conventions of the format as read here: a joint's transform in its parent is
/// `T(offset + position channels) * R`, where R is the product of the rotation channels in
/// the order they are declared (`Zrotation Xrotation Yrotation` gives Rz*Rx*Ry), angles in
/// degrees; one motion line per frame.

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mrqp/config/config.hpp"
#include "mrqp/mocap/human_motion.hpp"

namespace mrqp {

/// One BVH channel.
enum class BvhChannel : std::uint8_t {
  Xposition,
  Yposition,
  Zposition,
  Xrotation,
  Yrotation,
  Zrotation
};
/// "Xposition", ..., "Zrotation".
const char* toString(BvhChannel channel);

/// One joint of a BVH hierarchy.
struct BvhJoint {
  std::string name;
  int parent = -1;                                   ///< Index in BvhData::joints; -1 for the root.
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< In the parent's frame (file units).
  std::vector<BvhChannel> channels;                  ///< As declared (3 or 6).
  std::optional<Eigen::Vector3d> endSite;  ///< Offset of the joint's End Site, if it has one.
  int firstChannel = 0;                    ///< Column of its first channel in a motion line.
  int line = 0;                            ///< Line of its ROOT/JOINT keyword (0 when built).
};

/// A BVH file: hierarchy and motion, in file units and axes.
struct BvhData {
  std::string source;            ///< File name, for messages.
  std::vector<BvhJoint> joints;  ///< Depth-first, as declared: parents before children.
  double frameTime = 0;          ///< Seconds per frame.
  int numChannels = 0;           ///< Values per motion line.
  std::vector<double> values;    ///< numFrames() x numChannels, row-major.

  std::size_t numFrames() const {
    return numChannels > 0 ? values.size() / static_cast<std::size_t>(numChannels) : 0;
  }
  /// The motion line of frame `i`.
  const double* frame(std::size_t i) const {
    return values.data() + i * static_cast<std::size_t>(numChannels);
  }
  /// Index of the joint named `name`, or -1.
  int jointIndex(std::string_view name) const;
  /// Every joint's transform in the file's world frame at frame `i` (out is resized once).
  void globalTransforms(std::size_t i, std::vector<SE3>& out) const;
  /// Recomputes firstChannel and numChannels from the joints' channel lists.
  void layoutChannels();
};

/// Parses BVH text. Throws DataError "<source>:<line>: <what>, expected <what>" for a bad
/// hierarchy or braces, an unknown keyword, a channel count other than 3 or 6, a motion line
/// with the wrong number of values, a NaN or infinite value, fewer or more frames than
/// declared, or a non-positive frame time.
BvhData parseBvh(std::string_view text, const std::string& sourceName);
/// Reads a BVH file (DataError naming the file when it cannot be read or is malformed).
BvhData readBvh(const std::filesystem::path& file);
/// BVH text of `data`: numbers with `decimals` decimals, trailing zeros trimmed.
std::string formatBvh(const BvhData& data, int decimals = 6);
/// Writes formatBvh(data) to `file` (Error when it cannot be written).
void writeBvh(const std::filesystem::path& file, const BvhData& data, int decimals = 6);

/// Rotation matrix of Euler angles (rad) applied in `order` (three distinct rotation
/// channels): R = R_order[0](a[0]) * R_order[1](a[1]) * R_order[2](a[2]).
Eigen::Matrix3d eulerToMatrix(const std::array<BvhChannel, 3>& order,
                              const Eigen::Vector3d& angles);
/// Inverse of eulerToMatrix: the middle angle in [-pi/2, pi/2], the others in (-pi, pi].
Eigen::Vector3d matrixToEuler(const std::array<BvhChannel, 3>& order, const Eigen::Matrix3d& R);

/// How a BVH skeleton's joints become the 23 human segments (a mapping YAML file).
struct BvhMapping {
  /// Which file axis is up: Y-up files are turned Z-up (file x,y,z -> world y,z,x).
  enum class UpAxis : std::uint8_t { Y, Z };
  /// One mapped segment.
  struct Entry {
    std::string joint;                                     ///< BVH joint name.
    Eigen::Matrix3d offset = Eigen::Matrix3d::Identity();  ///< Segment frame in the joint frame.
    bool hasOffset = false;  ///< `rpy` given (a calibration frame then leaves it as it is).
    /// Segment origin in the segment frame, from the joint (m): e.g. an ankle joint placed
    /// above the anatomical ankle.
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    std::string location;   ///< file:line:column, for messages.
    bool optional = false;  ///< A missing joint leaves the segment out instead of failing.
  };
  /// The pose the actor holds in a calibration frame of the file.
  enum class CalibrationPose : std::uint8_t { NPose, TPose };
  /// `calibration: {frame, pose}`: every segment without an `rpy` gets the orientation
  /// offset that gives it the pose's orientation at that frame (N-pose: all segments
  /// upright, world-aligned after the heading; T-pose: the arms raised sideways, palms down).
  struct Calibration {
    int frame = 0;
    CalibrationPose pose = CalibrationPose::NPose;
    std::string location;
  };
  UpAxis upAxis = UpAxis::Z;
  double scale = 1.0;  ///< Metres per file unit (from `units`).
  double heading = 0;  ///< Extra rotation about the world vertical after the axis change (rad).
  /// `heading: auto`: the actor faces world +x at the calibration frame (or the first one),
  /// its facing taken from the hips (the thighs' joints).
  bool autoHeading = false;
  std::optional<Calibration> calibration;
  /// `floor: auto`: the floor is at the lowest sole point (heel or toe tip of the kinematic
  /// human's feet) at its 5th percentile over the frames; `floor: H` (file units): the
  /// file's floor height. Positions are shifted so that the floor is at z = 0.
  bool autoFloor = false;
  std::optional<double> floor;
  std::array<std::optional<Entry>, kNumSegments> segments{};
  std::string source;  ///< Mapping file, for messages.
};

/// Reads a mapping YAML (keys up_axis, units, heading, calibration, floor, segments; see
/// docs/mocap.md).
/// Throws ConfigError with file and line for unknown keys, segments or bad values.
BvhMapping parseBvhMapping(const ConfigNode& node);
/// Reads a mapping file.
BvhMapping loadBvhMapping(const std::filesystem::path& file);
/// The mapping of BVH files whose joints carry the 23 segment names, Z up, metres (the
/// files this project writes); segments whose joint the file lacks are left out.
BvhMapping xsensBvhMapping();

/// The orientation offset of each segment that gives it `pose`'s orientation at `frame`
/// (the actor's facing kept): the mapping's `rpy` where it has one, else computed. What a
/// `calibration:` entry applies; proposeBvhMapping writes them as `rpy`.
std::array<Eigen::Matrix3d, kNumSegments> calibrationOffsets(const BvhData& data,
                                                             const BvhMapping& mapping, int frame,
                                                             BvhMapping::CalibrationPose pose);

/// A mapping proposed for a BVH file by its rig (proposeBvhMapping).
struct BvhMappingProposal {
  std::string rig;     ///< The rig recognised, e.g. "Character Creator / iClone (CC_Base_*)".
  int found = 0;       ///< How many of its segment joints the file has.
  std::string upAxis;  ///< "y" or "z", from the pelvis-to-head line.
  std::string units;   ///< "m", "cm" or "mm", from the pelvis height.
  std::string pose;    ///< "n-pose", "t-pose", or "" (the frame is neither: `why`).
  std::string why;     ///< Why the frame is no calibration pose.
  std::string yaml;    ///< The mapping file, commented.
};

/// Proposes the mapping of a BVH whose joint names are those of a known rig (Character
/// Creator `CC_Base_*`, Mixamo `mixamorig:*`, CMU's BVH names, the 23 Xsens segment names),
/// reading the up axis and the units at `frame`; when the actor stands straight in an N-pose
/// or a T-pose there, each segment's orientation offset (`rpy`) from it. Throws DataError
/// naming the file for an unknown rig, a frame it lacks, or an actor not upright in it.
BvhMappingProposal proposeBvhMapping(const BvhData& data, int frame = 0);

/// The human motion of a BVH file through `mapping`. Throws ConfigError naming the mapping
/// entry when a mapped joint (not optional) is absent from the file, a calibration frame
/// the file does not have, or an automatic heading without both thighs; DataError when no
/// joint of the file maps to a segment (a skeleton of other names than the mapping's).
HumanMotion toHumanMotion(const BvhData& data, const BvhMapping& mapping, std::string name);

/// A BVH of the 23-segment tree (joint names = segment names, Z up, metres) holding
/// `motion`: root with 6 channels, other joints 3, all rotations in `order`. Joint offsets
/// come from the first frame (later frames keep them; only rotations and the root position
/// move). `endSites` gives the End Site offsets of Head, hands and toes (segment frame);
/// absent ones get a short default. Throws DataError when a frame lacks a segment.
BvhData toBvh(const HumanMotion& motion,
              const std::array<std::optional<Eigen::Vector3d>, kNumSegments>& endSites = {},
              const std::array<BvhChannel, 3>& order = {
                  BvhChannel::Zrotation, BvhChannel::Xrotation, BvhChannel::Yrotation});

}  // namespace mrqp
