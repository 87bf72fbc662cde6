// gaitstudio-cli map: a design study, the base study with one or two settings varied over a
// grid (issue #16), on N threads.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include <CLI/CLI.hpp>

#include "cli.hpp"
#include "cli_plots.hpp"
#include "io/atomic_file.hpp"
#include "run/design_map.hpp"
#include "run/sweep.hpp"

namespace gs::cli {
namespace {

namespace fs = std::filesystem;

struct MapOptions {
  std::string study = defaultStudy();
  std::vector<std::string> package_paths, vary;
  std::string out;  // empty: results/STUDY-NAME-map
  std::string max_speed_grid = "0.05:0.6:0.05";
  std::string shard;   // "K/N"; empty: the whole map
  int emit_slurm = 0;  // N > 0: write the Slurm scripts for N shards instead of solving
  MapSettings settings;
  bool quiet = false, list_keys = false, point_results = false, plots = false;
  std::vector<std::string> metrics;  // --metric; empty: J, and with --max-speed the speed
  MapOptions() {
    settings.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  }
};

/// `map`'s options as each shard of --emit-slurm runs them: paths absolute, no --out.
std::vector<std::string> mapArgsForShards(const MapOptions& o) {
  std::error_code ec;
  auto absolute = [&](const std::string& p) {
    return fs::absolute(p, ec).lexically_normal().string();
  };
  std::vector<std::string> a = {"--study", absolute(o.study)};
  for (const std::string& p : o.package_paths) a.insert(a.end(), {"--package-path", absolute(p)});
  for (const std::string& v : o.vary) a.insert(a.end(), {"--vary", v});
  if (o.settings.max_speed)
    a.insert(a.end(), {"--max-speed", "--max-speed-grid", o.max_speed_grid});
  a.insert(a.end(), {"--jobs", std::to_string(o.settings.jobs)});
  if (o.point_results) a.push_back("--results");
  return a;
}

int map(const MapOptions& o) {
  const auto prepared = PreparedStudy::loadFile(o.study, o.package_paths);
  if (o.list_keys) {
    for (const std::string& k : mapKeys(*prepared)) std::printf("%s\n", k.c_str());
    return 0;
  }
  MapSettings settings = o.settings;
  try {
    if (o.vary.empty()) throw std::invalid_argument("--vary KEY=FROM:TO:STEP is required");
    if (o.vary.size() > 2) throw std::invalid_argument("--vary: a map varies one or two settings");
    for (const std::string& v : o.vary) settings.axes.push_back(parseMapAxis(v));
    if (!o.shard.empty() && o.emit_slurm > 0)
      throw std::invalid_argument(
          "--shard with --emit-slurm: --emit-slurm N writes the job scripts whose tasks run "
          "--shard K/N, give one or the other");
    if (!o.shard.empty()) settings.shard = parseMapShard(o.shard);
    if (settings.max_speed) settings.speed_sweep.speeds_mps = parseSpeedRange(o.max_speed_grid);
  } catch (const std::invalid_argument& e) {
    std::string what = e.what();
    // parseSpeedRange names its own option; here it is --max-speed-grid.
    if (what.rfind("--speeds", 0) == 0) what = "--max-speed-grid" + what.substr(8);
    throw UsageError(what);
  }
  for (const std::string& w : prepared->warnings())
    std::cerr << "gaitstudio-cli: warning: " << w << "\n";
  (void)prepared->startingPoint();  // a bad initial guess is bad input, before any solve
  try {
    checkMapSettings(*prepared, settings);  // a key or a value the study refuses, before output
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  size_t points = 1;
  for (const MapAxis& a : settings.axes) points *= a.values.size();
  if (o.emit_slurm > 0 && static_cast<size_t>(o.emit_slurm) > points)
    throw UsageError("--emit-slurm " + std::to_string(o.emit_slurm) + ": the map has " +
                     std::to_string(points) + " point" + (points == 1 ? "" : "s") +
                     ", so at most " + std::to_string(points) + " shards");
  // A shard's part goes to shard-K of the map's folder, where --emit-slurm's scripts put it.
  const fs::path map_dir = fs::path("results") / (fs::path(o.study).stem().string() + "-map");
  const std::string dir =
      !o.out.empty()   ? o.out
      : settings.shard ? (map_dir / ("shard-" + std::to_string(settings.shard->index))).string()
                       : map_dir.string();
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw std::invalid_argument("--out " + dir + ": not a folder");
  checkOutputFolder(dir);
  if (o.plots && settings.shard && settings.shard->count > 1)
    throw UsageError(
        "--plots with --shard: a part holds only its slice of the grid; draw the merged map "
        "with 'gaitstudio-cli merge --plots'");
  if (o.emit_slurm > 0) {
    if (o.plots)
      throw UsageError(
          "--plots with --emit-slurm: the scripts solve nothing here; draw the merged map "
          "with 'gaitstudio-cli merge --plots' on the parts");
    return emitSlurmScripts(mapArgsForShards(o), o.emit_slurm, settings.jobs, dir,
                            fs::path(o.study).stem().string());
  }
  std::optional<PlotSession> plot_session;  // before the solves, like sweep
  std::vector<std::string> metrics;
  if (o.plots) {
    plot_session.emplace();
    std::vector<std::string> asked = o.metrics;
    if (asked.empty()) asked = {"cost_J_N2ms"};
    if (o.metrics.empty() && settings.max_speed) asked.push_back("largest_feasible_speed_mps");
    for (const std::string& m : asked) {
      if (std::find(metrics.begin(), metrics.end(), m) == metrics.end()) metrics.push_back(m);
    }
    std::vector<std::string> joints;
    for (const ChainJoint& cj : prepared->chain().joints()) joints.push_back(cj.name);
    plot_session->checkMapMetrics(metrics, joints, settings.max_speed);
  }

  installInterruptHandler();
  if (!o.quiet) {
    std::printf("map %s: %zu point%s (", o.study.c_str(), points, points == 1 ? "" : "s");
    for (size_t a = 0; a < settings.axes.size(); ++a)
      std::printf("%s%s: %zu values", a ? " x " : "", settings.axes[a].key.c_str(),
                  settings.axes[a].values.size());
    std::printf(") on %d thread%s", settings.jobs, settings.jobs == 1 ? "" : "s");
    if (settings.shard) {
      const auto [first, end] = shardPoints(static_cast<int>(points), *settings.shard);
      std::printf(", shard %d/%d: points %d to %d", settings.shard->index, settings.shard->count,
                  first, end - 1);
    }
    std::printf("\n");
    std::fflush(stdout);
  }
  auto progress = [&](const MapPoint& p, bool kept, const char* phase, const PreparedStudy*) {
    if (o.quiet) return;
    std::string at;
    for (size_t a = 0; a < p.values.size(); ++a) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%s%.6g", a ? " x " : "", p.values[a]);
      at += buf;
    }
    if (std::string(phase) == "not posed") {
      std::printf("%-9s at %-20s %s\n", phase, at.c_str(), p.error.c_str());
    } else if (std::string(phase) == "max-speed") {
      char speed[32] = "none";
      if (std::isfinite(p.largest_feasible_speed_mps))
        std::snprintf(speed, sizeof speed, "%.4f m/s", p.largest_feasible_speed_mps);
      std::printf("%-9s at %-20s largest feasible speed %s (%d solves)\n", phase, at.c_str(), speed,
                  p.speed_sweep_solves);
    } else {
      const SolveResult& r = p.solve.result;
      std::printf("%-9s round %2d  at %-20s %-15s J %12.6f  %3d it  %6.2f s%s\n", phase,
                  p.solve.round, at.c_str(), toString(r.status), r.evaluation.cost_J, r.iterations,
                  r.wall_time_s, kept ? "" : "  (not better; discarded)");
    }
    std::fflush(stdout);
  };
  MapResult m;
  try {
    m = runDesignMap(*prepared, settings, progress, &interruptFlag());
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());  // a key or a value the study refuses: the command line's fault
  }
  std::vector<std::pair<std::string, std::string>> files;
  for (auto& [name, text] : mapFiles(*prepared, m, o.study, settings.jobs, o.point_results))
    files.push_back({(fs::path(dir) / name).string(), std::move(text)});
  if (plot_session) {  // drawn from map.json, as from the file later; written with it
    const std::string map_json = (fs::path(dir) / "map.json").string();
    const auto doc = std::find_if(files.begin(), files.end(),
                                  [&](const auto& f) { return f.first == map_json; });
    if (doc == files.end()) throw std::logic_error("map: no map.json to draw the plots from");
    auto plots = plot_session->mapPlots(doc->second, metrics, dir);
    for (auto& plot : plots) files.push_back(std::move(plot));
  }
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw std::runtime_error(dir + ": cannot create the output folder");
  writeFilesAtomically(files);

