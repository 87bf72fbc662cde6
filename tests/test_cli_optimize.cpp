// gaitstudio-cli optimize and sweep, run as a user would: the paper study converges and its
// result files hold what docs/file-formats.md promises; a warm start from that result
// finishes at once; every bad study is refused with its key path, exit 2, and nothing
// written; an interrupted run keeps its result; a sweep gives the same answer on 1 and 2
// threads.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "run/prepared_study.hpp"
#include "run/result.hpp"
#include "run/sweep_file.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

class CliOptimize : public CliTest {
 protected:
  /// The paper study with the URDF path made absolute, so the copy can live anywhere.
  json paperStudy() {
    json j = json::parse(slurp(paperStudyPath()));
    j["model"]["urdf"] = spejblUrdf();
    return j;
  }
  std::string writeStudy(const std::string& name, const json& j) {
    spit(dir_ / name, j.dump(2));
    return (dir_ / name).string();
  }
  /// Names in the scratch folder other than the study files and the captured output.
  std::vector<std::string> written() {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string n = e.path().filename().string();
      if (n != ".out" && n != ".err" && e.path().extension() != ".json" &&
          e.path().extension() != ".urdf" && n != "meshes") {
        names.push_back(n);
      }
    }
    return names;
  }
};

/// Every number in a JSON array of arrays, row by row.
std::vector<std::vector<double>> matrix(const json& a) {
  std::vector<std::vector<double>> m;
  for (const json& row : a) {
    m.emplace_back();
    for (const json& x : row) m.back().push_back(x.is_null() ? std::nan("") : x.get<double>());
  }
  return m;
}

