#include "model/mesh.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <optional>
#include <utility>

#include <Eigen/Eigenvalues>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

namespace gs {
namespace {

[[noreturn]] void fail(const std::string& name, const std::string& what) {
  throw std::invalid_argument(name + ": " + what);
}

std::string lowerExtension(const std::string& name) {
  std::string ext = std::filesystem::path(name).extension().string();
  if (!ext.empty()) ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

bool startsWithWord(std::string_view bytes, std::string_view word) {
  std::size_t i = 0;
  while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i]))) ++i;
  return bytes.substr(i, word.size()) == word;
}

void checkAsciiStlSize(std::string_view bytes, const std::string& name) {
  if (bytes.size() > kMaxTextMeshFileBytes) {
    fail(name, "an ASCII STL of " + std::to_string(bytes.size()) + " bytes, more than the " +
                   std::to_string(kMaxTextMeshFileBytes) + " we accept for a text mesh");
  }
  if (bytes.find('\0') != std::string_view::npos) fail(name, "not an ASCII STL file (it has NUL bytes)");
}

/// ASCII STL, checked token by token before assimp parses it: assimp 5.2's ASCII STL reader
/// leaks the mesh it was filling when it gives up on a malformed file (found by fuzz_mesh).
/// Grammar, one statement a line as assimp reads it: one or more `solid <name>` { `facet
/// normal n n n` / `outer loop` / (`vertex x y z`)×3 / `endloop` / `endfacet` } `endsolid
/// [<name>]`, every number finite.
void checkAsciiStl(std::string_view bytes, const std::string& name) {
  // Separators as assimp's reader takes them: space and tab within a statement, CR and LF
  // between statements (a vertical tab, which std::isspace also skips, or a number on the
  // next line, made assimp give up and leak).
  auto inlineSpace = [](char c) { return c == ' ' || c == '\t'; };
  auto space = [&](char c) { return inlineSpace(c) || c == '\r' || c == '\n'; };
  std::size_t at = 0;
  int line = 1;
  auto skipSpace = [&] {
    while (at < bytes.size() && space(bytes[at])) {
      if (bytes[at] == '\n') ++line;
      ++at;
    }
  };
  // The next token: a statement's first (after any line ends) or one on the same line.
  auto next = [&](bool first) -> std::string_view {
    if (first) {
      skipSpace();
    } else {
      while (at < bytes.size() && inlineSpace(bytes[at])) ++at;
    }
    const std::size_t b = at;
    while (at < bytes.size() && !space(bytes[at])) ++at;
    return bytes.substr(b, at - b);
  };
  auto restOfLine = [&] {
    while (at < bytes.size() && bytes[at] != '\n') ++at;
  };
  auto bad = [&](std::string_view expected, std::string_view found) {
    fail(name, "ASCII STL, line " + std::to_string(line) + ": expected " + std::string(expected) + ", found '" +
                   std::string(found.substr(0, 40)) + "'");
  };
  auto word = [&](std::string_view w, bool first) {
    const std::string_view t = next(first);
    if (t != w) {
      std::string quoted(1, '\'');  // appended: GCC 12 warns falsely (-Wrestrict) on "'" + std::string
      quoted += w;
      quoted += '\'';
      bad(quoted, t);
    }
  };
  auto number = [&] {
    const std::string_view t = next(false);
    double v = 0.0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || ec != std::errc() || end != t.data() + t.size() || !std::isfinite(v)) {
      bad("a finite number on the same line", t);
    }
  };
  auto endOfStatement = [&] {
    const std::string_view t = next(false);
    if (!t.empty()) bad("the end of the line", t);
  };
  std::size_t solids = 0;
  for (skipSpace(); at < bytes.size(); skipSpace()) {
    word("solid", true);
    restOfLine();
    ++solids;
    for (;;) {
      const std::string_view t = next(true);
      if (t == "endsolid") {
        restOfLine();
        break;
      }
      if (t != "facet") bad("'facet' or 'endsolid'", t);
      word("normal", false);
      for (int i = 0; i < 3; ++i) number();
      endOfStatement();
      word("outer", true);
      word("loop", false);
      endOfStatement();
      for (int v = 0; v < 3; ++v) {
        word("vertex", true);
        for (int i = 0; i < 3; ++i) number();
        endOfStatement();
      }
      word("endloop", true);
      endOfStatement();
      word("endfacet", true);
      endOfStatement();
    }
  }
  if (solids == 0) fail(name, "ASCII STL without a solid");
}

