#include "run/map_file.hpp"

#include <algorithm>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "io/study.hpp"
#include "io/text_file.hpp"

namespace gs {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

std::optional<SolveStatus> statusFrom(const std::string& text) {
  for (SolveStatus st : {SolveStatus::Converged, SolveStatus::Infeasible,
                         SolveStatus::IterationLimit, SolveStatus::Cancelled, SolveStatus::Failed})
    if (text == toString(st)) return st;
  return std::nullopt;
}

double numberOr(const json& v, double otherwise) {
  return v.is_number() ? v.get<double>() : otherwise;
}

OpenedMap readMap(const std::string& path) {
  const std::string text = readTextFile(path, 512, "map");
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw std::invalid_argument(path + ": not valid JSON (" + e.what() + ")");
  }
  auto fail = [&](const std::string& key, const std::string& what) {
    throw std::invalid_argument(path + ": " + key + ": " + what);
  };
  if (!j.is_object() || j.value("format", json()) != "gaitstudio.map")
    fail("$.format", "expected \"gaitstudio.map\" (a map.json of gaitstudio-cli map)");
  if (j.value("version", json()) != 1) fail("$.version", "expected 1");
  if (j.contains("shard"))
    fail("$.shard",
         "this is one part of a map (a shard): join the parts with 'gaitstudio-cli "
         "merge' and open the merged map.json");
  if (!j.contains("base_study") || !j["base_study"].is_object())
    fail("$.base_study", "missing (the study the map varied)");
  if (!j.contains("axes") || !j["axes"].is_array() || j["axes"].empty() || j["axes"].size() > 2)
    fail("$.axes", "expected one or two axes");
  if (!j.contains("points") || !j["points"].is_array()) fail("$.points", "missing (an array)");

