// Design maps (issue #16, parts 1 and 2): a setting by its key, the grid, the schedule (a 1-D
// map of the imposed speed is the speed sweep; a 2-D map does not depend on the threads), the
// files, and the CLI's `map` with its bad input.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "run/design_map.hpp"
#include "run/map_file.hpp"
#include "run/prepared_study.hpp"
#include "run/sweep.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

using json = nlohmann::json;

std::unique_ptr<PreparedStudy> paper() {
  return PreparedStudy::loadFile(paperStudyPath());
}

TEST(DesignMap, AxesAreParsedAndBadOnesRefusedInWords) {
  const MapAxis a = parseMapAxis("contact.sole_length_m=0.14:0.2:0.02");
  EXPECT_EQ(a.key, "contact.sole_length_m");
  ASSERT_EQ(a.values.size(), 4u);
  EXPECT_DOUBLE_EQ(a.values[3], 0.2);
  EXPECT_EQ(parseMapAxis("joints.*.velocity_radps=4").values, std::vector<double>{4.0});
  EXPECT_NE(
      refusal([] { parseMapAxis("contact.sole_length_m"); }).find("expected KEY=FROM:TO:STEP"),
      std::string::npos);
  EXPECT_NE(refusal([] { parseMapAxis("k=0.2:0.1:0.01"); }).find("TO must be >= FROM"),
            std::string::npos);
  EXPECT_NE(refusal([] { parseMapAxis("k=0.1:0.2:0"); }).find("STEP must be > 0"),
            std::string::npos);
  EXPECT_NE(refusal([] { parseMapAxis("k=0.1:x:0.1"); }).find("'x' is not a number"),
            std::string::npos);
  EXPECT_NE(refusal([] { parseMapAxis("k=0:1000:0.5"); }).find("more than 1000 values"),
            std::string::npos);
}

TEST(DesignMap, ASettingIsSetByItsKeyAndCheckedAsTheStudyFileIs) {
  const auto p = paper();
  const StanceChain& chain = p->chain();
  const Study& base = p->study();
  EXPECT_EQ(
      studyWithSetting(base, chain, "contact.sole_length_m", 0.2).problem.contact.sole_length_m,
      0.2);
  EXPECT_EQ(studyWithSetting(base, chain, "speed.imposed_mps", 0.3).problem.imposed_speed_mps, 0.3);
  EXPECT_EQ(studyWithSetting(base, chain, "timing.segments", 4).problem.timing.segments, 4);
  const Study all = studyWithSetting(base, chain, "joints.*.velocity_radps", 4.5);
  ASSERT_EQ(all.joints.size(), 12u);
  for (const auto& [name, o] : all.joints) EXPECT_EQ(o.velocity_radps, 4.5) << name;
  EXPECT_EQ(
      studyWithSetting(base, chain, "joints.r_knee.effort_Nm", 1.5).joints.at("r_knee").effort_Nm,
      1.5);
  struct Bad {
    const char* key;
    double value;
    const char* expect;
  };
  for (const Bad& b : {
           Bad{"contact.sole_length_m", -0.1, "$.contact.sole_length_m: -0.1 is out of range"},
           Bad{"contact.nope", 1, "--vary contact.nope=1: not a setting of the study"},
           Bad{"format", 1, "not a numeric setting"},
           Bad{"solver", 1, "not a numeric setting"},
           Bad{"timing.segments", 2.5, "--vary timing.segments=2.5: expected an integer"},
           Bad{"joints.x_knee.effort_Nm", 1, "no joint 'x_knee' on the sole-to-sole chain"},
           Bad{"joints.*.stiffness", 1, "'stiffness' is not a joint setting"},
           Bad{"joints.*.velocity_radps", 0, "$.joints."},
       }) {
    const std::string msg = refusal([&] { studyWithSetting(base, chain, b.key, b.value); });
    EXPECT_NE(msg.find(b.expect), std::string::npos) << b.key << ": " << msg;
  }
  // The keys a map takes: the study file's numeric fields and the joints' limits.
  const std::vector<std::string> keys = mapKeys(*p);
  for (const char* k :
       {"timing.step_duration_s", "contact.sole_length_m", "speed.imposed_mps",
        "geometry.swing_clearance_m", "joints.*.velocity_radps", "joints.r_knee.effort_Nm"})
    EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
  EXPECT_EQ(std::find(keys.begin(), keys.end(), "version"), keys.end());
  // Every key takes the study's own value and changes nothing.
  const json file = json::parse(studyToJson(base));
  const JointLimitSet& lim = p->limits();
  for (const std::string& k : keys) {
    if (k.find('*') != std::string::npos) continue;
    double v = 0;
    if (k.rfind("joints.", 0) == 0) {
      const std::string rest = k.substr(7), joint = rest.substr(0, rest.find('.')),
                        field = rest.substr(rest.find('.') + 1);
      int i = 0;
      while (chain.joints()[static_cast<size_t>(i)].name != joint) ++i;
      v = field == "lower_rad"        ? lim.lower_rad[i]
          : field == "upper_rad"      ? lim.upper_rad[i]
          : field == "velocity_radps" ? lim.velocity_radps[i]
                                      : lim.effort_Nm[i];
    } else {
      const json leaf =
          file[json::json_pointer("/" + std::regex_replace(k, std::regex("\\."), "/"))];
      if (!leaf.is_number()) continue;  // speed.imposed_mps: null (free)
      v = leaf.get<double>();
    }
    Study same;
    ASSERT_NO_THROW(same = studyWithSetting(base, chain, k, v)) << k;
    EXPECT_EQ(same.limits(chain).velocity_radps, lim.velocity_radps) << k;
    if (k.rfind("joints.", 0) != 0) {
      EXPECT_EQ(studyToJson(same), studyToJson(base)) << k;
    }
  }
}

