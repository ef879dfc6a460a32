#pragma once
/// @file
/// Loading models from URDF (urdfdom) with their contact surfaces (YAML beside the URDF).

#include <filesystem>
#include <string>
#include <vector>

#include "mrqp/model/model.hpp"

namespace mrqp {

/// How the loader attaches the root link.
enum class BaseKind {
  Auto,      ///< Fixed when the URDF roots at a massless link named "world", else floating.
  Floating,  ///< Free flyer.
  Fixed,     ///< Root link fixed to the world.
};

/// Options of loadUrdf.
struct UrdfOptions {
  BaseKind base = BaseKind::Auto;
  /// Folders searched for `package://NAME/...` URIs: a package NAME is a folder NAME in one
  /// of them (or the folder itself when its name is NAME). ROS_PACKAGE_PATH is appended.
  std::vector<std::filesystem::path> packagePaths;
  /// Surfaces file; when empty, `<urdf stem>.surfaces.yaml` is looked for beside the URDF
  /// and in its parent folder, and the model has no surfaces when there is none.
  std::filesystem::path surfacesFile;
  /// Require every mesh file to exist (a missing mesh is an error when true).
  bool requireMeshes = true;
  /// Refuse what is otherwise accepted with a warning (an inertia off the triangle
  /// inequality within inertiaTolerance).
  bool strict = false;
  /// How far a link's principal moments may break the triangle inequality and still load
  /// (with a warning): the two smaller ones may sum to (1 - tolerance) times the largest.
  /// CAD exports of small or thin parts miss it by 10-20 %; Pinocchio and Drake do not check.
  double inertiaTolerance = 0.25;
};

/// Loads a URDF file. Throws ModelError naming the file (with the line when known) and the
/// element: unreadable file, XML syntax, joints without limits, negative or non-finite
/// masses, indefinite inertias, inertias breaking the triangle inequality beyond
/// UrdfOptions::inertiaTolerance, a movable joint that moves nothing with mass or inertia
/// (a singular mass matrix), missing meshes, unknown surface links. Massless links (sensor
/// and tool frames) load as frames; what is accepted but doubtful is in
/// Model::loadWarnings(). A `package://NAME/...` mesh whose package folder is not found is
/// looked for by the rest of its path (e.g. a package copied without its outer folders).
Model loadUrdf(const std::filesystem::path& file, const UrdfOptions& options = {});

/// Reads contact surfaces from a YAML file into `builder` (whose links must exist).
void loadSurfaces(const std::filesystem::path& file, ModelBuilder& builder);

/// A robot description: a URDF plus its surfaces and named postures, as in
/// `models/mrqp_humanoid/robot.yaml`.
struct RobotModule {
  std::string name;
  std::filesystem::path urdf;
  std::filesystem::path surfaces;
  std::string defaultPosture;
};

/// Loads a robot module YAML (name, urdf, surfaces, srdf, postures, default_posture) and its
/// model; `srdf` names an SRDF whose group states become postures (the YAML's go over them).
Model loadRobotModule(const std::filesystem::path& file, RobotModule* moduleOut = nullptr,
                      const std::vector<std::filesystem::path>& packagePaths = {});
/// The same with the URDF loaded under `options` (package paths, strictness); its
/// `surfacesFile` is the module's own.
Model loadRobotModule(const std::filesystem::path& file, const UrdfOptions& options,
                      RobotModule* moduleOut = nullptr);

/// The folder holding the project's models: the first existing folder of modelSearchPath()
/// (MRQP_MODEL_PATH, the installed `share/mrqp/models`, the source tree's for a build tree;
/// mrqp/config/search_path.hpp), else `models`.
std::filesystem::path defaultModelDirectory();

}  // namespace mrqp
