#include "model/mesh.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>
#include <utility>

#include <tinyxml2.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace gs {
namespace {

// Our own readers (STL, OBJ, Collada's geometry), not a general-purpose importer: assimp 5.2's
// STL and OBJ readers leaked
// what they had allocated whenever they gave up on a malformed file (found by fuzz_mesh four
// times, each after a checker in front of them had been patched), so nothing of a mesh file
// reaches a parser we cannot fuzz and fix. Each reader appends triangles, three corners each,
// in the file's own units; finish() scales them, checks them and gives them face normals.

[[noreturn]] void fail(const std::string& name, const std::string& what) {
  throw std::invalid_argument(name + ": " + what);
}

std::string lowerExtension(const std::string& name) {
  std::string ext = std::filesystem::path(name).extension().string();
  if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

bool startsWithWord(std::string_view bytes, std::string_view word) {
  std::size_t i = 0;
  while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i]))) ++i;
  return bytes.substr(i, word.size()) == word;
}

/// Text without a leading UTF-8 byte order mark.
std::string_view withoutBom(std::string_view text) {
  return text.substr(0, 3) == "\xEF\xBB\xBF" ? text.substr(3) : text;
}

/// Triangle corners in file units, three per triangle, counter-clockwise seen from outside.
struct Corners {
  std::vector<Eigen::Vector3d> p;
  std::size_t triangles() const { return p.size() / 3; }
};

void checkTriangleCount(std::size_t n, const std::string& name) {
  if (n > kMaxMeshTriangles) {
    fail(name, "the mesh has more than " + std::to_string(kMaxMeshTriangles) +
                   " triangles, which we do not accept");
  }
}

void checkText(std::string_view bytes, const std::string& name, std::string_view format) {
  if (bytes.size() > kMaxTextMeshFileBytes) {
    fail(name, std::string(format) + " file of " + std::to_string(bytes.size()) +
                   " bytes, more than the " + std::to_string(kMaxTextMeshFileBytes) + " we accept");
  }
  if (bytes.find('\0') != std::string_view::npos)
    fail(name, "not " + std::string(format) + " file (it has NUL bytes)");
}

/// A decimal number, the whole token ("1", "-2.5e-3", "+4"); nullopt if it is not one or not
/// finite.
std::optional<double> parseNumber(std::string_view t) {
  if (t.size() > 1 && t[0] == '+' && t[1] != '-' && t[1] != '+')
    t.remove_prefix(1);  // from_chars takes no '+'
  double v = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec != std::errc() || end != t.data() + t.size() || !std::isfinite(v))
    return std::nullopt;
  return v;
}

// --- STL ----------------------------------------------------------------------------------

/// Binary STL: 80-byte header, uint32 triangle count, then per triangle a normal and three
/// vertices (float32, little-endian) and a 2-byte attribute. The file normal is not used.
void readBinaryStl(std::string_view bytes, std::uint32_t n, Corners& out) {
  out.p.reserve(3 * static_cast<std::size_t>(n));
  for (std::uint32_t t = 0; t < n; ++t) {
    const char* rec = bytes.data() + 84 + 50 * static_cast<std::size_t>(t);
    for (int v = 0; v < 3; ++v) {
      float xyz[3];
      std::memcpy(xyz, rec + 12 + 12 * v,
                  sizeof xyz);  // little-endian on every platform we build for
      out.p.emplace_back(xyz[0], xyz[1], xyz[2]);
    }
  }
}

