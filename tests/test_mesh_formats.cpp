// Our mesh readers (engine/model/mesh.cpp): binary and ASCII STL, Wavefront OBJ and Collada.
// The oracles: one cube written in every format and every layout the readers take must come
// out as the same solid (volume, centroid, outward normals, by the divergence theorem); and
// the generated humanoids' inertias are those of the solids their meshes draw
// (models/humanoids/README.md), so every mesh of every robot, STL in millimetres, OBJ and
// Collada, must reproduce its link's mass centre and inertia tensor from its triangles alone.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "model/mesh.hpp"
#include "model/model.hpp"

namespace gs::test {
namespace {

namespace fs = std::filesystem;

/// Volume, first and second moments of the solid a closed triangle mesh bounds (divergence
/// theorem over signed tetrahedra from the origin): positive volume when the triangles are
/// counter-clockwise seen from outside.
struct Solid {
  double volume_m3 = 0.0;
  Eigen::Vector3d centroid_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second_moment_m5 = Eigen::Matrix3d::Zero();  ///< ∫ r rᵀ dV about the origin
};

Solid solidOf(const TriangleMesh& m, const Pose& X = Pose()) {
  Solid s;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    const Eigen::Vector3d a = X * m.positions_m[m.indices[3 * t]].cast<double>();
    const Eigen::Vector3d b = X * m.positions_m[m.indices[3 * t + 1]].cast<double>();
    const Eigen::Vector3d c = X * m.positions_m[m.indices[3 * t + 2]].cast<double>();
    const double v = a.dot(b.cross(c)) / 6.0;
    s.volume_m3 += v;
    first += v * (a + b + c) / 4.0;
    // ∫ over the tetrahedron (0, a, b, c) of r rᵀ = v/20 (Σ_i p_i p_iᵀ + (Σ p_i)(Σ p_i)ᵀ).
    const Eigen::Vector3d sum = a + b + c;
    s.second_moment_m5 +=
        v / 20.0 *
        (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose());
  }
  s.centroid_m = first / s.volume_m3;
  return s;
}

/// Every normal is unit and the triangle's own (right-handed from its corners).
void expectFaceNormals(const TriangleMesh& m) {
  ASSERT_EQ(m.normals.size(), m.positions_m.size());
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    const Eigen::Vector3f a = m.positions_m[m.indices[3 * t]],
                          b = m.positions_m[m.indices[3 * t + 1]],
                          c = m.positions_m[m.indices[3 * t + 2]];
    const Eigen::Vector3f n = (b - a).cross(c - a).normalized();
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f& nk = m.normals[m.indices[3 * t + static_cast<std::size_t>(k)]];
      EXPECT_NEAR(nk.norm(), 1.0f, 1e-5f);
      EXPECT_GT(nk.dot(n), 0.999f) << "triangle " << t;
    }
  }
}

// A 0.2 x 0.1 x 0.05 m box with its corner at (1, 2, 3): eight corners, six faces as quads
// counter-clockwise from outside.
const Eigen::Vector3d kSize(0.2, 0.1, 0.05), kCorner(1.0, 2.0, 3.0);
Eigen::Vector3d boxCorner(int k) {
  return kCorner + Eigen::Vector3d((k & 1) ? kSize.x() : 0.0, (k & 2) ? kSize.y() : 0.0,
                                   (k & 4) ? kSize.z() : 0.0);
}
const int kQuads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                          {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};

std::vector<Eigen::Vector3d> boxTriangles() {
  std::vector<Eigen::Vector3d> t;
  for (const auto& q : kQuads) {
    for (int k : {q[0], q[1], q[2], q[0], q[2], q[3]}) t.push_back(boxCorner(k));
  }
  return t;
}

