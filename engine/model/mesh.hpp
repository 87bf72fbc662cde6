#pragma once
// Triangle meshes of a model's visual and collision geometry, read by our own STL, OBJ and
// Collada readers (engine/model/mesh.cpp says why not assimp). No GPU or Qt types here:
// the UI uploads these arrays into its own buffers.

#include <cstdint>
#include <string>
#include <string_view>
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

// Limits on a mesh file (docs/file-formats.md, "Robot models"): a file outside them is refused
// as bad input, so that a hostile mesh cannot take the reader's time or memory.
/// Largest mesh file (bytes), checked before it is read.
inline constexpr std::uintmax_t kMaxMeshFileBytes = 16u << 20;
/// Largest ASCII STL file.
inline constexpr std::uintmax_t kMaxTextMeshFileBytes = 16u << 20;
/// Most triangles and vertices one mesh file may yield (a binary STL's header count is
/// checked against it before parsing, the others while they are read). Robot visual meshes
/// have far fewer; a loaded mesh takes 72 bytes per triangle.
inline constexpr std::size_t kMaxMeshTriangles = 250'000;
inline constexpr std::size_t kMaxMeshVertices = 3 * kMaxMeshTriangles;

/// Reads one mesh file, the format told by the extension (any case): binary or ASCII STL
/// (.stl; binary when the size matches the header's triangle count), Wavefront OBJ (.obj, its
/// vertices and faces) or Collada (.dae: the meshes its scene places, in metres by its
/// <unit>, up axis not applied, as URDF tools do). Other formats are refused. Three vertices per
/// triangle, each with the triangle's unit face normal (flat shading), counter-clockwise
/// seen from outside. Throws std::invalid_argument naming the file and what is wrong, with
/// the line for text formats (another format, a size or count limit, malformed content).
TriangleMesh loadMesh(const std::string& path, const Eigen::Vector3d& scale);
/// The same from the file's bytes; `name` is the file name (its extension picks the format)
/// and names it in messages. loadMesh reads the file and calls this.
TriangleMesh loadMeshBytes(std::string_view bytes, const std::string& name,
                           const Eigen::Vector3d& scale);

/// One loaded visual: which link, where in the link frame, what colour.
struct LinkVisual {
  int link = -1;
  Pose X_L_visual;
  Eigen::Vector4d rgba;
  TriangleMesh mesh;
};

/// Every mesh visual of every link. Without `warnings`, throws naming the link and the mesh
/// at fault. With it, a mesh that is missing or unreadable is a line in `warnings` and its
/// link is drawn as the solid box of the same mass and principal moments of inertia (at
/// its COM, along its principal axes), never a reason to refuse the model.
std::vector<LinkVisual> loadModelMeshes(const Model& model,
                                        std::vector<std::string>* warnings = nullptr);

/// A closed box of the given edge lengths, centred at the origin, with face normals.
TriangleMesh boxMesh(const Eigen::Vector3d& size_m);

}  // namespace gs