/// ASCII STL, one statement a line: one or more `solid <name>` { `facet normal n n n` /
/// `outer loop` / (`vertex x y z`)×3 / `endloop` / `endfacet` } `endsolid [<name>]`, every
/// number finite. Space and tab separate the words of a statement; CR and LF end it.
void readAsciiStl(std::string_view bytes, const std::string& name, Corners& out) {
  checkText(bytes, name, "an ASCII STL");
  auto inlineSpace = [](char c) { return c == ' ' || c == '\t'; };
  auto space = [&](char c) { return inlineSpace(c) || c == '\r' || c == '\n'; };
  std::size_t at = 0;
  int line = 1;
  // A line ends at LF, CRLF or a lone CR (old Mac exporters).
  auto lineEnd = [&](std::size_t i) {
    return bytes[i] == '\n' ||
           (bytes[i] == '\r' && (i + 1 == bytes.size() || bytes[i + 1] != '\n'));
  };
  auto skipSpace = [&] {
    while (at < bytes.size() && space(bytes[at])) {
      if (lineEnd(at)) ++line;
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
    while (at < bytes.size() && bytes[at] != '\n' && bytes[at] != '\r') ++at;
  };
  auto bad = [&](std::string_view expected, std::string_view found) {
    fail(name, "ASCII STL, line " + std::to_string(line) + ": expected " + std::string(expected) +
                   ", found '" + std::string(found.substr(0, 40)) + "'");
  };
  auto word = [&](std::string_view w, bool first) {
    const std::string_view t = next(first);
    if (t != w) {
      std::string quoted(1,
                         '\'');  // appended: GCC 12 warns falsely (-Wrestrict) on "'" + std::string
      quoted += w;
      quoted += '\'';
      bad(quoted, t);
    }
  };
  auto number = [&] {
    const std::string_view t = next(false);
    const std::optional<double> v = parseNumber(t);
    if (!v) bad("a finite number on the same line", t);
    return *v;
  };
  auto endOfStatement = [&] {
    const std::string_view t = next(false);
    if (!t.empty()) bad("the end of the line", t);
  };
  std::size_t solids = 0;
  for (skipSpace(); at < bytes.size(); skipSpace()) {
    word("solid", true);
    restOfLine();  // the solid's name
    ++solids;
    for (;;) {
      const std::string_view t = next(true);
      if (t == "endsolid") {
        restOfLine();
        break;
      }
      if (t != "facet") bad("'facet' or 'endsolid'", t);
      word("normal", false);
      // Not used (normals come from the vertices), so not parsed: exporters write "nan" or
      // "-1.#IND00e+000" for degenerate facets.
      for (int i = 0; i < 3; ++i) {
        if (next(false).empty()) bad("three numbers after 'facet normal' on the same line", "");
      }
      endOfStatement();
      word("outer", true);
      word("loop", false);
      endOfStatement();
      for (int v = 0; v < 3; ++v) {
        word("vertex", true);
        Eigen::Vector3d p;
        for (int i = 0; i < 3; ++i) p[i] = number();
        endOfStatement();
        out.p.push_back(p);
      }
      word("endloop", true);
      endOfStatement();
      word("endfacet", true);
      endOfStatement();
      checkTriangleCount(out.triangles(), name);
    }
  }
  if (solids == 0) fail(name, "ASCII STL without a solid");
}

void readStl(std::string_view bytes, const std::string& name, Corners& out) {
  // Binary when the size matches the header's count (binary files often begin with "solid"
  // too); otherwise it must be ASCII.
  if (bytes.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, sizeof n);
    const std::uintmax_t expected = 84 + 50 * static_cast<std::uintmax_t>(n);
    // Binary when the size matches the header's count; also when it has bytes past the last
    // triangle (some exporters pad) and is no text ("solid" with NUL bytes after the header).
    const bool padded =
        n > 0 && expected < bytes.size() &&
        (!startsWithWord(bytes, "solid") || bytes.find('\0') != std::string_view::npos);
    if (expected == bytes.size() || padded) {
      if (n == 0) fail(name, "a binary STL with no triangles");
      if (n > kMaxMeshTriangles) {
        fail(name, "a binary STL of " + std::to_string(n) + " triangles, more than the " +
                       std::to_string(kMaxMeshTriangles) + " we accept");
      }
      readBinaryStl(bytes, n, out);
      return;
    }
    if (!startsWithWord(withoutBom(bytes), "solid")) {
      fail(name, "not an STL file: its header counts " + std::to_string(n) + " triangles (" +
                     std::to_string(expected) + " bytes) but the file has " +
                     std::to_string(bytes.size()) +
                     " bytes, and it does not begin with 'solid' (ASCII STL)");
    }
  } else if (!startsWithWord(withoutBom(bytes), "solid")) {
    fail(name,
         "not an STL file: " + std::to_string(bytes.size()) +
             " bytes, too short for binary STL, and it does not begin with 'solid' (ASCII STL)");
  }
  readAsciiStl(withoutBom(bytes), name, out);
}

// --- Wavefront OBJ ------------------------------------------------------------------------

