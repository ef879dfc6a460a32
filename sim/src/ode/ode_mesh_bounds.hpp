#pragma once
/// @file
/// Axis-aligned bounds of a mesh file, used as the ODE collider of mesh geometry.

#include <Eigen/Geometry>
#include <optional>
#include <string>

namespace mrqp::ode {

/// The bounding box of every vertex of `file` in the mesh's own frame, scaled by `scale`;
/// nullopt when assimp cannot read the file or it holds no vertex.
std::optional<Eigen::AlignedBox3d> meshBounds(const std::string& file,
                                              const Eigen::Vector3d& scale);

}  // namespace mrqp::ode
