#include "run/map_shard.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "io/text_file.hpp"
#include "run/design_map.hpp"

namespace gs {

using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

// A part's map.json is held beside it, not in it: a struct with a json member has an implicit
// destructor that clang-tidy (bugprone-exception-escape) sees throwing, as json's may.
struct Part {
  std::string dir, json_path;
  const json* doc = nullptr;  // the parsed map.json
  [[nodiscard]] const json& j() const { return *doc; }
  std::string csv_header;
  std::vector<std::string> csv_rows;
  MapShard shard;
  int first = 0, end = 0;  // grid points [first, end)
};

std::string shardName(const MapShard& s) {
  return std::to_string(s.index) + "/" + std::to_string(s.count);
}

/// The lines of a CSV text, a quoted field's line breaks kept inside its line; the text ends
/// with a line break.
std::vector<std::string> csvLines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  bool quoted = false;
  for (char c : text) {
    if (c == '"') quoted = !quoted;
    if (c == '\n' && !quoted) {
      lines.push_back(line);
      line.clear();
    } else {
      line += c;
    }
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

int intAt(const json& j, const char* key, const std::string& file, const std::string& where) {
  if (!j.contains(key) || !j[key].is_number_integer())
    throw std::invalid_argument(file + ": " + where + "." + key + " is missing or not an integer");
  return j[key].get<int>();
}

/// Fills `p` and `doc`, its parsed map.json.
void readPart(const std::string& dir, Part& p, json& doc) {
  p.dir = dir;
  p.doc = &doc;
  p.json_path = (fs::path(dir) / "map.json").string();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw std::invalid_argument(dir + ": not a folder");
  if (!fs::exists(p.json_path, ec))
    throw std::invalid_argument(dir + ": no map.json (not a part that map --shard K/N wrote)");
  const std::string& file = p.json_path;
  const std::string text = readTextFile(file, 2048, "map");
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    throw std::invalid_argument(file + ": not JSON (" + e.what() + ")");
  }
  const json& j = doc;
  if (!j.is_object() || !j.contains("format") || j["format"] != "gaitstudio.map")
    throw std::invalid_argument(file + ": not a map file (its format is not gaitstudio.map)");
  if (!j.contains("version") || j["version"] != 1)
    throw std::invalid_argument(file + ": map file version " +
                                (j.contains("version") ? j["version"].dump() : "(none)") +
                                "; this merge reads version 1");
  if (!j.contains("shard"))
    throw std::invalid_argument(file + ": a whole map, not a part (written without --shard)");
  const json& s = j["shard"];
  if (!s.is_object()) throw std::invalid_argument(file + ": $.shard is not an object");
  p.shard.index = intAt(s, "index", file, "$.shard");
  p.shard.count = intAt(s, "count", file, "$.shard");
  (void)intAt(s, "grid_points", file, "$.shard");
  (void)intAt(s, "max_rounds", file, "$.shard");
  for (const char* key : {"axes", "points", "base_study", "joints"})
    if (!j.contains(key) || !(j[key].is_array() || j[key].is_object()))
      throw std::invalid_argument(file + ": $." + key + " is missing");
  for (const char* key : {"rounds", "solves", "evaluations", "jobs"})
    (void)intAt(j, key, file, "$");
  if (!j.contains("wall_time_s") || !j["wall_time_s"].is_number())
    throw std::invalid_argument(file + ": $.wall_time_s is missing or not a number");
  if (!j.contains("cancelled") || !j["cancelled"].is_boolean())
    throw std::invalid_argument(file + ": $.cancelled is missing or not true/false");

  const std::string csv_path = (fs::path(dir) / "map.csv").string();
  if (!fs::exists(csv_path, ec))
    throw std::invalid_argument(dir + ": no map.csv beside its map.json");
  std::vector<std::string> lines = csvLines(readTextFile(csv_path, 2048, "map table"));
  if (lines.empty()) throw std::invalid_argument(csv_path + ": empty (no header)");
  p.csv_header = lines.front();
  p.csv_rows.assign(lines.begin() + 1, lines.end());
  if (p.csv_rows.size() != j["points"].size())
    throw std::invalid_argument(csv_path + ": " + std::to_string(p.csv_rows.size()) +
                                " rows, but map.json has " + std::to_string(j["points"].size()) +
                                " points");
}

}  // namespace