/// Wavefront OBJ: the geometry statements `v x y z [w | r g b]` and `f v1 v2 v3 …` (each
/// corner `v`, `v/vt`, `v//vn` or `v/vt/vn`; negative indices count back from the last
/// vertex so far; a polygon is cut into a fan of triangles). Everything else (normals,
/// texture coordinates, groups, materials, lines, comments after '#') carries nothing we
/// draw or stand on and is skipped. A line that ends in '\' goes on on the next.
void readObj(std::string_view file, const std::string& name, Corners& out) {
  checkText(file, name, "a Wavefront OBJ");
  const std::string_view bytes = withoutBom(file);
  std::vector<Eigen::Vector3d> vertices;
  struct Face {
    std::size_t first;  // into corner_index
    std::size_t count;
    int line;
  };
  std::vector<long long> corner_index;  // 0-based once resolved; positive ones checked at the end
  std::vector<Face> faces;
  long long highest = -1;  // highest 0-based index named by a positive reference
  int highest_line = 0;
  std::size_t triangles = 0;
  std::size_t at = 0;
  int line = 0;
  auto bad = [&](int at_line, const std::string& what) {
    fail(name, "Wavefront OBJ, line " + std::to_string(at_line) + ": " + what);
  };
  std::vector<std::string_view> tokens;
  while (at < bytes.size()) {
    // One logical line: up to LF, joining lines that end in a backslash.
    ++line;
    const int first_line = line;
    std::string joined;
    std::string_view text;
    for (;;) {
      std::size_t e = bytes.find('\n', at);
      if (e == std::string_view::npos) e = bytes.size();
      std::string_view piece = bytes.substr(at, e - at);
      at = e == bytes.size() ? e : e + 1;
      if (!piece.empty() && piece.back() == '\r') piece.remove_suffix(1);
      if (!piece.empty() && piece.back() == '\\' && at < bytes.size()) {
        joined.append(piece.substr(0, piece.size() - 1)).push_back(' ');
        ++line;
        continue;
      }
      if (joined.empty()) {
        text = piece;
      } else {
        joined.append(piece);
        text = joined;
      }
      break;
    }
    if (const std::size_t hash = text.find('#'); hash != std::string_view::npos)
      text = text.substr(0, hash);
    tokens.clear();
    for (std::size_t i = 0; i < text.size();) {
      while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
      const std::size_t b = i;
      while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
      if (i > b) tokens.push_back(text.substr(b, i - b));
    }
    if (tokens.empty()) continue;
    if (tokens[0] == "v") {
      if (tokens.size() < 4 || tokens.size() > 8) {
        bad(first_line, "a vertex 'v x y z' needs three coordinates, found " +
                            std::to_string(tokens.size() - 1));
      }
      Eigen::Vector3d p;
      for (std::size_t i = 1; i < tokens.size(); ++i) {
        const std::optional<double> x = parseNumber(tokens[i]);
        if (!x)
          bad(first_line, "vertex coordinate '" + std::string(tokens[i].substr(0, 40)) +
                              "' is not a finite number");
        if (i <= 3) p[static_cast<int>(i - 1)] = *x;
      }
      if (vertices.size() >= kMaxMeshVertices) {
        bad(first_line,
            "more than " + std::to_string(kMaxMeshVertices) + " vertices, which we do not accept");
      }
      vertices.push_back(p);
    } else if (tokens[0] == "f" || tokens[0] == "fo") {
      if (tokens.size() < 4) {
        bad(first_line,
            "a face needs at least three corners, found " + std::to_string(tokens.size() - 1));
      }
      const Face face{corner_index.size(), tokens.size() - 1, first_line};
      triangles +=
          face.count - 2;  // checked before the corners are stored: one face may be the whole file
      if (triangles > kMaxMeshTriangles) {
        bad(first_line, "more than " + std::to_string(kMaxMeshTriangles) +
                            " triangles, which we do not accept");
      }
      for (std::size_t i = 1; i < tokens.size(); ++i) {
        std::string_view ref = tokens[i].substr(0, tokens[i].find('/'));
        if (ref.size() > 1 && ref[0] == '+') ref.remove_prefix(1);  // from_chars takes no '+'
        long long k = 0;
        const auto [end, ec] = std::from_chars(ref.data(), ref.data() + ref.size(), k);
        if (ref.empty() || ec != std::errc() || end != ref.data() + ref.size() || k == 0) {
          bad(first_line, "face corner '" + std::string(tokens[i].substr(0, 40)) +
                              "' does not name a vertex (a vertex number from 1, or from -1 back)");
        }
        if (k < 0) {
          const long long resolved = static_cast<long long>(vertices.size()) + k;
          if (resolved < 0) {
            bad(first_line, "face corner " + std::to_string(k) +
                                " counts back past the first vertex (" +
                                std::to_string(vertices.size()) + " so far)");
          }
          k = resolved;
        } else {
          k -= 1;
          if (k > highest) {
            highest = k;
            highest_line = first_line;
          }
        }
        corner_index.push_back(k);
      }
      faces.push_back(face);
    }
  }
  if (highest >= static_cast<long long>(vertices.size())) {
    bad(highest_line, "a face names vertex " + std::to_string(highest + 1) + " but the file has " +
                          std::to_string(vertices.size()) + " vertices");
  }
  out.p.reserve(out.p.size() + 3 * triangles);
  for (const Face& f : faces) {
    const Eigen::Vector3d& a = vertices[static_cast<std::size_t>(corner_index[f.first])];
    for (std::size_t i = 1; i + 1 < f.count; ++i) {
      out.p.push_back(a);
      out.p.push_back(vertices[static_cast<std::size_t>(corner_index[f.first + i])]);
      out.p.push_back(vertices[static_cast<std::size_t>(corner_index[f.first + i + 1])]);
    }
  }
}