std::string num(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

std::string asciiStl(double unit) {
  const auto t = boxTriangles();
  std::string s = "solid box made by test_mesh_formats\n";
  for (std::size_t i = 0; i < t.size(); i += 3) {
    s += "  facet normal 0 0 0\n    outer loop\n";
    for (std::size_t k = 0; k < 3; ++k) {
      s += "      vertex " + num(t[i + k].x() / unit) + " " + num(t[i + k].y() / unit) + "\t" +
           num(t[i + k].z() / unit) + "\r\n";
    }
    s += "    endloop\n  endfacet\n";
  }
  return s + "endsolid box\n";
}

std::string binaryStl(double unit) {
  const auto t = boxTriangles();
  std::string s(84, '\0');
  std::memcpy(s.data(), "solid binary STL that begins like an ASCII one", 46);
  const auto n = static_cast<std::uint32_t>(t.size() / 3);
  std::memcpy(s.data() + 80, &n, 4);
  for (std::size_t i = 0; i < t.size(); i += 3) {
    float rec[12] = {0, 0, 0};  // a zero file normal, as many exporters write
    for (std::size_t k = 0; k < 3; ++k) {
      for (int c = 0; c < 3; ++c)
        rec[3 + 3 * k + static_cast<std::size_t>(c)] = static_cast<float>(t[i + k][c] / unit);
    }
    s.append(reinterpret_cast<const char*>(rec), sizeof rec);
    s.append(2, '\0');
  }
  return s;
}

/// OBJ: shared vertices, quads, every corner form, negative indices, comments, a line
/// continued with a backslash, statements we skip.
std::string obj() {
  std::string s = "# box made by test_mesh_formats\nmtllib box.mtl\no box\n";
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d p = boxCorner(k);
    s += "v " + num(p.x()) + " " + num(p.y()) + (k == 3 ? " \\\n  " : " ") + num(p.z()) +
         (k == 5 ? " 1.0" : "") + "\n";
  }
  s += "vt 0 0\nvn 0 0 1\ng faces\nusemtl grey\ns off\n";
  const char* forms[6] = {"%d", "%d/1", "%d//1", "%d/1/1", "-%d", "%d"};
  for (int f = 0; f < 6; ++f) {
    s += "f";
    for (int k : kQuads[f]) {
      char buf[32];
      std::snprintf(buf, sizeof buf, forms[f],
                    f == 4 ? 8 - k : k + 1);  // -n counts back from vertex 8
      s += " ";
      s += buf;
    }
    s += f == 2 ? "  # a comment after a face\n" : "\n";
  }
  return s + "l 1 2\n";
}

/// Collada: the box's six quads as one <polylist> (in millimetres: <unit meter="0.001">),
/// placed by a node tree of translate / rotate / matrix / scale that composes to identity
/// plus the node's offset, and instantiated twice in the file through <instance_node> (a
/// second box, displaced by `second_offset_mm`).
std::string collada(const char* primitive) {
  std::string pos;
  for (int k = 0; k < 8; ++k)
    pos += num(1000 * (boxCorner(k).x() - 1.0)) + " " + num(1000 * boxCorner(k).y()) + " " +
           num(1000 * boxCorner(k).z()) + " ";
  // Interleave a normal index to make the corner stride 2, as exporters do.
  std::string p, vcount, polys;
  for (const auto& q : kQuads) {
    std::string one;
    for (int k : q) one += std::to_string(k) + " 0 ";
    p += one;
    vcount += "4 ";
    polys += "<p>" + one + "</p>";
  }
  std::string prim;
  if (std::string_view(primitive) == "polylist") {
    prim =
        "<polylist count=\"6\"><input semantic=\"VERTEX\" source=\"#box-vertices\" offset=\"0\"/>"
        "<input semantic=\"NORMAL\" source=\"#box-normals\" offset=\"1\"/><vcount>" +
        vcount + "</vcount><p>" + p + "</p></polylist>";
  } else if (std::string_view(primitive) == "polygons") {
    prim =
        "<polygons count=\"6\"><input semantic=\"VERTEX\" source=\"#box-vertices\" offset=\"0\"/>"
        "<input semantic=\"NORMAL\" source=\"#box-normals\" offset=\"1\"/>" +
        polys + "</polygons>";
  } else {
    std::string tris;
    for (const auto& q : kQuads) {
      for (int k : {q[0], q[1], q[2], q[0], q[2], q[3]}) tris += std::to_string(k) + " 0 ";
    }
    prim =
        "<triangles count=\"12\"><input semantic=\"VERTEX\" source=\"#box-vertices\" offset=\"0\"/>"
        "<input semantic=\"NORMAL\" source=\"#box-normals\" offset=\"1\"/><p>" +
        tris + "</p></triangles>";
  }
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="millimetre" meter="0.001"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="box" name="box"><mesh>
      <source id="box-positions"><float_array id="box-positions-array" count="24">)" +
         pos + R"(</float_array>
        <technique_common><accessor source="#box-positions-array" count="8" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common></source>
      <source id="box-normals"><float_array id="box-normals-array" count="3">0 0 1</float_array>
        <technique_common><accessor source="#box-normals-array" count="1" stride="3"/></technique_common></source>
      <vertices id="box-vertices"><input semantic="POSITION" source="#box-positions"/></vertices>
      )" +
         prim + R"(
      <lines count="1"><input semantic="VERTEX" source="#box-vertices" offset="0"/><p>0 1</p></lines>
    </mesh></geometry>
  </library_geometries>
  <library_nodes>
    <node id="placed-box">
      <rotate>0 0 1 90</rotate>
      <matrix>0 1 0 0  -1 0 0 0  0 0 1 0  0 0 0 1</matrix>
      <scale>2 1 1</scale><scale>0.5 1 1</scale>
      <instance_geometry url="#box"/>
    </node>
  </library_nodes>
  <library_visual_scenes>
    <visual_scene id="scene">
      <node id="root"><translate>1000 0 0</translate>
        <node id="inner"><instance_node url="#placed-box"/></node>
      </node>
      <node id="second"><translate>0 0 1000</translate><instance_node url="#placed-box"/></node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";
}

