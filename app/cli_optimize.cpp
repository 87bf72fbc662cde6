// gaitstudio-cli optimize: solve one study, write result.json and samples.csv (and with
// --plots the charts of the solved half step, all in one all-or-nothing group).

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include <CLI/CLI.hpp>

#include "cli.hpp"
#include "cli_plots.hpp"
#include "io/atomic_file.hpp"
#include "optim/limits.hpp"
#include "run/prepared_study.hpp"
#include "run/result.hpp"
#include "run/trajectory_export.hpp"

namespace gs::cli {

namespace fs = std::filesystem;

namespace {

struct OptimizeOptions {
  std::string study = defaultStudy();
  std::vector<std::string> package_paths;
  std::string out, warm_start;  // empty: not given
  bool quiet = false, plots = false;
  bool export_trajectory = false;  // --export-rate given: write trajectory.csv
  double export_rate_Hz = 500.0;
  int export_steps = 2;
  bool export_degrees = false;
};

int optimize(const OptimizeOptions& o) {
  const std::string& study_path = o.study;
  const std::vector<std::string>& package_paths = o.package_paths;
  const std::optional<std::string> out_dir =
      o.out.empty() ? std::nullopt : std::optional<std::string>(o.out);
  const std::optional<std::string> warm_path =
      o.warm_start.empty() ? std::nullopt : std::optional<std::string>(o.warm_start);
  const bool quiet = o.quiet, plots = o.plots;
  // Everything that can be refused is checked before the solve, and nothing is written
  // until the solve is over.
  const auto prepared = PreparedStudy::loadFile(study_path, package_paths);
  for (const std::string& w : prepared->warnings())
    std::cerr << "gaitstudio-cli: warning: " << w << "\n";
  const bool export_trajectory = o.export_trajectory;
  const TrajectoryExportOptions export_options{o.export_rate_Hz, o.export_steps, o.export_degrees};
  if (export_trajectory) {
    try {
      checkTrajectoryExportOptions(export_options,
                                   prepared->study().problem.timing.step_duration_s);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--export-rate / --steps: ") + e.what());
    }
  }
  const Eigen::VectorXd P0 =
      warm_path ? warmStartFromResult(*prepared, *warm_path) : prepared->startingPoint();
  const std::string dir =
      out_dir ? *out_dir : (fs::path("results") / fs::path(study_path).stem()).string();
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw std::invalid_argument("--out " + dir + ": not a folder");
  checkOutputFolder(dir);
  // Qt starts before the solve: a platform that cannot start fails before any time is spent.
  std::optional<PlotSession> plot_session;
  if (plots) plot_session.emplace();

  installInterruptHandler();
  const GaitTiming& t = prepared->study().problem.timing;
  if (!quiet) {
    std::printf("study %s: %s on %s, T_s %.3f s, n %d, %d samples, %d parameters, %s\n",
                study_path.c_str(), prepared->model().name().c_str(),
                prepared->chain().stanceSole().c_str(), t.step_duration_s, t.segments, t.samples,
                prepared->parameterCount(),
                prepared->study().problem.imposed_speed_mps > 0 ? "imposed speed" : "free speed");
    std::printf("%5s %6s %14s %12s %9s\n", "iter", "evals", "J", "max viol", "time s");
    std::fflush(stdout);
  }
  int non_finite = 0;  // iterations whose J or violation is not finite
  auto progress = [&](const IterationReport& r) {
    const bool finite = std::isfinite(r.cost_J) && std::isfinite(r.max_violation);
    if (!finite) ++non_finite;
    if (quiet) return;
    if (finite) {
      std::printf("%5d %6d %14.6f %12.3e %9.3f\n", r.iteration, r.evaluation, r.cost_J,
                  r.max_violation, r.elapsed_s);
    } else {
      std::printf(
          "%5d %6d %14s %12s %9.3f  (a point that cannot be evaluated; the solver steps back)\n",
          r.iteration, r.evaluation, std::isfinite(r.cost_J) ? "" : "not finite",
          std::isfinite(r.max_violation) ? "" : "not finite", r.elapsed_s);
    }
    std::fflush(stdout);
  };
  const SolveResult r = solveGait(prepared->chain(), prepared->problem(), P0,
                                  prepared->study().solver, progress, &interruptFlag());
  if (r.evaluation.step.t_s.empty()) {  // nothing to write: no point could be evaluated
    std::fprintf(stderr, "gaitstudio-cli: %s: %s\n", toString(r.status), r.message.c_str());
    return kExitNotConverged;
  }
  // Every text and picture in memory first, then one group write: result files and plots
  // appear together or not at all.
  std::vector<std::pair<std::string, std::string>> files = {
      {(fs::path(dir) / "result.json").string(), resultToJson(*prepared, r)},
      {(fs::path(dir) / "samples.csv").string(), samplesToCsv(*prepared, r)}};
  if (export_trajectory) {
    files.emplace_back((fs::path(dir) / "trajectory.csv").string(),
                       trajectoryCsv(exportTrajectory(*prepared, r, export_options)));
  }
  if (plot_session) {
    for (auto& f : plot_session->resultPlots(*prepared, r, dir)) files.push_back(std::move(f));
  }
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir, ec))
    throw std::runtime_error(dir + ": cannot create the output folder");
  writeFilesAtomically(files);
  const HalfStep& h = r.evaluation.step;
  const ResultSummary sum = summarizeResult(*prepared, r.evaluation);
  std::printf(
      "%s: %s\n  J %.6f   half step %.4f m   speed %.4f m/s   max violation %.2e\n"
      "  mean F_z %.3f N (weight %.3f N, impact impulse %.4f N s; momentum balance %.4f)\n"
      "  smallest CoP margin to the sole edges %.4f m; max |torque| %.3f N m; max |qd| %.3f rad/s\n"
      "  %d iterations, %d evaluations, %.2f s\n",
      toString(r.status), r.message.c_str(), r.evaluation.cost_J, h.half_step_length_m,
      h.half_step_length_m / t.step_duration_s, r.evaluation.maxViolation(),
      sum.mean_ground_force_z_N, sum.weight_N, sum.impulse_z_N_s, sum.vertical_momentum_balance,
      sum.min_cop_margin_m, sum.max_abs_torque_Nm, sum.max_abs_joint_rate_radps, r.iterations,
      r.evaluations, r.wall_time_s);
  const GaitEnergy& e = sum.energy;
  std::printf("  joint work %.4f J per half step, %.4f J/m (mechanical cost of transport %.4f)\n",
              e.positive_work_J, e.positive_work_per_m_J_per_m, e.mechanical_cost_of_transport);
  if (std::isfinite(e.electrical_energy_J)) {
    std::printf(
        "  electrical energy %.4f J/m (Joule losses %.4f J per half step), cost of transport "
        "%.4f, peak %.3f W, mean %.3f W\n",
        e.electrical_energy_per_m_J_per_m, e.joule_loss_J, e.cost_of_transport,
        e.peak_electrical_power_W, e.mean_electrical_power_W);
  }
  if (non_finite > 0) {
    std::printf(
        "  %d iteration%s tried a point whose J or violation is not finite (a pose the "
        "double support cannot reach, say); the solver stepped back from %s\n",
        non_finite, non_finite == 1 ? "" : "s", non_finite == 1 ? "it" : "them");
  }
  // What limits the gait: the binding and violated constraints by family and joint.
  const std::vector<LimitingGroup> limits = limitsOfSolve(*prepared, r);
  constexpr size_t kShown = 12;
  std::printf("what limits it (%zu families and joints at or over a bound%s):\n", limits.size(),
              limits.size() > kShown ? "; all in result.json, solution.limits" : "");
  for (size_t i = 0; i < limits.size() && i < kShown; ++i)
    std::printf("  %s\n", describeLimit(limits[i]).c_str());
  if (limits.size() > kShown) std::printf("  … and %zu more\n", limits.size() - kShown);
  std::vector<std::string> written;
  for (const auto& f : files) written.push_back(f.first);
  printWritten(dir, written);
  std::fflush(stdout);
  if (std::ferror(stdout)) throw std::runtime_error("cannot write to standard output");
  return r.status == SolveStatus::Converged ? 0 : kExitNotConverged;
}

}  // namespace