TEST_F(CliOptimize, PaperStudyConvergesAndWritesTheResultFiles) {
  const CliRun r = run("optimize --out res");  // the default study is the paper's
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("converged"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("wrote 2 files to res:\n  result.json samples.csv\n"), std::string::npos)
      << r.out;
  // No bare "nan" / "inf" (issue #15): a non-finite iteration says what it is.
  EXPECT_FALSE(std::regex_search(r.out, std::regex(R"(\b(nan|inf)\b)"))) << r.out;
  if (r.out.find("not finite") != std::string::npos) {
    EXPECT_NE(r.out.find("the solver stepped back"), std::string::npos) << r.out;
  }
  ASSERT_TRUE(fs::exists(dir_ / "res" / "result.json"));
  const json j = json::parse(slurp(dir_ / "res" / "result.json"));

  // The public contract of docs/file-formats.md.
  EXPECT_EQ(j["format"], "gaitstudio.result");
  EXPECT_EQ(j["version"], 1);
  const json& m = j["model"];
  EXPECT_TRUE(fs::path(m["urdf"].get<std::string>()).is_absolute());
  EXPECT_EQ(fs::path(m["urdf"].get<std::string>()), fs::path(spejblUrdf()).lexically_normal());
  EXPECT_NEAR(m["total_mass_kg"].get<double>(), 2.11, 1e-12);
  EXPECT_EQ(m["gravity_mps2"], 9.81);
  EXPECT_EQ(m["stance_sole"], "r_sole");
  EXPECT_EQ(m["swing_sole"], "l_sole");
  ASSERT_EQ(m["joints"].size(), 12u);
  EXPECT_EQ(m["joints"][0], "r_ankle_roll");
  EXPECT_EQ(m["joints"][11], "l_ankle_roll");
  EXPECT_EQ(j["study"]["contact"],
            json({{"friction_coefficient", 0.7}, {"sole_length_m", 0.18}, {"sole_width_m", 0.11}}));
  EXPECT_EQ(j["study"]["timing"]["step_duration_s"], 0.58);

  const json& s = j["solution"];
  EXPECT_EQ(s["status"], "converged");
  for (const char* k :
       {"cost_J", "half_step_length_m", "speed_mps", "wall_time_s", "max_constraint_violation"}) {
    EXPECT_TRUE(s[k].is_number()) << k;
  }
  EXPECT_GT(s["iterations"].get<int>(), 0);
  EXPECT_GE(s["evaluations"].get<int>(), s["iterations"].get<int>());
  EXPECT_EQ(s["restarts"].get<int>(), 0);  // the paper study converges in one SLSQP run
  EXPECT_NEAR(s["speed_mps"].get<double>(), s["half_step_length_m"].get<double>() / 0.58, 1e-15);
  EXPECT_LE(s["max_constraint_violation"].get<double>(), 1e-6);
  EXPECT_EQ(s["parameters"].size(), 43u);
  ASSERT_FALSE(s["active_constraints"].empty());

  const json& sm = j["samples"];
  const auto t = sm["t_s"].get<std::vector<double>>();
  ASSERT_EQ(t.size(), 50u);
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_NEAR(t.back(), 0.58, 1e-15);
  const std::pair<const char*, size_t> widths[] = {
      {"q_rad", 12},         {"qd_radps", 12},        {"qdd_radps2", 12}, {"torque_Nm", 12},
      {"ground_force_N", 3}, {"ground_moment_Nm", 3}, {"cop_m", 2}};
  for (const auto& [key, width] : widths) {
    const auto a = matrix(sm[key]);
    ASSERT_EQ(a.size(), 50u) << key;
    for (const auto& row : a) ASSERT_EQ(row.size(), width) << key;
  }
  // The CoP inside the sole rectangle (−L ≤ x ≤ 0, |y| ≤ l/2) at every sample, and equal to
  // (−M_y, M_x) / F_z of the recorded wrench.
  const auto cop = matrix(sm["cop_m"]), f = matrix(sm["ground_force_N"]),
             mo = matrix(sm["ground_moment_Nm"]);
  for (size_t k = 0; k < 50; ++k) {
    EXPECT_LE(cop[k][0], 1e-6);
    EXPECT_GE(cop[k][0], -0.18 - 1e-6);
    EXPECT_LE(std::abs(cop[k][1]), 0.055 + 1e-6);
    EXPECT_NEAR(cop[k][0], -mo[k][1] / f[k][2], 1e-12);
    EXPECT_NEAR(cop[k][1], mo[k][0] / f[k][2], 1e-12);
  }
  // Impact block: qd− is qd(T_s); E qd+ is the next half step's qd(0).
  const json& im = j["impact"];
  const auto qd = matrix(sm["qd_radps"]);
  EXPECT_EQ(im["qd_minus_radps"].get<std::vector<double>>(), qd.back());
  const auto next = im["qd_plus_exchanged_radps"].get<std::vector<double>>();
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(next[i], qd.front()[i], 1e-9) << i;
  EXPECT_EQ(im["qd_plus_radps"].size(), 12u);
  EXPECT_EQ(im["stance_foot_twist_plus"].size(), 6u);
  EXPECT_EQ(im["impulse_N_s"].size(), 3u);
  EXPECT_EQ(im["impulse_moment_N_m_s"].size(), 3u);
  EXPECT_GT(im["impulse_N_s"][2].get<double>(), 0.0);  // the ground pushes the landing foot up

  // Every constraint with name, value, bound and a margin that agrees with them; the
  // active ones are those at their bound.
  ASSERT_EQ(j["constraints"].size(), 3051u);
  std::set<std::string> active;
  for (const json& c : j["constraints"]) {
    const double v = c["value"], b = c["bound"], mg = c["margin"];
    const std::string sense = c["sense"];
    EXPECT_DOUBLE_EQ(mg, sense == "at_most"    ? b - v
                         : sense == "at_least" ? v - b
                                               : -std::abs(v - b))
        << c["name"];
    EXPECT_GE(mg, -1e-6) << c["name"];
    if (mg <= 1e-6) active.insert(c["name"].get<std::string>());
  }
  EXPECT_EQ(active, s["active_constraints"].get<std::set<std::string>>());
  // What limits it: every active row in one group, each group's line printed (up to 12).
  int grouped = 0;
  ASSERT_FALSE(s["limits"].empty());
  for (const json& g : s["limits"]) {
    grouped += g["rows_binding"].get<int>() + g["rows_violated"].get<int>();
    EXPECT_EQ(g["rows_violated"], 0) << g;
    EXPECT_FALSE(g["unit"].get<std::string>().empty()) << g;
  }
  EXPECT_EQ(grouped, static_cast<int>(active.size()));
  EXPECT_NE(r.out.find("what limits it ("), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  " + s["limits"][0]["text"].get<std::string>() + "\n"), std::string::npos)
      << r.out;

  // samples.csv: a header naming every column with its unit, then one row per sample that
  // repeats result.json's numbers exactly.
  std::istringstream csv(slurp(dir_ / "res" / "samples.csv"));
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t_s,q_r_ankle_roll_rad,", 0), 0u) << header;
  for (const char* col : {"qd_l_knee_radps", "qdd_r_hip_yaw_radps2", "torque_l_ankle_roll_Nm",
                          "ground_force_z_N", "ground_moment_x_Nm", "cop_x_m", "cop_y_m"}) {
    EXPECT_NE(header.find(col), std::string::npos) << col;
  }
  int rows = 0;
  while (std::getline(csv, line)) {
    std::vector<double> v;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 1u + 4 * 12 + 3 + 3 + 2);
    EXPECT_EQ(v[0], t[rows]);
    EXPECT_EQ(v[1 + 12 + 2], qd[rows][2]);  // qd of the stance knee
    EXPECT_EQ(v[49 + 2], f[rows][2]);
    ++rows;
  }
  EXPECT_EQ(rows, 50);

  // A warm start from this result is already at the optimum: SLSQP (starting again from an
  // identity Hessian) only confirms it, in fewer iterations than the cold start.
  const CliRun w = run("optimize --out warm --warm-start res/result.json");
  ASSERT_EQ(w.status, 0) << w.err << w.out;
  const json k = json::parse(slurp(dir_ / "warm" / "result.json"));
  EXPECT_LT(k["solution"]["iterations"].get<int>(), s["iterations"].get<int>());
  EXPECT_NEAR(k["solution"]["cost_J"].get<double>(), s["cost_J"].get<double>(),
              1e-6 * s["cost_J"].get<double>());
}

