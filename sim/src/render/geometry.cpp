#include "geometry.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "mrqp/error.hpp"

namespace mrqp::render {

void TriangleMesh::addVertex(const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  for (int k = 0; k < 3; ++k) vertices.push_back(static_cast<float>(p[k]));
  for (int k = 0; k < 3; ++k) vertices.push_back(static_cast<float>(n[k]));
}

namespace {

void addTriangle(TriangleMesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  m.indices.insert(m.indices.end(), {a, b, c});
}

// A flat disc of radius 1 at height z facing `nz` (+1 or -1), counter-clockwise seen from
// the side its normal points to (the front face for culling).
void addDisc(TriangleMesh& m, int segments, double z, double nz) {
  const Eigen::Vector3d n(0, 0, nz);
  const std::uint32_t centre = m.vertexCount();
  m.addVertex(Eigen::Vector3d(0, 0, z), n);
  for (int i = 0; i <= segments; ++i) {
    const double a = 2 * std::numbers::pi * i / segments;
    m.addVertex(Eigen::Vector3d(std::cos(a), std::sin(a), z), n);
  }
  for (int i = 0; i < segments; ++i) {
    const std::uint32_t a = centre + 1 + static_cast<std::uint32_t>(i);
    if (nz > 0) {
      addTriangle(m, centre, a, a + 1);
    } else {
      addTriangle(m, centre, a + 1, a);
    }
  }
}

}  // namespace

TriangleMesh makeUnitBox() {
  TriangleMesh m;
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {1.0, -1.0}) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[axis] = sign;
      // Two in-face directions u, v with u × v = n so the face winds counter-clockwise.
      Eigen::Vector3d u = Eigen::Vector3d::Zero();
      u[(axis + 1) % 3] = 1;
      const Eigen::Vector3d v = n.cross(u);
      const std::uint32_t base = m.vertexCount();
      for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        m.addVertex(0.5 * (n + a * u + b * v), n);
      }
      addTriangle(m, base, base + 1, base + 2);
      addTriangle(m, base, base + 2, base + 3);
    }
  }
  return m;
}

TriangleMesh makeUnitCylinder(int segments) {
  TriangleMesh m;
  for (int i = 0; i <= segments; ++i) {
    const double a = 2 * std::numbers::pi * i / segments;
    const Eigen::Vector3d n(std::cos(a), std::sin(a), 0);
    m.addVertex(Eigen::Vector3d(n.x(), n.y(), -0.5), n);
    m.addVertex(Eigen::Vector3d(n.x(), n.y(), 0.5), n);
  }
  for (int i = 0; i < segments; ++i) {
    const auto k = static_cast<std::uint32_t>(2 * i);
    addTriangle(m, k, k + 2, k + 3);
    addTriangle(m, k, k + 3, k + 1);
  }
  addDisc(m, segments, 0.5, 1);
  addDisc(m, segments, -0.5, -1);
  return m;
}

TriangleMesh makeUnitSphere(int segments, int rings) {
  TriangleMesh m;
  for (int r = 0; r <= rings; ++r) {
    const double polar = std::numbers::pi * r / rings;
    for (int s = 0; s <= segments; ++s) {
      const double a = 2 * std::numbers::pi * s / segments;
      const Eigen::Vector3d n(std::sin(polar) * std::cos(a), std::sin(polar) * std::sin(a),
                              std::cos(polar));
      m.addVertex(n, n);
    }
  }
  const auto row = static_cast<std::uint32_t>(segments + 1);
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const std::uint32_t a = static_cast<std::uint32_t>(r) * row + static_cast<std::uint32_t>(s);
      const std::uint32_t b = a + row;
      // Rows run from the north pole down, so (a, b, b+1) winds counter-clockwise outside.
      if (r != 0) addTriangle(m, a, b, a + 1);
      if (r != rings - 1) addTriangle(m, a + 1, b, b + 1);
    }
  }
  return m;
}

