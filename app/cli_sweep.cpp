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

namespace gs::cli {
namespace {

namespace fs = std::filesystem;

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

/// Grid points: result-v<speed>.json with 4 decimals, or as many as the grid step needs to
/// tell its speeds apart; refinement solves: result-refine<k>-v<speed>.json with 8 decimals.
/// Names never collide (writeFilesAtomically refuses duplicate targets anyway).
std::string gridResultName(double speed_mps, int decimals) {
  return "result-v" + fixed(speed_mps, decimals) + ".json";
}
std::string refineResultName(int k, double speed_mps) {
  return "result-refine" + std::to_string(k) + "-v" + fixed(speed_mps, 8) + ".json";
}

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
  std::ostringstream csv;
  csv << "speed_mps,status,cost_J,half_step_length_m,max_constraint_violation,feasible,phase,round,"
         "warm_from_speed_mps,iterations,evaluations,wall_time_s,result_file\n";
  nlohmann::json summary;
  summary["format"] = "gaitstudio.sweep";
  summary["version"] = 1;
  summary["study"] = fs::absolute(study_path, ec).lexically_normal().string();
  const double step =
      settings.speeds_mps.size() > 1 ? settings.speeds_mps[1] - settings.speeds_mps[0] : 1.0;
  const int decimals = std::max(4, static_cast<int>(std::ceil(-std::log10(step) + 1e-9)) + 1);
  int refine_k = 0;
  // What limits the point most (optim/limits.hpp): the first line of its result's limits.
  auto topLimitAt = [](const PreparedStudy& at_speed, const SweepPoint& p) {
    const std::vector<LimitingGroup> g = limitsOfSolve(at_speed, p.result);
    return g.empty() ? nlohmann::json(nullptr) : nlohmann::json(describeLimit(g[0]));
  };
  auto topLimit = [&](const SweepPoint& p) {
    return topLimitAt(*prepared->withImposedSpeed(p.speed_mps), p);
  };
  auto row = [&](const SweepPoint& p, const char* phase) {
    const GaitEvaluation& ev = p.result.evaluation;
    const bool have = !ev.step.t_s.empty();
    const bool grid = std::string(phase) == "grid";
    const std::string file = !have  ? ""
                             : grid ? gridResultName(p.speed_mps, decimals)
                                    : refineResultName(refine_k, p.speed_mps);
    if (!grid) ++refine_k;
    const double warm = p.warm_from_speed_mps;
    csv << g12(p.speed_mps) << ',' << toString(p.result.status) << ','
        << (have ? csvNumber(ev.cost_J) : "") << ','
        << (have ? csvNumber(ev.step.half_step_length_m) : "") << ','
        << (have ? csvNumber(ev.maxViolation()) : "") << ',' << (p.feasible ? "true" : "false")
        << ',' << phase << ',' << p.round << ',' << g12(warm) << ',' << p.result.iterations << ','
        << p.result.evaluations << ',' << csvNumber(p.result.wall_time_s) << ',' << file << '\n';
    nlohmann::json limit = nullptr;  // what limits the point most, from its result
    if (have) {
      const auto at_speed = prepared->withImposedSpeed(p.speed_mps);
      files.push_back({(fs::path(dir) / file).string(), resultToJson(*at_speed, p.result)});
      limit = topLimitAt(*at_speed, p);
    }
    summary["points"].push_back(
        {{"speed_mps", p.speed_mps},
         {"phase", phase},
         {"status", toString(p.result.status)},
         {"feasible", p.feasible},
         {"cost_J", have ? nlohmann::json(ev.cost_J) : nlohmann::json(nullptr)},
         {"limit", limit},
         {"result_file", file}});
  };
  for (const SweepPoint& p : sw.points) row(p, "grid");
  for (const SweepPoint& p : sw.refinement) row(p, "refine");
  auto numOrNull = [](double x) {
    return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
  };
  summary["largest_feasible_speed_mps"] = numOrNull(sw.largest_feasible_speed_mps);
  summary["smallest_infeasible_speed_mps"] = numOrNull(sw.smallest_infeasible_speed_mps);
  summary["rounds"] = sw.rounds;
  summary["solves"] = sw.solves;
  summary["evaluations"] = sw.evaluations;
  summary["jobs"] = settings.jobs;
  summary["wall_time_s"] = sw.wall_time_s;
  summary["cancelled"] = sw.cancelled;
  files.push_back({(fs::path(dir) / "sweep.csv").string(), csv.str()});
  files.push_back({(fs::path(dir) / "sweep.json").string(), summary.dump(1) + "\n"});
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
      ->check(CLI::Range(1, 100000));
  c->add_option("--out", o->out, "The output folder (default: results/STUDY-NAME-sweep)")
      ->type_name("DIR");
  c->add_option("--refine", o->settings.refine_steps,
                "Past the last feasible grid speed, K rounds of refinement (0: none)")
      ->type_name("K")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  c->add_option("--refine-points", o->settings.refine_points,
                "Speeds solved side by side in each refinement round (1: bisection)")
      ->type_name("P")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  c->add_flag("--plots", o->plots,
              "Also write the chart of J against speed as PNG and SVG; drawn offscreen");
  c->add_flag("--quiet", o->quiet, "No progress lines");
  return {c, [o] { return sweep(*o); }};
}

}  // namespace gs::cli
