#include "hqp/geometry/mesh.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace hqp::geometry {
namespace {

void collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
             const Eigen::Vector3d& scale, TriangleMesh& out) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const int offset = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = transform * mesh.mVertices[v];
      out.vertices.emplace_back(scale.x() * p.x, scale.y() * p.y, scale.z() * p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      for (unsigned k = 2; k < face.mNumIndices; ++k)  // fan (faces are already triangles)
        out.triangles.push_back({offset + static_cast<int>(face.mIndices[0]),
                                 offset + static_cast<int>(face.mIndices[k - 1]),
                                 offset + static_cast<int>(face.mIndices[k])});
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) collect(scene, *node.mChildren[c], transform, scale, out);
}

}  // namespace

TriangleMesh loadMesh(const std::string& path, const Eigen::Vector3d& scale) {
  if (!std::ifstream(path)) throw std::runtime_error("cannot open mesh file '" + path + "'");
  Assimp::Importer importer;
  // Assimp brings every COLLADA scene to its own Y-up convention (Z_UP files get a -90 deg
  // rotation about x, Y_UP files, the COLLADA default, none). URDF links are Z-up, so rotate
  // COLLADA scenes back by +90 deg about x (y -> z). Checked on iCub (Y_UP files): the thigh mesh
  // then lies along the knee offset (link -y), as the link's inertial CoM does; without it, it
  // pointed along +x (tests/geometry/test_meshes.cpp checks this).
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, false);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode)
    throw std::runtime_error("cannot read mesh file '" + path + "': " + importer.GetErrorString());
  aiMatrix4x4 root;  // identity
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".dae" || ext == ".DAE") root = aiMatrix4x4(1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1);
  TriangleMesh out;
  collect(*scene, *scene->mRootNode, root, scale, out);
  if (out.vertices.empty()) throw std::runtime_error("mesh file '" + path + "' has no vertices");
  return out;
}

}  // namespace hqp::geometry
