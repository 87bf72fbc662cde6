// Loading URDFs: the bundled model loads, and every kind of bad input is refused with a
// message that names the file and the link or joint at fault (never a crash or abort).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "dynamics/dynamics.hpp"
#include "model/chain.hpp"
#include "model/mesh.hpp"
#include "model/model.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

namespace fs = std::filesystem;

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string spejblText() {
  return readFile(spejblUrdf());
}

/// Replaces exactly one occurrence of `from` (the edit must hit, or the test is wrong).
std::string replaceOnce(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "test edit did not apply: " << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

/// Replaces the <inertial>…</inertial> block of `link` (left and right blocks are
/// textually identical, so the edit is made at that link's position).
std::string editInertial(std::string text, const std::string& link,
                         const std::function<std::string(const std::string&)>& edit) {
  const auto at = text.find("<link name=\"" + link + "\">");
  EXPECT_NE(at, std::string::npos) << link;
  const auto b = text.find("<inertial>", at);
  const auto e = text.find("</inertial>", b) + std::string("</inertial>").size();
  const std::string block = text.substr(b, e - b);
  const std::string edited = edit(block);
  EXPECT_NE(edited, block) << "test edit did not apply to " << link;
  return text.replace(b, e - b, edited);
}

/// Sets attribute `name` (its first occurrence) to `value` in an XML fragment.
std::string setAttribute(std::string xml, const std::string& name, const std::string& value) {
  const auto b = xml.find(name + "=\"");
  EXPECT_NE(b, std::string::npos) << name;
  if (b == std::string::npos) return xml;
  const auto v = b + name.size() + 2;
  return xml.replace(v, xml.find('"', v) - v, value);
}

/// Loads text as a URDF and builds the r_sole chain; returns the error message ("" if none).
std::string loadError(const std::string& xml, const std::string& stance = "r_sole") {
  try {
    const Model m = Model::loadUrdfString(xml, "edited.urdf", fs::path(spejblUrdf()).parent_path());
    (void)StanceChain::build(m, stance);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

void expectRefused(const std::string& xml, const std::vector<std::string>& words) {
  const std::string msg = loadError(xml);
  ASSERT_FALSE(msg.empty()) << "accepted a bad model";
  EXPECT_EQ(msg.rfind("edited.urdf: ", 0), 0u) << msg;  // names the source first
  for (const auto& w : words)
    EXPECT_NE(msg.find(w), std::string::npos) << "'" << w << "' not in: " << msg;
}

TEST(ModelLoading, BundledSpejblLoads) {
  const Model m = Model::loadUrdfFile(spejblUrdf());
  EXPECT_EQ(m.name(), "spejbl");
  EXPECT_EQ(m.links().size(), 16u);
  EXPECT_EQ(m.joints().size(), 15u);
  EXPECT_EQ(m.links()[m.rootLink()].name, "base_link");
  EXPECT_NEAR(m.totalMass_kg(), 2.11, 1e-12);
  for (const char* sole : {"r_sole", "l_sole"}) {
    const StanceChain c = StanceChain::build(m, sole);
    EXPECT_EQ(c.stanceSole(), sole);
    EXPECT_NEAR(c.totalMass_kg(), 2.11, 1e-12);
    // Every joint of SPEJBL is axis-aligned with no fixed rotation: the fast path applies.
    for (const ChainJoint& j : c.joints()) {
      EXPECT_TRUE(j.fixed_rotation_is_identity) << j.name;
      EXPECT_NE(j.axis_kind, AxisKind::General) << j.name;
    }
    // The torso is merged into the pelvis body; the soles into the feet.
    EXPECT_EQ(c.bodies()[6].name, "base_link");
    EXPECT_NE(std::find(c.bodies()[6].links.begin(), c.bodies()[6].links.end(), "torso"),
              c.bodies()[6].links.end());
  }
}

TEST(ModelLoading, ChainOrderRunsFromStanceAnkleToSwingAnkle) {
  const Model m = Model::loadUrdfFile(spejblUrdf());
  const StanceChain r = StanceChain::build(m, "r_sole");
  const char* expected[12] = {"r_ankle_roll", "r_ankle_pitch", "r_knee",        "r_hip_pitch",
                              "r_hip_roll",   "r_hip_yaw",     "l_hip_yaw",     "l_hip_roll",
                              "l_hip_pitch",  "l_knee",        "l_ankle_pitch", "l_ankle_roll"};
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(r.joints()[i].name, expected[i]);
    EXPECT_EQ(r.joints()[i].reversed, i < 6);
  }
  const StanceChain l = StanceChain::build(m, "l_sole");
  EXPECT_EQ(l.joints()[0].name, "l_ankle_roll");
  EXPECT_EQ(l.joints()[11].name, "r_ankle_roll");
}

TEST(ModelLoading, MissingFileIsNamed) {
  try {
    (void)Model::loadUrdfFile("/nonexistent/robot.urdf");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf: no such file"),
              std::string::npos)
        << e.what();
  }
}

TEST(ModelLoading, MalformedXmlGivesTheLine) {
  const std::string text = spejblText();
  expectRefused(text.substr(0, text.size() / 2), {"malformed XML at line"});
  expectRefused("<robot name='x'><link name='a'></robot>", {"malformed XML at line 1"});
  expectRefused("", {"malformed XML"});
  expectRefused("<notarobot/>", {"no <robot> root element"});
}

TEST(ModelLoading, UnknownSoleFrameIsRefused) {
  expectRefused(
      replaceOnce(replaceOnce(spejblText(), "<link name=\"l_sole\"/>", "<link name=\"l_toe\"/>"),
                  "<child link=\"l_sole\"/>", "<child link=\"l_toe\"/>"),
      {"no sole frame 'l_sole'"});
  EXPECT_NE(loadError(spejblText(), "m_sole").find("stance sole 'm_sole'"), std::string::npos);
}

TEST(ModelLoading, MissingInertialNamesTheLink) {
  const std::string t = spejblText();
  auto drop = [](const std::string&) { return std::string(); };
  expectRefused(editInertial(t, "r_shin", drop), {"link 'r_shin'", "joint 'r_knee'", "no mass"});
  // On the swing foot and on the stance foot itself.
  expectRefused(editInertial(t, "l_foot", drop),
                {"link 'l_foot'", "joint 'l_ankle_roll'", "no mass"});
  expectRefused(editInertial(t, "r_foot", drop), {"link 'r_foot'", "no mass"});
}

TEST(ModelLoading, ZeroOrNegativeMassNamesTheLink) {
  const std::string t = spejblText();
  expectRefused(editInertial(t, "r_thigh",
                             [](const std::string& b) {
                               return replaceOnce(b, "<mass value=\"0.12\"/>",
                                                  "<mass value=\"0\"/>");
                             }),
                {"link 'r_thigh'", "mass 0 kg", "must be positive"});
  expectRefused(editInertial(t, "r_thigh",
                             [](const std::string& b) {
                               return replaceOnce(b, "<mass value=\"0.12\"/>",
                                                  "<mass value=\"-0.12\"/>");
                             }),
                {"link 'r_thigh'", "mass -0.12 kg"});
}

TEST(ModelLoading, NonPositiveDefiniteInertiaNamesTheLink) {
  const std::string t = spejblText();
  expectRefused(editInertial(t, "l_shin",
                             [](const std::string& b) { return setAttribute(b, "ixx", "-1e-5"); }),
                {"link 'l_shin'", "not positive definite"});
  // Off-diagonal terms can break definiteness with positive diagonals.
  expectRefused(editInertial(t, "l_shin",
                             [](const std::string& b) { return setAttribute(b, "ixy", "0.01"); }),
                {"link 'l_shin'", "not positive definite"});
}

TEST(ModelLoading, LoopsAreRefused) {
  const std::string t = spejblText();
  // r_hip_yaw_link hung from r_foot: the right leg becomes a cycle with no root.
  expectRefused(replaceOnce(t, "<parent link=\"base_link\"/>\n    <child link=\"r_hip_yaw_link\"/>",
                            "<parent link=\"r_foot\"/>\n    <child link=\"r_hip_yaw_link\"/>"),
                {"the joints form a loop through link 'r_", "a URDF must be a tree"});
  // A second joint onto the same child.
  expectRefused(replaceOnce(t, "</robot>",
                            "  <joint name=\"extra\" type=\"fixed\"><parent link=\"torso\"/><child "
                            "link=\"r_shin\"/></joint>\n</robot>"),
                {"link 'r_shin'", "'r_knee'", "'extra'", "loop"});
}

TEST(ModelLoading, WrongJointCountNamesTheLegAndItsJoints) {
  const std::string t = spejblText();
  expectRefused(
      replaceOnce(t, "<joint name=\"r_knee\" type=\"revolute\">",
                  "<joint name=\"r_knee\" type=\"fixed\">"),
      {"leg from 'base_link' to 'r_sole'", "5 movable joints", "r_hip_pitch", "exactly 6"});
  // A movable joint off the chain (a head).
  expectRefused(
      replaceOnce(
          t, "</robot>",
          "  <link name=\"head\"><inertial><mass value=\"0.1\"/><inertia ixx=\"1e-4\" ixy=\"0\" "
          "ixz=\"0\" iyy=\"1e-4\" iyz=\"0\" izz=\"1e-4\"/></inertial></link>\n"
          "  <joint name=\"neck\" type=\"revolute\"><parent link=\"torso\"/><child link=\"head\"/>"
          "<axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" "
          "velocity=\"1\"/></joint>\n</robot>"),
      {"joint 'neck'", "off the sole-to-sole chain"});
  expectRefused(replaceOnce(t, "<joint name=\"l_knee\" type=\"revolute\">",
                            "<joint name=\"l_knee\" type=\"prismatic\">"),
                {"joint 'l_knee' is prismatic"});
}

TEST(ModelLoading, SevenJointLegNamesItsJoints) {
  // Split the right shin with a twist joint: that leg now has 7 movable joints.
  std::string t =
      replaceOnce(spejblText(), "<parent link=\"r_shin\"/>", "<parent link=\"r_shin_lower\"/>");
  t = replaceOnce(t, "</robot>",
                  "  <link name=\"r_shin_lower\"><inertial><mass value=\"0.01\"/><inertia "
                  "ixx=\"1e-6\" ixy=\"0\" "
                  "ixz=\"0\" iyy=\"1e-6\" iyz=\"0\" izz=\"1e-6\"/></inertial></link>\n"
                  "  <joint name=\"r_shin_twist\" type=\"revolute\"><parent "
                  "link=\"r_shin\"/><child link=\"r_shin_lower\"/>"
                  "<axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" "
                  "velocity=\"1\"/></joint>\n</robot>");
  expectRefused(t, {"the leg from 'base_link' to 'r_sole' has 7 movable joints", "r_shin_twist",
                    "r_hip_yaw"});
}

TEST(ModelLoading, TheLegsMayMeetAtALinkOfAnyName) {
  std::string t = spejblText();
  for (size_t at; (at = t.find("\"base_link\"")) != std::string::npos;)
    t.replace(at, 11, "\"pelvis\"");
  EXPECT_EQ(loadError(t), "");
  const Model m = Model::loadUrdfString(t, "edited.urdf", fs::path(spejblUrdf()).parent_path());
  EXPECT_EQ(StanceChain::build(m, "r_sole").bodies()[6].name, "pelvis");
}

TEST(ModelLoading, SoleFramesMustBeZUp) {
  const std::string t = spejblText();
  const auto at = t.find("<joint name=\"l_sole_joint\"");
  std::string flipped = t;
  flipped.replace(flipped.find("rpy=\"0 0 0\"", at), 11, "rpy=\"3.14159265 0 0\"");
  expectRefused(flipped, {"sole frame 'l_sole' is not z-up"});
}

TEST(ModelLoading, UnreadableMassesAndImpossibleInertiasNameTheLink) {
  const std::string t = spejblText();
  for (const char* bad : {"nan", "abc", "inf"}) {
    expectRefused(editInertial(t, "r_thigh",
                               [&](const std::string& b) { return setAttribute(b, "value", bad); }),
                  {"urdfdom refused the robot", "mass"});
  }
  // Positive definite, but no rigid body has Izz > Ixx + Iyy.
  expectRefused(
      editInertial(t, "l_thigh", [](const std::string& b) { return setAttribute(b, "izz", "1"); }),
      {"link 'l_thigh'", "triangle inequality"});
  // A finite but absurd origin that overflows on composition.
  const auto knee = t.find("<joint name=\"l_knee\"");
  std::string huge = t;
  huge.replace(huge.find("<origin xyz=\"0 0 -0.12\"", knee), 23, "<origin xyz=\"0 0 -1e308\"");
  expectRefused(huge, {"link 'l_shin' lies", "m from the root"});
}

TEST(ModelLoading, OnlyRegularFilesAreRead) {
  const fs::path dir =
      fs::temp_directory_path() / ("gaitstudio-files-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto error = [](const std::string& path) {
    try {
      (void)Model::loadUrdfFile(path);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error(dir.string()).find("is a directory"), std::string::npos);
  std::ofstream(dir / "empty.urdf").close();
  EXPECT_NE(error((dir / "empty.urdf").string()).find("the URDF file is empty"), std::string::npos);
  EXPECT_NE(error("/dev/zero").find("is not a regular file"),
            std::string::npos);  // would never end
  fs::remove_all(dir);
}

TEST(ModelLoading, StructuralErrorsNameTheElement) {
  const std::string t = spejblText();
  expectRefused(
      replaceOnce(t, "<link name=\"l_sole\"/>", "<link name=\"l_sole\"/><link name=\"l_sole\"/>"),
      {"duplicate link name 'l_sole'"});
  expectRefused(replaceOnce(t, "<child link=\"l_shin\"/>", "<child link=\"l_shinbone\"/>"),
                {"joint 'l_knee'", "child link 'l_shinbone', which does not exist"});
  expectRefused(
      replaceOnce(
          t,
          "<joint name=\"torso_joint\" type=\"fixed\">\n    <parent link=\"base_link\"/>\n    "
          "<child link=\"torso\"/>\n    <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n  </joint>\n",
          ""),
      {"2 root links", "base_link", "torso"});
  expectRefused(replaceOnce(t, "<joint name=\"r_knee\" type=\"revolute\">",
                            "<joint name=\"r_hip_pitch\" type=\"revolute\">"),
                {"duplicate joint name 'r_hip_pitch'"});
}

TEST(ModelLoading, BadNumbersNameTheJoint) {
  const std::string t = spejblText();
  const auto knee = t.find("<joint name=\"l_knee\"");
  std::string axis_zero = t;
  axis_zero.replace(axis_zero.find("<axis xyz=\"0 1 0\"/>", knee), 19, "<axis xyz=\"0 0 0\"/>");
  expectRefused(axis_zero, {"joint 'l_knee'", "axis (0, 0, 0) has no direction"});
  std::string nan_origin = t;
  nan_origin.replace(nan_origin.find("<origin xyz=\"0 0 -0.12\"", knee), 23,
                     "<origin xyz=\"0 nan -0.12\"");
  const std::string msg = loadError(nan_origin);
  EXPECT_FALSE(msg.empty());
  EXPECT_NE(msg.find("l_knee"), std::string::npos) << msg;
  expectRefused(replaceOnce(t, "lower=\"0\" upper=\"2.094\"", "lower=\"2.5\" upper=\"2.094\""),
                {"lower 2.5 is above upper 2.094"});
}

class MeshLoading : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gaitstudio-mesh-test-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::copy(fs::path(spejblUrdf()).parent_path() / "meshes", dir_ / "meshes");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string meshError(const std::string& xml) {
    try {
      (void)loadModelMeshes(Model::loadUrdfString(xml, "edited.urdf", dir_.string()));
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(MeshLoading, EveryBundledMeshLoads) {
  const Model m = Model::loadUrdfFile(spejblUrdf());
  const auto meshes = loadModelMeshes(m);
  EXPECT_EQ(meshes.size(), 13u);
  for (const auto& v : meshes) {
    EXPECT_GT(v.mesh.triangleCount(), 0u) << v.mesh.path;
    EXPECT_EQ(v.mesh.positions_m.size(), v.mesh.normals.size());
  }
  EXPECT_EQ(meshError(spejblText()), "");
}

TEST_F(MeshLoading, MissingMeshNamesLinkAndFile) {
  fs::remove(dir_ / "meshes" / "l_thigh.stl");
  const std::string msg = meshError(spejblText());
  EXPECT_NE(msg.find("link 'l_thigh'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("meshes/l_thigh.stl"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not found"), std::string::npos) << msg;
}

TEST_F(MeshLoading, PackageUrisResolveAgainstParentFoldersAndRosPackagePath) {
  // A ROS-style layout: <dir>/spejbl_description/urdf/robot.urdf, meshes in …/meshes.
  const fs::path pkg = dir_ / "spejbl_description";
  fs::create_directories(pkg / "urdf");
  fs::rename(dir_ / "meshes", pkg / "meshes");
  std::string text = spejblText();
  for (size_t at; (at = text.find("filename=\"meshes/")) != std::string::npos;) {
    text.replace(at, 17, "filename=\"package://spejbl_description/meshes/");
  }
  const Model m = Model::loadUrdfString(text, "ros.urdf", (pkg / "urdf").string());
  EXPECT_EQ(loadModelMeshes(m).size(), 13u);
  EXPECT_EQ(m.links()[m.linkIndex("torso")].meshes[0].mesh_path,
            (pkg / "meshes" / "torso.stl").string());
  // Elsewhere, only through ROS_PACKAGE_PATH.
  const fs::path other = dir_ / "elsewhere";
  fs::create_directories(other);
  const Model lost = Model::loadUrdfString(text, "ros.urdf", other.string());
  try {
    (void)loadModelMeshes(lost);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("package 'spejbl_description' not found"),
              std::string::npos)
        << e.what();
  }
  ::setenv("ROS_PACKAGE_PATH", ("/nonexistent:" + dir_.string()).c_str(), 1);
  const Model found = Model::loadUrdfString(text, "ros.urdf", other.string());
  ::unsetenv("ROS_PACKAGE_PATH");
  EXPECT_EQ(loadModelMeshes(found).size(), 13u);
}

TEST_F(MeshLoading, CorruptMeshIsBadInput) {
  std::ofstream(dir_ / "meshes" / "r_foot.stl", std::ios::trunc) << "this is not a mesh";
  const std::string msg = meshError(spejblText());
  EXPECT_NE(msg.find("link 'r_foot'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("r_foot.stl"), std::string::npos) << msg;
}

TEST(DynamicsInput, NonFiniteJointValuesAreNamed) {
  const Model m = Model::loadUrdfFile(spejblUrdf());
  const StanceChain c = StanceChain::build(m);
  ChainData d;
  Vector12d q = Vector12d::Zero(), qd = Vector12d::Zero(), qdd = Vector12d::Zero();
  qd[3] = std::numeric_limits<double>::quiet_NaN();
  try {
    inverseDynamics(c, d, q, qd, qdd);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("qd[3] (r_hip_pitch)"), std::string::npos) << e.what();
  }
  q[11] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(forwardKinematics(c, d, q), std::invalid_argument);
  Matrix18d D;
  EXPECT_THROW(inertiaMatrix(c, d, q, D), std::invalid_argument);
}

}  // namespace
}  // namespace gs::test