/// Checks the bytes against the format the name's extension says, before assimp sees them;
/// returns assimp's format hint.
const char* checkFormat(std::string_view bytes, const std::string& name) {
  const std::string ext = lowerExtension(name);
  if (bytes.empty()) fail(name, "the mesh file is empty");
  if (ext == "stl") {
    // Binary STL: 80-byte header, uint32 triangle count, 50 bytes per triangle; anything
    // else must be ASCII STL ("solid …"). assimp tells them apart the same way.
    if (bytes.size() >= 84) {
      std::uint32_t n = 0;
      std::memcpy(&n, bytes.data() + 80, sizeof n);  // little-endian on every platform we build for
      const std::uintmax_t expected = 84 + 50 * static_cast<std::uintmax_t>(n);
      if (expected == bytes.size()) {
        if (n == 0) fail(name, "a binary STL with no triangles");
        if (n > kMaxMeshTriangles) {
          fail(name, "a binary STL of " + std::to_string(n) + " triangles, more than the " +
                         std::to_string(kMaxMeshTriangles) + " we accept");
        }
        return "stl";
      }
      if (!startsWithWord(bytes, "solid")) {
        fail(name, "not an STL file: its header counts " + std::to_string(n) + " triangles (" +
                       std::to_string(expected) + " bytes) but the file has " + std::to_string(bytes.size()) +
                       " bytes, and it does not begin with 'solid' (ASCII STL)");
      }
    } else if (!startsWithWord(bytes, "solid")) {
      fail(name, "not an STL file: " + std::to_string(bytes.size()) +
                     " bytes, too short for binary STL, and it does not begin with 'solid' (ASCII STL)");
    }
    checkAsciiStlSize(bytes, name);
    checkAsciiStl(bytes, name);
    return "stl";
  }
  if (ext == "obj" || ext == "dae") {
    // assimp 5.2's OBJ reader leaks what it allocated when it gives up on a malformed file
    // (found by fuzz_mesh, like its ASCII STL reader); its Collada reader, a larger parser,
    // has not been fuzzed clean. Neither is read until it has a checker in front of it
    // like ASCII STL's.
    fail(name, ext == "obj" ? std::string("Wavefront OBJ meshes are not read (assimp 5.2 leaks memory on malformed "
                                          "ones); convert the mesh to STL")
                            : std::string("Collada meshes are not read (assimp 5.2's reader is not fuzzed clean); "
                                          "convert the mesh to STL"));
  }
  fail(name, "mesh format '" + (ext.empty() ? std::string("(no extension)") : "." + ext) +
                 "' is not one we read (binary or ASCII .stl)");
}

