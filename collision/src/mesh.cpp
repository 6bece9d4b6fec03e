#include "reflexplan/collision/mesh.hpp"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "reflexplan/collision/errors.hpp"

namespace reflexplan::collision {
namespace {

void collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent,
             const Eigen::Vector3d& scale, TriangleMesh& out) {
  const aiMatrix4x4 transform = parent * node->mTransformation;
  for (unsigned m = 0; m < node->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
    const int base = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = transform * mesh->mVertices[v];
      out.vertices.emplace_back(scale.x() * p.x, scale.y() * p.y, scale.z() * p.z);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no volume
      out.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]),
                                 base + static_cast<int>(face.mIndices[1]),
                                 base + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) collect(scene, node->mChildren[c], transform, scale, out);
}

}  // namespace

TriangleMesh load_mesh(const std::filesystem::path& path, const Eigen::Vector3d& scale) {
  const std::string file = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw MeshError("mesh '" + file + "': file not found");
  if (std::filesystem::is_directory(path, ec)) throw MeshError("mesh '" + file + "': is a directory");
  if (std::filesystem::file_size(path, ec) == 0) throw MeshError("mesh '" + file + "': file is empty");
  Assimp::Importer importer;
  // Keep the file's own axes: ROS tools ignore COLLADA's <up_axis> as well.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      file, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode)
    throw MeshError("mesh '" + file + "': cannot be read (" + importer.GetErrorString() + ")");
  TriangleMesh mesh;
  collect(scene, scene->mRootNode, aiMatrix4x4(), scale, mesh);
  if (mesh.triangles.empty()) throw MeshError("mesh '" + file + "': contains no triangles");
  for (const Eigen::Vector3d& v : mesh.vertices)
    if (!v.allFinite()) throw MeshError("mesh '" + file + "': has non-finite vertex coordinates");
  return mesh;
}

}  // namespace reflexplan::collision