TEST_F(CliOptimize, BadStudiesAreRefusedWithTheirKeyAndWriteNothing) {
  // An earlier result in the output folder must survive every refusal untouched.
  fs::create_directories(dir_ / "keep");
  spit(dir_ / "keep" / "result.json", "earlier result");

  struct Case {
    const char* what;
    std::function<void(json&)> edit;
    std::string expect;  // in the message
  };
  const std::vector<Case> cases = {
      {"negative friction", [](json& j) { j["contact"]["friction_coefficient"] = -0.7; },
       "$.contact.friction_coefficient"},
      {"zero friction", [](json& j) { j["contact"]["friction_coefficient"] = 0; },
       "$.contact.friction_coefficient"},
      {"empty foot", [](json& j) { j["contact"]["sole_length_m"] = 0; }, "$.contact.sole_length_m"},
      {"negative sole width", [](json& j) { j["contact"]["sole_width_m"] = -0.1; },
       "$.contact.sole_width_m"},
      {"T_s = 0", [](json& j) { j["timing"]["step_duration_s"] = 0; }, "$.timing.step_duration_s"},
      {"T_s < 0", [](json& j) { j["timing"]["step_duration_s"] = -0.58; },
       "$.timing.step_duration_s"},
      {"lower > upper",
       [](json& j) {
         j["joints"]["r_knee"] = {{"lower_rad", 1.0}, {"upper_rad", 0.5}};
       },
       "$.joints.r_knee"},
      {"override of an unknown joint",
       [](json& j) {
         j["joints"]["r_elbow"] = {{"effort_Nm", 1.0}};
       },
       "$.joints.r_elbow"},
      {"unknown key", [](json& j) { j["contact"]["frictoin"] = 0.7; }, "$.contact.frictoin"},
      {"wrong type", [](json& j) { j["timing"]["segments"] = "3"; }, "$.timing.segments"},
      {"unknown sole", [](json& j) { j["model"]["stance_sole"] = "m_sole"; }, "m_sole"},
      {"initial guess of the wrong size",
       [](json& j) {
         j["initial_guess"] = {0.1, 0.2};
       },
       "$.initial_guess"},
      {"missing URDF", [](json& j) { j["model"]["urdf"] = "nowhere/robot.urdf"; },
       "nowhere/robot.urdf"},
      {"wrong format", [](json& j) { j["format"] = "gaitstudio.result"; }, "$.format"},
  };
  for (const Case& c : cases) {
    json j = paperStudy();
    c.edit(j);
    const std::string study = writeStudy("bad.json", j);
    for (const char* cmd :
         {"optimize --out keep --study ", "sweep --speeds 0.2:0.3:0.1 --out keep --study "}) {
      const CliRun r = run(cmd + quoted(study));
      EXPECT_EQ(r.status, 2) << c.what << ": " << r.err << r.out;
      ASSERT_FALSE(r.err.empty()) << c.what;
      EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << c.what << ": more than one line: " << r.err;
      EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.what << ": " << r.err;
      EXPECT_EQ(written(), std::vector<std::string>{"keep"}) << c.what;
      EXPECT_EQ(slurp(dir_ / "keep" / "result.json"), "earlier result") << c.what;
      EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "keep"), fs::directory_iterator()), 1)
          << c.what;
    }
  }

  // Texts that are not studies: NaN (not JSON), a truncated file, a folder, no file at all.
  spit(dir_ / "nan.json",
       std::string(slurp(paperStudyPath())).replace(slurp(paperStudyPath()).find("0.7"), 3, "NaN"));
  spit(dir_ / "truncated.json", slurp(paperStudyPath()).substr(0, 100));
  fs::create_directories(dir_ / "folder.json");
  for (const char* study : {"nan.json", "truncated.json", "folder.json", "absent.json"}) {
    const CliRun r = run(std::string("optimize --out keep --study ") + study);
    EXPECT_EQ(r.status, 2) << study;
    EXPECT_NE(r.err.find(study), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
    EXPECT_EQ(slurp(dir_ / "keep" / "result.json"), "earlier result");
  }
  fs::remove_all(dir_ / "folder.json");

  // A model that is not a 12-joint biped (the right ankle roll made fixed: a 5-joint leg), a
  // malformed URDF, and a missing mesh.
  fs::copy(fs::path(spejblUrdf()).parent_path() / "meshes", dir_ / "meshes",
           fs::copy_options::recursive);
  std::string urdf = slurp(spejblUrdf());
  const std::string rev = "<joint name=\"r_ankle_roll\" type=\"revolute\">";
  std::string five = urdf;
  five.replace(five.find(rev), rev.size(), "<joint name=\"r_ankle_roll\" type=\"fixed\">");
  spit(dir_ / "five.urdf", five);
  spit(dir_ / "truncated.urdf", urdf.substr(0, 3000));
  spit(dir_ / "nomesh.urdf", urdf);
  // (A missing visual mesh is only a warning since issue #13: CliOptimize.AMissingMesh….)
  const std::vector<std::pair<std::string, std::string>> models = {
      {"five.urdf", "has 5 moving joints"}, {"truncated.urdf", "malformed XML"}};
  for (const auto& [file, expect] : models) {
    json j = paperStudy();
    j["model"]["urdf"] = file;  // relative to the study file's folder
    const CliRun r = run("optimize --out keep --study " + quoted(writeStudy("model.json", j)));
    EXPECT_EQ(r.status, 2) << file << ": " << r.err;
    EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
    EXPECT_EQ(slurp(dir_ / "keep" / "result.json"), "earlier result");
  }

  // A missing visual mesh: a warning naming the link and the file, and the solve runs.
  fs::remove(dir_ / "meshes" / "torso.stl");
  {
    json j = paperStudy();
    j["model"]["urdf"] = "nomesh.urdf";
    j["timing"]["samples"] = 12;
    j["solver"]["max_evaluations"] = 5;
    const CliRun r =
        run("optimize --quiet --out nomesh-out --study " + quoted(writeStudy("nomesh.json", j)));
    EXPECT_NE(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("gaitstudio-cli: warning: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("link 'torso'"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("torso.stl"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::exists(dir_ / "nomesh-out" / "result.json"));
    fs::remove_all(dir_ / "nomesh-out");  // the checks below are about what bad input writes
  }

  // A warm start that is not a result of this study.
  spit(dir_ / "garbage.json",
       "{\"format\": \"gaitstudio.result\", \"version\": 1, \"solution\": {\"parameters\": [1, "
       "2]}}");
  const CliRun g = run("optimize --out keep --warm-start garbage.json");
  EXPECT_EQ(g.status, 2);
  EXPECT_NE(g.err.find("garbage.json"), std::string::npos) << g.err;
  EXPECT_EQ(slurp(dir_ / "keep" / "result.json"), "earlier result");

  // An output folder that cannot be made (below a file) is refused before the solve.
  const CliRun o = run("optimize --out keep/result.json/sub");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("is not a folder"), std::string::npos) << o.err;
  EXPECT_EQ(slurp(dir_ / "keep" / "result.json"), "earlier result");

  // Usage mistakes.
  for (const char* args :
       {"optimize --bogus", "optimize --study", "sweep", "sweep --speeds 0.3:0.2:0.1",
        "sweep --speeds 0.1:0.2:0", "sweep --speeds a:b:c", "sweep --speeds 0.1:0.2:0.1 --jobs 0",
        "sweep --speeds -0.1:0.2:0.1", "sweep --speeds 0.1:0.2:0.1 --refine-points 0",
        "sweep --speeds 0.1:0.2:0.1 --refine-points"}) {
    const CliRun r = run(args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << args << ": " << r.err;
  }
  EXPECT_EQ(written(), std::vector<std::string>{"keep"});
}

TEST_F(CliOptimize, AnInterruptedRunKeepsItsResult) {
  // SIGINT once the solve has printed its fifth iteration (the whole solve takes well under a
  // second, so a fixed delay would race it): the run stops at its next evaluation, writes its
  // point marked cancelled, and exits 1.
  const std::string cmd =
      "cd " + quoted(dir_.string()) + " && (" + quoted(GAITSTUDIO_CLI) +
      " optimize --out res >.out 2>.err & pid=$!; i=0; "
      "until grep -qE '^ +5 ' .out || [ $i -ge 1000 ]; do sleep 0.005; i=$((i+1)); done; "
      "kill -INT $pid; wait $pid)";
  const int raw = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 1) << slurp(dir_ / ".err");
  const json j = json::parse(slurp(dir_ / "res" / "result.json"));
  EXPECT_EQ(j["solution"]["status"], "cancelled");
  EXPECT_LT(j["solution"]["wall_time_s"].get<double>(), 1.5);
  EXPECT_GE(j["solution"]["iterations"].get<int>(), 5);
  EXPECT_TRUE(fs::exists(dir_ / "res" / "samples.csv"));
}

TEST_F(CliOptimize, SweepIsTheSameOnOneAndTwoThreads) {
  json j = paperStudy();
  j["timing"]["samples"] = 30;  // a coarser grid keeps the test short
  const std::string study = quoted(writeStudy("coarse.json", j));
  const CliRun a =
      run("sweep --speeds 0.28:0.32:0.02 --refine 0 --jobs 1 --quiet --out one --study " + study);
  ASSERT_EQ(a.status, 0) << a.err << a.out;
  const CliRun b =
      run("sweep --speeds 0.28:0.32:0.02 --refine 0 --jobs 2 --quiet --out two --study " + study);
  ASSERT_EQ(b.status, 0) << b.err << b.out;
  // Identical but for the wall times.
  auto strip = [](const std::string& csv) {
    std::string out;
    std::istringstream in(csv);
    std::string line;
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::istringstream c(line);
      std::string cell;
      while (std::getline(c, cell, ',')) cells.push_back(cell);
      cells.erase(cells.begin() + 11);  // wall_time_s
      for (const auto& x : cells) out += x + ",";
      out += "\n";
    }
    return out;
  };
  const std::string one = slurp(dir_ / "one" / "sweep.csv");
  EXPECT_EQ(strip(one), strip(slurp(dir_ / "two" / "sweep.csv")));
  EXPECT_EQ(
      one.substr(0, one.find('\n')),
      "speed_mps,status,cost_J,half_step_length_m,max_constraint_violation,feasible,phase,round,"
      "warm_from_speed_mps,iterations,evaluations,wall_time_s,result_file");
  const json summary = json::parse(slurp(dir_ / "two" / "sweep.json"));
  ASSERT_EQ(summary["points"].size(), 3u);
  for (const json& p : summary["points"]) {
    ASSERT_EQ(p["status"], "converged") << p;
    const json r = json::parse(slurp(dir_ / "two" / p["result_file"].get<std::string>()));
    EXPECT_EQ(r["format"], "gaitstudio.result");
    EXPECT_NEAR(r["solution"]["speed_mps"].get<double>(), p["speed_mps"].get<double>(), 1e-6);
    EXPECT_EQ(r["study"]["speed"]["imposed_mps"], p["speed_mps"]);
    ASSERT_FALSE(r["solution"]["limits"].empty());
    EXPECT_EQ(p["limit"], r["solution"]["limits"][0]["text"]) << "the point's first limit";
  }
  EXPECT_NEAR(summary["largest_feasible_speed_mps"].get<double>(), 0.32, 1e-12);
  // The last lines name every file written: sweep.csv, sweep.json and the result files.
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "two")) {
    ++files;
    EXPECT_NE(b.out.find(" " + e.path().filename().string()), std::string::npos) << b.out;
  }
  EXPECT_EQ(files, 5u);
  EXPECT_NE(b.out.find("wrote 5 files to two:"), std::string::npos) << b.out;
  // An option given twice: the last one counts; --jobs 002 is 2 (base 10).
  const CliRun c =
      run("sweep --speeds 0.28:0.32:0.02 --refine 0 --jobs 1 --jobs 002 --quiet --out "
          "three --out two-again --study " +
          study);
  ASSERT_EQ(c.status, 0) << c.err << c.out;
  EXPECT_EQ(json::parse(slurp(dir_ / "two-again" / "sweep.json"))["jobs"], 2);
  EXPECT_FALSE(fs::exists(dir_ / "three"));
}

