// gaitstudio-cli inspect, run as a user would: JSON on the bundled model, and a one-line
// error with exit status 2 on broken input; a study's robot as its solve finds it, and the
// package path for robots whose meshes are package:// URIs.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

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
  for (const char* args :
       {"", "frobnicate", "inspect --bogus", "inspect --urdf", "inspect --stance m_sole",
        "inspect --urdf /nonexistent.urdf", "inspect --study", "inspect --study /nonexistent.json",
        "inspect --urdf a.urdf --study b.json", "inspect --package-path", "optimize --package-path",
        "sweep --package-path"}) {
    const CliRun r = run(args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_FALSE(r.err.empty()) << args;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << args << ": " << r.err;
  }
}

TEST_F(Cli, HelpForEveryCommandAndVersionExitZero) {
  const CliRun top = run("--help");
  EXPECT_EQ(top.status, 0) << top.err;
  for (const char* command : {"init", "inspect", "optimize", "sweep"})
    EXPECT_NE(top.out.find(command), std::string::npos) << top.out;
  EXPECT_NE(top.out.find("Exit status"), std::string::npos) << top.out;
  // Each command's help names its own options, and only its own.
  const std::map<std::string, std::vector<std::string>> options = {
      {"init", {"--urdf", "--package-path", "--out", "--force"}},
      {"inspect", {"--urdf", "--study", "--package-path", "--stance", "--json"}},
      {"optimize", {"--study", "--package-path", "--out", "--warm-start", "--plots", "--quiet"}},
      {"sweep",
       {"--speeds", "--study", "--jobs", "--out", "--refine", "--refine-points", "--plots"}}};
  for (const auto& [command, names] : options) {
    for (const char* h : {" --help", " -h"}) {
      const CliRun r = run(command + h);
      EXPECT_EQ(r.status, 0) << command << h << ": " << r.err;
      EXPECT_TRUE(r.err.empty()) << r.err;
      for (const std::string& n : names) EXPECT_NE(r.out.find(n), std::string::npos) << r.out;
    }
  }
  EXPECT_EQ(run("sweep --help").out.find("--force"), std::string::npos);
  const CliRun v = run("--version");
  EXPECT_EQ(v.status, 0);
  EXPECT_EQ(v.out, "gaitstudio-cli " GAITSTUDIO_VERSION "\n");
  EXPECT_FALSE(fs::exists(dir_ / "results"));  // asking for help writes nothing
}

TEST_F(Cli, UsageMistakesNameTheOptionAndTheCommandsHelp) {
  const CliRun bogus = run("optimize --bogus");
  EXPECT_EQ(bogus.status, 2);
  EXPECT_NE(bogus.err.find("--bogus"), std::string::npos) << bogus.err;
  EXPECT_NE(bogus.err.find("gaitstudio-cli optimize --help"), std::string::npos) << bogus.err;
  const CliRun jobs = run("sweep --speeds 0.1:0.2:0.1 --jobs 0");
  EXPECT_EQ(jobs.status, 2);
  EXPECT_NE(jobs.err.find("--jobs"), std::string::npos) << jobs.err;
  const CliRun stance = run("inspect --stance m_sole");
  EXPECT_NE(stance.err.find("m_sole"), std::string::npos) << stance.err;
  const CliRun both = run("inspect --urdf a.urdf --study b.json");
  EXPECT_NE(both.err.find("--urdf"), std::string::npos) << both.err;
  EXPECT_NE(both.err.find("--study"), std::string::npos) << both.err;
  const CliRun none = run("");
  EXPECT_NE(none.err.find("gaitstudio-cli --help"), std::string::npos) << none.err;
  const CliRun word = run("frobnicate");
  EXPECT_NE(word.err.find("unknown command 'frobnicate'"), std::string::npos) << word.err;
  // An empty value is refused, not taken as "not given".
  for (const char* args : {"inspect --urdf ''", "optimize --warm-start '' --out x",
                           "optimize --out ''", "init --urdf ''"}) {
    const CliRun e = run(args);
    EXPECT_EQ(e.status, 2) << args;
    EXPECT_NE(e.err.find("empty"), std::string::npos) << args << ": " << e.err;
  }
  // Integers in base 10 only.
  for (const char* args :
       {"sweep --speeds 0.1:0.2:0.1 --jobs 0x2", "sweep --speeds 0.1:0.2:0.1 --jobs 2.5"}) {
    const CliRun e = run(args);
    EXPECT_EQ(e.status, 2) << args;
    EXPECT_NE(e.err.find("not a whole number"), std::string::npos) << args << ": " << e.err;
  }
  // Repeated --package-path: one folder each, not a list after one flag.
  const CliRun two = run("inspect --package-path a b");
  EXPECT_EQ(two.status, 2) << two.out;
  EXPECT_NE(two.err.find("b"), std::string::npos) << two.err;
}