/// Appends every mesh of the node tree (iteratively: a file may nest nodes deeply), in the
/// file's frame scaled by `scale`, within the vertex and triangle limits.
void appendScene(const aiScene& scene, const Eigen::Vector3d& scale, const std::string& name, TriangleMesh& out) {
  std::vector<std::pair<const aiNode*, aiMatrix4x4>> stack{{scene.mRootNode, aiMatrix4x4()}};
  while (!stack.empty()) {
    const auto [node, parent] = stack.back();
    stack.pop_back();
    const aiMatrix4x4 T = parent * node->mTransformation;
    const aiMatrix3x3 Rn(T);  // normals: rotation part (meshes are not sheared in practice)
    for (unsigned mi = 0; mi < node->mNumMeshes; ++mi) {
      if (node->mMeshes[mi] >= scene.mNumMeshes) fail(name, "a node names a mesh that does not exist");
      const aiMesh& mesh = *scene.mMeshes[node->mMeshes[mi]];
      if (out.positions_m.size() + mesh.mNumVertices > kMaxMeshVertices ||
          out.indices.size() / 3 + mesh.mNumFaces > kMaxMeshTriangles) {
        fail(name, "the mesh has more than " + std::to_string(kMaxMeshVertices) + " vertices or " +
                       std::to_string(kMaxMeshTriangles) + " triangles, which we do not accept");
      }
      const auto base = static_cast<std::uint32_t>(out.positions_m.size());
      for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
        const aiVector3D p = T * mesh.mVertices[v];
        const Eigen::Vector3f p_m(static_cast<float>(p.x * scale.x()), static_cast<float>(p.y * scale.y()),
                                  static_cast<float>(p.z * scale.z()));
        if (!p_m.allFinite()) fail(name, "vertex " + std::to_string(v) + " is not a finite point");
        out.positions_m.push_back(p_m);
        Eigen::Vector3f n(0.0f, 0.0f, 1.0f);
        if (mesh.HasNormals()) {
          // In double: a file's normal may be tiny or huge in float, whose norm then
          // underflows or overflows (found by fuzz_mesh: a non-unit normal came out).
          const aiVector3D nv = Rn * mesh.mNormals[v];
          const Eigen::Vector3d nn(nv.x, nv.y, nv.z);
          const double len = nn.norm();
          if (std::isfinite(len) && len > 1e-30) n = (nn / len).cast<float>();  // degenerate faces keep +z
        }
        out.normals.push_back(n);
      }
      for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
        const aiFace& face = mesh.mFaces[f];
        if (face.mNumIndices != 3) continue;  // points and lines left by triangulation
        for (unsigned i = 0; i < 3; ++i) {
          if (face.mIndices[i] >= mesh.mNumVertices) {
            fail(name, "face " + std::to_string(f) + " names vertex " + std::to_string(face.mIndices[i]) +
                           " of " + std::to_string(mesh.mNumVertices));
          }
          out.indices.push_back(base + face.mIndices[i]);
        }
      }
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) stack.emplace_back(node->mChildren[c], T);
  }
}

}  // namespace

TriangleMesh loadMeshBytes(std::string_view bytes, const std::string& name, const Eigen::Vector3d& scale) {
  if (!scale.allFinite()) fail(name, "the mesh scale is not finite");
  if (bytes.size() > kMaxMeshFileBytes) {
    fail(name, "mesh file is " + std::to_string(bytes.size()) + " bytes, more than the " +
                   std::to_string(kMaxMeshFileBytes) + " we accept");
  }
  const char* hint = checkFormat(bytes, name);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFileFromMemory(
      bytes.data(), bytes.size(),
      aiProcess_ValidateDataStructure | aiProcess_Triangulate | aiProcess_GenSmoothNormals |
          aiProcess_JoinIdenticalVertices | aiProcess_SortByPType,
      hint);
  if (scene == nullptr || scene->mRootNode == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    fail(name, std::string("assimp cannot read the mesh: ") + importer.GetErrorString());
  }
  TriangleMesh out;
  out.path = name;
  appendScene(*scene, scale, name, out);
  if (out.indices.empty()) fail(name, "the mesh has no triangles");
  return out;
}

