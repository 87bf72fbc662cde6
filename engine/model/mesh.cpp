#include "model/mesh.hpp"

#include <filesystem>
#include <stdexcept>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

namespace gs {
namespace {

void appendNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
                const Eigen::Vector3d& scale, TriangleMesh& out) {
  const aiMatrix4x4 T = parent * node.mTransformation;
  aiMatrix3x3 Rn(T);  // normals: rotation part (meshes are not sheared in practice)
  for (unsigned mi = 0; mi < node.mNumMeshes; ++mi) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[mi]];
    const auto base = static_cast<std::uint32_t>(out.positions_m.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = T * mesh.mVertices[v];
      out.positions_m.emplace_back(static_cast<float>(p.x * scale.x()),
                                   static_cast<float>(p.y * scale.y()),
                                   static_cast<float>(p.z * scale.z()));
      aiVector3D n = mesh.HasNormals() ? Rn * mesh.mNormals[v] : aiVector3D(0, 0, 1);
      n.Normalize();
      out.normals.emplace_back(n.x, n.y, n.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by triangulation
      for (unsigned i = 0; i < 3; ++i) out.indices.push_back(base + face.mIndices[i]);
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    appendNode(scene, *node.mChildren[c], T, scale, out);
  }
}

}  // namespace

TriangleMesh loadMesh(const std::string& path, const Eigen::Vector3d& scale) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::invalid_argument(path + ": mesh file not found");
  }
  const auto bytes = std::filesystem::file_size(path, ec);
  if (ec) throw std::invalid_argument(path + ": cannot read the mesh file: " + ec.message());
  if (bytes > kMaxMeshFileBytes) {
    throw std::invalid_argument(path + ": mesh file is " + std::to_string(bytes) +
                                " bytes, more than the " + std::to_string(kMaxMeshFileBytes) +
                                " we accept");
  }
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_GenSmoothNormals | aiProcess_JoinIdenticalVertices |
                aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr ||
      (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    throw std::invalid_argument(path + ": assimp cannot read the mesh: " +
                                importer.GetErrorString());
  }
  TriangleMesh out;
  out.path = path;
  appendNode(*scene, *scene->mRootNode, aiMatrix4x4(), scale, out);
  if (out.indices.empty()) throw std::invalid_argument(path + ": the mesh has no triangles");
  return out;
}

std::vector<LinkVisual> loadModelMeshes(const Model& model) {
  std::vector<LinkVisual> out;
  for (size_t l = 0; l < model.links().size(); ++l) {
    for (const VisualMesh& v : model.links()[l].meshes) {
      try {
        if (v.mesh_path.empty()) throw std::invalid_argument(v.resolve_error);
        out.push_back({static_cast<int>(l), v.X_L_visual, v.rgba, loadMesh(v.mesh_path, v.scale)});
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(model.source() + ": link '" + model.links()[l].name +
                                    "', mesh '" + v.uri + "': " + e.what());
      }
    }
  }
  return out;
}

}  // namespace gs