MergedMap mergeMapParts(const std::vector<std::string>& dirs) {
  if (dirs.empty()) throw std::invalid_argument("merge: no part folders given");
  std::vector<Part> parts(dirs.size());
  std::vector<json> docs(
      dirs.size());  // the parts' map.json, where Part::doc points (never resized)
  for (size_t i = 0; i < dirs.size(); ++i) readPart(dirs[i], parts[i], docs[i]);

  // Every part of one map: the first part's settings.
  const Part& ref = parts.front();
  const json& r = ref.j();
  for (const Part& p : parts) {
    const json& j = p.j();
    const std::string& f = p.json_path;
    auto differs = [&](const char* key) {
      return j.contains(key) != r.contains(key) || (j.contains(key) && j[key] != r[key]);
    };
    auto refuse = [&](const std::string& what) {
      throw std::invalid_argument(f + ": " + what + " than " + ref.json_path);
    };
    if (differs("base_study")) refuse("another base study ($.base_study)");
    if (differs("joints")) refuse("another chain's joints ($.joints)");
    if (differs("axes")) refuse("other axes ($.axes: the --vary settings)");
    if (differs("max_speed")) refuse("other --max-speed settings ($.max_speed)");
    if (p.shard.count != ref.shard.count)
      refuse("shard " + shardName(p.shard) + ": another shard count");
    if (j["shard"]["max_rounds"] != r["shard"]["max_rounds"])
      refuse("another max_rounds ($.shard.max_rounds)");
  }

  // The grid, from the axes.
  const json& axes = r["axes"];
  if (axes.empty() || axes.size() > 2)
    throw std::invalid_argument(ref.json_path + ": $.axes has " + std::to_string(axes.size()) +
                                " axes (a map has one or two)");
  std::vector<int> n;
  for (const json& a : axes) {
    if (!a.is_object() || !a.contains("values") || !a["values"].is_array() || a["values"].empty())
      throw std::invalid_argument(ref.json_path + ": $.axes holds an axis without values");
    n.push_back(static_cast<int>(a["values"].size()));
  }
  const int n0 = n[0], n1 = n.size() == 2 ? n[1] : 1;
  const int grid = n0 * n1;
  const int N = ref.shard.count;

  // Each shard once, each holding the points the slicing rule gives it, each point's place.
  std::map<int, const Part*> by_index;
  for (Part& p : parts) {
    const std::string& f = p.json_path;
    if (p.j()["shard"]["grid_points"] != grid)
      throw std::invalid_argument(f + ": $.shard.grid_points is " +
                                  p.j()["shard"]["grid_points"].dump() + ", but its axes have " +
                                  std::to_string(grid) + " points");
    std::pair<int, int> range;
    try {
      range = shardPoints(grid, p.shard);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(f + ": " + e.what());
    }
    p.first = range.first;
    p.end = range.second;
    const auto [it, fresh] = by_index.emplace(p.shard.index, &p);
    if (!fresh)
      throw std::invalid_argument(f + ": shard " + shardName(p.shard) + " again (" +
                                  it->second->json_path + " is that shard too)");
    std::vector<int> expected;
    for (int k = p.first; k < p.end; ++k) expected.push_back(k);
    const json& held = p.j()["shard"]["points"];
    if (held != json(expected))
      throw std::invalid_argument(f + ": shard " + shardName(p.shard) + " should hold points " +
                                  std::to_string(p.first) + " to " + std::to_string(p.end - 1) +
                                  " of the " + std::to_string(grid) +
                                  " (the slicing rule), but $.shard.points is " + held.dump());
    const json& pts = p.j()["points"];
    if (pts.size() != expected.size())
      throw std::invalid_argument(f + ": $.points has " + std::to_string(pts.size()) +
                                  " points, but $.shard.points names " +
                                  std::to_string(expected.size()));
    for (size_t i = 0; i < pts.size(); ++i) {
      const int k = expected[i];
      json index = json::array({k % n0});
      if (n.size() == 2) index.push_back(k / n0);
      if (!pts[i].is_object() || !pts[i].contains("index") || pts[i]["index"] != index)
        throw std::invalid_argument(f + ": $.points[" + std::to_string(i) + "] is not grid point " +
                                    std::to_string(k) + " (its index should be " + index.dump() +
                                    ")");
    }
    if (p.csv_header != ref.csv_header)
      throw std::invalid_argument(p.dir + "/map.csv: another header than " + ref.dir + "/map.csv");
  }
  for (int k = 0; k < N; ++k) {
    if (by_index.count(k)) continue;
    std::string found;
    for (const auto& [i, p] : by_index) found += (found.empty() ? "" : ", ") + shardName(p->shard);
    throw std::invalid_argument("no part for shard " + shardName({k, N}) + " among the " +
                                std::to_string(parts.size()) + " folder" +
                                (parts.size() == 1 ? "" : "s") + " given (parts: " + found + ")");
  }

  // The merged files, in shard order (so in point order).
  MergedMap out;
  out.shards = N;
  out.points = grid;
  json m = by_index.at(0)->j();
  m.erase("shard");
  json points = json::array();
  json part_list = json::array();
  std::string csv = ref.csv_header + "\n";
  int rounds = 0, jobs = 0;
  long long solves = 0, evaluations = 0;
  double wall_time_s = 0;
  bool cancelled = false;
  std::vector<int> shard_of(static_cast<size_t>(grid));
  for (const auto& [index, p] : by_index) {
    const json& j = p->j();
    for (int k = p->first; k < p->end; ++k) shard_of[static_cast<size_t>(k)] = index;
    for (size_t i = 0; i < j["points"].size(); ++i) {
      const json& pt = j["points"][i];
      const int k = p->first + static_cast<int>(i);
      if (pt.contains("feasible") && pt["feasible"] == true) ++out.feasible_points;
      if (pt.contains("result_file") && pt["result_file"].is_string() &&
          !pt["result_file"].get<std::string>().empty()) {
        const std::string name = pt["result_file"].get<std::string>();
        if (name != "result-" + std::to_string(k) + ".json")
          throw std::invalid_argument(p->json_path + ": point " + std::to_string(k) +
                                      "'s result_file is '" + name + "', expected result-" +
                                      std::to_string(k) + ".json");
        out.files.push_back(
            {name, readTextFile((fs::path(p->dir) / name).string(), 2048, "result")});
      }
      points.push_back(pt);
    }
    for (const std::string& row : p->csv_rows) csv += row + "\n";
    rounds = std::max(rounds, j["rounds"].get<int>());
    jobs = std::max(jobs, j["jobs"].get<int>());
    solves += j["solves"].get<long long>();
    evaluations += j["evaluations"].get<long long>();
    wall_time_s = std::max(wall_time_s, j["wall_time_s"].get<double>());
    cancelled = cancelled || j["cancelled"].get<bool>();
    std::error_code ec;
    part_list.push_back({{"shard", index},
                         {"folder", fs::absolute(p->dir, ec).lexically_normal().string()},
                         {"first_point", p->first},
                         {"last_point", p->end - 1},
                         {"rounds", j["rounds"]},
                         {"solves", j["solves"]},
                         {"evaluations", j["evaluations"]},
                         {"jobs", j["jobs"]},
                         {"wall_time_s", j["wall_time_s"]},
                         {"cancelled", j["cancelled"]}});
  }
  json cross = json::array();
  for (int k = 0; k < grid; ++k) {
    std::vector<int> other;
    for (int nb : mapNeighbours(n0, n1, k))
      if (shard_of[static_cast<size_t>(nb)] != shard_of[static_cast<size_t>(k)])
        other.push_back(nb);
    if (other.empty()) continue;
    out.cross_shard_points.push_back(k);
    cross.push_back({{"point", k}, {"neighbours_in_other_shards", other}});
  }
  m["points"] = points;
  m["rounds"] = rounds;
  m["solves"] = solves;
  m["evaluations"] = evaluations;
  m["jobs"] = jobs;
  m["wall_time_s"] = wall_time_s;
  m["cancelled"] = cancelled;
  m["merge"] = {{"shards", N}, {"parts", part_list}, {"cross_shard_points", cross}};
  out.cancelled = cancelled;
  out.study = m.contains("study") && m["study"].is_string() ? m["study"].get<std::string>() : "";
  out.files.push_back({"map.csv", csv});
  out.files.push_back({"map.json", m.dump(1, ' ', false, json::error_handler_t::replace) + "\n"});
  return out;
}

