// gaitstudio-cli merge, and map --emit-slurm: a design map beyond one machine (issue #16,
// part 3). `map --shard K/N` (app/cli_map.cpp) writes one part; merge joins the N parts into
// the map.json and map.csv one run writes; --emit-slurm writes the Slurm job array that runs
// the shards and the merge job that runs after them (run/map_shard.hpp).

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "cli_plots.hpp"
#include "io/atomic_file.hpp"
#include "run/map_shard.hpp"

namespace gs::cli {
namespace {

namespace fs = std::filesystem;

struct MergeOptions {
  std::vector<std::string> dirs;
  std::string out;  // empty: results/STUDY-NAME-map
  bool quiet = false;
  bool plots = false;
  std::vector<std::string> metrics;  // empty: J, and the largest speed with max_speed
};

int merge(const MergeOptions& o) {
  MergedMap m;
  try {
    m = mergeMapParts(o.dirs);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const std::string dir =
      !o.out.empty()
          ? o.out
          : (fs::path("results") / (fs::path(m.study).stem().string() + "-map")).string();
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw std::invalid_argument("--out " + dir + ": not a folder");
  checkOutputFolder(dir);
  if (!o.metrics.empty() && !o.plots) throw UsageError("--metric needs --plots");
  std::vector<std::pair<std::string, std::string>> files;
  for (auto& [name, text] : m.files)
    files.push_back({(fs::path(dir) / name).string(), std::move(text)});
  if (o.plots) {  // the merged map's charts, as map --plots draws a single run's
    const std::string map_json = (fs::path(dir) / "map.json").string();
    const auto doc = std::find_if(files.begin(), files.end(),
                                  [&](const auto& f) { return f.first == map_json; });
    if (doc == files.end()) throw std::logic_error("merge: no map.json to draw the plots from");
    const nlohmann::json j = nlohmann::json::parse(doc->second);
    const bool max_speed = j.contains("max_speed");
    std::vector<std::string> metrics;  // in the order given, each once (as map's)
    for (const std::string& m : o.metrics)
      if (std::find(metrics.begin(), metrics.end(), m) == metrics.end()) metrics.push_back(m);
    if (metrics.empty()) {
      metrics = {"cost_J_N2ms"};
      if (max_speed) metrics.push_back("largest_feasible_speed_mps");
    }
    const PlotSession session;
    session.checkMapMetrics(metrics, j.at("joints").get<std::vector<std::string>>(), max_speed);
    auto plots = session.mapPlots(doc->second, metrics, dir);
    for (auto& plot : plots) files.push_back(std::move(plot));
  }
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw std::runtime_error(dir + ": cannot create the output folder");
  writeFilesAtomically(files);

  std::printf("merged %d shard%s: %d of %d points feasible", m.shards, m.shards == 1 ? "" : "s",
              m.feasible_points, m.points);
  if (m.cancelled) std::printf(" (a part was cancelled: map.json's merge block says which)");
  std::printf("\n");
  if (!o.quiet) {
    std::string list;
    for (int k : m.cross_shard_points) list += " " + std::to_string(k);
    if (m.cross_shard_points.empty())
      std::printf("no point has a warm-start neighbour in another shard\n");
    else
      std::printf(
          "%zu point%s had warm-start neighbours in another shard and may differ from a "
          "single run (map.json, merge.cross_shard_points):%s\n",
          m.cross_shard_points.size(), m.cross_shard_points.size() == 1 ? "" : "s", list.c_str());
  }
  std::vector<std::string> written;
  for (const auto& f : files) written.push_back(f.first);
  printWritten(dir, written);
  std::fflush(stdout);
  if (std::ferror(stdout)) throw std::runtime_error("cannot write to standard output");
  if (m.cancelled) return kExitNotConverged;
  return m.feasible_points > 0 ? 0 : kExitNotConverged;
}

/// Slurm's --job-name from the study's name: letters, digits, '.', '_' and '-'.
std::string jobName(const std::string& study_name) {
  std::string n = "gaitstudio-map-";
  for (char c : study_name)
    n += std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-' ? c : '-';
  return n;
}

}  // namespace

int emitSlurmScripts(const std::vector<std::string>& map_args, int shards, int cpus_per_task,
                     const std::string& dir, const std::string& study_name) {
  std::error_code ec;
  SlurmMapJob job;
  job.cli = fs::canonical("/proc/self/exe", ec).string();
  if (ec || job.cli.empty())
    throw std::runtime_error(
        "cannot find gaitstudio-cli's own path (/proc/self/exe) for the scripts");
  job.map_args = map_args;
  job.out_dir = fs::absolute(dir, ec).lexically_normal().string();
  while (job.out_dir.size() > 1 && job.out_dir.back() == '/') job.out_dir.pop_back();
  job.shards = shards;
  job.cpus_per_task = cpus_per_task;
  job.job_name = jobName(study_name);
  std::vector<std::pair<std::string, std::string>> files;
  try {
    for (auto& [name, text] : slurmMapScripts(job))
      files.push_back({(fs::path(dir) / name).string(), std::move(text)});
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw std::runtime_error(dir + ": cannot create the output folder");
  writeFilesAtomically(files);
  std::vector<std::string> written;
  for (const auto& f : files) written.push_back(f.first);
  printWritten(dir, written);
  std::printf(
      "submit on the cluster (the folder on a file system every node sees) with\n"
      "  bash %s/submit-slurm.sh [sbatch options, e.g. --partition=P --account=A]\n"
      "%d shards of --cpus-per-task=%d; the merged map.json and map.csv go to %s\n",
      job.out_dir.c_str(), shards, cpus_per_task, job.out_dir.c_str());
  std::fflush(stdout);
  if (std::ferror(stdout)) throw std::runtime_error("cannot write to standard output");
  return 0;
}

Command addMerge(CLI::App& cli) {
  auto o = std::make_shared<MergeOptions>();
  CLI::App* c = cli.add_subcommand(
      "merge", "Join the parts 'map --shard K/N' wrote into one map.json and map.csv");
  c->footer(
      "Each DIR holds one part (its map.json and map.csv); every shard 0 to N-1 of one map\n"
      "must be given once. The merged files are those one run writes, with a \"merge\" block in\n"
      "map.json: the parts, and the points with a warm-start neighbour in another shard, which\n"
      "may differ from a single run (docs/design-studies.md). Exit 0: at least one point\n"
      "feasible; 1: none (or a part was cancelled); 2: bad input (nothing written).\n");
  c->add_option("DIR", o->dirs, "The parts' folders (shard-0 shard-1 ...)")
      ->required()
      ->expected(1, -1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->type_name("DIR");
  c->add_option("--out", o->out, "The output folder (default: results/STUDY-NAME-map)")
      ->type_name("DIR");
  c->add_flag("--quiet", o->quiet, "Not the list of points that may differ");
  c->add_flag("--plots", o->plots,
              "Also the merged map's charts, map-METRIC.png and .svg (as map --plots)");
  c->add_option("--metric", o->metrics, "With --plots: what to draw (map --help names them)")
      ->type_name("NAME")
      ->delimiter(',')
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  refuseEmpty(*c);
  return {c, [o] { return merge(*o); }};
}

}  // namespace gs::cli
