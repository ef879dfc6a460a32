#include "mrqp/sim/mesh_bounds.hpp"

#include <assimp/config.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

namespace mrqp {

namespace {

void accumulate(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
                Eigen::AlignedBox3d& box) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[k]];
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = transform * mesh.mVertices[v];
      box.extend(Eigen::Vector3d(p.x, p.y, p.z));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    accumulate(scene, *node.mChildren[c], transform, box);
}

}  // namespace

std::optional<Eigen::AlignedBox3d> meshBounds(const std::string& file,
                                              const Eigen::Vector3d& scale) {
  Assimp::Importer importer;
  // URDF meshes are expressed in the link frame as written: assimp would otherwise turn
  // Collada's Z_UP files into its own Y-up convention.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(file, 0);
  if (!scene || !scene->mRootNode) return std::nullopt;
  Eigen::AlignedBox3d box;  // empty until the first vertex
  accumulate(*scene, *scene->mRootNode, aiMatrix4x4(), box);
  if (box.isEmpty()) return std::nullopt;
  // A negative scale mirrors the mesh and swaps the corners.
  const Eigen::Vector3d a = box.min().cwiseProduct(scale);
  const Eigen::Vector3d b = box.max().cwiseProduct(scale);
  return Eigen::AlignedBox3d(a.cwiseMin(b), a.cwiseMax(b));
}

}  // namespace mrqp