// --- Collada ------------------------------------------------------------------------------

/// Collada 1.4/1.5, the geometry only: the meshes (`<triangles>`, `<polylist>`, `<polygons>`,
/// `<trifans>`, `<tristrips>`; lines and points are skipped) that the scene instantiates,
/// through its node tree's `<matrix>`, `<translate>`, `<rotate>` and `<scale>` and
/// `<instance_node>`, in metres by the asset's `<unit meter>`. The `<up_axis>` is not applied:
/// URDF tools (rviz, MoveIt, Gazebo) take the vertices in the link frame as they are, and so
/// do we. Without a scene, every geometry is taken as it is.
class ColladaReader {
 public:
  ColladaReader(std::string_view bytes, const std::string& name, Corners& out)
      : name_(name), out_(out) {
    checkText(bytes, name, "a Collada");
    if (doc_.Parse(bytes.data(), bytes.size()) != tinyxml2::XML_SUCCESS) {
      fail(name, "Collada, line " + std::to_string(doc_.ErrorLineNum()) +
                     ": not well-formed XML (" +
                     std::string(doc_.ErrorStr() ? doc_.ErrorStr() : "") + ")");
    }
  }

  void read() {
    const tinyxml2::XMLElement* root = doc_.FirstChildElement("COLLADA");
    if (root == nullptr) fail(name_, "not a Collada file (no <COLLADA> element)");
    collectIds(root);
    double metre = 1.0;
    if (const auto* unit = child(child(root, "asset"), "unit");
        unit != nullptr && unit->Attribute("meter") != nullptr) {
      const std::optional<double> m = parseNumber(unit->Attribute("meter"));
      if (!m || !(*m > 0.0))
        bad(unit, "<unit meter> must be a positive number, found '" +
                      std::string(unit->Attribute("meter")) + "'");
      metre = *m;
    }
    const Eigen::Matrix4d S = Eigen::Vector4d(metre, metre, metre, 1.0).asDiagonal();
    const tinyxml2::XMLElement* scene = nullptr;
    if (const auto* inst = child(child(root, "scene"), "instance_visual_scene"); inst != nullptr) {
      scene = byUrl(inst, "visual_scene");
    } else if (const auto* lib = child(root, "library_visual_scenes"); lib != nullptr) {
      scene = child(lib, "visual_scene");
    }
    if (scene != nullptr) {
      walk(scene, S);
    } else {
      for (const auto* lib = child(root, "library_geometries"); lib != nullptr;
           lib = lib->NextSiblingElement("library_geometries")) {
        for (const auto* g = child(lib, "geometry"); g != nullptr;
             g = g->NextSiblingElement("geometry"))
          append(g, S);
      }
    }
  }

 private:
  static const tinyxml2::XMLElement* child(const tinyxml2::XMLElement* e, const char* tag) {
    return e == nullptr ? nullptr : e->FirstChildElement(tag);
  }

  [[noreturn]] void bad(const tinyxml2::XMLElement* e, const std::string& what) const {
    fail(name_, "Collada, line " + std::to_string(e->GetLineNum()) + ": " + what);
  }

  void collectIds(const tinyxml2::XMLElement* root) {
    std::vector<const tinyxml2::XMLElement*> stack{root};
    while (!stack.empty()) {
      const tinyxml2::XMLElement* e = stack.back();
      stack.pop_back();
      if (const char* id = e->Attribute("id"); id != nullptr) ids_.emplace(id, e);
      for (const auto* c = e->FirstChildElement(); c != nullptr; c = c->NextSiblingElement())
        stack.push_back(c);
    }
  }

  /// The element a `url` or `source` attribute ("#id") names, which must be a `tag`.
  const tinyxml2::XMLElement* byUrl(const tinyxml2::XMLElement* e, const char* tag,
                                    const char* attribute = "url") const {
    const char* url = e->Attribute(attribute);
    if (url == nullptr) bad(e, "<" + std::string(e->Name()) + "> without its '" + attribute + "'");
    if (url[0] != '#')
      bad(e, "'" + std::string(url) + "' refers to another file, which we do not read");
    const auto it = ids_.find(url + 1);
    if (it == ids_.end() || std::string_view(it->second->Name()) != tag) {
      bad(e, "'" + std::string(url) + "' names no <" + tag + "> in the file");
    }
    return it->second;
  }

