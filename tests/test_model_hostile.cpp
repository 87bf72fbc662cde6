// Hostile models (issue #5): inputs built at test time in a temporary folder (nothing huge
// is committed). Each is refused with a message naming the file and the element at fault,
// or handled within the time and memory bounds stated in docs/file-formats.md ("Robot
// models: limits"), which these tests assert. Memory is the growth of the process's peak
// resident set (VmHWM, reset through /proc/self/clear_refs before each case); sanitizer
// builds check the outcome and time only (ASan's shadow memory and quarantine are no
// measure of ours) and use smaller meshes.

#include <gtest/gtest.h>

#include <malloc.h>
#include <pthread.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "model/chain.hpp"
#include "model/mesh.hpp"
#include "model/model.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

namespace fs = std::filesystem;

#ifdef GAITSTUDIO_SANITIZER_BUILD
constexpr bool kSanitizer = true;
#else
constexpr bool kSanitizer = false;
#endif

/// kB from a "Name:   1234 kB" line of /proc/self/status; -1 if absent.
long statusKb(const char* name) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(name, 0) == 0) return std::stol(line.substr(std::strlen(name) + 1));
  }
  return -1;
}

struct Cost {
  double seconds = 0.0;
  double peak_growth_MiB = -1.0;  ///< -1: the peak could not be reset (then no bound is checked)
};

/// Runs `f`, timing it and measuring how far the peak resident set rises above the resident
/// set before it.
Cost measure(const std::function<void()>& f) {
  malloc_trim(0);  // hand memory freed by earlier cases back, so that the resident set is ours
  const bool reset = static_cast<bool>(std::ofstream("/proc/self/clear_refs") << "5");
  const long rss0 = statusKb("VmRSS:");
  const auto t0 = std::chrono::steady_clock::now();
  f();
  Cost c;
  c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const long hwm = statusKb("VmHWM:");
  if (reset && rss0 >= 0 && hwm >= 0) c.peak_growth_MiB = static_cast<double>(hwm - rss0) / 1024.0;
  return c;
}

void expectWithin(const Cost& c, double max_seconds, double max_MiB) {
  EXPECT_LT(c.seconds, max_seconds) << "took " << c.seconds << " s";
  if (!kSanitizer && c.peak_growth_MiB >= 0.0) {
    EXPECT_LT(c.peak_growth_MiB, max_MiB)
        << "peak resident set grew by " << c.peak_growth_MiB << " MiB";
  }
  std::cout << "[ cost     ] " << c.seconds << " s, peak RSS +" << c.peak_growth_MiB << " MiB\n";
}

