#pragma once
/// @file
/// Offscreen rendering of scenes of Models with OSMesa (no display), into RGBA images,
/// saved as PNG. Deterministic: the same scene gives the same bytes on a machine.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mrqp/model/model.hpp"

namespace mrqp {

/// An 8-bit RGBA image, rows top to bottom.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  ///< width * height * 4 bytes.
};

/// Writes `image` as a PNG file; throws DataError when the file cannot be written.
void writePng(const std::filesystem::path& file, const Image& image);
/// Reads a PNG file (converted to RGBA); throws DataError naming the file on failure.
Image readPng(const std::filesystem::path& file);

/// Result of comparing two images.
struct ImageDiff {
  double fractionDiffering = 0;  ///< Pixels whose largest channel difference exceeds the threshold.
  int maxChannelDifference = 0;
  Image diff;  ///< Differing pixels in red over a dimmed copy of `expected`.
};
/// Compares two images of the same size (a size mismatch differs everywhere).
ImageDiff compareImages(const Image& expected, const Image& actual, int channelThreshold);

/// A pinhole camera looking from `eye` at `target`.
struct Camera {
  Eigen::Vector3d eye{3.0, -2.0, 1.6};
  Eigen::Vector3d target{0.0, 0.0, 0.8};
  Eigen::Vector3d up{0.0, 0.0, 1.0};
  double fovYDegrees = 40.0;
  int width = 640;
  int height = 480;
};

/// One entity to draw: a model at a configuration (its visual geometry).
struct DrawnEntity {
  std::shared_ptr<const Model> model;
  Eigen::VectorXd q;
  std::optional<Eigen::Vector4d> tint;  ///< Replaces every colour when set.
};

/// An arrow in the world (contact forces), drawn from `origin` along `vector`.
struct SceneArrow {
  Eigen::Vector3d origin;
  Eigen::Vector3d vector;
  Eigen::Vector4d rgba{1.0, 0.3, 0.1, 1.0};
};

/// A rod from `a` to `b` with a ball at each end (a skeleton's bone).
struct SceneSegment {
  Eigen::Vector3d a, b;
  double radius = 0.012;  ///< m
  Eigen::Vector4d rgba{0.25, 0.45, 0.85, 1.0};
};

/// What to draw.
struct Scene {
  std::vector<DrawnEntity> entities;
  std::vector<SceneArrow> arrows;
  std::vector<SceneSegment> segments;
  std::optional<Eigen::Vector3d> com;           ///< Drawn as a ball and its ground projection.
  std::vector<Eigen::Vector3d> supportPolygon;  ///< Drawn as a closed line on the ground.
  bool grid = true;                             ///< Ground plane with a 0.5 m grid.
  Eigen::Vector4d background{0.92, 0.94, 0.97, 1.0};
};

/// Options of a Renderer.
struct RendererOptions {
  /// Multisample antialiasing samples (1 = off). llvmpipe resolves them deterministically.
  int samples = 4;
  bool shadows = true;       ///< The key light casts shadows (shadow map).
  int shadowMapSize = 1024;  ///< Shadow map side in texels.
};

/// An offscreen OSMesa renderer. Keeps its GL context and mesh cache between frames.
/// Not thread-safe: use one Renderer per thread (each makes its own context current).
class Renderer {
 public:
  Renderer();
  explicit Renderer(const RendererOptions& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders `scene` seen by `camera`. Throws DataError when a mesh cannot be loaded.
  Image render(const Scene& scene, const Camera& camera);

  /// World bounding box of the scene's entity geometry, arrows and CoM (empty when there is
  /// nothing). Loads meshes like render(), so it throws the same errors.
  Eigen::AlignedBox3d bounds(const Scene& scene);

  /// `q` with the floating base raised or lowered so that the model's lowest visual point
  /// touches z = 0. Throws ModelError when the model has no floating base or no visuals.
  Eigen::VectorXd placeOnGround(const std::shared_ptr<const Model>& model,
                                const Eigen::VectorXd& q);

  /// Number of mesh files held in the cache (for tests).
  std::size_t cachedMeshCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A camera looking at the centre of `box` from the direction given by `azimuthDegrees`
/// (from +x toward +y, about z) and `elevationDegrees` (above the horizontal), just far
/// enough for the whole box to fit in the image with `margin` (1.1 = 10 % room).
/// Example: `frameCamera(renderer.bounds(scene), 35, 15, 640, 480)` is a front-left view of
/// a robot facing +x.
Camera frameCamera(const Eigen::AlignedBox3d& box, double azimuthDegrees, double elevationDegrees,
                   int width, int height, double fovYDegrees = 40.0, double margin = 1.1);

}  // namespace mrqp