void expectBox(const TriangleMesh& m, double scale = 1.0,
               const Eigen::Vector3d& centroid_offset = Eigen::Vector3d::Zero()) {
  const Solid s = solidOf(m);
  EXPECT_NEAR(s.volume_m3, kSize.prod() * scale * scale * scale,
              1e-5 * kSize.prod());  // float corners
  EXPECT_TRUE(s.centroid_m.isApprox(scale * (kCorner + 0.5 * kSize) + centroid_offset, 1e-6))
      << s.centroid_m.transpose();
  expectFaceNormals(m);
}

TEST(MeshFormats, OneBoxInEveryFormatIsTheSameSolid) {
  for (double unit : {1.0, 0.001}) {
    SCOPED_TRACE(unit);
    const Eigen::Vector3d to_m = Eigen::Vector3d::Constant(unit);
    const TriangleMesh a = loadMeshBytes(asciiStl(unit), "box.stl", to_m);
    EXPECT_EQ(a.triangleCount(), 12u);
    expectBox(a);
    const std::string bin = binaryStl(unit);
    ASSERT_EQ(bin.size(), 84u + 12u * 50u);
    const TriangleMesh b = loadMeshBytes(bin, "box.STL", to_m);
    EXPECT_EQ(b.triangleCount(), 12u);
    expectBox(b);
  }
  const TriangleMesh o = loadMeshBytes(obj(), "box.obj", Eigen::Vector3d::Ones());
  EXPECT_EQ(o.triangleCount(), 12u);
  expectBox(o);
}

TEST(MeshFormats, ColladaPlacesEveryInstanceByItsNodeTreeInMetres) {
  for (const char* primitive : {"triangles", "polylist", "polygons"}) {
    SCOPED_TRACE(primitive);
    const TriangleMesh m = loadMeshBytes(collada(primitive), "box.dae", Eigen::Vector3d::Ones());
    // Two boxes: the one under root/inner (x back by +1 m) and the one under second (z +1 m).
    ASSERT_EQ(m.triangleCount(), 24u);
    const Solid s = solidOf(m);
    EXPECT_NEAR(s.volume_m3, 2 * kSize.prod(), 1e-5 * kSize.prod());
    const Eigen::Vector3d c1 = kCorner + 0.5 * kSize,
                          c2 = c1 - Eigen::Vector3d(1.0, 0.0, 0.0) + Eigen::Vector3d(0.0, 0.0, 1.0);
    EXPECT_TRUE(s.centroid_m.isApprox(0.5 * (c1 + c2), 1e-6)) << s.centroid_m.transpose();
    expectFaceNormals(m);
  }
}