namespace {

/// Single quotes for bash.
std::string shellWord(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

std::vector<std::pair<std::string, std::string>> slurmMapScripts(const SlurmMapJob& job) {
  if (job.out_dir.find_first_of(" \t\n\r'\"%\\$`") != std::string::npos)
    throw std::invalid_argument("--out " + job.out_dir +
                                ": an #SBATCH --output line cannot hold a path with whitespace, "
                                "quotes, %, $, ` or \\ (choose another folder)");
  if (job.shards < 1) throw std::invalid_argument("--emit-slurm: N must be at least 1");
  if (job.cpus_per_task < 1) throw std::invalid_argument("--jobs must be >= 1");
  const std::string& out = job.out_dir;
  const int N = job.shards;
  std::string map_cmd = shellWord(job.cli) + " map";
  for (const std::string& a : job.map_args) {
    map_cmd += ' ';
    map_cmd += shellWord(a);
  }

  // (Streams and +=: GCC 12 at -O3 warns falsely, -Wrestrict, on a literal + a temporary string.)
  std::ostringstream shards;
  shards
      << "#!/bin/bash\n"
      << "# A GaitStudio design map as a Slurm job array: task K runs shard K of " << N
      << " (gaitstudio-cli map --shard K/" << N << ", K from 0) into shard-K/.\n"
      << "# Written by gaitstudio-cli map --emit-slurm; submit-slurm.sh submits it and the "
         "merge.\n"
      << "#SBATCH --job-name=" << job.job_name << "\n"
      << "#SBATCH --array=0-" << N - 1 << "\n"
      << "#SBATCH --ntasks=1\n"
      << "#SBATCH --cpus-per-task=" << job.cpus_per_task << "\n"
      << "#SBATCH --output=" << out << "/slurm-%A_%a.out\n"
      << "set -euo pipefail\n"
      << "shard=${SLURM_ARRAY_TASK_ID:?run this script as a task of a Slurm job array}\n"
      << "# Exit 1 is a shard without a feasible point (an interrupted one Slurm marks cancelled\n"
      << "# or timed out itself): the merge still runs. Exit 2, bad input or a failed write, "
         "fails\n"
      << "# the task, and the merge does not run.\n"
      << "status=0\n"
      << map_cmd << " --shard \"$shard/" << N << "\" --out " << shellWord(out)
      << "/shard-\"$shard\" || status=$?\n"
      << "if ((status == 1)); then exit 0; fi\n"
      << "exit \"$status\"\n";

  std::ostringstream merge;
  merge << "#!/bin/bash\n"
        << "# The merge of the " << N
        << " shards of map-shards.sbatch into one map.json and map.csv (gaitstudio-cli merge).\n"
        << "# Submitted by submit-slurm.sh with --dependency=afterok on the job array.\n"
        << "#SBATCH --job-name=" << job.job_name << "-merge\n"
        << "#SBATCH --ntasks=1\n"
        << "#SBATCH --cpus-per-task=1\n"
        << "#SBATCH --output=" << out << "/slurm-merge-%j.out\n"
        << "set -euo pipefail\n"
        << "exec " << shellWord(job.cli) << " merge --out " << shellWord(out);
  for (int k = 0; k < N; ++k) merge << " " << shellWord(out + "/shard-" + std::to_string(k));
  merge << "\n";

  std::ostringstream submit;
  submit << "#!/usr/bin/env bash\n"
         << "# Submits the map's " << N
         << " shards as a Slurm job array and the merge to run after every one of them\n"
         << "# succeeded (afterok; the merge is cancelled if a shard fails). Arguments go to both\n"
         << "# sbatch calls, e.g. bash submit-slurm.sh --partition=compute --account=myproject\n"
         << "set -euo pipefail\n"
         << "array=$(sbatch --parsable \"$@\" " << shellWord(out + "/map-shards.sbatch") << ")\n"
         << "array=${array%%;*}\n"
         << "merge=$(sbatch --parsable --dependency=afterok:\"$array\" --kill-on-invalid-dep=yes "
            "\"$@\" "
         << shellWord(out + "/map-merge.sbatch") << ")\n"
         << "merge=${merge%%;*}\n"
         << "echo \"submitted the shards as job array $array and the merge as job $merge (after "
            "every shard succeeded); the map will be in "
         << out << "\"\n";
  return {{"map-shards.sbatch", shards.str()},
          {"map-merge.sbatch", merge.str()},
          {"submit-slurm.sh", submit.str()}};
}

}  // namespace gs