#ifdef GAITSTUDIO_APP
// The app reads its command line before Qt's GUI starts: help, version and mistakes work on a
// machine without a display, and without one it says so instead of Qt's platform-plugin abort.
TEST_F(Cli, TheAppsHelpAndVersionWorkWithoutADisplay) {
  const std::string app =
      "env -u DISPLAY -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM " + quoted(GAITSTUDIO_APP);
  const CliRun help = runProgram(app + " --help");
  EXPECT_EQ(help.status, 0) << help.err;
  EXPECT_NE(help.out.find("gaitstudio [options] [study]"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("--fresh"), std::string::npos) << help.out;
  EXPECT_EQ(runProgram(app + " --help-all").status, 0);
  const CliRun version = runProgram(app + " --version");
  EXPECT_EQ(version.status, 0) << version.err;
  EXPECT_EQ(version.out, "GaitStudio " GAITSTUDIO_VERSION "\n");
  // A mistake in the options, on a platform that can start (Qt's own -platform option is
  // Qt's, not a mistake): one line, exit 2, before any window.
  const CliRun bogus = runProgram("env -u DISPLAY -u WAYLAND_DISPLAY " + quoted(GAITSTUDIO_APP) +
                                  " -platform offscreen --bogus");
  EXPECT_EQ(bogus.status, 2);
  // (Qt may say something of its own first, e.g. about XDG_RUNTIME_DIR.)
  EXPECT_NE(bogus.err.find("gaitstudio: Unknown option 'bogus'. (see gaitstudio --help)\n"),
            std::string::npos)
      << bogus.err;
  const CliRun headless = runProgram(app);
  EXPECT_EQ(headless.status, 2);
  EXPECT_NE(headless.err.find("no display"), std::string::npos) << headless.err;
  EXPECT_NE(headless.err.find("gaitstudio-cli"), std::string::npos) << headless.err;
}
#endif

TEST_F(Cli, AFailedWriteIsAnError) {
  const std::string cmd =
      std::string("'") + GAITSTUDIO_CLI + "' inspect --json > /dev/full 2>/dev/null";
  const int raw = std::system(cmd.c_str());
  EXPECT_EQ(WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, 2);
}

// --- Own robots: a study's model, package paths ---------------------------------------------

std::string humanoidsDir() {
  return std::string(GAITSTUDIO_MODELS_DIR) + "/humanoids";
}

/// resources/studies/NAME.json with its URDF made absolute and `edit` applied, in `dir`.
fs::path studyCopy(const fs::path& dir, const std::string& name,
                   const std::function<void(nlohmann::json&)>& edit) {
  const std::string from = std::string(GAITSTUDIO_RESOURCES_DIR) + "/studies/" + name + ".json";
  nlohmann::json j = nlohmann::json::parse(slurp(from));
  j["model"]["urdf"] = (fs::path(from).parent_path() / j["model"]["urdf"].get<std::string>())
                           .lexically_normal()
                           .string();
  edit(j);
  const fs::path out = dir / (name + "-copy.json");
  spit(out, j.dump(2));
  return out;
}

/// `text` with every `from` replaced by `to`.
std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

/// atlas10's package in `parent` with `urdf` as its URDF and the real meshes linked, as a
/// vendor package would be laid out; returns the URDF's path.
fs::path atlasPackage(const fs::path& parent, const std::string& urdf) {
  const fs::path pkg = parent / "atlas10_description";
  fs::create_directories(pkg / "urdf");
  fs::create_symlink(humanoidsDir() + "/atlas10_description/meshes", pkg / "meshes");
  spit(pkg / "urdf" / "atlas10.urdf", urdf);
  return pkg / "urdf" / "atlas10.urdf";
}

TEST_F(Cli, InspectAStudyShowsItsRobotAsItsSolveFindsIt) {
  const fs::path study = studyCopy(dir_, "atlas10", [](nlohmann::json& j) {
    j["model"]["locked_joints"] = {{"waist_yaw", 0.2}, {"l_elbow", -0.3}};
    j["model"]["stance_sole"] = "l_sole";
  });
  const CliRun r = run("inspect --json --study " + quoted(study.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["stance_sole"], "l_sole");  // the study's stance, not r_sole
  std::map<std::string, nlohmann::json> locked;
  for (const auto& l : j["biped"]["locked_joints"]) locked[l["name"].get<std::string>()] = l;
  ASSERT_EQ(locked.count("waist_yaw"), 1u);
  EXPECT_DOUBLE_EQ(locked["waist_yaw"]["value"].get<double>(), 0.2);
  EXPECT_EQ(locked["waist_yaw"]["source"], "study");
  EXPECT_DOUBLE_EQ(locked["l_elbow"]["value"].get<double>(), -0.3);
  EXPECT_DOUBLE_EQ(locked["r_elbow"]["value"].get<double>(), 0.0);
  // --stance still chooses.
  const CliRun right = run("inspect --json --stance r_sole --study " + quoted(study.string()));
  ASSERT_EQ(right.status, 0) << right.err;
  EXPECT_EQ(nlohmann::json::parse(right.out)["stance_sole"], "r_sole");
  // A study whose robot cannot be analysed: the message names the study file and the key.
  const fs::path bad = studyCopy(dir_, "atlas10", [](nlohmann::json& j) {
    j["model"]["locked_joints"] = {{"r_knee", 0.1}};
  });
  const CliRun b = run("inspect --study " + quoted(bad.string()));
  EXPECT_EQ(b.status, 2);
  EXPECT_NE(b.err.find(bad.string() + ": "), std::string::npos) << b.err;
  EXPECT_NE(b.err.find("model.locked_joints names 'r_knee', a leg joint"), std::string::npos)
      << b.err;
}

TEST_F(Cli, InspectAStudyListsTheLimitsItsSolveWaitsFor) {
  // atlas10 with placeholder knee limits, as CAD exporters write them.
  const fs::path urdf =
      atlasPackage(dir_ / "pkgs",
                   replaceAll(slurp(humanoidsDir() + "/atlas10_description/urdf/atlas10.urdf"),
                              "velocity=\"10\" effort=\"40\"", "velocity=\"1000\" effort=\"40\""));
  const fs::path study =
      studyCopy(dir_, "atlas10", [&](nlohmann::json& j) { j["model"]["urdf"] = urdf.string(); });
  const CliRun r = run("inspect --study " + quoted(study.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("joint 'r_knee': velocity limit 1000 rad/s looks like a placeholder"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("a solve of this study is refused"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("set $.joints.l_knee.velocity_radps"), std::string::npos) << r.out;
  // optimize refuses, names both joints and writes nothing.
  const CliRun o = run("optimize --quiet --out res --study " + quoted(study.string()));
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("'r_knee' (velocity limit 1000 rad/s looks like a placeholder: set "
                       "$.joints.r_knee.velocity_radps)"),
            std::string::npos)
      << o.err;
  EXPECT_NE(o.err.find("'l_knee'"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(dir_ / "res"));
  // Set in the study, the solve runs (two evaluations here: only that it is not refused).
  const fs::path set = studyCopy(dir_, "atlas10", [&](nlohmann::json& j) {
    j["model"]["urdf"] = urdf.string();
    j["joints"] = {{"r_knee", {{"velocity_radps", 10.0}}}, {"l_knee", {{"velocity_radps", 10.0}}}};
    j["solver"]["max_evaluations"] = 2;
  });
  const CliRun s = run("optimize --quiet --out res --study " + quoted(set.string()));
  EXPECT_EQ(s.status, 1) << s.err;  // stopped at the evaluation budget: not converged, not refused
  EXPECT_EQ(s.err.find("refused"), std::string::npos) << s.err;
  EXPECT_EQ(s.err.find("placeholder"), std::string::npos)
      << s.err;  // settled: no longer warned about
  const CliRun i = run("inspect --study " + quoted(set.string()));
  EXPECT_EQ(i.status, 0) << i.err;
  EXPECT_EQ(i.out.find("placeholder"), std::string::npos)
      << i.out;  // inspect shows the study as its solve finds it
  EXPECT_EQ(i.out.find("refused"), std::string::npos) << i.out;
}

TEST_F(Cli, PackagePathsFromTheCommandLineFindPackageMeshes) {
  // cad10's URDF alone in a folder: its package://cad10_description/... meshes (the feet's
  // collision meshes among them) are found only through a package path.
  spit(dir_ / "cad10.urdf", slurp(humanoidsDir() + "/cad10_description/urdf/cad10.urdf"));
  const fs::path study = studyCopy(dir_, "cad10", [&](nlohmann::json& j) {
    j["model"]["urdf"] = "cad10.urdf";
    j["solver"]["max_evaluations"] = 2;
  });
  ::unsetenv("ROS_PACKAGE_PATH");  // only the paths given here
  const std::string pp = " --package-path " + quoted(humanoidsDir());
  const std::vector<std::string> commands = {
      "inspect --urdf cad10.urdf",
      "optimize --quiet --out res --study " + study.filename().string(),
      "sweep --quiet --jobs 1 --refine 0 --speeds 0.2:0.2:0.1 --out res --study " +
          study.filename().string()};
  for (const std::string& cmd : commands) {
    const CliRun without = run(cmd);
    EXPECT_EQ(without.status, 2) << cmd;
    EXPECT_NE(without.err.find("the right foot 'r_foot' is modelled by a collision mesh, "
                               "'package://cad10_description/meshes/"),
              std::string::npos)
        << cmd << ": " << without.err;
    EXPECT_NE(without.err.find("package 'cad10_description' not found"), std::string::npos)
        << cmd << ": " << without.err;
    EXPECT_NE(without.err.find("--package-path on the command line"), std::string::npos)
        << cmd << ": " << without.err;
    EXPECT_FALSE(fs::exists(dir_ / "res")) << cmd;
    const CliRun with = run(cmd + pp);
    EXPECT_NE(with.status, 2) << cmd << ": "
                              << with.err;  // optimize and sweep: 1, the budget of two evaluations
    EXPECT_EQ(with.err.find("not found"), std::string::npos) << cmd << ": " << with.err;
    fs::remove_all(dir_ / "res");
  }
  // A relative --package-path is the working folder's, and the result records it, absolute.
  fs::create_directories(dir_ / "pk");
  fs::create_directory_symlink(humanoidsDir() + "/cad10_description",
                               dir_ / "pk" / "cad10_description");
  const CliRun ok =
      run("optimize --quiet --out res --package-path pk --study " + study.filename().string());
  ASSERT_EQ(ok.status, 1) << ok.err;  // the two evaluations' point, written as not converged
  const nlohmann::json result = nlohmann::json::parse(slurp(dir_ / "res" / "result.json"));
  EXPECT_EQ(result["study"]["model"]["package_paths"],
            nlohmann::json::array({(dir_ / "pk").string()}));
  // A study's own relative package path ("pk", its folder's) is recorded resolved, so the
  // result file opens again from another working folder, where "pk" would name nothing (the
  // app's File ▸ Open and `export` read it the same way).
  const fs::path own = studyCopy(dir_, "cad10", [&](nlohmann::json& j) {
    j["model"]["urdf"] = "cad10.urdf";
    j["model"]["package_paths"] = nlohmann::json::array({"pk"});
    j["solver"]["max_evaluations"] = 2;
  });
  ASSERT_EQ(run("optimize --quiet --out res2 --study " + own.filename().string()).status, 1);
  fs::create_directories(dir_ / "elsewhere");
  const CliRun reopened =
      runProgram("cd elsewhere && " + quoted(GAITSTUDIO_CLI) +
                 " export ../res2/result.json --rate 100 --steps 2 --out t.csv");
  EXPECT_EQ(reopened.status, 0) << reopened.err;
  EXPECT_EQ(reopened.err.find("not found"), std::string::npos) << reopened.err;
  EXPECT_TRUE(fs::exists(dir_ / "elsewhere" / "t.csv"));
}

// --- init: a study for any robot -------------------------------------------------------------

/// The sections of a study that init scales (everything but the model's paths).
nlohmann::json settingsOf(const nlohmann::json& study) {
  nlohmann::json j;
  for (const char* k :
       {"timing", "contact", "geometry", "solver", "speed", "joints", "initial_guess"})
    j[k] = study[k];
  j["stance_sole"] = study["model"]["stance_sole"];
  return j;
}

TEST_F(Cli, InitScalesThePaperStudyToTheRobot) {
  // SPEJBL gets the paper's study back; atlas10, cad10 and valkyrie35 the bundled studies
  // that OwnRobotSolve solves to converged, mirror-symmetric gaits.
  const std::vector<std::pair<std::string, std::string>> robots = {
      {spejblUrdf(), "spejbl-paper"},
      {humanoidsDir() + "/atlas10_description/urdf/atlas10.urdf", "atlas10"},
      {humanoidsDir() + "/cad10_description/urdf/cad10.urdf", "cad10"},
      {humanoidsDir() + "/valkyrie35_description/urdf/valkyrie35.urdf", "valkyrie35"}};
  for (const auto& [urdf, bundled] : robots) {
    const std::string out = bundled + "-init.json";
    const CliRun r = run("init --urdf " + quoted(urdf) + " --out " + out);
    ASSERT_EQ(r.status, 0) << bundled << ": " << r.err;
    EXPECT_NE(r.out.find("study defaults, scaled from the paper's SPEJBL study by the leg length"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("T_s "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(") in '"), std::string::npos)
        << r.out;  // each leg joint's axis in the trunk frame
    EXPECT_NE(r.out.find("next: gaitstudio-cli optimize --study " + out), std::string::npos)
        << r.out;
    const nlohmann::json written = nlohmann::json::parse(slurp(dir_ / out));
    const nlohmann::json expected = nlohmann::json::parse(
        slurp(std::string(GAITSTUDIO_RESOURCES_DIR) + "/studies/" + bundled + ".json"));
    EXPECT_EQ(settingsOf(written), settingsOf(expected)) << bundled << "\n" << written.dump(1);
    if (expected["model"].contains("locked_joints")) {
      EXPECT_EQ(written["model"]["locked_joints"], expected["model"]["locked_joints"]) << bundled;
    }
    // The URDF path is relative to the study's folder, and the study loads from anywhere.
    EXPECT_EQ((dir_ / written["model"]["urdf"].get<std::string>()).lexically_normal(),
              fs::path(urdf).lexically_normal());
    const CliRun again = run("inspect --study " + quoted((dir_ / out).string()));
    EXPECT_EQ(again.status, 0) << again.err;
  }
  // The locked joints are written at the postures used, for the user to edit.
  const nlohmann::json a = nlohmann::json::parse(slurp(dir_ / "atlas10-init.json"));
  EXPECT_EQ(a["model"]["locked_joints"].size(), 11u);
  EXPECT_EQ(a["model"]["locked_joints"]["waist_yaw"], 0.0);
  // The 35 kg robot: T_s and lengths scaled by L = 0.75 m (3.125 x SPEJBL's).
  const CliRun v =
      run("init --urdf " + quoted(humanoidsDir() + "/valkyrie35_description/urdf/valkyrie35.urdf"));
  ASSERT_EQ(v.status, 0) << v.err;
  const nlohmann::json vs =
      nlohmann::json::parse(slurp(dir_ / "valkyrie35.json"));             // named after the robot
  EXPECT_DOUBLE_EQ(vs["timing"]["step_duration_s"].get<double>(), 1.03);  // 0.58 s x sqrt(3.125)
  EXPECT_DOUBLE_EQ(vs["geometry"]["max_hip_ankle_distance_m"].get<double>(),
                   0.735);  // 0.235 m x 3.125
  EXPECT_DOUBLE_EQ(vs["geometry"]["swing_clearance_m"].get<double>(), 0.031);
  EXPECT_DOUBLE_EQ(vs["contact"]["sole_length_m"].get<double>(),
                   0.25);  // the four spheres' footprint
  EXPECT_DOUBLE_EQ(vs["contact"]["sole_width_m"].get<double>(), 0.14);
  EXPECT_TRUE(vs["model"]["locked_joints"].contains("leftGripperFinger"));
  EXPECT_FALSE(vs["model"]["locked_joints"].contains(
      "leftGripperFingerMimic"));  // a mimic follows its leader
}

TEST_F(Cli, InitWithPlaceholderLimitsWritesTheStudyAndExitsOne) {
  (void)atlasPackage(
      dir_, replaceAll(slurp(humanoidsDir() + "/atlas10_description/urdf/atlas10.urdf"),
                       "velocity=\"10\" effort=\"40\"", "velocity=\"10\" effort=\"10000\""));
  const CliRun r = run("init --urdf atlas10_description/urdf/atlas10.urdf --out placeholder.json");
  EXPECT_EQ(r.status, 1) << r.err;
  ASSERT_TRUE(fs::exists(dir_ / "placeholder.json"));
  EXPECT_NE(r.out.find("not ready to solve: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("set $.joints.r_knee.effort_Nm"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("set $.joints.l_knee.effort_Nm"), std::string::npos) << r.out;
  // The study is refused by a solve until the user sets them.
  const CliRun o = run("optimize --quiet --out res --study placeholder.json");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("effort limit 10000 N m looks like a placeholder"), std::string::npos)
      << o.err;
}

TEST_F(Cli, InitRefusesBadInputAndWritesNothing) {
  EXPECT_EQ(run("init").status, 2);
  EXPECT_EQ(run("init --urdf").status, 2);
  EXPECT_EQ(run("init --urdf x.urdf --bogus").status, 2);
  const CliRun missing = run("init --urdf /nonexistent.urdf --out s.json");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("/nonexistent.urdf"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(dir_ / "s.json"));
  // A robot that is not a biped: the analysis's message, nothing written.
  std::string five = slurp(humanoidsDir() + "/atlas10_description/urdf/atlas10.urdf");
  five.replace(five.find("<joint name=\"r_knee\" type=\"revolute\">"), 35,
               "<joint name=\"r_knee\" type=\"fixed\">   ");
  spit(dir_ / "five.urdf", five);
  const CliRun f = run("init --urdf five.urdf --out s.json");
  EXPECT_EQ(f.status, 2);
  EXPECT_NE(f.err.find("has 5 moving joints"), std::string::npos) << f.err;
  EXPECT_FALSE(fs::exists(dir_ / "s.json"));
  // An existing study is not replaced without --force.
  spit(dir_ / "s.json", "my edits");
  const CliRun exists = run("init --urdf " + quoted(spejblUrdf()) + " --out s.json");
  EXPECT_EQ(exists.status, 2);
  EXPECT_NE(exists.err.find("s.json exists; init does not replace a study unless --force is given"),
            std::string::npos)
      << exists.err;
  EXPECT_EQ(slurp(dir_ / "s.json"), "my edits");
  EXPECT_EQ(run("init --force --urdf " + quoted(spejblUrdf()) + " --out s.json").status, 0);
  EXPECT_NE(slurp(dir_ / "s.json"), "my edits");
  // An output folder that cannot be written.
  const CliRun nowhere = run("init --urdf " + quoted(spejblUrdf()) + " --out /proc/s.json");
  EXPECT_EQ(nowhere.status, 2);
}

TEST_F(Cli, InitRecordsPackagePathsRelativeToTheStudy) {
  spit(dir_ / "cad10.urdf", slurp(humanoidsDir() + "/cad10_description/urdf/cad10.urdf"));
  fs::create_directories(dir_ / "studies");
  ::unsetenv("ROS_PACKAGE_PATH");
  const CliRun r = run("init --urdf cad10.urdf --package-path " + quoted(humanoidsDir()) +
                       " --out studies/cad10.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json s = nlohmann::json::parse(slurp(dir_ / "studies" / "cad10.json"));
  EXPECT_EQ(s["model"]["urdf"], "../cad10.urdf");
  ASSERT_EQ(s["model"]["package_paths"].size(), 1u);
  EXPECT_EQ(
      (dir_ / "studies" / s["model"]["package_paths"][0].get<std::string>()).lexically_normal(),
      fs::path(humanoidsDir()).lexically_normal());
  // Without the package path the mesh feet are not found; the written study carries it.
  EXPECT_EQ(run("init --urdf cad10.urdf --out other.json").status, 2);
  EXPECT_EQ(run("inspect --study studies/cad10.json").status, 0);
}

TEST_F(Cli, InitLeavesOutJointsThatCannotBeLocked) {
  // A floating joint below the trunk (an IMU on a six-dof mount) is held at its origin: the
  // study init writes must not name it in model.locked_joints, or it would never load.
  (void)atlasPackage(dir_,
                     replaceAll(slurp(humanoidsDir() + "/atlas10_description/urdf/atlas10.urdf"),
                                "<joint name=\"imu_joint\" type=\"fixed\">",
                                "<joint name=\"imu_joint\" type=\"floating\">"));
  const CliRun r = run("init --urdf atlas10_description/urdf/atlas10.urdf --out imu.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json s = nlohmann::json::parse(slurp(dir_ / "imu.json"));
  EXPECT_FALSE(s["model"]["locked_joints"].contains("imu_joint")) << s.dump(1);
  EXPECT_TRUE(s["model"]["locked_joints"].contains("waist_yaw"));
  EXPECT_EQ(run("inspect --study imu.json").status, 0);
}

}  // namespace
}  // namespace gs::test