  /// The numbers (or, with `integers`, the non-negative integers) of an element's text.
  std::vector<double> numbers(const tinyxml2::XMLElement* e, bool integers) const {
    std::vector<double> v;
    const char* text = e->GetText();
    const std::string_view s = text == nullptr ? std::string_view() : std::string_view(text);
    for (std::size_t i = 0; i < s.size();) {
      while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      const std::size_t b = i;
      while (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      if (i == b) break;
      const std::string_view t = s.substr(b, i - b);
      if (integers) {
        std::uint32_t k = 0;
        const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), k);
        if (ec != std::errc() || end != t.data() + t.size()) {
          bad(e, "<" + std::string(e->Name()) + "> holds '" + std::string(t.substr(0, 40)) +
                     "', not an index");
        }
        v.push_back(k);
      } else {
        const std::optional<double> x = parseNumber(t);
        if (!x)
          bad(e, "<" + std::string(e->Name()) + "> holds '" + std::string(t.substr(0, 40)) +
                     "', not a finite number");
        v.push_back(*x);
      }
      if (v.size() > 3 * kMaxMeshVertices)
        bad(e, "<" + std::string(e->Name()) + "> holds more numbers than we accept");
    }
    return v;
  }

  /// The points of a `<source>` (its accessor's first three values per point).
  const std::vector<Eigen::Vector3d>& points(const tinyxml2::XMLElement* source) {
    if (const auto it = points_.find(source); it != points_.end()) return it->second;
    const tinyxml2::XMLElement* accessor = child(child(source, "technique_common"), "accessor");
    if (accessor == nullptr) bad(source, "<source> without an <accessor>");
    // Each float_array is parsed once, however many sources read it.
    const tinyxml2::XMLElement* array = byUrl(accessor, "float_array", "source");
    auto a = arrays_.find(array);
    if (a == arrays_.end()) a = arrays_.emplace(array, numbers(array, false)).first;
    const std::vector<double>& values = a->second;
    const unsigned stride = accessor->UnsignedAttribute("stride", 1);
    const unsigned offset = accessor->UnsignedAttribute("offset", 0);
    const unsigned count = accessor->UnsignedAttribute("count", 0);
    if (stride < 3)
      bad(accessor, "positions need a stride of at least 3, found " + std::to_string(stride));
    if (static_cast<std::uint64_t>(offset) + static_cast<std::uint64_t>(count) * stride >
        values.size() + (stride - 3)) {
      bad(accessor, "the accessor reads " + std::to_string(count) + " points of stride " +
                        std::to_string(stride) + " from " + std::to_string(values.size()) +
                        " numbers");
    }
    // Sources may share one array: a bound on the points taken over all of them keeps the
    // memory within what one mesh may have.
    points_taken_ += count;
    if (points_taken_ > kMaxMeshVertices) {
      bad(accessor, "the sources read more than " + std::to_string(kMaxMeshVertices) +
                        " points in all, which we do not accept");
    }
    std::vector<Eigen::Vector3d> p(count);
    for (unsigned i = 0; i < count; ++i) {
      const std::size_t k = offset + static_cast<std::size_t>(i) * stride;
      p[i] = Eigen::Vector3d(values[k], values[k + 1], values[k + 2]);
    }
    return points_.emplace(source, std::move(p)).first->second;
  }

  /// Appends one geometry's triangles, placed by T. Each geometry is read once, however
  /// often the scene places it.
  void append(const tinyxml2::XMLElement* geometry, const Eigen::Matrix4d& T) {
    auto it = geometries_.find(geometry);
    if (it == geometries_.end()) it = geometries_.emplace(geometry, read(geometry)).first;
    const std::vector<Eigen::Vector3d>& c = it->second;
    checkTriangleCount(out_.triangles() + c.size() / 3, name_);
    const bool mirrored = T.topLeftCorner<3, 3>().determinant() < 0.0;
    for (std::size_t k = 0; k < c.size(); k += 3) {
      for (std::size_t j : {k, mirrored ? k + 2 : k + 1, mirrored ? k + 1 : k + 2}) {
        out_.p.push_back(T.topLeftCorner<3, 3>() * c[j] + T.topRightCorner<3, 1>());
      }
    }
  }

  /// One geometry's triangles in its own frame.
  std::vector<Eigen::Vector3d> read(const tinyxml2::XMLElement* geometry) {
    std::vector<Eigen::Vector3d> out;
    const tinyxml2::XMLElement* mesh = child(geometry, "mesh");
    if (mesh == nullptr) return out;  // splines and other geometry: nothing to draw or stand on
    auto triangle = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                        const Eigen::Vector3d& c) {
      out.insert(out.end(), {a, b, c});
      checkTriangleCount(out.size() / 3, name_);
    };
    for (const auto* prim = mesh->FirstChildElement(); prim != nullptr;
         prim = prim->NextSiblingElement()) {
      const std::string_view kind = prim->Name();
      if (kind != "triangles" && kind != "polylist" && kind != "polygons" && kind != "trifans" &&
          kind != "tristrips")
        continue;
      // The corner layout: one index per input offset; the VERTEX input's gives the position.
      unsigned stride = 0, vertex_offset = 0;
      const std::vector<Eigen::Vector3d>* pos = nullptr;
      for (const auto* in = prim->FirstChildElement("input"); in != nullptr;
           in = in->NextSiblingElement("input")) {
        const unsigned off = in->UnsignedAttribute("offset", 0);
        if (off > 64) bad(in, "an input offset of " + std::to_string(off));
        stride = std::max(stride, off + 1);
        if (in->Attribute("semantic", "VERTEX")) {
          const tinyxml2::XMLElement* vertices = byUrl(in, "vertices", "source");
          const tinyxml2::XMLElement* position = nullptr;
          for (const auto* vi = vertices->FirstChildElement("input"); vi != nullptr;
               vi = vi->NextSiblingElement("input")) {
            if (vi->Attribute("semantic", "POSITION")) position = vi;
          }
          if (position == nullptr) bad(vertices, "<vertices> without a POSITION input");
          pos = &points(byUrl(position, "source", "source"));
          vertex_offset = off;
        }
      }
      if (pos == nullptr) bad(prim, "<" + std::string(kind) + "> without a VERTEX input");
      auto at = [&](const std::vector<double>& p, std::size_t k,
                    const tinyxml2::XMLElement* where) -> const Eigen::Vector3d& {
        const auto i = static_cast<std::size_t>(p[k * stride + vertex_offset]);
        if (i >= pos->size()) {
          bad(where, "corner " + std::to_string(k + 1) + " names position " + std::to_string(i) +
                         " of " + std::to_string(pos->size()));
        }
        return (*pos)[i];
      };
      auto corners = [&](const std::vector<double>& p, const tinyxml2::XMLElement* where) {
        if (p.size() % stride != 0) {
          bad(where, std::to_string(p.size()) + " indices are not whole corners of " +
                         std::to_string(stride));
        }
        return p.size() / stride;
      };
      auto fan = [&](const std::vector<double>& p, std::size_t first, std::size_t n,
                     const tinyxml2::XMLElement* where) {
        for (std::size_t i = 1; i + 1 < n; ++i)
          triangle(at(p, first, where), at(p, first + i, where), at(p, first + i + 1, where));
      };
      if (kind == "triangles") {
        if (const auto* pe = child(prim, "p"); pe != nullptr) {
          const std::vector<double> p = numbers(pe, true);
          const std::size_t n = corners(p, pe);
          if (n % 3 != 0) bad(pe, std::to_string(n) + " corners are not whole triangles");
          for (std::size_t t = 0; t < n; t += 3)
            triangle(at(p, t, pe), at(p, t + 1, pe), at(p, t + 2, pe));
        }
      } else if (kind == "polylist") {
        const auto* pe = child(prim, "p");
        const auto* vc = child(prim, "vcount");
        if (pe == nullptr || vc == nullptr) continue;
        const std::vector<double> p = numbers(pe, true);
        const std::vector<double> counts = numbers(vc, true);
        const std::size_t n = corners(p, pe);
        std::size_t first = 0;
        for (double c : counts) {
          const auto k = static_cast<std::size_t>(c);
          if (first + k > n)
            bad(vc, "<vcount> counts more corners than <p> has (" + std::to_string(n) + ")");
          fan(p, first, k, pe);
          first += k;
        }
      } else {
        for (const auto* pe = prim->FirstChildElement("p"); pe != nullptr;
             pe = pe->NextSiblingElement("p")) {
          const std::vector<double> p = numbers(pe, true);
          const std::size_t n = corners(p, pe);
          if (kind == "tristrips") {
            for (std::size_t i = 0; i + 2 < n; ++i) {
              if (i % 2 == 0) {
                triangle(at(p, i, pe), at(p, i + 1, pe), at(p, i + 2, pe));
              } else {
                triangle(at(p, i + 1, pe), at(p, i, pe), at(p, i + 2, pe));
              }
            }
          } else {
            fan(p, 0, n, pe);  // a polygon or a triangle fan
          }
        }
      }
    }
    return out;
  }

  /// The node tree under a visual scene, each node's transform composed in document order.
  void walk(const tinyxml2::XMLElement* scene, const Eigen::Matrix4d& S) {
    struct Item {
      const tinyxml2::XMLElement* node;
      Eigen::Matrix4d T;
      int depth;
    };
    std::vector<Item> stack;
    // instance_node may point back up the tree, or place one node many times: bounds on the
    // nodes placed and on the elements read over all of them stop a loop and keep the time
    // linear in what a file of kMaxTextMeshFileBytes can hold (each transform and geometry
    // is parsed once).
    std::size_t visited = 0, elements = 0;
    for (const auto* n = scene->FirstChildElement("node"); n != nullptr;
         n = n->NextSiblingElement("node")) {
      if (++visited > 100000)
        bad(n, "the node tree is deeper or larger than we accept (a loop of <instance_node>?)");
      stack.push_back({n, S, 1});
    }
    while (!stack.empty()) {
      const Item item = stack.back();
      stack.pop_back();
      Eigen::Matrix4d T = item.T;
      for (const auto* e = item.node->FirstChildElement(); e != nullptr;
           e = e->NextSiblingElement()) {
        if (++elements > 2'000'000)
          bad(item.node,
              "the node tree places more elements than we accept (a node instantiated too often?)");
        const std::string_view tag = e->Name();
        if (tag == "instance_geometry") {
          append(byUrl(e, "geometry"), T);
        } else if (tag == "instance_controller") {
          // A skinned mesh (an armature's export): its geometry in the bind pose.
          const tinyxml2::XMLElement* skin = child(byUrl(e, "controller"), "skin");
          if (skin == nullptr)
            bad(e, "<instance_controller> of a controller without a <skin>, which we do not read");
          Eigen::Matrix4d B = Eigen::Matrix4d::Identity();
          if (const auto* bind = child(skin, "bind_shape_matrix"); bind != nullptr)
            B = transform(bind, "matrix");
          append(byUrl(skin, "geometry", "source"), T * B);
        } else if (tag == "instance_node" || tag == "node") {
          // Counted when pushed: a node with millions of children is refused before they are
          // stacked.
          if (++visited > 100000 || item.depth >= 100) {
            bad(e, "the node tree is deeper or larger than we accept (a loop of <instance_node>?)");
          }
          stack.push_back({tag == "node" ? e : byUrl(e, "node"), T, item.depth + 1});
        } else if (tag == "matrix" || tag == "translate" || tag == "scale" || tag == "rotate" ||
                   tag == "lookat" || tag == "skew") {
          T = T * transform(e, tag);
        }
      }
    }
  }

  /// One transform element as a matrix, parsed once however often its node is placed.
  const Eigen::Matrix4d& transform(const tinyxml2::XMLElement* e, std::string_view tag) {
    if (const auto it = transforms_.find(e); it != transforms_.end()) return it->second;
    Eigen::Matrix4d X = Eigen::Matrix4d::Identity();
    if (tag == "matrix") {
      const std::vector<double> m = numbers(e, false);
      if (m.size() != 16) bad(e, "<matrix> needs 16 numbers, found " + std::to_string(m.size()));
      for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c)
          X(r, c) = m[4 * static_cast<std::size_t>(r) + static_cast<std::size_t>(c)];
      }
    } else if (tag == "translate" || tag == "scale") {
      const std::vector<double> v = numbers(e, false);
      if (v.size() != 3)
        bad(e, "<" + std::string(tag) + "> needs 3 numbers, found " + std::to_string(v.size()));
      if (tag == "translate") {
        X.topRightCorner<3, 1>() = Eigen::Vector3d(v[0], v[1], v[2]);
      } else {
        X.topLeftCorner<3, 3>() = Eigen::Vector3d(v[0], v[1], v[2]).asDiagonal();
      }
    } else if (tag == "rotate") {
      const std::vector<double> v = numbers(e, false);
      if (v.size() != 4)
        bad(e, "<rotate> needs an axis and an angle in degrees, found " + std::to_string(v.size()) +
                   " numbers");
      const Eigen::Vector3d axis(v[0], v[1], v[2]);
      if (axis.norm() > 0.0)
        X.topLeftCorner<3, 3>() =
            Eigen::AngleAxisd(v[3] * (3.14159265358979323846 / 180.0), axis.normalized())
                .toRotationMatrix();
    } else {
      bad(e, "<" + std::string(tag) + "> transforms are not read; bake them into the vertices");
    }
    return transforms_.emplace(e, X).first->second;
  }

  const std::string& name_;
  Corners& out_;
  tinyxml2::XMLDocument doc_;
  std::map<std::string, const tinyxml2::XMLElement*, std::less<>> ids_;
  std::map<const tinyxml2::XMLElement*, std::vector<Eigen::Vector3d>> points_;
  std::map<const tinyxml2::XMLElement*, std::vector<Eigen::Vector3d>>
      geometries_;  ///< read() of each, in its frame
  std::map<const tinyxml2::XMLElement*, std::vector<double>>
      arrays_;  ///< each float_array's numbers
  std::map<const tinyxml2::XMLElement*, Eigen::Matrix4d>
      transforms_;  ///< each transform element's matrix
  std::size_t points_taken_ = 0;
};

