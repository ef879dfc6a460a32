#pragma once
/// @file
/// The scene a demonstration assumes (a `<demo>.scene.yaml` file, keys in docs/mocap.md):
/// the environment's and the objects' shapes, poses and contact surfaces, in the human's
/// world frame (x forward, y left, z up, metres). Contact-event detectors and `mrqp
/// detect-events` read it; the demonstration generators (mrqp-demo-gen) write it.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mrqp/config/config.hpp"
#include "mrqp/model/spatial.hpp"

namespace mrqp {

/// A rectangle on a scene entity, in the entity frame: z is the surface's outward normal,
/// `size` its extent along x and y.
struct SceneSurface {
  std::string name;
  SE3 pose;
  Eigen::Vector2d size = Eigen::Vector2d::Zero();
};

/// An environment entity (fixed) or object (moved by the human) of a demonstration scene.
struct SceneEntity {
  std::string name;
  bool isObject = false;
  /// "plane" (the ground: the plane z = 0 of its frame), "box" (a cuboid centred on its
  /// frame) or "door" (a leaf hinged on its frame's z axis; see docs/mocap.md).
  std::string shape;
  Eigen::Vector3d size =
      Eigen::Vector3d::Zero();   ///< Box: full sides; door: thickness, width, height.
  SE3 pose;                      ///< Initial pose (door: the hinge axis at floor level).
  double mass = 0;               ///< Objects (kg).
  std::optional<SE3> finalPose;  ///< Objects the demonstration moves: where it leaves them.
  double hingeInitial = 0;       ///< Door: leaf angle about the hinge z at the start (rad).
  double hingeFinal = 0;         ///< Door: leaf angle at the end (rad).
  /// Surfaces in the entity frame (door: in the leaf frame, the hinge frame turned by the angle).
  std::vector<SceneSurface> surfaces;

  /// The surface named `name`; throws Error listing the surfaces when absent.
  const SceneSurface& surface(std::string_view name) const;
  /// World pose of surface `name` when the entity is at `pose` (door: hinge angle `angle`).
  SE3 surfaceInWorld(std::string_view name, const SE3& pose, double angle = 0) const;
};

/// The scene a demonstration assumes (a `<demo>.scene.yaml` file).
struct DemoScene {
  std::string demo;        ///< Demonstration name.
  std::string motion;      ///< Motion file, relative to the scene file.
  std::string events;      ///< Contact-event file, relative to the scene file.
  double humanHeight = 0;  ///< m.
  double humanMass = 0;    ///< kg.
  std::vector<SceneEntity> entities;
  /// The entity named `name`; throws Error listing the entities when absent.
  const SceneEntity& entity(std::string_view name) const;
};

/// Parses a scene document (ConfigError with file and line on unknown keys or bad values).
DemoScene parseDemoScene(const ConfigNode& root);
/// Reads a scene file.
DemoScene loadDemoScene(const std::filesystem::path& file);
/// YAML text of `scene`, after `headerComment` lines.
std::string formatDemoScene(const DemoScene& scene, const std::string& headerComment);

}  // namespace mrqp