// The robot-ready export (issue #15 item 6) from both ends: optimize --export-rate writes
// trajectory.csv beside the result files, and export writes it from a result file without
// solving; the same gait gives the same rows, in degrees when asked. Bad options exit 2
// before any solve and write nothing.
TEST_F(CliOptimize, TrajectoryExportFromOptimizeAndFromAResultFile) {
  json j = paperStudy();
  j["timing"]["samples"] = 30;
  j["solver"]["max_evaluations"] = 8;  // any gait will do: the export walks what it is given
  const std::string study = quoted(writeStudy("coarse.json", j));
  const CliRun r = run("optimize --quiet --out res --export-rate 100 --steps 4 --study " + study);
  ASSERT_LE(r.status, 1) << r.err << r.out;
  EXPECT_NE(r.out.find("wrote 3 files to res:\n  result.json samples.csv trajectory.csv\n"),
            std::string::npos)
      << r.out;
  const std::string from_optimize = slurp(dir_ / "res" / "trajectory.csv");
  std::istringstream in(from_optimize);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("t_s,step,stance_sole,q_r_hip_yaw_rad,", 0), 0u) << header;
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(line);
  ASSERT_EQ(rows.size(), 4u * 58u + 1u);  // 4 steps of 0.58 s at 100 Hz, both ends
  EXPECT_EQ(rows[58].rfind("0.58,1,l_sole,", 0), 0u) << rows[58];

  // export: the same rows from the result file, and a degrees file beside it.
  const CliRun e = run("export res/result.json --rate 100 --steps 4 --out again.csv");
  ASSERT_EQ(e.status, 0) << e.err << e.out;
  EXPECT_NE(e.out.find("again.csv"), std::string::npos) << e.out;
  // The same rows: the result file re-evaluated (its double-support IK from a cold start
  // rather than the solve's warm one, so equal to the IK's tolerance, not bit for bit).
  const std::string again = slurp(dir_ / "again.csv");
  std::istringstream ain(again);
  std::string aheader;
  std::getline(ain, aheader);
  EXPECT_EQ(aheader, header);
  std::size_t k = 0;
  double worst = 0.0;
  for (std::string line; std::getline(ain, line) && k < rows.size(); ++k) {
    std::istringstream x(line), y(rows[k]);
    std::string fx, fy;
    for (int c = 0; std::getline(x, fx, ',') && std::getline(y, fy, ','); ++c) {
      if (c < 3) {
        EXPECT_EQ(fx, fy) << "row " << k << " column " << c;
      } else {
        worst = std::max(worst, std::abs(std::stod(fx) - std::stod(fy)));
      }
    }
  }
  EXPECT_EQ(k, rows.size());
  EXPECT_LT(worst, 1e-8);
  const CliRun d = run("export res/result.json --degrees --rate 100 --steps 1");
  ASSERT_EQ(d.status, 0) << d.err << d.out;
  std::istringstream din(slurp(dir_ / "res" / "trajectory.csv"));
  std::getline(din, header);
  EXPECT_NE(header.find("q_r_knee_deg,"), std::string::npos) << header;
  std::size_t drows = 0;
  for (std::string line; std::getline(din, line);) ++drows;
  EXPECT_EQ(drows, 59u);

  // Refused in words, exit 2, before any solve, nothing written.
  const std::pair<std::string, const char*> refused[] = {
      {"optimize --out no1 --export-rate 0 --study " + study, "the export rate must be"},
      {"optimize --out no2 --export-rate 1e9 --study " + study, "at most 100000 Hz"},
      {"optimize --out no3 --steps 3 --study " + study, "--steps requires --export-rate"},
      {"optimize --out no4 --export-rate 100 --steps 0 --study " + study, "--steps"},
      {"export res/result.json --rate -5 --out no5.csv", "the export rate must be"},
      {"export res/result.json --rate 100000 --steps 1000 --out no6.csv",
       "lower the rate or the steps"},
      {"export missing.json --out no7.csv", "missing.json: no such result file"},
      {"export res/result.json --out res/result.json", "is the result file itself"}};
  for (const auto& [bad, says] : refused) {
    const CliRun b = run(bad);
    EXPECT_EQ(b.status, 2) << bad << "\n" << b.out << b.err;
    EXPECT_EQ(b.err.find('\n'), b.err.size() - 1) << bad << ": one line\n" << b.err;
    EXPECT_NE(b.err.find(says), std::string::npos) << bad << "\n" << b.err;
  }
  for (const char* n : {"no1", "no2", "no3", "no4", "no5.csv", "no6.csv", "no7.csv"})
    EXPECT_FALSE(fs::exists(dir_ / n)) << n;
  EXPECT_EQ(slurp(dir_ / "res" / "result.json").rfind("{", 0), 0u);  // still the result file
  // A folder that does not exist yet is made, as optimize's --out is.
  const CliRun deep = run("export res/result.json --rate 50 --steps 1 --out new/dir/t.csv");
  ASSERT_EQ(deep.status, 0) << deep.err << deep.out;
  EXPECT_TRUE(fs::exists(dir_ / "new" / "dir" / "t.csv"));
  EXPECT_NE(deep.out.find("base pose of link 'base_link'"), std::string::npos) << deep.out;
}