/// Scales the corners, checks them and gives every triangle its face normal (a zero-area
/// triangle gets +z). A scale that mirrors (negative determinant) would turn the triangles
/// inside out; their corners are swapped so that they stay counter-clockwise from outside.
TriangleMesh finish(const Corners& c, const Eigen::Vector3d& scale, const std::string& name) {
  if (c.p.empty()) fail(name, "the mesh has no triangles");
  const bool mirrored = scale.prod() < 0.0;
  TriangleMesh out;
  out.path = name;
  out.positions_m.reserve(c.p.size());
  out.normals.reserve(c.p.size());
  out.indices.reserve(c.p.size());
  for (std::size_t t = 0; t < c.triangles(); ++t) {
    Eigen::Vector3d p[3];
    for (int k = 0; k < 3; ++k) {
      p[k] = scale.cwiseProduct(c.p[3 * t + static_cast<std::size_t>(k)]);
      if (!p[k].allFinite() || !p[k].cast<float>().allFinite()) {
        char at[96];
        std::snprintf(at, sizeof at, "(%g, %g, %g)", p[k].x(), p[k].y(), p[k].z());
        fail(name, "triangle " + std::to_string(t + 1) + " has a corner at " + at +
                       " m after the scale, not a point we can draw (not finite, or beyond float's "
                       "range)");
      }
    }
    if (mirrored) std::swap(p[1], p[2]);
    // In double: the cross product of float-sized coordinates may over- or underflow in float
    // (found by fuzz_mesh: a non-unit normal came out).
    const Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]);
    const double len = n.norm();
    const Eigen::Vector3f unit =
        (std::isfinite(len) && len > 1e-300) ? (n / len).cast<float>() : Eigen::Vector3f(0, 0, 1);
    const auto base = static_cast<std::uint32_t>(out.positions_m.size());
    for (int k = 0; k < 3; ++k) {
      out.positions_m.push_back(p[k].cast<float>());
      out.normals.push_back(unit);
      out.indices.push_back(base + static_cast<std::uint32_t>(k));
    }
  }
  return out;
}

}  // namespace