// Issue #16, part 6: a 1-D map over speed.imposed_mps is the speed sweep on the same grid (the
// same schedule, so the same solves, bit for bit).
TEST(DesignMap, AOneDimensionalMapOfTheSpeedIsTheSpeedSweep) {
  const auto p = paper();
  SweepSettings ss;
  ss.speeds_mps = {0.2, 0.25, 0.3};
  ss.refine_steps = 0;
  ss.jobs = 2;
  const SweepResult sw = runSpeedSweep(*p, ss);
  MapSettings ms;
  ms.axes = {{"speed.imposed_mps", ss.speeds_mps}};
  ms.jobs = 2;
  const MapResult m = runDesignMap(*p, ms);
  ASSERT_EQ(m.points.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    SCOPED_TRACE(k);
    EXPECT_TRUE(m.points[k].error.empty()) << m.points[k].error;
    EXPECT_EQ(m.points[k].solve.feasible, sw.points[k].feasible);
    EXPECT_EQ(m.points[k].solve.result.P, sw.points[k].result.P);
    EXPECT_EQ(m.points[k].solve.result.evaluation.cost_J, sw.points[k].result.evaluation.cost_J);
    EXPECT_EQ(m.points[k].solve.round, sw.points[k].round);
  }
  EXPECT_EQ(m.rounds, sw.rounds);
  EXPECT_EQ(m.solves, sw.solves);
}