TEST(MeshFormats, AMirroringScaleKeepsTheTrianglesFacingOut) {
  // URDF <mesh scale="1 -1 1">, the way a right foot is sometimes drawn from the left's mesh.
  for (const auto& [bytes, file] :
       {std::pair{obj(), "box.obj"}, std::pair{asciiStl(1.0), "box.stl"}}) {
    const TriangleMesh m = loadMeshBytes(bytes, file, Eigen::Vector3d(1.0, -1.0, 1.0));
    const Solid s = solidOf(m);
    EXPECT_NEAR(s.volume_m3, kSize.prod(), 1e-5 * kSize.prod())
        << file;  // positive: still counter-clockwise from outside
    EXPECT_NEAR(s.centroid_m.y(), -(kCorner.y() + 0.5 * kSize.y()), 1e-6) << file;
    expectFaceNormals(m);
  }
}

std::string refusal(const std::string& bytes, const std::string& name) {
  try {
    loadMeshBytes(bytes, name, Eigen::Vector3d::Ones());
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(MeshFormats, MalformedObjIsRefusedWithItsLine) {
  const std::string v3 = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  EXPECT_EQ(refusal(v3 + "f 1 2 4\n", "m.obj"),
            "m.obj: Wavefront OBJ, line 4: a face names vertex 4 but the file has 3 vertices");
  EXPECT_EQ(
      refusal(v3 + "f -1 -2 -4\n", "m.obj"),
      "m.obj: Wavefront OBJ, line 4: face corner -4 counts back past the first vertex (3 so far)");
  EXPECT_EQ(refusal(v3 + "f 1 2\n", "m.obj"),
            "m.obj: Wavefront OBJ, line 4: a face needs at least three corners, found 2");
  EXPECT_EQ(refusal(v3 + "f 1 0 2\n", "m.obj"),
            "m.obj: Wavefront OBJ, line 4: face corner '0' does not name a vertex (a vertex number "
            "from 1, or from -1 back)");
  EXPECT_EQ(refusal("v 0 0\n", "m.obj"),
            "m.obj: Wavefront OBJ, line 1: a vertex 'v x y z' needs three coordinates, found 2");
  EXPECT_EQ(refusal("# c\nv 0 nan 0\n", "m.obj"),
            "m.obj: Wavefront OBJ, line 2: vertex coordinate 'nan' is not a finite number");
  EXPECT_EQ(refusal("v 0 1e999 0\n", "m.obj"),
            "m.obj: Wavefront OBJ, line 1: vertex coordinate '1e999' is not a finite number");
  EXPECT_EQ(refusal(v3, "m.obj"), "m.obj: the mesh has no triangles");
  EXPECT_EQ(refusal(v3 + std::string("f 1 2 3\0", 8), "m.obj"),
            "m.obj: not a Wavefront OBJ file (it has NUL bytes)");
  // A vertex coordinate past float's range is refused, not drawn as infinity.
  EXPECT_EQ(refusal("v 0 0 1e300\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "m.obj"),
            "m.obj: triangle 1 has a corner at (0, 0, 1e+300) m after the scale, not a point we "
            "can draw (not finite, or beyond float's range)");
  // One face line that would be more triangles than a mesh may have: refused before its
  // corners are stored.
  std::string fan = v3 + "f";
  for (int i = 0; i < 260000; ++i) fan += " 1";
  EXPECT_EQ(refusal(fan + "\n", "m.obj"),
            "m.obj: Wavefront OBJ, line 4: more than 250000 triangles, which we do not accept");
}

TEST(MeshFormats, MalformedColladaIsRefusedWithItsLine) {
  const std::string good = collada("triangles");
  auto edit = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  EXPECT_NE(
      refusal("<COLLADA><asset>", "m.dae").find("m.dae: Collada, line 1: not well-formed XML"),
      std::string::npos)
      << refusal("<COLLADA><asset>", "m.dae");
  EXPECT_EQ(refusal("<?xml version=\"1.0\"?><robot/>", "m.dae"),
            "m.dae: not a Collada file (no <COLLADA> element)");
  EXPECT_EQ(refusal(edit("meter=\"0.001\"", "meter=\"-1\""), "m.dae"),
            "m.dae: Collada, line 3: <unit meter> must be a positive number, found '-1'");
  EXPECT_EQ(
      refusal(edit("url=\"#box\"", "url=\"other.dae#box\""), "m.dae"),
      "m.dae: Collada, line 22: 'other.dae#box' refers to another file, which we do not read");
  EXPECT_EQ(refusal(edit("url=\"#box\"", "url=\"#nothing\""), "m.dae"),
            "m.dae: Collada, line 22: '#nothing' names no <geometry> in the file");
  EXPECT_EQ(refusal(edit("<p>0 0 2 0", "<p>0 0 9 0"), "m.dae"),
            "m.dae: Collada, line 13: corner 2 names position 9 of 8");
  EXPECT_EQ(refusal(edit("<p>0 0 2 0", "<p>0 0 -2 0"), "m.dae"),
            "m.dae: Collada, line 13: <p> holds '-2', not an index");
  EXPECT_EQ(refusal(edit("count=\"8\" stride=\"3\"", "count=\"9\" stride=\"3\""), "m.dae"),
            "m.dae: Collada, line 7: the accessor reads 9 points of stride 3 from 24 numbers");
  EXPECT_EQ(refusal(edit("<instance_node url=\"#placed-box\"/></node>\n      </node>",
                         "<instance_node url=\"#root\"/></node>\n      </node>"),
                    "m.dae"),
            "m.dae: Collada, line 28: the node tree is deeper or larger than we accept (a loop of "
            "<instance_node>?)");
}

/// One triangle as a Collada geometry "g".
const std::string kOneTriangle =
    R"(<geometry id="g"><mesh><source id="s"><float_array id="a" count="9">0 0 0 1 0 0 0 1 0</float_array>
    <technique_common><accessor source="#a" count="3" stride="3"/></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#s"/></vertices>
    <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles></mesh></geometry>)";

/// A Collada file whose library node "n" holds `node_content` and the triangle, placed
/// `places` times by <instance_node> from one scene node.
std::string placedNode(const std::string& node_content, int places) {
  std::string p;
  for (int i = 0; i < places; ++i) p += "<instance_node url=\"#n\"/>";
  return "<COLLADA><library_geometries>" + kOneTriangle +
         "</library_geometries><library_nodes><node id=\"n\">" + node_content +
         "<instance_geometry "
         "url=\"#g\"/></node></library_nodes><library_visual_scenes><visual_scene "
         "id=\"scene\"><node>" +
         p + "</node></visual_scene></library_visual_scenes></COLLADA>";
}

TEST(MeshFormats, AColladaSceneThatPlacesOneNodeTooOftenIsRefusedQuickly) {
  // 15,000 places of a node of 200 transforms (a 0.5 MB file) would be 3·10⁶ elements to
  // read; the reader stops at 2·10⁶ and names the node. A geometry placed many times is read
  // once: 50,000 places of one triangle load. (Release build, under load: 0.7 s.)
  std::string transforms;
  for (int i = 0; i < 200; ++i) transforms += "<translate>0 0 0</translate>";
  const std::string many = placedNode(transforms, 15000);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(refusal(many, "many.dae"),
            "many.dae: Collada, line 4: the node tree places more elements than we accept (a node "
            "instantiated too often?)");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
            60.0);  // sanitizer builds too
  std::string geoms;
  for (int i = 0; i < 50000; ++i) geoms += "<instance_geometry url=\"#g\"/>";
  const std::string placed = "<COLLADA><library_geometries>" + kOneTriangle +
                             "</library_geometries><library_visual_scenes>"
                             "<visual_scene id=\"scene\"><node>" +
                             geoms + "</node></visual_scene></library_visual_scenes></COLLADA>";
  EXPECT_EQ(loadMeshBytes(placed, "placed.dae", Eigen::Vector3d::Ones()).triangleCount(), 50000u);
}

// What exporters write that the format allows (found by a review of the readers).
TEST(MeshFormats, ExporterQuirksAreRead) {
  const std::string stl = asciiStl(1.0);
  auto replaced = [](std::string s, const std::string& from, const std::string& to) {
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
      s.replace(at, from.size(), to);
    return s;
  };
  // Old Mac line ends (CR only), a byte order mark, and "nan" file normals on degenerate facets.
  expectBox(loadMeshBytes(replaced(replaced(stl, "\r\n", "\n"), "\n", "\r"), "cr.stl",
                          Eigen::Vector3d::Ones()));
  expectBox(loadMeshBytes("\xEF\xBB\xBF" + stl, "bom.stl", Eigen::Vector3d::Ones()));
  expectBox(
      loadMeshBytes(replaced(stl, "facet normal 0 0 0", "facet normal nan -1.#IND00e+000 nan"),
                    "nan.stl", Eigen::Vector3d::Ones()));
  // A binary STL padded past its last triangle, with and without a "solid" header.
  std::string padded = binaryStl(1.0) + std::string(7, '\0');
  expectBox(loadMeshBytes(padded, "padded.stl", Eigen::Vector3d::Ones()));
  std::memcpy(padded.data(), "binary", 6);
  expectBox(loadMeshBytes(padded, "padded2.stl", Eigen::Vector3d::Ones()));
  // OBJ with a byte order mark and '+' on an index.
  expectBox(loadMeshBytes("\xEF\xBB\xBF" + replaced(obj(), "f 1 3 4 2", "f +1 3 4 2"), "bom.obj",
                          Eigen::Vector3d::Ones()));
  // A skinned Collada export: the geometry through <instance_controller>, in its bind pose.
  std::string skinned = collada("triangles");
  skinned = replaced(skinned, "<instance_geometry url=\"#box\"/>",
                     "<instance_controller url=\"#skin\"/>");
  skinned = replaced(
      skinned, "  <library_nodes>",
      "  <library_controllers><controller id=\"skin\"><skin source=\"#box\"><bind_shape_matrix>1 0 "
      "0 0 0 1 0 0 0 0 1 0 0 0 0 "
      "1</bind_shape_matrix></skin></controller></library_controllers>\n  <library_nodes>");
  const TriangleMesh m = loadMeshBytes(skinned, "skinned.dae", Eigen::Vector3d::Ones());
  EXPECT_EQ(m.triangleCount(), 24u);
  EXPECT_NEAR(solidOf(m).volume_m3, 2 * kSize.prod(), 1e-5 * kSize.prod());
}

// Hostile Collada that stays small but would cost time or memory in proportion to the
// places it is read from (found by a review of the reader): each array and transform is
// parsed once, and the points taken over all sources are bounded.
TEST(MeshFormats, ColladaReadFromManyPlacesCostsItsSizeOnly) {
  // One float_array of 750,000 points read by 40 sources: refused, not 40 copies.
  std::string zeros;
  for (int i = 0; i < 3 * 750000; ++i) zeros += "0 ";
  std::string sources, inputs;
  for (int i = 0; i < 40; ++i) {
    const std::string k = std::to_string(i);
    sources += "<source id=\"s" + k +
               "\"><technique_common><accessor source=\"#a\" count=\"750000\" "
               "stride=\"3\"/></technique_common></source>"
               "<vertices id=\"v" +
               k + "\"><input semantic=\"POSITION\" source=\"#s" + k + "\"/></vertices>";
    inputs += "<input semantic=\"VERTEX\" source=\"#v" + k + "\" offset=\"" + k + "\"/>";
  }
  const std::string shared =
      "<COLLADA><library_geometries><geometry id=\"g\"><mesh><source id=\"arr\"><float_array "
      "id=\"a\">" +
      zeros + "</float_array></source>" + sources + "<triangles>" + inputs +
      "<p></p></triangles></mesh></geometry></library_geometries></COLLADA>";
  auto t0 = std::chrono::steady_clock::now();
  const std::string why = refusal(shared, "shared.dae");
  EXPECT_NE(why.find("the sources read more than 750000 points in all, which we do not accept"),
            std::string::npos)
      << why;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 60.0);
  // A <matrix> padded with 1 MB of spaces, in a node placed 2,000 times: parsed once.
  const std::string padded = placedNode(
      "<matrix>1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1" + std::string(1 << 20, ' ') + "</matrix>", 2000);
  t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(loadMeshBytes(padded, "padded.dae", Eigen::Vector3d::Ones()).triangleCount(), 2000u);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 60.0);
  // A node of 200,000 children: refused as they are met, before they are all stacked.
  std::string kids;
  for (int i = 0; i < 200000; ++i) kids += "<node/>";
  const std::string wide = "<COLLADA><library_visual_scenes><visual_scene id=\"scene\"><node>" +
                           kids + "</node></visual_scene></library_visual_scenes></COLLADA>";
  EXPECT_EQ(refusal(wide, "wide.dae"),
            "wide.dae: Collada, line 1: the node tree is deeper or larger than we accept (a loop "
            "of <instance_node>?)");
}