TriangleMesh loadMesh(const std::string& path, const Eigen::Vector3d& scale) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) fail(path, "mesh file not found");
  const auto bytes = std::filesystem::file_size(path, ec);
  if (ec) fail(path, "cannot read the mesh file: " + ec.message());
  if (bytes > kMaxMeshFileBytes) {
    fail(path, "mesh file is " + std::to_string(bytes) + " bytes, more than the " +
                   std::to_string(kMaxMeshFileBytes) + " we accept");
  }
  std::string data(static_cast<std::size_t>(bytes), '\0');
  std::ifstream in(path, std::ios::binary);
  if (!in || !in.read(data.data(), static_cast<std::streamsize>(data.size())) ||
      in.peek() != std::ifstream::traits_type::eof()) {
    fail(path, "cannot read the mesh file (unreadable, or it changed while read)");
  }
  return loadMeshBytes(data, path, scale);
}

TriangleMesh boxMesh(const Eigen::Vector3d& size_m) {
  TriangleMesh m;
  m.path = "(box)";
  const Eigen::Vector3f h = (0.5 * size_m).cast<float>();
  for (int axis = 0; axis < 3; ++axis) {
    for (float sign : {-1.0f, 1.0f}) {
      // One face: four corners, two triangles, outward normal sign * e_axis.
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = sign;
      const auto base = static_cast<std::uint32_t>(m.positions_m.size());
      for (int k = 0; k < 4; ++k) {
        Eigen::Vector3f p;
        p[axis] = sign * h[axis];
        p[u] = ((k == 1 || k == 2) ? 1.0f : -1.0f) * h[u];
        p[v] = (k >= 2 ? 1.0f : -1.0f) * h[v];
        m.positions_m.push_back(p);
        m.normals.push_back(n);
      }
      // Counter-clockwise seen from outside.
      if (sign > 0) {
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
      } else {
        m.indices.insert(m.indices.end(), {base, base + 2, base + 1, base, base + 3, base + 2});
      }
    }
  }
  return m;
}

std::optional<LinkVisual> inertiaBox(const Model& model, int link) {
  const auto& in = model.links()[static_cast<size_t>(link)].inertial;
  if (!in || !(in->mass_kg > 0)) return std::nullopt;
  // A solid box with the same mass and principal moments: I_x = m (b² + c²) / 12, …
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(in->I_com_L_kgm2);
  const Eigen::Vector3d I = eig.eigenvalues();
  const double k = 6.0 / in->mass_kg;
  Eigen::Vector3d size(std::sqrt(std::max(0.0, k * (I[1] + I[2] - I[0]))), std::sqrt(std::max(0.0, k * (I[0] + I[2] - I[1]))),
                       std::sqrt(std::max(0.0, k * (I[0] + I[1] - I[2]))));
  size = size.cwiseMax(1e-3);
  Pose X;
  X.p_AB = in->p_L_com_m;
  X.R_AB = eig.eigenvectors();
  if (X.R_AB.determinant() < 0) X.R_AB.col(2) *= -1.0;
  return LinkVisual{link, X, Eigen::Vector4d(0.75, 0.55, 0.55, 1.0), boxMesh(size)};
}

std::vector<LinkVisual> loadModelMeshes(const Model& model, std::vector<std::string>* warnings) {
  std::vector<LinkVisual> out;
  for (size_t l = 0; l < model.links().size(); ++l) {
    bool substituted = false;
    for (const VisualMesh& v : model.links()[l].meshes) {
      try {
        if (v.mesh_path.empty()) throw std::invalid_argument(v.resolve_error);
        out.push_back({static_cast<int>(l), v.X_L_visual, v.rgba, loadMesh(v.mesh_path, v.scale)});
      } catch (const std::invalid_argument& e) {
        const std::string what = model.source() + ": link '" + model.links()[l].name + "', mesh '" + v.uri + "': " + e.what();
        if (warnings == nullptr) throw std::invalid_argument(what);
        std::optional<LinkVisual> box = substituted ? std::nullopt : inertiaBox(model, static_cast<int>(l));
        warnings->push_back(what + (box ? "; drawn as its inertia-equivalent box" : substituted ? "" : "; not drawn"));
        if (box) {
          out.push_back(std::move(*box));
          substituted = true;
        }
      }
    }
  }
  return out;
}

}  // namespace gs
