// gaitstudio-cli sweep: J against imposed speed (the paper's Fig. 8), on N threads.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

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

}  // namespace

int sweep(const std::vector<std::string>& args) {
  std::string study_path = defaultStudy();
  std::vector<std::string> package_paths;
  std::optional<std::string> speeds_text, out_dir;
  SweepSettings settings;
  settings.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool quiet = false, plots = false;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--speeds")
      speeds_text = optionValue(args, i);
    else if (args[i] == "--plots")
      plots = true;
    else if (args[i] == "--study")
      study_path = optionValue(args, i);
    else if (args[i] == "--package-path")
      package_paths.push_back(optionValue(args, i));
    else if (args[i] == "--out")
      out_dir = optionValue(args, i);
    else if (args[i] == "--jobs")
      settings.jobs = positiveInt("--jobs", optionValue(args, i));
    else if (args[i] == "--refine") {
      const std::string& v = optionValue(args, i);
      settings.refine_steps = v == "0" ? 0 : positiveInt("--refine", v);
    } else if (args[i] == "--refine-points") {
      settings.refine_points = positiveInt("--refine-points", optionValue(args, i));
    } else if (args[i] == "--quiet")
      quiet = true;
    else
      throw UsageError("unknown option '" + args[i] + "' for sweep");
  }
  if (!speeds_text) throw UsageError("sweep needs --speeds FROM:TO:STEP (m/s)");
  try {
    settings.speeds_mps = parseSpeedRange(*speeds_text);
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
  std::printf("wrote %s\n", (fs::path(dir) / "sweep.csv").c_str());
  if (plot_session) std::printf("wrote %s\n", (fs::path(dir) / "plot-sweep.png").c_str());
  std::fflush(stdout);
  if (std::ferror(stdout)) throw std::runtime_error("cannot write to standard output");
  if (sw.cancelled) return kExitNotConverged;
  return feasible > 0 ? 0 : kExitNotConverged;
}

}  // namespace gs::cli
