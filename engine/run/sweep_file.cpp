#include "run/sweep_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "io/study.hpp"
#include "io/text_file.hpp"
#include "optim/limits.hpp"
#include "run/result.hpp"
#include "run/worker_pool.hpp"

namespace gs {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

std::string fixed(double x, int digits) {
  if (!std::isfinite(x)) return "";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}
/// Speeds come from FROM + i STEP: 12 digits show them as typed (0.3, not 0.29999999999999999).
std::string g12(double x) {
  return csvNumber(x, 12);
}

OpenedSweep readSweep(const std::string& path) {
  const std::string text = readTextFile(path, 64, "sweep");
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw std::invalid_argument(path + ": not valid JSON (" + e.what() + ")");
  }
  auto fail = [&](const std::string& key, const std::string& what) {
    throw std::invalid_argument(path + ": " + key + ": " + what);
  };
  if (!j.is_object() || j.value("format", json()) != "gaitstudio.sweep")
    fail("$.format", "expected \"gaitstudio.sweep\"");
  if (j.value("version", json()) != 1) fail("$.version", "expected 1");
  if (!j.contains("points") || !j["points"].is_array()) fail("$.points", "missing (an array)");
  auto number = [](const json& v) {
    return v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN();
  };
  OpenedSweep out;
  out.study_path = j.value("study", std::string());
  const fs::path dir = fs::path(path).has_parent_path() ? fs::path(path).parent_path() : ".";
  std::string first_base;
  for (std::size_t i = 0; i < j["points"].size(); ++i) {
    const json& p = j["points"][i];
    const std::string key = "$.points[" + std::to_string(i) + "]";
    if (!p.is_object() || !p.contains("speed_mps") || !p["speed_mps"].is_number())
      fail(key + ".speed_mps", "missing (a number)");
    SweepPoint point;
    point.speed_mps = p["speed_mps"].get<double>();
    point.feasible = p.value("feasible", false);
    const std::string file = p.value("result_file", std::string());
    if (!file.empty()) {
      if (fs::path(file).has_parent_path() || file == "." || file == "..")
        fail(key + ".result_file", "'" + file + "' is not a file name in the sweep's folder");
      OpenedResult r = openResultFile((dir / file).string());
      // One base study for all: the points may differ only in their imposed speed (the
      // app evaluates every point with the first one's model and layout).
      Study base = r.prepared->study();
      base.problem.imposed_speed_mps = 0.0;
      const std::string base_json = studyToJson(base);
      if (!out.prepared) {
        out.prepared = r.prepared;
        first_base = base_json;
      } else if (base_json != first_base) {
        fail(key + ".result_file", "'" + file +
                                       "' was solved for another study than the sweep's "
                                       "first point (more than the imposed speed differs)");
      }
      point.result = std::move(r.result);
    } else {
      const std::string status = p.value("status", std::string());
      point.result.status = SolveStatus::Failed;
      for (SolveStatus st :
           {SolveStatus::Converged, SolveStatus::Infeasible, SolveStatus::IterationLimit,
            SolveStatus::Cancelled, SolveStatus::Failed}) {
        if (status == toString(st)) point.result.status = st;
      }
      point.result.message = "no point could be evaluated (no result file)";
    }
    const std::string phase = p.value("phase", std::string("grid"));
    if (phase == "grid") {
      out.result.points.push_back(std::move(point));
    } else if (phase == "refine") {
      out.result.refinement.push_back(std::move(point));
    } else {
      fail(key + ".phase", "'" + phase + "': expected \"grid\" or \"refine\"");
    }
  }
  if (out.result.points.empty()) fail("$.points", "no grid point");
  out.result.largest_feasible_speed_mps = number(j.value("largest_feasible_speed_mps", json()));
  out.result.smallest_infeasible_speed_mps =
      number(j.value("smallest_infeasible_speed_mps", json()));
  out.result.rounds = j.value("rounds", json()).is_number_integer() ? j["rounds"].get<int>() : 0;
  out.result.solves = j.value("solves", json()).is_number_integer() ? j["solves"].get<int>() : 0;
  out.result.evaluations =
      j.value("evaluations", json()).is_number_integer() ? j["evaluations"].get<long>() : 0;
  out.result.wall_time_s = std::isfinite(number(j.value("wall_time_s", json())))
                               ? number(j.value("wall_time_s", json()))
                               : 0.0;
  out.result.cancelled = j.value("cancelled", false);
  return out;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> sweepFiles(const PreparedStudy& prepared,
                                                            const SweepResult& sw,
                                                            const std::string& study_path,
                                                            int jobs) {
  std::vector<std::pair<std::string, std::string>> files;
  std::ostringstream csv;
  csv << "speed_mps,status,cost_J,half_step_length_m,max_constraint_violation,feasible,phase,round,"
         "warm_from_speed_mps,iterations,evaluations,wall_time_s,result_file\n";
  json summary;
  summary["format"] = "gaitstudio.sweep";
  summary["version"] = 1;
  std::error_code ec;
  summary["study"] = fs::absolute(study_path, ec).lexically_normal().string();
  // Grid points: result-v<speed>.json with 4 decimals, or as many as the grid step needs to
  // tell its speeds apart; refinement solves: result-refine<k>-v<speed>.json with 8 decimals.
  // Names never collide (writeFilesAtomically refuses duplicate targets anyway).
  const double step = sw.points.size() > 1 ? sw.points[1].speed_mps - sw.points[0].speed_mps : 1.0;
  const int decimals = std::max(4, static_cast<int>(std::ceil(-std::log10(step) + 1e-9)) + 1);
  // Each point's file name (in order: refinement files are numbered), then its result file
  // and limit, built on `jobs` threads (each a re-evaluation and 0.6 MB of JSON), then the
  // table and the summary in order.
  struct Entry {
    const SweepPoint* point;
    const char* phase;
    std::string file;  // empty: the point has no gait to write
    std::string text;
    json limit = nullptr;  // what limits the point most: the first of its result's limits
  };
  std::vector<Entry> entries;
  int refine_k = 0;
  auto add = [&](const SweepPoint& p, const char* phase) {
    const bool have = !p.result.evaluation.step.t_s.empty();
    const bool grid = std::string(phase) == "grid";
    std::string file = !have  ? ""
                       : grid ? "result-v" + fixed(p.speed_mps, decimals) + ".json"
                              : "result-refine" + std::to_string(refine_k) + "-v" +
                                    fixed(p.speed_mps, 8) + ".json";
    if (!grid) ++refine_k;
    entries.push_back({&p, phase, std::move(file), {}, nullptr});
  };
  for (const SweepPoint& p : sw.points) add(p, "grid");
  for (const SweepPoint& p : sw.refinement) add(p, "refine");
  parallelFor(static_cast<int>(entries.size()), std::max(1, jobs), [&](int i) {
    Entry& e = entries[static_cast<size_t>(i)];
    if (e.file.empty()) return;
    const auto at_speed = prepared.withImposedSpeed(e.point->speed_mps);
    e.text = resultToJson(*at_speed, e.point->result);
    const std::vector<LimitingGroup> g = limitsOfSolve(*at_speed, e.point->result);
    if (!g.empty()) e.limit = describeLimit(g[0]);
  });
  for (Entry& e : entries) {
    const SweepPoint& p = *e.point;
    const GaitEvaluation& ev = p.result.evaluation;
    const bool have = !e.file.empty();
    csv << g12(p.speed_mps) << ',' << toString(p.result.status) << ','
        << (have ? csvNumber(ev.cost_J) : "") << ','
        << (have ? csvNumber(ev.step.half_step_length_m) : "") << ','
        << (have ? csvNumber(ev.maxViolation()) : "") << ',' << (p.feasible ? "true" : "false")
        << ',' << e.phase << ',' << p.round << ',' << g12(p.warm_from_speed_mps) << ','
        << p.result.iterations << ',' << p.result.evaluations << ','
        << csvNumber(p.result.wall_time_s) << ',' << e.file << '\n';
    if (have) files.push_back({e.file, std::move(e.text)});
    summary["points"].push_back({{"speed_mps", p.speed_mps},
                                 {"phase", e.phase},
                                 {"status", toString(p.result.status)},
                                 {"feasible", p.feasible},
                                 {"cost_J", have ? json(ev.cost_J) : json(nullptr)},
                                 {"limit", e.limit},
                                 {"result_file", e.file}});
  }
  auto numOrNull = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  summary["largest_feasible_speed_mps"] = numOrNull(sw.largest_feasible_speed_mps);
  summary["smallest_infeasible_speed_mps"] = numOrNull(sw.smallest_infeasible_speed_mps);
  summary["rounds"] = sw.rounds;
  summary["solves"] = sw.solves;
  summary["evaluations"] = sw.evaluations;
  summary["jobs"] = jobs;
  summary["wall_time_s"] = sw.wall_time_s;
  summary["cancelled"] = sw.cancelled;
  files.push_back({"sweep.csv", csv.str()});
  files.push_back({"sweep.json", summary.dump(1) + "\n"});
  return files;
}

OpenedSweep openSweepFile(const std::string& path) {
  try {
    return readSweep(path);
  } catch (const json::exception& e) {  // a key of the wrong type
    throw std::invalid_argument(path + ": a value of the wrong type (" + e.what() + ")");
  }
}

}  // namespace gs