// A 2-D map's answer does not depend on the thread count; a point the study refuses is that
// point's error, not the map's; the files hold every point, with units in the table's header.
TEST(DesignMap, ATwoDimensionalMapIsTheSameOnOneOrTwoThreadsAndItsFilesHoldEveryPoint) {
  const auto p = paper();
  MapSettings ms;
  ms.axes = {parseMapAxis("contact.sole_length_m=0.16:0.18:0.02"),
             parseMapAxis("joints.*.velocity_radps=4:5.24:1.24")};
  ms.jobs = 1;
  const MapResult a = runDesignMap(*p, ms);
  ms.jobs = 2;
  const MapResult b = runDesignMap(*p, ms);
  ASSERT_EQ(a.points.size(), 4u);
  for (size_t k = 0; k < 4; ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(a.points[k].values, b.points[k].values);
    EXPECT_EQ(a.points[k].solve.result.P, b.points[k].solve.result.P);
    EXPECT_EQ(a.points[k].solve.round, b.points[k].solve.round);
    EXPECT_EQ(a.points[k].solve.warm_from, b.points[k].solve.warm_from);
  }
  // The first axis varies fastest; each point's study has its own values.
  EXPECT_EQ(a.points[1].values, (std::vector<double>{0.18, 4.0}));
  EXPECT_EQ(a.prepared[1]->study().problem.contact.sole_length_m, 0.18);
  EXPECT_EQ(a.prepared[1]->limits().velocity_radps[3], 4.0);
  EXPECT_EQ(a.prepared[3]->limits().velocity_radps[3], 5.24);
  // The paper's optimum is the point (0.18, 5.24): the base study itself.
  EXPECT_TRUE(a.points[3].solve.feasible);
  EXPECT_NEAR(a.points[3].solve.result.evaluation.cost_J, 6.38535, 1e-4);

  const auto files = mapFiles(*p, a, paperStudyPath(), 2, true);
  std::map<std::string, std::string> by_name(files.begin(), files.end());
  ASSERT_TRUE(by_name.count("map.csv") && by_name.count("map.json"));
  EXPECT_TRUE(by_name.count("result-0.json") && by_name.count("result-3.json"));
  std::istringstream csv(by_name["map.csv"]);
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(
      header.rfind("contact.sole_length_m,joints.*.velocity_radps,status,feasible,cost_J_N2ms,", 0),
      0u)
      << header;
  EXPECT_NE(header.find("max_torque_fraction_r_knee"), std::string::npos);
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 4);
  const json j = json::parse(by_name["map.json"]);
  EXPECT_EQ(j["format"], "gaitstudio.map");
  EXPECT_EQ(j["axes"].size(), 2u);
  ASSERT_EQ(j["points"].size(), 4u);
  const json& p3 = j["points"][3];
  EXPECT_EQ(p3["status"], "converged");
  EXPECT_EQ(p3["solution"]["parameters"].size(), 43u);
  EXPECT_TRUE(p3["solution"].contains("active_constraints"));
  EXPECT_TRUE(p3["solution"].contains("limits"));
  EXPECT_GT(p3["joints"]["r_knee"]["max_rate_fraction"].get<double>(), 0.9);
  EXPECT_LE(p3["joints"]["r_knee"]["max_rate_fraction"].get<double>(), 1.0 + 1e-6);

  // The map read back (as the app opens it): every point's gait re-evaluated for its own
  // study from its parameters is the gait that was solved.
  const auto dir = std::filesystem::temp_directory_path() / "gaitstudio-map-reopen";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "map.json").string();
  { std::ofstream(path) << by_name["map.json"]; }
  const OpenedMap back = openMapFile(path);
  ASSERT_EQ(back.result.points.size(), 4u);
  EXPECT_EQ(back.result.axes[1].key, "joints.*.velocity_radps");
  EXPECT_EQ(back.study_path,
            std::filesystem::absolute(paperStudyPath()).lexically_normal().string());
  for (size_t k = 0; k < 4; ++k) {
    SCOPED_TRACE(k);
    const MapPoint& q = back.result.points[k];
    EXPECT_EQ(q.values, a.points[k].values);
    EXPECT_EQ(q.solve.feasible, a.points[k].solve.feasible);
    EXPECT_EQ(q.solve.result.status, a.points[k].solve.result.status);
    EXPECT_EQ(q.solve.result.P, a.points[k].solve.result.P);
    // Re-evaluated plainly where the solver's last evaluation had gradients and a warm start
    // for the double support: the same gait to rounding.
    const double J = a.points[k].solve.result.evaluation.cost_J;
    EXPECT_NEAR(q.solve.result.evaluation.cost_J, J, 1e-9 * J);
    ASSERT_TRUE(back.result.prepared[k]);
    EXPECT_EQ(back.result.prepared[k]->limits().velocity_radps[3],
              a.prepared[k]->limits().velocity_radps[3]);
  }
  // Refused in words: not a map, a shard's part, a point outside the grid.
  auto reopened = [&](const json& doc) {
    { std::ofstream(path) << doc.dump(); }
    return refusal([&] { openMapFile(path); });
  };
  EXPECT_NE(
      reopened(json{{"format", "gaitstudio.sweep"}}).find("$.format: expected \"gaitstudio.map\""),
      std::string::npos);
  json part = j;
  part["shard"] = {{"index", 0}, {"count", 2}};
  EXPECT_NE(reopened(part).find("one part of a map (a shard)"), std::string::npos);
  json outside = j;
  outside["points"][2]["index"] = {5, 0};
  EXPECT_NE(reopened(outside).find("$.points[2].index: outside the grid"), std::string::npos);
  std::filesystem::remove_all(dir);

  // A value the study refuses at one point: that point is not posed, the rest are solved.
  MapSettings bad;
  bad.axes = {{"contact.friction_coefficient", {0.7, 1e9}}};
  const MapResult c = runDesignMap(*p, bad);
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_TRUE(c.points[0].error.empty());
  EXPECT_NE(c.points[1].error.find("$.contact.friction_coefficient"), std::string::npos)
      << c.points[1].error;
  EXPECT_FALSE(c.prepared[1]);
}

