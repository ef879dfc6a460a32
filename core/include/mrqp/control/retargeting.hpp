#pragma once
/// @file
/// Human-to-robot retargeting: which human contact frame drives which robot surface, and
/// how human positions map to the robot's size.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "mrqp/config/config.hpp"
#include "mrqp/mocap/human_model.hpp"
#include "mrqp/mocap/human_motion.hpp"
#include "mrqp/model/model.hpp"

namespace mrqp {

/// A robot's retargeting map (YAML, e.g. models/mrqp_humanoid/retarget.yaml; keys in
/// docs/retargeting.md). Robot surfaces use the robot-agnostic names of contact events
/// (LeftFoot, RightFoot, LeftHand, RightHand, LeftGripper, RightGripper); each maps to the
/// human contact frame of the same name on a segment of the demonstration.
///
/// Positions scale uniformly about the world origin (the demonstration's floor under the
/// person): p_robot = scale · p_human, which is also how the scene's objects are placed, so
/// hands meet objects where the human's did. At the start, the difference between the
/// robot's and the scaled human's poses is blended out over `blendTime`. Orientations keep
/// the difference measured at the start (the two rest poses differ), so a surface turns as
/// the human's contact frame turns.
class RetargetMap {
 public:
  /// One mapped robot surface.
  struct Link {
    std::string surface;     ///< Robot surface name (and the human contact frame's).
    std::string humanFrame;  ///< Human contact frame name (default = surface).
  };

  /// Reads a map; `robot` checks the surfaces exist. Throws ConfigError with file and line.
  static RetargetMap load(const ConfigNode& node, const Model& robot);
  static RetargetMap loadFile(const std::filesystem::path& file, const Model& robot);

  /// A robot body whose orientation follows a human segment's (pelvis, chest), always tracked.
  struct BodyLink {
    std::string frame;   ///< Robot link frame.
    Segment segment;     ///< Human segment.
    double weight = 30;  ///< Task weight.
  };
  const std::vector<BodyLink>& bodies() const { return bodies_; }
  /// Target orientation of body link `i` for human frame `f` (start difference kept).
  Eigen::Matrix3d bodyTarget(std::size_t i, const HumanFrame& f) const;

  /// Position scale robot / human (0 = from pelvis heights at calibration).
  double scale() const { return scale_; }
  double blendTime() const { return blendTime_; }
  const std::vector<Link>& links() const { return links_; }
  /// Whether `surface` is mapped.
  bool maps(std::string_view surface) const;
  /// Surfaces tracked whenever they are free (the paper's E2'): every mapped one by default.
  const std::vector<std::string>& tracked() const { return tracked_; }

  /// Latches the start: the robot's surface poses and CoM height, the human's first frame.
  /// With scale 0, sets it from the robot's base height over the human's pelvis height.
  void calibrate(const HumanFrame& human, const std::map<std::string, SE3>& robotSurfaces,
                 double robotBaseHeight, double robotComHeight,
                 const std::vector<Eigen::Matrix3d>& robotBodyRotations = {});
  /// Target pose of robot surface `surface` at demonstration time t for human frame `f`.
  SE3 target(std::string_view surface, const HumanFrame& f, double t) const;
  /// Robot CoM height for the human's CoM height (offset kept from the calibration).
  double comHeight(const HumanFrame& f) const;
  /// A human contact frame's world pose, scaled to the robot (for CoM offsets, eqs. 31–33).
  SE3 scaledHumanFrame(std::string_view surface, const HumanFrame& f) const;
  const HumanModel& human() const { return human_; }

 private:
  struct Calibration {
    Eigen::Vector3d positionOffset = Eigen::Vector3d::Zero();
    Eigen::Matrix3d rotationOffset = Eigen::Matrix3d::Identity();
  };
  double scale_ = 0;
  double blendTime_ = 2.0;
  std::vector<Link> links_;
  std::vector<std::string> tracked_;
  std::vector<BodyLink> bodies_;
  std::vector<Eigen::Matrix3d> bodyOffset_;
  std::map<std::string, Calibration, std::less<>> calibration_;
  double comOffset_ = 0;
  HumanModel human_;
};

}  // namespace mrqp