Command addOptimize(CLI::App& cli) {
  auto o = std::make_shared<OptimizeOptions>();
  CLI::App* c =
      cli.add_subcommand("optimize", "Solve one study; write result.json and samples.csv");
  c->footer(
      "One progress line per solver iteration, then the figures, what limits the gait (by\n"
      "family and joint, with what each costs) and the files written. Exit 0: converged;\n"
      "1: not converged (results written if any point could be evaluated); 2: bad input.\n");
  c->add_option("--study", o->study, "The study to solve")
      ->type_name("FILE")
      ->capture_default_str();
  addPackagePathOption(*c, o->package_paths);
  c->add_option("--out", o->out, "The output folder (default: results/STUDY-NAME)")
      ->type_name("DIR");
  c->add_option("--warm-start", o->warm_start,
                "Start from a result file's parameters instead of the study's start")
      ->type_name("RESULT.json");
  c->add_flag("--plots", o->plots,
              "Also write the charts, plot-*.png and plot-*.svg (drawn offscreen)");
  c->add_flag("--quiet", o->quiet, "No progress lines");
  CLI::Option* rate =
      c->add_option("--export-rate", o->export_rate_Hz,
                    "Also write trajectory.csv: the gait walked over --steps steps in the world "
                    "frame, resampled from its splines at HZ samples per second (e.g. 100, 500, "
                    "1000), one column per URDF joint")
          ->type_name("HZ");
  c->add_option("--steps", o->export_steps,
                "Steps (footfalls, the paper's half steps) in trajectory.csv; 2 is one period")
      ->type_name("N")
      ->transform(decimalInteger())
      ->check(CLI::Range(1, 1000))
      ->capture_default_str()
      ->needs(rate);
  c->add_flag("--degrees", o->export_degrees,
              "trajectory.csv in deg and deg/s instead of rad and rad/s")
      ->needs(rate);
  refuseEmpty(*c);
  return {c, [o, rate] {
            o->export_trajectory = rate->count() > 0;
            return optimize(*o);
          }};
}

}  // namespace gs::cli