  OpenedMap out;
  out.study_path = j.value("study", std::string());
  const fs::path map_dir = fs::path(path).has_parent_path() ? fs::path(path).parent_path() : ".";
  const std::string study_dir = !out.study_path.empty() && fs::path(out.study_path).is_absolute()
                                    ? fs::path(out.study_path).parent_path().string()
                                    : map_dir.string();
  const Study base = parseStudy(j["base_study"].dump(), path + " ($.base_study)");
  try {
    out.prepared = PreparedStudy::prepare(base, study_dir);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path +
                                ": its base study cannot be prepared (its model is looked "
                                "for from " +
                                study_dir + "): " + e.what());
  }
  if (j.contains("merge") && j["merge"].is_object())
    out.merged_shards = j["merge"].value("shards", 0);

  MapResult& r = out.result;
  for (size_t a = 0; a < j["axes"].size(); ++a) {
    const json& ax = j["axes"][a];
    const std::string key = "$.axes[" + std::to_string(a) + "]";
    if (!ax.is_object() || !ax.contains("key") || !ax["key"].is_string() ||
        !ax.contains("values") || !ax["values"].is_array() || ax["values"].empty())
      fail(key, "expected {\"key\": …, \"values\": [...]}");
    r.axes.push_back({ax["key"].get<std::string>(), ax["values"].get<std::vector<double>>()});
  }
  if (j.contains("max_speed") && j["max_speed"].is_object()) {
    SweepSettings ss;
    ss.speeds_mps = j["max_speed"].value("speeds_mps", std::vector<double>{});
    ss.refine_steps = j["max_speed"].value("refine_steps", ss.refine_steps);
    ss.refine_points = j["max_speed"].value("refine_points", ss.refine_points);
    r.speed_sweep = ss;
  }
  const int n0 = static_cast<int>(r.axes[0].values.size());
  const int n1 = r.axes.size() > 1 ? static_cast<int>(r.axes[1].values.size()) : 1;
  const size_t K = static_cast<size_t>(n0) * static_cast<size_t>(n1);
  if (j["points"].size() != K)
    fail("$.points",
         std::to_string(j["points"].size()) + " points for a grid of " + std::to_string(K));
  r.points.resize(K);
  r.prepared.resize(K);
  std::vector<char> seen(K, 0);
  for (size_t i = 0; i < K; ++i) {
    const json& jp = j["points"][i];
    const std::string key = "$.points[" + std::to_string(i) + "]";
    if (!jp.is_object() || !jp.contains("index") || !jp["index"].is_array() ||
        jp["index"].size() != r.axes.size())
      fail(key + ".index", "expected one index per axis");
    const int i0 = jp["index"][0].get<int>(),
              i1 = r.axes.size() > 1 ? jp["index"][1].get<int>() : 0;
    if (i0 < 0 || i0 >= n0 || i1 < 0 || i1 >= n1) fail(key + ".index", "outside the grid");
    const size_t k = static_cast<size_t>(i0) + static_cast<size_t>(i1) * static_cast<size_t>(n0);
    if (seen[k]) fail(key + ".index", "a grid point given twice");
    seen[k] = 1;
    MapPoint& p = r.points[k];
    p.index = {i0};
    p.values = {r.axes[0].values[static_cast<size_t>(i0)]};
    if (r.axes.size() > 1) {
      p.index.push_back(i1);
      p.values.push_back(r.axes[1].values[static_cast<size_t>(i1)]);
    }
    p.error = jp.value("error", std::string());
    p.max_speed_error = jp.value("max_speed_error", std::string());
    p.solve.feasible = jp.value("feasible", false);
    p.solve.round = jp.value("round", 0);
    p.solve.warm_from = jp.value("warm_from_point", json()).is_number_integer()
                            ? jp["warm_from_point"].get<int>()
                            : -1;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    p.largest_feasible_speed_mps = numberOr(jp.value("largest_feasible_speed_mps", json()), nan);
    p.smallest_infeasible_speed_mps =
        numberOr(jp.value("smallest_infeasible_speed_mps", json()), nan);
    p.speed_sweep_solves = jp.value("speed_sweep_solves", 0);
    if (!jp.contains("solution") || !jp["solution"].is_object()) {
      p.solve.result.status =
          statusFrom(jp.value("status", std::string())).value_or(SolveStatus::Failed);
      if (p.error.empty()) p.error = "no gait in the map file";
      continue;
    }
    const json& sol = jp["solution"];
    // The point's study: the base study with the point's settings, as the map posed it.
    Study st = out.prepared->study();
    try {
      for (size_t a = 0; a < r.axes.size(); ++a)
        st = studyWithSetting(st, out.prepared->chain(), r.axes[a].key, p.values[a]);
      r.prepared[k] = out.prepared->withStudy(st);
    } catch (const std::invalid_argument& e) {
      fail(key, std::string("its settings cannot be posed: ") + e.what());
    }
    SolveResult& s = p.solve.result;
    const std::optional<SolveStatus> status = statusFrom(sol.value("status", std::string()));
    if (!status) fail(key + ".solution.status", "not a solve status");
    s.status = *status;
    s.message = sol.value("message", std::string());
    s.iterations = sol.value("iterations", 0);
    s.evaluations = sol.value("evaluations", 0);
    s.wall_time_s = numberOr(sol.value("wall_time_s", json()), 0.0);
    const json solver = sol.value("solver", json());
    s.algorithm = solver.is_string()
                      ? solverAlgorithmFromString(solver.get<std::string>()).value_or(s.algorithm)
                      : s.algorithm;
    if (!sol.contains("parameters") || !sol["parameters"].is_array())
      fail(key + ".solution.parameters", "missing (the gait's parameter vector)");
    const std::vector<double> P = sol["parameters"].get<std::vector<double>>();
    if (static_cast<int>(P.size()) != r.prepared[k]->parameterCount())
      fail(key + ".solution.parameters", std::to_string(P.size()) +
                                             " parameters; the point's study has " +
                                             std::to_string(r.prepared[k]->parameterCount()));
    s.P = Eigen::Map<const Eigen::VectorXd>(P.data(), static_cast<Eigen::Index>(P.size()));
    ChainData data;
    try {
      s.evaluation = r.prepared[k]->problem().evaluate(s.P, data);
    } catch (const std::exception& e) {
      fail(key + ".solution.parameters", std::string("cannot be evaluated: ") + e.what());
    }
  }
  out.jobs = std::max(1, j.value("jobs", 1));
  r.rounds = j.value("rounds", 0);
  r.solves = j.value("solves", 0);
  r.evaluations = j.value("evaluations", 0L);
  r.wall_time_s = numberOr(j.value("wall_time_s", json()), 0.0);
  r.cancelled = j.value("cancelled", false);
  return out;
}

}  // namespace

OpenedMap openMapFile(const std::string& path) {
  try {
    return readMap(path);
  } catch (const json::exception& e) {  // a key of the wrong type
    throw std::invalid_argument(path + ": a value of the wrong type (" + e.what() + ")");
  }
}

}  // namespace gs
