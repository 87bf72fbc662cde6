// Every input a fuzz target (tests/fuzz/) found a crash, hang or leak with, committed under
// tests/fuzz/regressions/<target>/ and loaded here through the same entry point in the
// normal suite: each must now be refused as bad input with a clear message.

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "io/study.hpp"
#include "model/chain.hpp"
#include "model/mesh.hpp"
#include "model/model.hpp"
#include "optim/solver.hpp"
#include "run/prepared_study.hpp"
#include "run/result.hpp"

namespace gs::test {
namespace {

namespace fs = std::filesystem;

std::string regression(const std::string& target, const std::string& name) {
  const fs::path p = fs::path(GAITSTUDIO_FUZZ_REGRESSIONS_DIR) / target / name;
  std::ifstream in(p, std::ios::binary);
  EXPECT_TRUE(in.good()) << p;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string slurpSpejbl() {
  std::ifstream in(GAITSTUDIO_SPEJBL_URDF, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// fuzz_study: a number beyond double's range made nlohmann::json throw out_of_range, which
// parseStudy did not catch (only parse_error): the CLI reported an internal error instead
// of bad input naming the file.
TEST(FuzzRegression, StudyNumberOverflowIsBadJson) {
  const std::string text = regression("fuzz_study", "number-overflow.json");
  const std::string msg = refusal([&] { parseStudy(text, "number-overflow.json"); });
  EXPECT_NE(msg.find("number-overflow.json: $.timing.segments: not valid JSON: "
                     "[json.exception.out_of_range.406] number "
                     "overflow"),
            std::string::npos)
      << msg;
}

// fuzz_study: the paper study standing on the left sole could not start: the default guess
// and the pose's bounds put the swing sole at +y whichever sole was the stance, so the right
// foot was placed on the left of the left one and the double-support IK gave up
// (std::runtime_error). Now the lateral side is read from the model and the start evaluates.
// (Tests the same path fuzz_study takes: parse, prepare against the bundled model, start.)
TEST(FuzzRegression, LeftStanceStudyStartsOnTheRightSide) {
  Study study = parseStudy(regression("fuzz_study", "left-stance-paper-study.json"),
                           "left-stance-paper-study.json");
  study.urdf_path = GAITSTUDIO_SPEJBL_URDF;
  const auto prepared = PreparedStudy::prepare(study, "/");
  const Eigen::VectorXd P = prepared->startingPoint();
  ASSERT_EQ(P.size(), prepared->parameterCount());
  const int o = 12 * study.problem.timing.segments;
  EXPECT_LT(P[o + 1], 0.0) << "the right (swing) sole starts on the left stance sole's -y side";
  const ParameterBounds b = defaultParameterBounds(prepared->chain(), prepared->problem());
  EXPECT_TRUE(((P.array() >= b.lower.array()) && (P.array() <= b.upper.array())).all());
  ChainData data;
  GaitEvaluation ev;
  prepared->problem().evaluate(P, data, EvaluationOptions{}, ev);
  EXPECT_TRUE(std::isfinite(ev.cost_J));
}

// fuzz_study: a study without "model" (here a key renamed) made the reader's json::at throw
// out_of_range, not the refusal naming $.model.
TEST(FuzzRegression, StudyWithoutModelNamesTheKey) {
  const std::string text = regression("fuzz_study", "missing-model.json");
  const std::string msg = refusal([&] { parseStudy(text, "missing-model.json"); });
  EXPECT_EQ(msg, "missing-model.json: $.model: missing (an object is required)");
  EXPECT_EQ(refusal([] {
              parseStudy(R"({"format": "gaitstudio.study", "version": 1, "model": null})",
                         "null.json");
            }),
            "null.json: $.model: missing (an object is required)");
}

// fuzz_result: the same in result.json (a warm start).
TEST(FuzzRegression, ResultNumberOverflowIsBadJson) {
  const std::string text = regression("fuzz_result", "number-overflow.json");
  const std::string msg = refusal([&] { parseResultParameters(text, "number-overflow.json"); });
  EXPECT_NE(msg.find("number-overflow.json: not valid JSON ([json.exception.out_of_range.406] "
                     "number overflow"),
            std::string::npos)
      << msg;
  // And through the file path the CLI uses.
  const fs::path file = fs::temp_directory_path() /
                        ("gaitstudio-fuzz-regression-" + std::to_string(::getpid()) + ".json");
  std::ofstream(file, std::ios::binary) << text;
  const std::string msg_file = refusal([&] { readResultParameters(file.string()); });
  fs::remove(file);
  EXPECT_NE(msg_file.find(file.string() + ": not valid JSON"), std::string::npos) << msg_file;
}

// fuzz_result (fresh-clone CI): $.study.timing.segments of 1e300 went through json's
// get<int>(), a double-to-int cast out of range (UBSan: undefined behaviour). A count that is
// not a positive integer is now refused with its key, as are 2.5 and 0.
TEST(FuzzRegression, ResultSegmentsOutOfIntRangeIsRefusedWithTheKey) {
  const std::string text = regression("fuzz_result", "segments-out-of-int-range.json");
  EXPECT_EQ(refusal([&] { parseResultParameters(text, "r.json"); }),
            "r.json: $.study.timing.segments: 1e+300 is not a positive integer");
  auto withSegments = [&](const std::string& n) {
    std::string t = text;
    t.replace(t.find("1e300"), 5, n);
    return t;
  };
  EXPECT_EQ(refusal([&] { parseResultParameters(withSegments("2.5"), "r.json"); }),
            "r.json: $.study.timing.segments: 2.5 is not a positive integer");
  EXPECT_EQ(refusal([&] { parseResultParameters(withSegments("0"), "r.json"); }),
            "r.json: $.study.timing.segments: 0 is not a positive integer");
  EXPECT_EQ(refusal([&] { parseResultParameters(withSegments("\"8\""), "r.json"); }),
            "r.json: $.study.timing.segments: missing (an integer)");
  EXPECT_EQ(parseResultParameters(withSegments("8"), "r.json").segments, 8);
  EXPECT_EQ(parseResultParameters(withSegments("8.0"), "r.json").segments, 8);
}

// fuzz_mesh: assimp 5.2's ASCII STL reader leaked the mesh it was filling (1320 + 1144
// bytes) on a facet whose normal was no number ("0)"). Our reader does not use the file's
// normals (exporters write "nan" for degenerate facets), so the file loads. (The first byte
// of a fuzz_mesh input picks the extension: 3 is ".STL".)
TEST(FuzzRegression, AsciiStlWithAMalformedNormalLoads) {
  const std::string input = regression("fuzz_mesh", "ascii-stl-bad-normal-leak.bin");
  ASSERT_FALSE(input.empty());
  ASSERT_EQ(input[0], '\x03');
  EXPECT_EQ(loadMeshBytes(std::string_view(input).substr(1), "leak.STL", Eigen::Vector3d::Ones())
                .triangleCount(),
            2u);
}

// fuzz_mesh: vertical tabs as a facet's normal, which our first ASCII STL check skipped as
// spaces (std::isspace) and assimp did not, made assimp give up and leak the same way. A
// vertical tab is no separator in STL: here it is the (unused) normal's text, and the file
// loads; in a vertex it is refused (MeshFormats.* and the next test).
TEST(FuzzRegression, AsciiStlWithVerticalTabsInTheNormalLoads) {
  const std::string input = regression("fuzz_mesh", "ascii-stl-vertical-tab-leak.bin");
  ASSERT_FALSE(input.empty());
  ASSERT_EQ(input[0], '\x03');
  EXPECT_EQ(loadMeshBytes(std::string_view(input).substr(1), "vt.STL", Eigen::Vector3d::Ones())
                .triangleCount(),
            2u);
  const std::string msg = refusal([&] {
    loadMeshBytes("solid v\nfacet normal 0 0 1\nouter loop\nvertex 0 \v 0\n", "vt.STL",
                  Eigen::Vector3d::Ones());
  });
  EXPECT_EQ(msg,
            "vt.STL: ASCII STL, line 4: expected a finite number on the same line, found '\v'");
}

// fuzz_mesh: a vertex whose numbers went on over the next line, which assimp's line-wise
// reader did not take (and leaked on); nor does ours (one statement a line).
TEST(FuzzRegression, AsciiStlVertexOverTwoLinesIsRefusedWithItsLine) {
  const std::string input = regression("fuzz_mesh", "ascii-stl-split-vertex-leak.bin");
  ASSERT_FALSE(input.empty());
  const std::string msg = refusal([&] {
    loadMeshBytes(std::string_view(input).substr(1), "split.STL", Eigen::Vector3d::Ones());
  });
  EXPECT_EQ(msg,
            "split.STL: ASCII STL, line 4: expected a finite number on the same line, found ''");
}

// fuzz_mesh: a binary STL (the bundled r_foot.stl, mutated) whose facet normals are tiny
// floats: their norm underflowed in float and the "unit" normals handed to the renderer were
// not unit. The file is a valid mesh: it loads, with unit normals.
TEST(FuzzRegression, TinyStlNormalsComeOutUnit) {
  const std::string input = regression("fuzz_mesh", "stl-tiny-normal.bin");
  ASSERT_FALSE(input.empty());
  ASSERT_EQ(input[0], '\x00');
  const TriangleMesh m =
      loadMeshBytes(std::string_view(input).substr(1), "tiny.stl", Eigen::Vector3d(1.0, 2.0, 0.5));
  ASSERT_GT(m.triangleCount(), 0u);
  ASSERT_EQ(m.normals.size(), m.positions_m.size());
  for (const Eigen::Vector3f& n : m.normals) EXPECT_NEAR(n.norm(), 1.0f, 1e-3f) << n.transpose();
}

// fuzz_mesh: assimp 5.2's OBJ reader leaked (1392 bytes in 4 allocations) on a face naming
// vertex -12 of 4. Our OBJ reader names the first bad statement (first byte 1 is ".obj").
TEST(FuzzRegression, MalformedObjIsRefusedWithItsLine) {
  const std::string input = regression("fuzz_mesh", "obj-bad-face-leak.bin");
  ASSERT_FALSE(input.empty());
  ASSERT_EQ(input[0], '\x01');
  const std::string msg = refusal([&] {
    loadMeshBytes(std::string_view(input).substr(1), "leak.obj", Eigen::Vector3d::Ones());
  });
  EXPECT_EQ(msg,
            "leak.obj: Wavefront OBJ, line 2: vertex coordinate '0(0/1' is not a finite number");
}

// fuzz_mesh (CI, stop 18): an ASCII STL whose solid's name held "facet"; assimp 5.2 read the
// name as one word and the rest of the line as statements, began a facet, found no vertex
// and leaked the mesh (2464 bytes) when it gave up, past the grammar check we had put in
// front of it (which took the whole line as the name). The fourth leak of its kind, and why
// meshes are now read by our own readers: here the solid has no facet.
TEST(FuzzRegression, AsciiStlWithFacetInTheSolidsNameHasNoTriangles) {
  const std::string input = regression("fuzz_mesh", "ascii-stl-facet-in-name-leak.bin");
  ASSERT_FALSE(input.empty());
  ASSERT_EQ(input[0], '\x03');
  const std::string msg = refusal([&] {
    loadMeshBytes(std::string_view(input).substr(1), "name.STL", Eigen::Vector3d::Ones());
  });
  EXPECT_EQ(msg, "name.STL: the mesh has no triangles");
}

// fuzz_urdf (fresh-clone CI, 2026-12-17): an <origin rpy="0 0 1.57</jo%nt>">. urdfdom 3.x
// reports a value it cannot parse by passing the value itself to console_bridge as a printf
// format, and "%n" wrote through a null pointer (SEGV in vsnprintf). Our XML precheck now
// refuses a '%' in any attribute but a mesh filename, before urdfdom sees the text.
TEST(FuzzRegression, APercentInAUrdfValueIsRefusedBeforeUrdfdomFormatsIt) {
  const std::string input = regression("fuzz_urdf", "percent-n-in-rpy-format-string.urdf");
  ASSERT_NE(input.find("%n"), std::string::npos);
  const std::string msg =
      refusal([&] { Model::loadUrdfString(input, "fuzz.urdf", GAITSTUDIO_MODELS_DIR "/spejbl"); });
  EXPECT_EQ(msg.rfind("fuzz.urdf: line 5: <origin> attribute rpy holds a '%'", 0), 0u) << msg;
  // Every other attribute too (a name, a limit, a colour); a mesh filename may hold one.
  const std::string ok = slurpSpejbl();
  for (const auto& [from, to] :
       std::vector<std::pair<std::string, std::string>>{{"name=\"r_knee\"", "name=\"r_%s_knee\""},
                                                        {"effort=\"", "effort=\"%d"},
                                                        {"rgba=\"", "rgba=\"%x "}}) {
    std::string t = ok;
    const auto at = t.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    const std::string m =
        refusal([&] { Model::loadUrdfString(t, "spejbl.urdf", GAITSTUDIO_MODELS_DIR "/spejbl"); });
    EXPECT_NE(m.find("holds a '%'"), std::string::npos) << to << ": " << m;
  }
}

}  // namespace
}  // namespace gs::test
