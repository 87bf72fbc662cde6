#pragma once
// Triangle meshes of a model's visual geometry, read with assimp. No GPU or Qt types here:
// the UI uploads these arrays into its own buffers.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/model.hpp"

namespace gs {

/// Vertices in the mesh file's frame, already scaled by the URDF <mesh scale>.
struct TriangleMesh {
  std::string path;
  std::vector<Eigen::Vector3f> positions_m;
  std::vector<Eigen::Vector3f> normals;
  std::vector<std::uint32_t> indices;  ///< three per triangle
  std::size_t triangleCount() const { return indices.size() / 3; }
};

/// Largest mesh file we hand to assimp (bytes); bigger files are refused as bad input.
inline constexpr std::uintmax_t kMaxMeshFileBytes = 64u << 20;

/// Reads one mesh file (STL, Collada, OBJ, … whatever assimp reads), triangulated, with
/// normals. Throws std::invalid_argument naming the file and what is wrong.
TriangleMesh loadMesh(const std::string& path, const Eigen::Vector3d& scale);

/// One loaded visual: which link, where in the link frame, what colour.
struct LinkVisual {
  int link = -1;
  Pose X_L_visual;
  Eigen::Vector4d rgba;
  TriangleMesh mesh;
};

/// Every mesh visual of every link. Throws naming the link and the mesh at fault.
std::vector<LinkVisual> loadModelMeshes(const Model& model);

}  // namespace gs
