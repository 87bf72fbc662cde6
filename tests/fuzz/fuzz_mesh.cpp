// Mesh files as the app loads them (RobotScene::load → loadModelMeshes → loadMesh, which
// reads the file and calls loadMeshBytes). The first input byte picks the file name's
// extension, since the format is told by it; the rest is the file. The checks after are what
// the renderer relies on when it uploads the arrays (ui/render/gait_renderer.cpp).
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "fuzz_support.hpp"
#include "model/mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static constexpr std::array<const char*, 6> kNames = {"fuzz.stl", "fuzz.obj", "fuzz.dae",
                                                        "fuzz.STL", "fuzz.ply", "fuzz"};
  const std::string name = kNames[data[0] % kNames.size()];
  const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    const gs::TriangleMesh m = gs::loadMeshBytes(bytes, name, Eigen::Vector3d(1.0, 2.0, 0.5));
    gs::fuzz::check(!m.indices.empty() && m.indices.size() % 3 == 0, "indices not whole triangles");
    gs::fuzz::check(m.normals.size() == m.positions_m.size(), "one normal per vertex");
    gs::fuzz::check(m.positions_m.size() <= gs::kMaxMeshVertices, "vertex limit");
    gs::fuzz::check(m.triangleCount() <= gs::kMaxMeshTriangles, "triangle limit");
    for (std::uint32_t i : m.indices)
      gs::fuzz::check(i < m.positions_m.size(), "index out of range");
    for (const auto& p : m.positions_m) gs::fuzz::check(p.allFinite(), "non-finite vertex");
    for (const auto& n : m.normals)
      gs::fuzz::check(std::abs(n.norm() - 1.0f) < 1e-3f, "normal not unit");
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