// --- the generated humanoids: every mesh against its link's inertia --------------------

std::string humanoidUrdf(const std::string& name) {
  return std::string(GAITSTUDIO_MODELS_DIR) + "/humanoids/" + name + "_description/urdf/" + name +
         ".urdf";
}

TEST(MeshFormats, EveryHumanoidMeshIsTheSolidItsLinkInertiaDescribes) {
  // atlas10: STL in millimetres with <mesh scale="0.001 …">; valkyrie35: OBJ and Collada in
  // metres. Their inertias are uniform solids of the shapes the visual meshes draw, so the
  // triangles alone give back each link's COM and inertia about it: exactly for links drawn
  // with boxes; for links with cylinders, which the meshes draw as 16-sided prisms, to the
  // prism's difference (2.5 % in the radial moments, up to 4.2 % with the COM shift that
  // follows when a link has boxes too). A wrong unit is a factor of 10^3, a wrong frame or axis
  // order moves the COM or swaps unequal moments.
  std::map<std::string, int> formats;
  for (const std::string robot : {"atlas10", "valkyrie35"}) {
    const Model model = Model::loadUrdfFile(humanoidUrdf(robot));
    std::vector<std::string> warnings;
    const std::vector<LinkVisual> visuals = loadModelMeshes(model, &warnings);
    EXPECT_TRUE(warnings.empty()) << robot << ": " << warnings.front();
    std::map<int, std::vector<const LinkVisual*>> by_link;
    for (const LinkVisual& v : visuals) by_link[v.link].push_back(&v);
    int checked = 0, exact = 0;
    for (const auto& [link, vs] : by_link) {
      const auto& L = model.links()[static_cast<std::size_t>(link)];
      if (!L.inertial || !(L.inertial->mass_kg > 0.0)) continue;
      double volume = 0.0;
      Eigen::Vector3d first = Eigen::Vector3d::Zero();
      Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
      Eigen::AlignedBox3d bounds;
      for (const LinkVisual* v : vs) {
        const Solid s = solidOf(v->mesh, v->X_L_visual);
        volume += s.volume_m3;
        first += s.volume_m3 * s.centroid_m;
        second += s.second_moment_m5;
        for (const Eigen::Vector3f& p : v->mesh.positions_m)
          bounds.extend(v->X_L_visual * p.cast<double>());
        ++formats[fs::path(v->mesh.path).extension().string()];
      }
      ASSERT_GT(volume, 0.0) << robot << " " << L.name;
      const Eigen::Vector3d com = first / volume;
      const double rho = L.inertial->mass_kg / volume;
      // Inertia about the COM: ρ (tr(M) 1 − M), M = ∫ (r − c)(r − c)ᵀ dV.
      const Eigen::Matrix3d M = second - volume * com * com.transpose();
      const Eigen::Matrix3d I = rho * (M.trace() * Eigen::Matrix3d::Identity() - M);
      const double com_error = (com - L.inertial->p_L_com_m).norm() / bounds.diagonal().norm();
      const double inertia_error =
          (I - L.inertial->I_com_L_kgm2).norm() / L.inertial->I_com_L_kgm2.norm();
      EXPECT_LT(com_error, 0.03) << robot << " " << L.name << ": COM " << com.transpose();
      EXPECT_LT(inertia_error, 0.05) << robot << " " << L.name << ":\n"
                                     << I << "\nURDF:\n"
                                     << L.inertial->I_com_L_kgm2;
      if (com_error < 1e-5 && inertia_error < 1e-5) ++exact;
      ++checked;
    }
    EXPECT_GT(checked, 15) << robot;
    EXPECT_GT(exact, 8) << robot << ": links drawn with boxes only must match to float precision";
  }
  EXPECT_GT(formats[".stl"], 10);
  EXPECT_GT(formats[".obj"], 5);
  EXPECT_GT(formats[".dae"], 5);
}

}  // namespace
}  // namespace gs::test