// The app's File ▸ Open reads the CLI's files back: a result file becomes the solve it was
// (same parameters, J and status; re-evaluated), a sweep file the sweep it was; broken ones
// are refused naming the file and the key.
TEST_F(CliOptimize, ResultAndSweepFilesReadBackAsTheSolvesTheyWere) {
  json j = paperStudy();
  j["timing"]["samples"] = 30;
  const std::string study = quoted(writeStudy("coarse.json", j));
  const CliRun r =
      run("sweep --speeds 0.28:0.30:0.02 --refine 0 --jobs 2 --quiet --out sw --study " + study);
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  const json written = json::parse(slurp(dir_ / "sw" / "sweep.json"));
  const OpenedSweep sweep = openSweepFile((dir_ / "sw" / "sweep.json").string());
  ASSERT_TRUE(sweep.prepared);
  ASSERT_EQ(sweep.result.points.size(), 2u);
  EXPECT_TRUE(sweep.result.refinement.empty());
  for (std::size_t i = 0; i < 2; ++i) {
    const json& w = written["points"][i];
    const SweepPoint& p = sweep.result.points[i];
    EXPECT_EQ(p.speed_mps, w["speed_mps"].get<double>());
    EXPECT_EQ(p.feasible, w["feasible"].get<bool>());
    EXPECT_EQ(toString(p.result.status), w["status"].get<std::string>());
    EXPECT_NEAR(p.result.evaluation.cost_J, w["cost_J"].get<double>(),
                1e-9 * std::abs(w["cost_J"].get<double>()));
    // The result file alone gives the same solve, with its own study at that speed.
    const json rf = json::parse(slurp(dir_ / "sw" / w["result_file"].get<std::string>()));
    const OpenedResult one =
        openResultFile((dir_ / "sw" / w["result_file"].get<std::string>()).string());
    EXPECT_EQ(one.prepared->study().problem.imposed_speed_mps, p.speed_mps);
    EXPECT_EQ(one.result.iterations, rf["solution"]["iterations"].get<int>());
    EXPECT_EQ(one.result.evaluations, rf["solution"]["evaluations"].get<int>());
    EXPECT_EQ(rf["solution"]["solver"], "sqp");
    EXPECT_EQ(one.result.algorithm, SolverAlgorithm::Sqp);
    ASSERT_EQ(one.result.P.size(), static_cast<Eigen::Index>(rf["solution"]["parameters"].size()));
    for (Eigen::Index k = 0; k < one.result.P.size(); ++k)
      EXPECT_EQ(one.result.P[k], rf["solution"]["parameters"][static_cast<std::size_t>(k)]);
    EXPECT_NEAR(one.result.evaluation.cost_J, rf["solution"]["cost_J"].get<double>(),
                1e-9 * std::abs(rf["solution"]["cost_J"].get<double>()));
  }
  EXPECT_EQ(sweep.result.largest_feasible_speed_mps,
            written["largest_feasible_speed_mps"].get<double>());

  // Broken files: the file and the key are named.
  const std::string result0 =
      slurp(dir_ / "sw" / written["points"][0]["result_file"].get<std::string>());
  {  // A file from before solution.solver existed was solved by SLSQP, the default then.
    json old = json::parse(result0);
    old["solution"].erase("solver");
    spit(dir_ / "sw" / "old.json", old.dump());
    EXPECT_EQ(openResultFile((dir_ / "sw" / "old.json").string()).result.algorithm,
              SolverAlgorithm::Slsqp);
  }
  auto refused = [&](const std::string& name, const std::string& text, const std::string& what,
                     bool is_sweep) {
    spit(dir_ / "sw" / name, text);
    try {
      if (is_sweep)
        (void)openSweepFile((dir_ / "sw" / name).string());
      else
        (void)openResultFile((dir_ / "sw" / name).string());
      ADD_FAILURE() << name << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  json bad = json::parse(result0);
  bad["solution"]["status"] = "brilliant";
  refused("bad-status.json", bad.dump(), "$.solution.status", false);
  bad = json::parse(result0);
  bad.erase("study");
  refused("no-study.json", bad.dump(), "$.study", false);
  bad = json::parse(result0);
  bad["model"]["urdf"] = (dir_ / "gone.urdf").string();
  refused("gone-model.json", bad.dump(), "gone.urdf", false);
  bad = json::parse(result0);
  bad["solution"]["message"] = 7;
  refused("wrong-type.json", bad.dump(), "wrong type", false);
  refused("not-json.json", "{", "not valid JSON", false);
  json sw = written;
  sw["points"][0]["result_file"] = "../elsewhere.json";
  refused("escape-sweep.json", sw.dump(), "$.points[0].result_file", true);
  sw = written;
  sw["points"][1]["phase"] = "later";
  refused("phase-sweep.json", sw.dump(), "$.points[1].phase", true);
  // A point solved for another study (another friction coefficient) than the first.
  json other =
      json::parse(slurp(dir_ / "sw" / written["points"][1]["result_file"].get<std::string>()));
  other["study"]["contact"]["friction_coefficient"] = 0.5;
  spit(dir_ / "sw" / "other-study.json", other.dump());
  sw = written;
  sw["points"][1]["result_file"] = "other-study.json";
  refused("mixed-sweep.json", sw.dump(), "$.points[1].result_file", true);
  sw = written;
  sw["format"] = "gaitstudio.result";
  refused("format-sweep.json", sw.dump(), "$.format", true);
}

TEST_F(CliOptimize, HostileNumbersAreRefusedWithTheirKeyAndWriteNothing) {
  fs::create_directories(dir_ / "keep");
  spit(dir_ / "keep" / "result.json", "earlier result");
  // Values JSON can hold, and texts it cannot (NaN, infinities, numbers beyond a double).
  struct Case {
    const char* key;     // JSON pointer
    const char* raw;     // put verbatim
    const char* expect;  // in the message
  };
  const Case cases[] = {
      {"/timing/step_duration_s", "1e9", "$.timing.step_duration_s: 1e+09 is out of range"},
      {"/timing/step_duration_s", "0.001", "$.timing.step_duration_s: 0.001 is out of range"},
      {"/timing/samples", "100000000", "$.timing.samples: 100000000 is out of range"},
      {"/timing/samples", "9223372036854775808",
       "$.timing.samples: 9223372036854775808 is out of range"},
      {"/timing/samples", "3.5", "$.timing.samples: expected an integer, found 3.5"},
      {"/timing/samples", "501",
       "$.timing.samples: 501 samples with 3 segments (43 parameters) is too large"},
      {"/timing/segments", "10001", "$.timing.segments: 10001 is out of range"},
      {"/contact/friction_coefficient", "NaN", "$.contact.friction_coefficient: not valid JSON"},
      {"/contact/sole_width_m", "-1e999", "$.contact.sole_width_m: not valid JSON"},
      {"/geometry/min_normal_force_N", "Infinity", "$.geometry.min_normal_force_N: not valid JSON"},
      {"/solver/max_evaluations", "1e300", "$.solver.max_evaluations: 1e+300 is out of range"},
  };
  for (const Case& c : cases) {
    json j = paperStudy();
    j[json::json_pointer(c.key)] = "@VALUE@";
    std::string text = j.dump(2);
    text.replace(text.find("\"@VALUE@\""), 9, c.raw);
    spit(dir_ / "hostile.json", text);
    for (const char* cmd : {"optimize --out keep --study hostile.json",
                            "sweep --speeds 0.2:0.3:0.1 --out keep --study hostile.json"}) {
      const auto t0 = std::chrono::steady_clock::now();
      const CliRun r = run(cmd);
      EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0)
          << c.key;
      EXPECT_EQ(r.status, 2) << c.key << " = " << c.raw << ": " << r.err << r.out;
      EXPECT_NE(r.err.find("hostile.json: " + std::string(c.expect)), std::string::npos) << r.err;
      EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
      EXPECT_EQ(written(), std::vector<std::string>{"keep"}) << c.key;
      EXPECT_EQ(slurp(dir_ / "keep" / "result.json"), "earlier result");
    }
  }
}

TEST_F(CliOptimize, SolverTroubleExitsOneAndWritesNothingOrAFailedResult) {
  // 1. Feet of 1e-30 kg (both: the model must stay symmetric): accepted by the loader, but the
  //    impact's inertia matrix is singular. Exit 1, the reason on stderr, nothing written.
  fs::copy(fs::path(spejblUrdf()).parent_path() / "meshes", dir_ / "meshes",
           fs::copy_options::recursive);
  std::string urdf = slurp(spejblUrdf());
  auto feet = [&](const std::string& mass) {
    std::string u = urdf;
    for (const char* foot : {"<link name=\"r_foot\">", "<link name=\"l_foot\">"}) {
      const size_t at = u.find("<mass value=\"0.3\"/>", u.find(foot));
      u.replace(at, 19, "<mass value=\"" + mass + "\"/>");
      const size_t i = u.find("<inertia ", at);
      u.replace(
          i, u.find("/>", i) + 2 - i,
          "<inertia ixx=\"1e-40\" ixy=\"0\" ixz=\"0\" iyy=\"1e-40\" iyz=\"0\" izz=\"1e-40\"/>");
    }
    return u;
  };
  spit(dir_ / "light.urdf", feet("1e-30"));
  spit(dir_ / "massless.urdf", feet("0"));
  json j = paperStudy();
  j["model"]["urdf"] = "light.urdf";
  writeStudy("light.json", j);
  const CliRun a = run("optimize --out res --study light.json");
  EXPECT_EQ(a.status, 1) << a.err << a.out;
  EXPECT_NE(a.err.find("failed: the starting point cannot be evaluated: impact at touchdown: the "
                       "inertia matrix D"),
            std::string::npos)
      << a.err;
  EXPECT_NE(a.err.find("joint 'l_ankle_roll'"), std::string::npos) << a.err;
  EXPECT_FALSE(fs::exists(dir_ / "res"));
  // Massless feet are bad input: exit 2, naming the link.
  j["model"]["urdf"] = "massless.urdf";
  writeStudy("massless.json", j);
  const CliRun b = run("optimize --out res --study massless.json");
  EXPECT_EQ(b.status, 2) << b.err;
  EXPECT_NE(b.err.find("link 'l_foot': mass 0 kg"), std::string::npos) << b.err;
  EXPECT_FALSE(fs::exists(dir_ / "res"));

  // 2. An initial guess whose double-support pose no leg reaches: optimize exits 1 and writes
  //    nothing; a sweep exits 1 and writes its table, every speed failed, no result files.
  const auto prepared = PreparedStudy::loadFile(paperStudyPath());
  Eigen::VectorXd P = prepared->startingPoint();
  const ParameterBounds bounds = defaultParameterBounds(prepared->chain(), prepared->problem());
  const Eigen::Index o = P.size() - 7;
  P[o] = bounds.lower[o];
  P[o + 1] = bounds.upper[o + 1];
  P[o + 3] = bounds.upper[o + 3];
  P[o + 5] = bounds.upper[o + 5];
  j = paperStudy();
  j["initial_guess"] = std::vector<double>(P.data(), P.data() + P.size());
  writeStudy("unreachable.json", j);
  const CliRun c = run("optimize --out res --study unreachable.json");
  EXPECT_EQ(c.status, 1) << c.err << c.out;
  EXPECT_NE(
      c.err.find("failed: the starting point cannot be evaluated: double-support pose unreachable"),
      std::string::npos)
      << c.err;
  EXPECT_FALSE(fs::exists(dir_ / "res"));
  const CliRun d = run("sweep --speeds 0.2:0.3:0.1 --quiet --out sw --study unreachable.json");
  EXPECT_EQ(d.status, 1) << d.err << d.out;
  const std::string csv = slurp(dir_ / "sw" / "sweep.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3) << csv;
  EXPECT_EQ(csv.find("converged"), std::string::npos) << csv;
  EXPECT_NE(csv.find("0.2,failed,"), std::string::npos) << csv;
  const json summary = json::parse(slurp(dir_ / "sw" / "sweep.json"));
  for (const json& p : summary["points"]) {
    EXPECT_EQ(p["status"], "failed");
    EXPECT_EQ(p["result_file"], "");
  }
  EXPECT_TRUE(summary["largest_feasible_speed_mps"].is_null());
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "sw"), fs::directory_iterator()), 2);
}

}  // namespace
}  // namespace gs::test
