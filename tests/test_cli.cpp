// gaitstudio-cli inspect, run as a user would: JSON on the bundled model, and a one-line
// error with exit status 2 on broken input.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

namespace fs = std::filesystem;

using Cli = CliTest;

TEST_F(Cli, InspectJsonOnTheBundledModel) {
  const CliRun r = run("inspect --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format"], "gaitstudio.model-summary");
  EXPECT_EQ(j["robot"], "spejbl");
  EXPECT_EQ(fs::path(j["urdf"].get<std::string>()), fs::path(spejblUrdf()).lexically_normal());
  EXPECT_NEAR(j["total_mass_kg"].get<double>(), 2.11, 1e-12);
  EXPECT_EQ(j["stance_sole"], "r_sole");
  EXPECT_EQ(j["swing_sole"], "l_sole");
  ASSERT_EQ(j["chain"].size(), 12u);
  EXPECT_EQ(j["chain"][0]["name"], "r_ankle_roll");
  EXPECT_EQ(j["chain"][11]["name"], "l_ankle_roll");
  EXPECT_EQ(j["chain"][0]["reversed"], true);
  EXPECT_EQ(j["chain"][6]["axis_S"], nlohmann::json({0.0, 0.0, 1.0}));
  EXPECT_NEAR(j["hip_width_m"].get<double>(), 0.13, 1e-12);
  EXPECT_NEAR(j["stance_leg_length_m"].get<double>(), 0.24, 1e-12);
  EXPECT_NEAR(j["sole"]["length_m"].get<double>(), 0.18, 1e-7);
  EXPECT_NEAR(j["sole"]["width_m"].get<double>(), 0.11, 1e-7);
  double sum = 0;
  for (const auto& l : j["links"]) sum += l["mass_kg"].get<double>();
  EXPECT_NEAR(sum, 2.11, 1e-12);
  EXPECT_EQ(j["meshes"]["count"], 13);
}

TEST_F(Cli, InspectTextOnTheLeftSole) {
  const CliRun r = run("inspect --stance l_sole --urdf '" + spejblUrdf() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("chain from l_sole (S) to r_sole"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("total                 2.1100"), std::string::npos) << r.out;
}

TEST_F(Cli, BrokenCopyIsOneLineAndExitTwo) {
  // A copy of the bundled model with the right shin's inertial removed.
  fs::copy(fs::path(spejblUrdf()).parent_path() / "meshes", dir_ / "meshes");
  std::string text = slurp(spejblUrdf());
  const auto at = text.find("<link name=\"r_shin\">");
  const auto b = text.find("<inertial>", at), e = text.find("</inertial>", b) + 11;
  text.erase(b, e - b);
  std::ofstream(dir_ / "broken.urdf") << text;
  const CliRun r = run("inspect --json --urdf '" + (dir_ / "broken.urdf").string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "");
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line: " << r.err;
  EXPECT_NE(r.err.find("broken.urdf"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("link 'r_shin'"), std::string::npos) << r.err;

  // Malformed XML: urdfdom's own logging must not leak onto stderr either.
  std::ofstream(dir_ / "truncated.urdf") << text.substr(0, 3000);
  const CliRun t = run("inspect --urdf '" + (dir_ / "truncated.urdf").string() + "'");
  EXPECT_EQ(t.status, 2);
  EXPECT_EQ(t.err.find('\n'), t.err.size() - 1) << t.err;
  EXPECT_NE(t.err.find("malformed XML at line"), std::string::npos) << t.err;

  // A missing visual mesh is a warning naming the link and the file, never a refusal
  // (issue #13): the link is drawn as its inertia-equivalent box.
  fs::remove(dir_ / "meshes" / "torso.stl");
  std::ofstream(dir_ / "nomesh.urdf") << slurp(spejblUrdf());
  const CliRun m = run("inspect --urdf '" + (dir_ / "nomesh.urdf").string() + "'");
  EXPECT_EQ(m.status, 0) << m.err;
  EXPECT_NE(m.out.find("warning: "), std::string::npos) << m.out;
  EXPECT_NE(m.out.find("link 'torso'"), std::string::npos) << m.out;
  EXPECT_NE(m.out.find("torso.stl"), std::string::npos) << m.out;
  EXPECT_NE(m.out.find("inertia-equivalent box"), std::string::npos) << m.out;
}

TEST_F(Cli, UsageErrorsExitTwo) {
  for (const char* args : {"", "frobnicate", "inspect --bogus", "inspect --urdf", "inspect --stance m_sole",
                           "inspect --urdf /nonexistent.urdf"}) {
    const CliRun r = run(args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_FALSE(r.err.empty()) << args;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << args << ": " << r.err;
  }
}

TEST_F(Cli, AFailedWriteIsAnError) {
  const std::string cmd = std::string("'") + GAITSTUDIO_CLI + "' inspect --json > /dev/full 2>/dev/null";
  const int raw = std::system(cmd.c_str());
  EXPECT_EQ(WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, 2);
}

}  // namespace
}  // namespace gs::test