TriangleMesh makeUnitCone(int segments) {
  TriangleMesh m;
  // Normals of a cone of unit radius and unit height lean up by 45 degrees.
  const double k = 1 / std::sqrt(2.0);
  for (int i = 0; i <= segments; ++i) {
    const double a = 2 * std::numbers::pi * i / segments;
    const double am = 2 * std::numbers::pi * (i + 0.5) / segments;
    m.addVertex(Eigen::Vector3d(std::cos(a), std::sin(a), 0),
                Eigen::Vector3d(k * std::cos(a), k * std::sin(a), k));
    m.addVertex(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(k * std::cos(am), k * std::sin(am), k));
  }
  for (int i = 0; i < segments; ++i) {
    const auto j = static_cast<std::uint32_t>(2 * i);
    addTriangle(m, j, j + 2, j + 1);
  }
  addDisc(m, segments, 0, -1);
  return m;
}

TriangleMesh makeUnitSquare() {
  TriangleMesh m;
  const Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  m.addVertex(Eigen::Vector3d(-0.5, -0.5, 0), n);
  m.addVertex(Eigen::Vector3d(0.5, -0.5, 0), n);
  m.addVertex(Eigen::Vector3d(0.5, 0.5, 0), n);
  m.addVertex(Eigen::Vector3d(-0.5, 0.5, 0), n);
  addTriangle(m, 0, 1, 2);
  addTriangle(m, 0, 2, 3);
  return m;
}

MeshAsset loadMeshAsset(const std::string& file, const std::string& owner) {
  if (file.empty()) throw DataError(fmt::format("mesh of {} has no resolved file", owner));
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw DataError(fmt::format("mesh file '{}' of {} does not exist", file, owner));
  }
  Assimp::Importer importer;
  // Points and lines carry no surface to draw.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      file, aiProcess_Triangulate | aiProcess_GenSmoothNormals | aiProcess_JoinIdenticalVertices |
                aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    throw DataError(fmt::format("cannot read mesh file '{}' of {}: {}", file, owner,
                                importer.GetErrorString()));
  }
  // Assimp turns COLLADA files to y-up using the file's <up_axis> (and applies <unit>). A
  // URDF's meshes are z-up, so the file's own up axis must map to z: rotate y-up to z-up.
  // Other formats carry no up axis and are kept as written.
  std::string ext = std::filesystem::path(file).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  Eigen::Matrix3d fix = Eigen::Matrix3d::Identity();
  if (ext == ".dae") fix << 1, 0, 0, 0, 0, -1, 0, 1, 0;

  MeshAsset asset;
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* mesh = scene->mMeshes[mi];
    if (mesh->mNumVertices == 0 || mesh->mNumFaces == 0 || !mesh->HasNormals()) continue;
    MeshAsset::Part part;
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      const aiVector3D& n = mesh->mNormals[v];
      const Eigen::Vector3d pw = fix * Eigen::Vector3d(p.x, p.y, p.z);
      Eigen::Vector3d nw = fix * Eigen::Vector3d(n.x, n.y, n.z);
      // GenSmoothNormals leaves zero normals on degenerate faces; any unit vector will do.
      nw = nw.norm() > 1e-12 ? nw.normalized() : Eigen::Vector3d::UnitZ();
      part.triangles.addVertex(pw, nw);
      asset.bounds.extend(pw);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      part.triangles.indices.insert(part.triangles.indices.end(),
                                    {face.mIndices[0], face.mIndices[1], face.mIndices[2]});
    }
    if (mesh->mMaterialIndex < scene->mNumMaterials) {
      const aiMaterial* material = scene->mMaterials[mesh->mMaterialIndex];
      aiColor4D c;
      // A textured material's diffuse colour is only the texture's multiplier (usually
      // white), and textures are not drawn: the model's colour is the better guess then.
      if (material->GetTextureCount(aiTextureType_DIFFUSE) == 0 &&
          material->Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS) {
        part.rgba = Eigen::Vector4d(c.r, c.g, c.b, c.a);
        part.hasColor = true;
      }
    }
    if (!part.triangles.indices.empty()) asset.parts.push_back(std::move(part));
  }
  if (asset.parts.empty()) {
    throw DataError(fmt::format("mesh file '{}' of {} has no triangles", file, owner));
  }
  return asset;
}

}  // namespace mrqp::render