/// Runs `f` on a thread with a `stack_bytes` stack: recursion once per link would overflow it.
void onSmallStack(std::size_t stack_bytes, std::function<void()> f) {
  pthread_attr_t attr;
  ASSERT_EQ(pthread_attr_init(&attr), 0);
  ASSERT_EQ(pthread_attr_setstacksize(&attr, stack_bytes), 0);
  pthread_t thread;
  auto body = [](void* p) -> void* {
    (*static_cast<std::function<void()>*>(p))();
    return nullptr;
  };
  ASSERT_EQ(pthread_create(&thread, &attr, body, &f), 0);
  pthread_join(thread, nullptr);
  pthread_attr_destroy(&attr);
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class HostileModel : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("gaitstudio-hostile-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::copy(fs::path(spejblUrdf()).parent_path() / "meshes", dir_ / "meshes");
    spejbl_ = readFile(spejblUrdf());
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  std::string write(const std::string& name, const std::string& text) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
    return path;
  }
  /// The bundled model with `extra` inserted before </robot>.
  std::string spejblWith(const std::string& extra) const {
    std::string t = spejbl_;
    t.insert(t.rfind("</robot>"), extra);
    return t;
  }
  /// The refusal message of loading `text` from a file `name` (and building both chains); ""
  /// if it loads.
  std::string refusal(const std::string& name, const std::string& text) const {
    try {
      const Model m = Model::loadUrdfFile(write(name, text));
      StanceChain::build(m, "r_sole");
      StanceChain::build(m, "l_sole");
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  }
  void expectRefused(const std::string& name, const std::string& text,
                     const std::vector<std::string>& parts) const {
    const std::string msg = refusal(name, text);
    ASSERT_FALSE(msg.empty()) << name << " loaded";
    EXPECT_NE(msg.find((dir_ / name).string()), std::string::npos) << "names no file: " << msg;
    for (const auto& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
  }

  fs::path dir_;
  std::string spejbl_;
};

// --- size and shape -------------------------------------------------------------------------

TEST_F(HostileModel, HundredThousandLinksLoadWithinBounds) {
  // 10^5 massless frames fixed to the pelvis: a valid biped, far wider than any real robot.
  constexpr int kLinks = kSanitizer ? 20000 : 100000;
  std::string extra;
  extra.reserve(kLinks * 96);
  for (int i = 0; i < kLinks; ++i) {
    const std::string n = std::to_string(i);
    extra += "<link name=\"x" + n + "\"/><joint name=\"xj" + n +
             "\" type=\"fixed\"><parent link=\"base_link\"/><child link=\"x" + n + "\"/></joint>\n";
  }
  const std::string path = write("wide.urdf", spejblWith(extra));
  ASSERT_LT(fs::file_size(path), kMaxUrdfFileBytes);
  std::size_t links = 0;
  const Cost c = measure([&] {
    const Model m = Model::loadUrdfFile(path);
    links = m.links().size();
    const StanceChain chain = StanceChain::build(m, "r_sole");
    EXPECT_EQ(chain.frames().size(), links);
    EXPECT_EQ(chain.frames()[chain.frameIndex("x" + std::to_string(kLinks - 1))].body,
              chain.frames()[chain.frameIndex("base_link")].body);
  });
  EXPECT_EQ(links,
            static_cast<std::size_t>(kLinks) + Model::loadUrdfFile(spejblUrdf()).links().size());
  expectWithin(c, 60.0, 1024.0);
}

TEST_F(HostileModel, HundredThousandDeepChainLoadsWithinBounds) {
  // A 10^5-deep chain of fixed joints hanging from the pelvis: every walk over the tree
  // (loop check, rigid groups, zero posture) must stay linear in depth and off the stack,
  // and so must freeing urdfdom's model (its links own their children: it recursed once per
  // link and overflowed the stack). Loaded on a 2 MiB stack, a quarter of the main thread's.
  // Names zero-padded so that each child sorts after its parent: urdfdom's link map then
  // frees the children first and the whole chain hangs from the last link it frees.
  constexpr int kDepth = kSanitizer ? 20000 : 100000;
  auto name = [](int i) {
    std::string n = std::to_string(i);
    std::string s = "d";  // appended, not "d" + …: GCC 12 warns falsely (-Wrestrict) on that
    s.append(6 - n.size(), '0');
    s += n;
    return s;
  };
  std::string extra;
  extra.reserve(kDepth * 100);
  for (int i = 0; i < kDepth; ++i) {
    const std::string parent = i == 0 ? std::string("base_link") : name(i - 1);
    extra += "<link name=\"" + name(i) + "\"/><joint name=\"j" + name(i) +
             "\" type=\"fixed\"><parent link=\"" + parent + "\"/><child link=\"" + name(i) +
             "\"/><origin xyz=\"0 0 1e-6\"/></joint>\n";
  }
  const std::string path = write("deep.urdf", spejblWith(extra));
  ASSERT_LT(fs::file_size(path), kMaxUrdfFileBytes);
  const Cost c = measure([&] {
    onSmallStack(2u << 20, [&] {
      try {
        const Model m = Model::loadUrdfFile(path);
        const StanceChain chain = StanceChain::build(m, "l_sole");
        const int tip = chain.frameIndex(name(kDepth - 1));
        ASSERT_GE(tip, 0);
        EXPECT_EQ(chain.frames()[tip].body, chain.frames()[chain.frameIndex("base_link")].body);
        const auto X = m.zeroPosePoses();
        EXPECT_NEAR(X[m.linkIndex(name(kDepth - 1))].p_AB.z() - X[m.rootLink()].p_AB.z(),
                    kDepth * 1e-6, 1e-9);
      } catch (const std::exception& e) {
        ADD_FAILURE() << e.what();
      }
    });
  });
  expectWithin(c, 60.0, 1024.0);
}

TEST_F(HostileModel, DeepChainWithALoopIsRefusedWithinBounds) {
  // 10^5 links in one chain whose last joint closes it into a ring: no root can reach them.
  constexpr int kDepth = 100000;
  std::string extra;
  for (int i = 0; i < kDepth; ++i) {
    const std::string n = std::to_string(i);
    std::string parent = "d";
    parent += std::to_string((i + kDepth - 1) % kDepth);
    extra += "<link name=\"d" + n + "\"/><joint name=\"dj" + n +
             "\" type=\"fixed\"><parent link=\"" + parent + "\"/><child link=\"d" + n +
             "\"/></joint>\n";
  }
  const std::string text = spejblWith(extra);
  std::string msg;
  const Cost c = measure([&] { msg = refusal("ring.urdf", text); });
  EXPECT_NE(msg.find("the joints form a loop through link 'd"), std::string::npos) << msg;
  EXPECT_NE(msg.find("ring.urdf"), std::string::npos) << msg;
  expectWithin(c, 60.0, 1024.0);
}

TEST_F(HostileModel, DeepXmlNestingIsRefusedAsMalformed) {
  // 10^5 nested elements: tinyxml2 stops at its depth limit (100) instead of recursing.
  std::string nest;
  for (int i = 0; i < 100000; ++i) nest += "<g>";
  for (int i = 0; i < 100000; ++i) nest += "</g>";
  std::string msg;
  const Cost c = measure(
      [&] { msg = refusal("nested.urdf", spejblWith("<link name=\"n\">" + nest + "</link>")); });
  EXPECT_NE(msg.find("nested.urdf: malformed XML at line"), std::string::npos) << msg;
  expectWithin(c, 10.0, 256.0);
}

TEST_F(HostileModel, UrdfOverTheSizeLimitIsRefusedBeforeReading) {
  const std::string path = (dir_ / "huge.urdf").string();
  std::ofstream(path) << "<robot name=\"r\">";
  fs::resize_file(path, kMaxUrdfFileBytes + 1);  // sparse: no disk used
  std::string msg;
  const Cost c = measure([&] {
    try {
      Model::loadUrdfFile(path);
    } catch (const std::invalid_argument& e) {
      msg = e.what();
    }
  });
  EXPECT_NE(
      msg.find(path + ": the URDF file is " + std::to_string(kMaxUrdfFileBytes + 1) + " bytes"),
      std::string::npos)
      << msg;
  expectWithin(c, 1.0, 16.0);
}

// --- names ------------------------------------------------------------------------------------

TEST_F(HostileModel, DuplicateLinkNamesAreRefused) {
  expectRefused("dup_link.urdf", spejblWith("<link name=\"r_shin\"/>\n"),
                {"duplicate link name 'r_shin'"});
}

TEST_F(HostileModel, DuplicateJointNamesAreRefused) {
  expectRefused(
      "dup_joint.urdf",
      spejblWith(
          "<link name=\"extra\"/><joint name=\"r_knee\" type=\"fixed\"><parent link=\"base_link\"/>"
          "<child link=\"extra\"/></joint>\n"),
      {"duplicate joint name 'r_knee'"});
}

// --- numbers ----------------------------------------------------------------------------------

/// The bundled model with the first `from` at or after `anchor` replaced by `to`.
std::string editAfter(std::string text, const std::string& anchor, const std::string& from,
                      const std::string& to) {
  const auto a = text.find(anchor);
  EXPECT_NE(a, std::string::npos) << anchor;
  const auto at = text.find(from, a);
  EXPECT_NE(at, std::string::npos) << from;
  if (a != std::string::npos && at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST_F(HostileModel, ZeroLengthAndNonFiniteAxesAreRefused) {
  const std::string knee = "<joint name=\"r_knee\"";
  for (const char* axis : {"0 0 0", "0 1e-12 0", "nan 1 0", "0 inf 0", "0 1e999 0"}) {
    SCOPED_TRACE(axis);
    const std::string text = editAfter(spejbl_, knee, "<axis xyz=\"0 1 0\"/>",
                                       std::string("<axis xyz=\"") + axis + "\"/>");
    const std::string msg = refusal("axis.urdf", text);
    ASSERT_FALSE(msg.empty());
    EXPECT_NE(msg.find("axis.urdf"), std::string::npos) << msg;
    // A zero axis is ours to refuse; a number urdfdom cannot read is refused by urdfdom,
    // whose message names the joint.
    EXPECT_TRUE(msg.find("joint 'r_knee': axis") != std::string::npos ||
                msg.find("r_knee") != std::string::npos)
        << msg;
  }
}

TEST_F(HostileModel, NonFiniteOriginsAreRefused) {
  const std::string knee = "<joint name=\"r_knee\"";
  for (const char* xyz : {"0 nan -0.12", "inf 0 -0.12", "0 0 -1e999"}) {
    SCOPED_TRACE(xyz);
    const std::string msg =
        refusal("origin.urdf", editAfter(spejbl_, knee, "<origin xyz=\"0 0 -0.12\"",
                                         std::string("<origin xyz=\"") + xyz + "\""));
    ASSERT_FALSE(msg.empty());
    EXPECT_NE(msg.find("origin.urdf"), std::string::npos) << msg;
    EXPECT_NE(msg.find("r_knee"), std::string::npos) << msg;
  }
  for (const char* rpy : {"nan 0 0", "0 -inf 0"}) {
    SCOPED_TRACE(rpy);
    const std::string msg = refusal(
        "rpy.urdf", editAfter(spejbl_, knee, "rpy=\"0 0 0\"", std::string("rpy=\"") + rpy + "\""));
    ASSERT_FALSE(msg.empty());
    EXPECT_NE(msg.find("rpy.urdf"), std::string::npos) << msg;
    EXPECT_NE(msg.find("r_knee"), std::string::npos) << msg;
  }
  // Finite but absurd: 1e300 m parses, and is refused by the chain's extent check.
  const std::string msg = refusal("far.urdf", editAfter(spejbl_, knee, "<origin xyz=\"0 0 -0.12\"",
                                                        "<origin xyz=\"0 0 -1e300\""));
  EXPECT_NE(msg.find("far.urdf"), std::string::npos) << msg;
  EXPECT_NE(msg.find("more than the 1000 m we accept"), std::string::npos) << msg;
}

TEST_F(HostileModel, BadMassesAndInertiasAreRefused) {
  const std::string thigh = "<link name=\"r_thigh\">";
  struct Case {
    std::string from, to, says;
  };
  const std::vector<Case> cases = {
      {"<mass value=\"0.12\"/>", "<mass value=\"nan\"/>", "mass"},
      {"<mass value=\"0.12\"/>", "<mass value=\"inf\"/>", "mass"},
      {"<mass value=\"0.12\"/>", "<mass value=\"1e999\"/>", "mass"},
      {"<mass value=\"0.12\"/>", "<mass value=\"0\"/>", "mass 0 kg"},
      {"<mass value=\"0.12\"/>", "<mass value=\"-1\"/>", "mass -1 kg"},
      {"ixx=\"", "ixx=\"nan\" x=\"", "ixx"},
      {"iyy=\"", "iyy=\"-inf\" y=\"", "iyy"},
      {"izz=\"", "izz=\"-1\" z=\"", "not positive definite"},
      {"ixy=\"0\"", "ixy=\"1\"", "not positive definite"},
      {"izz=\"", "izz=\"100\" z=\"", "triangle inequality"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.to);
    const std::string msg = refusal("inertial.urdf", editAfter(spejbl_, thigh, c.from, c.to));
    ASSERT_FALSE(msg.empty());
    EXPECT_NE(msg.find("inertial.urdf"), std::string::npos) << msg;
    EXPECT_NE(msg.find("r_thigh"), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.says), std::string::npos) << msg;
  }
}

// --- meshes -----------------------------------------------------------------------------------

/// A binary STL of `triangles` triangles (a fan of distinct vertices).
std::string binaryStl(std::uint32_t triangles, std::uint32_t header_count) {
  std::string s(84 + 50 * static_cast<std::size_t>(triangles), '\0');
  std::memcpy(s.data(), "binary STL made by test_model_hostile", 37);
  std::memcpy(s.data() + 80, &header_count, 4);
  for (std::uint32_t t = 0; t < triangles; ++t) {
    float f[12] = {0,
                   0,
                   1,
                   0,
                   0,
                   0,
                   1e-3f * static_cast<float>(t % 1000),
                   1e-3f * static_cast<float>(t / 1000),
                   0,
                   0,
                   1e-3f,
                   1e-3f * static_cast<float>(t)};
    std::memcpy(s.data() + 84 + 50 * static_cast<std::size_t>(t), f, sizeof f);
  }
  return s;
}

std::string meshRefusal(const std::string& path) {
  try {
    loadMesh(path, Eigen::Vector3d::Ones());
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST_F(HostileModel, TwoHundredMegabyteMeshIsRefusedBeforeReading) {
  const std::string path = (dir_ / "huge.stl").string();
  std::ofstream(path) << "solid huge\n";
  fs::resize_file(path, 200u << 20);  // sparse
  std::string msg;
  const Cost c = measure([&] { msg = meshRefusal(path); });
  EXPECT_NE(msg.find(path + ": mesh file is 209715200 bytes, more than the 16777216 we accept"),
            std::string::npos)
      << msg;
  expectWithin(c, 1.0, 16.0);
}

TEST_F(HostileModel, MeshHeaderClaimingBillionTrianglesIsRefused) {
  std::string stl = binaryStl(1, 1000000000u);
  const std::string path = write("liar.stl", stl);
  std::string msg;
  const Cost c = measure([&] { msg = meshRefusal(path); });
  EXPECT_NE(msg.find(path + ": not an STL file: its header counts 1000000000 triangles"),
            std::string::npos)
      << msg;
  expectWithin(c, 1.0, 16.0);
  // The same lie behind a "solid" header (binary STLs often begin so) is no ASCII STL either.
  std::memcpy(stl.data(), "solid", 5);
  const std::string path2 = write("liar_solid.stl", stl);
  EXPECT_NE(meshRefusal(path2).find(path2 + ": not an ASCII STL file (it has NUL bytes"),
            std::string::npos)
      << meshRefusal(path2);
}

TEST_F(HostileModel, LargestBinaryStlLoadsWithinBounds) {
  // The most triangles we accept (2.5e5, a 12.5 MB file); a fifth of it under the sanitizers.
  const auto n = static_cast<std::uint32_t>(kSanitizer ? kMaxMeshTriangles / 5 : kMaxMeshTriangles);
  const std::string path = write("big.stl", binaryStl(n, n));
  std::size_t triangles = 0;
  const Cost c =
      measure([&] { triangles = loadMesh(path, Eigen::Vector3d::Ones()).triangleCount(); });
  EXPECT_EQ(triangles, n);
  expectWithin(c, 60.0, 768.0);
  // One triangle more, its header honest, is refused before it is parsed.
  const std::string over =
      write("over.stl", binaryStl(static_cast<std::uint32_t>(kMaxMeshTriangles + 1),
                                  static_cast<std::uint32_t>(kMaxMeshTriangles + 1)));
  std::string msg;
  const Cost c_over = measure([&] { msg = meshRefusal(over); });
  EXPECT_NE(msg.find(over + ": a binary STL of 250001 triangles, more than the 250000 we accept"),
            std::string::npos)
      << msg;
  expectWithin(c_over, 5.0, 64.0);
}

TEST_F(HostileModel, LargestAsciiStlLoadsWithinBounds) {
  // An ASCII STL at the text size limit (about 1.2e5 facets); a quarter of it under the
  // sanitizers.
  const std::string facet =
      "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n "
      "endloop\nendfacet\n";
  const std::size_t limit = kSanitizer ? kMaxTextMeshFileBytes / 4 : kMaxTextMeshFileBytes;
  std::string stl = "solid big\n";
  std::size_t facets = 0;
  while (stl.size() + facet.size() + 13 <= limit) {
    stl += facet;
    ++facets;
  }
  stl += "endsolid big\n";
  const std::string path = write("big_ascii.stl", stl);
  std::size_t triangles = 0;
  const Cost c =
      measure([&] { triangles = loadMesh(path, Eigen::Vector3d::Ones()).triangleCount(); });
  EXPECT_EQ(triangles, facets);
  expectWithin(c, 60.0, 1024.0);
  // Over the size limit: refused before it is read.
  const std::string big =
      write("too_big.stl", "solid x\n" + std::string(kMaxTextMeshFileBytes, ' '));
  EXPECT_NE(meshRefusal(big).find(
                big + ": mesh file is 16777224 bytes, more than the 16777216 we accept"),
            std::string::npos)
      << meshRefusal(big);
}

TEST_F(HostileModel, NonFiniteVerticesAreRefused) {
  std::string stl = binaryStl(2, 2);
  const float inf = std::numeric_limits<float>::infinity();
  std::memcpy(stl.data() + 84 + 50 + 12, &inf, 4);  // triangle 1, vertex 0, x
  const std::string path = write("inf.stl", stl);
  const std::string msg = meshRefusal(path);
  EXPECT_EQ(msg, path +
                     ": triangle 2 has a corner at (inf, 0, 0) m after the scale, not a point we "
                     "can draw (not finite, or beyond float's range)");
}

TEST_F(HostileModel, OtherMeshFormatsAreRefused) {
  const std::string ply = write("m.ply", "ply\nformat ascii 1.0\nelement vertex 0\nend_header\n");
  EXPECT_EQ(meshRefusal(ply), ply +
                                  ": mesh format '.ply' is not one we read (binary or ASCII .stl, "
                                  "Wavefront .obj, Collada .dae)");
  const std::string none = write("m", "solid x\nendsolid x\n");
  EXPECT_NE(meshRefusal(none).find(none + ": mesh format '(no extension)'"), std::string::npos)
      << meshRefusal(none);
  // OBJ and Collada are read (tests/test_mesh_formats.cpp); an empty Collada scene has nothing
  // to draw.
  const std::string dae = write("m.dae", "<?xml version=\"1.0\"?><COLLADA/>");
  EXPECT_EQ(meshRefusal(dae), dae + ": the mesh has no triangles");
  const std::string obj = write("m.OBJ", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(meshRefusal(obj), "");
  const std::string garbled =
      write("garbled.stl", "solid x\nfacet normal 0 0 1\n outer loop\n  vertex 0 0\n");
  EXPECT_EQ(meshRefusal(garbled),
            garbled + ": ASCII STL, line 4: expected a finite number on the same line, found ''");
  // Upper-case extensions are the same formats.
  const std::string upper = write("M.STL", binaryStl(3, 3));
  EXPECT_EQ(meshRefusal(upper), "");
}

TEST_F(HostileModel, HugeMeshInAModelNamesTheLinkAndTheFile) {
  const fs::path foot = dir_ / "meshes" / "r_foot.stl";
  fs::resize_file(foot, 200u << 20);
  const std::string path = write("robot.urdf", spejbl_);
  std::string msg;
  try {
    loadModelMeshes(Model::loadUrdfFile(path));
  } catch (const std::invalid_argument& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find(path + ": link 'r_foot', mesh 'meshes/r_foot.stl': " + foot.string() +
                     ": mesh file is"),
            std::string::npos)
      << msg;
}

}  // namespace
}  // namespace gs::test
