// gaitstudio-cli sweep: J against imposed speed (the paper's Fig. 8), on N threads.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "cli_plots.hpp"
#include "io/atomic_file.hpp"
#include "optim/limits.hpp"
#include "run/result.hpp"
#include "run/sweep.hpp"
#include "run/sweep_file.hpp"

namespace gs::cli {
namespace {

namespace fs = std::filesystem;

struct SweepOptions {
  std::string study = defaultStudy();
  std::vector<std::string> package_paths;
  std::string speeds, out;  // out empty: results/STUDY-NAME-sweep
  SweepSettings settings;
  bool quiet = false, plots = false;
  SweepOptions() {
    settings.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  }
};

int sweep(const SweepOptions& o) {
  const std::string& study_path = o.study;
  const std::vector<std::string>& package_paths = o.package_paths;
  const std::optional<std::string> out_dir =
      o.out.empty() ? std::nullopt : std::optional<std::string>(o.out);
  SweepSettings settings = o.settings;
  const bool quiet = o.quiet, plots = o.plots;
  try {
    settings.speeds_mps = parseSpeedRange(o.speeds);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const auto prepared = PreparedStudy::loadFile(study_path, package_paths);
  for (const std::string& w : prepared->warnings())
    std::cerr << "gaitstudio-cli: warning: " << w << "\n";
  (void)prepared->startingPoint();  // a bad initial guess is bad input, before any solve
  const std::string dir =
      out_dir ? *out_dir
              : (fs::path("results") / (fs::path(study_path).stem().string() + "-sweep")).string();
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw std::invalid_argument("--out " + dir + ": not a folder");
  checkOutputFolder(dir);
  std::optional<PlotSession> plot_session;  // before the solves, like optimize
  if (plots) plot_session.emplace();

  installInterruptHandler();
  if (!quiet) {
    std::printf("sweep %s: %zu speeds %.4f .. %.4f m/s on %d thread%s\n", study_path.c_str(),
                settings.speeds_mps.size(), settings.speeds_mps.front(), settings.speeds_mps.back(),
                settings.jobs, settings.jobs == 1 ? "" : "s");
    std::fflush(stdout);
  }
  auto progress = [&](const SweepPoint& p, bool kept, const char* phase) {
    if (quiet) return;
    std::printf("%-6s round %2d  v %.4f m/s  %-15s J %12.6f  max viol %9.2e  %3d it  %6.2f s%s\n",
                phase, p.round, p.speed_mps, toString(p.result.status), p.result.evaluation.cost_J,
                p.result.evaluation.step.t_s.empty() ? NAN : p.result.evaluation.maxViolation(),
                p.result.iterations, p.result.wall_time_s, kept ? "" : "  (not better; discarded)");
    std::fflush(stdout);
  };
  const SweepResult sw = runSpeedSweep(*prepared, settings, progress, &interruptFlag());

  // Build every file, then write them all at once.
  std::vector<std::pair<std::string, std::string>> files;
  for (auto& [name, text] : sweepFiles(*prepared, sw, study_path, settings.jobs))
    files.push_back({(fs::path(dir) / name).string(), std::move(text)});
  // What limits the point most (optim/limits.hpp): the first line of its result's limits.
  auto topLimit = [&](const SweepPoint& p) {
    const std::vector<LimitingGroup> g =
        limitsOfSolve(*prepared->withImposedSpeed(p.speed_mps), p.result);
    return g.empty() ? nlohmann::json(nullptr) : nlohmann::json(describeLimit(g[0]));
  };
  if (plot_session) {
    for (auto& f : plot_session->sweepPlots(sw, dir)) files.push_back(std::move(f));
  }
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw std::runtime_error(dir + ": cannot create the output folder");
  writeFilesAtomically(files);

  int feasible = 0;
  for (const SweepPoint& p : sw.points) feasible += p.feasible ? 1 : 0;
  std::printf(
      "%d of %zu speeds feasible; %d warm-start round%s, %d solves, %ld evaluations; %.2f s\n",
      feasible, sw.points.size(), sw.rounds, sw.rounds == 1 ? "" : "s", sw.solves, sw.evaluations,
      sw.wall_time_s);
  if (std::isfinite(sw.largest_feasible_speed_mps)) {
    std::printf("largest feasible speed %.4f m/s", sw.largest_feasible_speed_mps);
    if (std::isfinite(sw.smallest_infeasible_speed_mps)) {
      std::printf(" (none found at %.4f m/s)", sw.smallest_infeasible_speed_mps);
      // The solve that found none: what it ended most over (the first of its limits).
      const SweepPoint* stop = nullptr;
      for (const std::vector<SweepPoint>* list : {&sw.refinement, &sw.points}) {
        for (const SweepPoint& p : *list) {
          if (!stop && !p.feasible && p.speed_mps == sw.smallest_infeasible_speed_mps) stop = &p;
        }
      }
      if (stop) {
        const nlohmann::json top = topLimit(*stop);
        if (top.is_string())
          std::printf("\n  at %.4f m/s: %s", stop->speed_mps, top.get<std::string>().c_str());
      }
    } else {
      std::printf(" (the top of the grid; it may be higher)");
    }
    std::printf("\n");
  } else {
    std::printf("no feasible speed found\n");
  }
  std::vector<std::string> written;
  for (const auto& f : files) written.push_back(f.first);
  printWritten(dir, written);
  std::fflush(stdout);
  if (std::ferror(stdout)) throw std::runtime_error("cannot write to standard output");
  if (sw.cancelled) return kExitNotConverged;
  return feasible > 0 ? 0 : kExitNotConverged;
}

}  // namespace

Command addSweep(CLI::App& cli) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* c =
      cli.add_subcommand("sweep", "J against imposed speed (the paper's Fig. 8), on N threads");
  c->footer(
      "Every grid speed is solved warm-started from its neighbours; past the last feasible\n"
      "one, --refine rounds bracket the largest feasible speed. Writes sweep.csv, sweep.json\n"
      "and one result file per solved point; the answer does not depend on --jobs. Exit 0:\n"
      "at least one speed feasible; 1: none (or cancelled); 2: bad input.\n");
  c->add_option("--speeds", o->speeds, "The grid of imposed speeds, in m/s, FROM to TO inclusive")
      ->type_name("FROM:TO:STEP")
      ->required();
  c->add_option("--study", o->study, "The base study")->type_name("FILE")->capture_default_str();
  addPackagePathOption(*c, o->package_paths);
  c->add_option("--jobs", o->settings.jobs,
                "Worker threads (the answer does not depend on it; default: the cores)")
      ->type_name("N")
      ->transform(decimalInteger())
      ->check(CLI::Range(1, 100000));
  c->add_option("--out", o->out, "The output folder (default: results/STUDY-NAME-sweep)")
      ->type_name("DIR");
  c->add_option("--refine", o->settings.refine_steps,
                "Past the last feasible grid speed, K rounds of refinement (0: none)")
      ->type_name("K")
      ->transform(decimalInteger())
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  c->add_option("--refine-points", o->settings.refine_points,
                "Speeds solved side by side in each refinement round (1: bisection)")
      ->type_name("P")
      ->transform(decimalInteger())
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  c->add_flag("--plots", o->plots,
              "Also write the chart of J against speed as PNG and SVG; drawn offscreen");
  c->add_flag("--quiet", o->quiet, "No progress lines");
  refuseEmpty(*c);
  return {c, [o] { return sweep(*o); }};
}

}  // namespace gs::cli