// A study with its own initial guess, mapped over timing.segments: the points with another
// parameter count start from their own default start, and every point is solved.
TEST(DesignMap, APointWithAnotherParameterCountStartsFromItsDefaultStart) {
  const auto p = paper();
  Study s = p->study();
  const Eigen::VectorXd P0 = p->startingPoint();
  s.initial_guess = std::vector<double>(P0.data(), P0.data() + P0.size());
  const auto with_guess = p->withStudy(s);
  MapSettings ms;
  ms.axes = {{"timing.segments", {3, 4}}};
  ms.max_rounds = 1;
  const MapResult m = runDesignMap(*with_guess, ms);
  ASSERT_EQ(m.points.size(), 2u);
  for (const MapPoint& pt : m.points) {
    EXPECT_TRUE(pt.error.empty()) << pt.error;
    EXPECT_FALSE(pt.solve.result.evaluation.step.t_s.empty());
  }
  EXPECT_EQ(m.points[0].solve.result.P.size(), 43);
  EXPECT_EQ(m.points[1].solve.result.P.size(), 55);
  EXPECT_EQ(m.points[1].solve.warm_from, -1) << "a start of another size was used";
}

// The progress names each reported point's own study (the app's live cells read their limits
// from it), also for a shard, whose points are a slice of the grid; a point the study refuses
// is reported too, with no study.
TEST(DesignMap, TheProgressNamesEachPointsOwnStudyAlsoInAShard) {
  const auto p = paper();
  MapSettings ms;
  ms.axes = {parseMapAxis("contact.friction_coefficient=9:11:0.5")};  // 10.5 and 11 refused
  ms.max_rounds = 1;
  ms.shard = MapShard{1, 2};                    // points 2, 3, 4 of 0 … 4
  std::vector<std::pair<double, double>> seen;  // (the point's value, its study's value)
  int not_posed = 0;
  const MapResult m = runDesignMap(
      *p, ms, [&](const MapPoint& pt, bool, const char* phase, const PreparedStudy* study) {
        if (std::string(phase) == "not posed") {
          EXPECT_EQ(study, nullptr);
          ++not_posed;
          return;
        }
        ASSERT_NE(study, nullptr);
        seen.emplace_back(pt.values[0], study->study().problem.contact.friction_coefficient);
      });
  ASSERT_EQ(m.points.size(), 3u);
  EXPECT_EQ(not_posed, 2);
  ASSERT_FALSE(seen.empty());
  for (const auto& [value, studied] : seen) EXPECT_EQ(value, studied);
  EXPECT_EQ(seen.front().first, 10.0);
}