TriangleMesh loadMeshBytes(std::string_view bytes, const std::string& name,
                           const Eigen::Vector3d& scale) {
  if (!scale.allFinite()) fail(name, "the mesh scale is not finite");
  if (bytes.size() > kMaxMeshFileBytes) {
    fail(name, "mesh file is " + std::to_string(bytes.size()) + " bytes, more than the " +
                   std::to_string(kMaxMeshFileBytes) + " we accept");
  }
  if (bytes.empty()) fail(name, "the mesh file is empty");
  const std::string ext = lowerExtension(name);
  Corners corners;
  if (ext == "stl") {
    readStl(bytes, name, corners);
  } else if (ext == "obj") {
    readObj(bytes, name, corners);
  } else if (ext == "dae") {
    ColladaReader(bytes, name, corners).read();
  } else {
    fail(name, "mesh format '" + (ext.empty() ? std::string("(no extension)") : "." + ext) +
                   "' is not one we read (binary or ASCII .stl, Wavefront .obj, Collada .dae)");
  }
  return finish(corners, scale, name);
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
  const Eigen::Vector3d& I = eig.eigenvalues();
  const double k = 6.0 / in->mass_kg;
  Eigen::Vector3d size(std::sqrt(std::max(0.0, k * (I[1] + I[2] - I[0]))),
                       std::sqrt(std::max(0.0, k * (I[0] + I[2] - I[1]))),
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
        const std::string what = model.source() + ": link '" + model.links()[l].name + "', mesh '" +
                                 v.uri + "': " + e.what();
        if (warnings == nullptr) throw std::invalid_argument(what);
        std::optional<LinkVisual> box =
            substituted ? std::nullopt : inertiaBox(model, static_cast<int>(l));
        warnings->push_back(what + (box           ? "; drawn as its inertia-equivalent box"
                                    : substituted ? ""
                                                  : "; not drawn"));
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