  int feasible = 0, not_posed = 0;
  for (const MapPoint& p : m.points) {
    feasible += p.solve.feasible ? 1 : 0;
    not_posed += p.error.empty() ? 0 : 1;
  }
  std::printf("%d of %zu points feasible", feasible, m.points.size());
  if (not_posed > 0) std::printf(" (%d could not be posed: map.csv says why)", not_posed);
  if (m.shard) std::printf(" in shard %d/%d", m.shard->index, m.shard->count);
  std::printf("; %d warm-start round%s, %d solves, %ld evaluations; %.2f s\n", m.rounds,
              m.rounds == 1 ? "" : "s", m.solves, m.evaluations, m.wall_time_s);
  std::vector<std::string> written;
  for (const auto& f : files) written.push_back(f.first);
  printWritten(dir, written);
  std::fflush(stdout);
  if (std::ferror(stdout)) throw std::runtime_error("cannot write to standard output");
  if (m.cancelled) return kExitNotConverged;
  return feasible > 0 ? 0 : kExitNotConverged;
}

}  // namespace

Command addMap(CLI::App& cli) {
  auto o = std::make_shared<MapOptions>();
  CLI::App* c = cli.add_subcommand(
      "map", "A design study: one or two settings of the study varied over a grid");
  c->footer(
      "Every grid point is solved, warm-started from its solved neighbours; the answer does\n"
      "not depend on --jobs. KEY is a study field by its key (contact.sole_length_m,\n"
      "timing.step_duration_s, speed.imposed_mps, joints.r_knee.effort_Nm, or every joint's\n"
      "joints.*.velocity_radps; --list-keys names them all). Writes map.csv and map.json\n"
      "(docs/design-studies.md); with --plots also map-METRIC.png and .svg: a line chart for\n"
      "one setting, a heat map for two. --metric takes cost_J_N2ms, largest_feasible_speed_mps\n"
      "(with --max-speed), max_torque_fraction[:JOINT], max_rate_fraction[:JOINT],\n"
      "half_step_length_m, min_cop_margin_m, positive_work_per_m_J_per_m,\n"
      "electrical_energy_per_m_J_per_m, cost_of_transport. Exit 0: at least one point\n"
      "feasible; 1: none (or cancelled); 2: bad input.\n"
      "Beyond one machine: --shard K/N solves the K-th of N slices (K from 0; contiguous blocks\n"
      "of the point order) into results/STUDY-NAME-map/shard-K; 'gaitstudio-cli merge' joins\n"
      "the parts. --emit-slurm N writes Slurm job scripts for N shards and their merge instead\n"
      "of solving (run DIR/submit-slurm.sh on the cluster).\n");
  c->add_option("--vary", o->vary, "A setting and its grid; give it once or twice")
      ->type_name("KEY=FROM:TO:STEP")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  c->add_option("--study", o->study, "The base study")->type_name("FILE")->capture_default_str();
  addPackagePathOption(*c, o->package_paths);
  CLI::Option* max_speed = c->add_flag(
      "--max-speed", o->settings.max_speed,
      "Also find each point's largest feasible imposed speed (a speed sweep per point)");
  c->add_option("--max-speed-grid", o->max_speed_grid,
                "The speeds that sweep starts from, in m/s, before its k-section")
      ->type_name("FROM:TO:STEP")
      ->capture_default_str()
      ->needs(max_speed);
  c->add_option("--jobs", o->settings.jobs,
                "Worker threads (the answer does not depend on it; default: the cores)")
      ->type_name("N")
      ->transform(decimalInteger())
      ->check(CLI::Range(1, 100000));
  c->add_option("--out", o->out, "The output folder (default: results/STUDY-NAME-map)")
      ->type_name("DIR");
  c->add_flag("--results", o->point_results, "Also write each point's result file");
  CLI::Option* plots = c->add_flag(
      "--plots", o->plots,
      "Also write the map's charts as PNG and SVG (default: J; with --max-speed also the "
      "largest feasible speed); drawn offscreen");
  c->add_option("--metric", o->metrics,
                "The charts' metrics, instead of the default (repeat it or give a comma list)")
      ->type_name("NAME")
      ->delimiter(',')
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->needs(plots);
  c->add_flag("--list-keys", o->list_keys, "Print the keys --vary takes for the study, and exit");
  c->add_flag("--quiet", o->quiet, "No progress lines");
  c->add_option("--shard", o->shard,
                "Solve only slice K of N (K from 0) and write it as a part for 'merge'")
      ->type_name("K/N");
  c->add_option("--emit-slurm", o->emit_slurm,
                "Write sbatch scripts for N shards and their merge to --out, and exit (no solve)")
      ->type_name("N")
      ->transform(decimalInteger())
      ->check(CLI::Range(1, 10000));
  refuseEmpty(*c);
  return {c, [o] { return map(*o); }};
}

}  // namespace gs::cli
