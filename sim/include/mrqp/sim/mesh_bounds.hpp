#pragma once
/// @file
/// Axis-aligned bounds of a mesh file: the box both simulators collide a mesh geometry with,
/// and what `mrqp model --propose-surfaces` puts contact surfaces on.

#include <Eigen/Geometry>
#include <optional>
#include <string>

namespace mrqp {

/// The bounding box of every vertex of `file` in the mesh's own frame (the frame the URDF
/// places: node transforms applied, a Collada file's up axis ignored), scaled by `scale` (a
/// negative scale mirrors it); nullopt when assimp cannot read the file or it holds no vertex.
std::optional<Eigen::AlignedBox3d> meshBounds(
    const std::string& file, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

}  // namespace mrqp
