#pragma once
/// @file
/// Xsens MVN XML exports (MVNX, versions 3 and 4): segment names and points, calibration
/// poses and the normal frames' segment positions and orientations (MVN global frame: Z up,
/// metres, quaternions w x y z).

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mrqp/mocap/human_motion.hpp"

namespace mrqp {

/// One segment as the file declares it.
struct MvnxSegment {
  std::string label;               ///< As in the file ("Pelvis", or a prop's name).
  std::optional<Segment> segment;  ///< The human segment, when the label is one of the 23.
  /// Named points in the segment frame (`<points>`: joints "jRightHip", markers "pTopOfHead").
  std::vector<std::pair<std::string, Eigen::Vector3d>> points;
};

/// The content of an MVNX file that mrqp uses.
struct MvnxData {
  std::string source;                 ///< File name, for messages.
  int version = 0;                    ///< `<mvnx version>`.
  std::string label;                  ///< Subject label.
  double frameRate = 0;               ///< Subject frame rate (Hz).
  std::vector<MvnxSegment> segments;  ///< In file order (the order of the frame data).
  /// Calibration frames by type ("identity", "npose", "tpose"), kept as exported; their
  /// orientations are not in the N-pose = identity convention of the normal frames.
  std::map<std::string, HumanFrame> calibration;
  /// The normal frames. Times are (index - first index) / frameRate: the `time` attribute is
  /// rounded to whole milliseconds.
  HumanMotion motion;
  /// MVN's own centre of mass per normal frame, when exported (`<centerOfMass>`).
  std::vector<std::optional<Eigen::Vector3d>> centerOfMass;
};

/// Parses MVNX text. Throws DataError "<source>:<line>: ..." for malformed XML (the parser's
/// row), a missing element or attribute, or a frame whose position/orientation lists have
/// the wrong number of values or non-finite ones.
MvnxData parseMvnx(const std::string& text, const std::string& sourceName);
/// Reads an MVNX file.
MvnxData readMvnx(const std::filesystem::path& file);

}  // namespace mrqp
