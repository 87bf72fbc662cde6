#include "run/sweep_file.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "run/result.hpp"

namespace gs {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

OpenedSweep readSweep(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw std::invalid_argument(
        path + (fs::exists(path, ec) ? ": not a regular file" : ": no such sweep file"));
  }
  if (fs::file_size(path, ec) > (64u << 20))
    throw std::invalid_argument(path + ": larger than 64 MiB");
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  json j;
  try {
    j = json::parse(text.str());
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
      if (!out.prepared) out.prepared = r.prepared;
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

OpenedSweep openSweepFile(const std::string& path) {
  try {
    return readSweep(path);
  } catch (const json::exception& e) {  // a key of the wrong type
    throw std::invalid_argument(path + ": a value of the wrong type (" + e.what() + ")");
  }
}

}  // namespace gs
