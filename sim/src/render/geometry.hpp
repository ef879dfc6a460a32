#pragma once
/// @file
/// Private to the renderer: triangle meshes on the CPU, the unit primitives, mesh files.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace mrqp::render {

/// Triangles with per-vertex normals: x y z nx ny nz per vertex, three indices per triangle.
struct TriangleMesh {
  std::vector<float> vertices;
  std::vector<std::uint32_t> indices;

  void addVertex(const Eigen::Vector3d& p, const Eigen::Vector3d& n);
  std::uint32_t vertexCount() const { return static_cast<std::uint32_t>(vertices.size() / 6); }
};

/// Cube of side 1 centred at the origin, flat-shaded faces.
TriangleMesh makeUnitBox();
/// Cylinder of radius 1 and length 1 along z, centred at the origin, with flat caps.
TriangleMesh makeUnitCylinder(int segments);
/// Sphere of radius 1 at the origin.
TriangleMesh makeUnitSphere(int segments, int rings);
/// Cone of base radius 1 in the plane z = 0 with its apex at (0, 0, 1), base capped.
TriangleMesh makeUnitCone(int segments);
/// Square of side 1 in the plane z = 0, centred at the origin, facing +z.
TriangleMesh makeUnitSquare();

/// A mesh file as the renderer draws it: one part per material.
struct MeshAsset {
  struct Part {
    TriangleMesh triangles;
    Eigen::Vector4d rgba = Eigen::Vector4d(0.7, 0.7, 0.7, 1.0);
    bool hasColor = false;  ///< Whether the file gives a usable (untextured) diffuse colour.
  };
  std::vector<Part> parts;
  Eigen::AlignedBox3d bounds;  ///< In the mesh file's frame, after the up-axis fix.
};

/// Loads a DAE, STL or OBJ file through assimp, node transforms and units applied, in the
/// z-up frame the URDF expects. Throws DataError naming the file and `owner` (for example
/// "link 'R_KNEE' of model 'jvrc1'").
MeshAsset loadMeshAsset(const std::string& file, const std::string& owner);

}  // namespace mrqp::render