TEST(DesignMap, BadSettingsAreRefusedBeforeAnySolve) {
  const auto p = paper();
  auto refused = [&](MapSettings s) { return refusal([&] { (void)runDesignMap(*p, s); }); };
  EXPECT_NE(refused({}).find("one or two settings"), std::string::npos);
  MapSettings three;
  three.axes = {
      {"timing.samples", {30}}, {"timing.segments", {3}}, {"contact.sole_length_m", {0.18}}};
  EXPECT_NE(refused(three).find("one or two settings"), std::string::npos);
  MapSettings twice;
  twice.axes = {{"contact.sole_length_m", {0.18}}, {"contact.sole_length_m", {0.2}}};
  EXPECT_NE(refused(twice).find("given twice"), std::string::npos);
  MapSettings unknown;
  unknown.axes = {{"contact.colour", {1}}};
  EXPECT_NE(refused(unknown).find("not a setting of the study"), std::string::npos);
  MapSettings speed;
  speed.axes = {{"speed.imposed_mps", {0.2}}};
  speed.max_speed = true;
  speed.speed_sweep.speeds_mps = {0.1};
  EXPECT_NE(refused(speed).find("--max-speed with speed.imposed_mps"), std::string::npos);
  MapSettings no_speeds;
  no_speeds.axes = {{"contact.sole_length_m", {0.18}}};
  no_speeds.max_speed = true;
  EXPECT_NE(refused(no_speeds).find("the speed sweep has no speeds"), std::string::npos);
  MapSettings overlapping;
  overlapping.axes = {{"joints.*.effort_Nm", {2.0}}, {"joints.l_knee.effort_Nm", {2.0}}};
  EXPECT_NE(refused(overlapping).find("set the same limit"), std::string::npos);
}

class CliMap : public CliTest {};

TEST_F(CliMap, AMapIsWrittenAndBadInputExitsTwoWithNothingWritten) {
  const std::string study = quoted(paperStudyPath());
  CliRun r = run("map --study " + study +
                 " --vary contact.sole_length_m=0.16:0.18:0.02 --jobs 2 --out m --quiet");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("2 of 2 points feasible"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir_ / "m" / "map.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir_ / "m" / "map.json"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "m" / "result-0.json")) << "only with --results";
  const json j = json::parse(slurp(dir_ / "m" / "map.json"));
  EXPECT_EQ(j["points"].size(), 2u);

  r = run("map --study " + study + " --list-keys");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("joints.*.velocity_radps\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("contact.sole_length_m\n"), std::string::npos) << r.out;

  struct Bad {
    std::string args, expect;
  };
  for (const Bad& b : {
           Bad{"", "--vary KEY=FROM:TO:STEP is required"},
           Bad{"--vary contact.colour=1:2:1",
               "--vary contact.colour=1: not a setting of the study"},
           Bad{"--vary contact.sole_length_m=0.2:0.1:0.01", "TO must be >= FROM"},
           Bad{"--vary contact.sole_length_m=-1", "$.contact.sole_length_m: -1 is out of range"},
           Bad{"--vary a=1 --vary b=2 --vary c=3", "one or two settings"},
           Bad{"--vary contact.sole_length_m=0.18 --max-speed --max-speed-grid 0.5:0.1:0.1",
               "--max-speed-grid '0.5:0.1:0.1': TO must be >= FROM"},
           Bad{"--vary contact.sole_length_m=0.18 --jobs 0", "--jobs"},
           Bad{"--vary contact.sole_length_m=0.18 --max-speed-grid 0.1:0.5:0.1", "--max-speed"},
           Bad{"--vary joints.r_knee.velocity_radps=4 --vary joints.*.velocity_radps=3:5:1",
               "set the same limit"},
           Bad{"--vary contact.sole_length_m=0.1:0.2:0.0002 --vary "
               "timing.step_duration_s=0.4:0.8:0.01",
               "at most 10000"},
       }) {
    SCOPED_TRACE(b.args);
    r = run("map --study " + study + " --out bad " + b.args);
    EXPECT_EQ(r.status, 2) << r.out << r.err;
    EXPECT_NE(r.err.find(b.expect), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir_ / "bad"));
  }
}

}  // namespace
}  // namespace gs::test
