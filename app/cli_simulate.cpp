// gaitstudio-cli simulate and export-mjcf: the gait checked in MuJoCo (engine/sim/,
// docs/simulation.md). A build without MuJoCo (GAITSTUDIO_WITH_MUJOCO=OFF) refuses both.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "cli.hpp"
#include "cli_plots.hpp"
#include "io/atomic_file.hpp"
#include "run/result.hpp"
#if GAITSTUDIO_HAS_MUJOCO
#include "sim/mjcf.hpp"
#include "sim/simulation.hpp"
#endif

namespace gs::cli {
namespace {

namespace fs = std::filesystem;

struct SimulateOptions {
  std::string result, study, out;
  std::vector<std::string> package_paths;
  int steps = 4;
  double timestep_ms = 0.0;  // chosen for the gains
  std::vector<double> kp, kd;
  double friction_scale = 1.0, trunk_mass_scale = 1.0, delay_ms = 0.0, armature = 0.0;
  bool plots = false;
  double rate_Hz = 0.0;
};

struct ExportMjcfOptions {
  std::string study, out;
  std::vector<std::string> package_paths;
  double timestep_ms = 0.5;
};

#if GAITSTUDIO_HAS_MUJOCO

std::vector<double> gains(const std::vector<double>& given, const char* option) {
  if (given.empty() || given.size() == static_cast<std::size_t>(kChainJoints)) return given;
  if (given.size() == 1) return std::vector<double>(kChainJoints, given[0]);
  throw UsageError(std::string(option) + " takes one value (every joint) or 12 (chain order); " +
                   std::to_string(given.size()) + " were given");
}

int simulate(const SimulateOptions& o) {
  if (o.result.empty() == o.study.empty()) {
    throw UsageError("simulate needs exactly one of --result R.json and --study S.json");
  }
  if (o.plots && o.out.empty()) throw UsageError("--plots needs --out DIR");
  SimulationOptions so;
  so.steps = o.steps;
  so.timestep_s = o.timestep_ms * 1e-3;
  so.kp_Nm_per_rad = gains(o.kp, "--kp");
  so.kd_Nms_per_rad = gains(o.kd, "--kd");
  so.friction_scale = o.friction_scale;
  so.trunk_mass_scale = o.trunk_mass_scale;
  so.actuator_delay_s = o.delay_ms * 1e-3;
  so.armature_kgm2 = o.armature;
  so.record_rate_Hz = o.rate_Hz;
  checkSimulationOptions(so);  // before anything is read or solved
  if (!o.out.empty()) checkOutputFolder(o.out);
  std::optional<PlotSession> plot_session;  // after the command line was accepted
  if (o.plots) plot_session.emplace();
  std::shared_ptr<const PreparedStudy> prepared;
  SolveResult solved;
  std::string source;
  if (!o.result.empty()) {
    OpenedResult opened = openResultFile(o.result);
    prepared = opened.prepared;
    solved = std::move(opened.result);
    source = o.result;
  } else {
    prepared = PreparedStudy::loadFile(o.study, o.package_paths);
    std::printf("solving %s first ...\n", o.study.c_str());
    std::fflush(stdout);
    solved = solveGait(prepared->chain(), prepared->problem(), prepared->startingPoint(),
                       prepared->study().solver, {}, &interruptFlag());
    std::printf("  %s, J = %.6g after %d iterations\n", toString(solved.status),
                solved.evaluation.cost_J, solved.iterations);
    if (solved.evaluation.step.t_s.empty()) {
      std::fprintf(stderr, "gaitstudio-cli: %s: the solve gave no gait to simulate: %s\n",
                   o.study.c_str(), solved.message.c_str());
      return kExitNotConverged;
    }
    source = o.study;
  }
  if (solved.status != SolveStatus::Converged) {
    std::fprintf(stderr,
                 "warning: %s: the solve did not converge (%s): the gait simulated may violate "
                 "the study's constraints\n",
                 source.c_str(), toString(solved.status));
  }
  SimulationResult sim;
  try {
    sim =
        simulateGait(*prepared, solved, so, [](double, double) { return !interruptFlag().load(); });
  } catch (const std::invalid_argument& e) {  // the gains against this robot, or no gait
    throw std::invalid_argument(source + ": " + e.what());
  }
  std::fputs(simulationSummary(sim).c_str(), stdout);
  if (!o.out.empty()) {
    // Every text and picture in memory first, then one group write.
    std::vector<std::pair<std::string, std::string>> files = {
        {(fs::path(o.out) / "sim.json").string(), simulationJson(*prepared, sim)},
        {(fs::path(o.out) / "sim.csv").string(), simulationCsv(sim)}};
    if (plot_session) {
      for (auto& f : plot_session->simulationPlots(*prepared, sim, o.out))
        files.push_back(std::move(f));
    }
    std::error_code ec;
    fs::create_directories(o.out, ec);
    if (ec || !fs::is_directory(o.out, ec)) {
      throw std::runtime_error(o.out + ": cannot create the output folder");
    }
    writeFilesAtomically(files);
    std::vector<std::string> written;
    for (const auto& f : files) written.push_back(f.first);
    printWritten(o.out, written);
  }
  std::fflush(stdout);
  if (std::ferror(stdout)) throw std::runtime_error("cannot write to standard output");
  if (!sim.report.completed) return kExitNotConverged;
  return sim.report.walked_all ? 0 : kExitNotConverged;
}

int exportMjcf(const ExportMjcfOptions& o) {
  checkOutputFolder(o.out);
  const auto prepared = PreparedStudy::loadFile(o.study, o.package_paths);
  MjcfOptions mo;
  mo.timestep_s = o.timestep_ms * 1e-3;
  MjcfRobot robot;
  try {
    robot = writeMjcf(*prepared, o.out, mo);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(o.study + ": " + e.what());
  }
  for (const std::string& w : robot.mesh_warnings) {
    std::fprintf(stderr, "warning: %s (left out of the MJCF)\n", w.c_str());
  }
  std::printf(
      "%s: MJCF of '%s': %zu bodies, 12 hinges and motors, a free joint on '%s', sole "
      "boxes and a floor; timestep %g ms\n",
      o.study.c_str(), prepared->model().name().c_str(), robot.bodies.size(),
      robot.trunk_body.c_str(), o.timestep_ms);
  std::vector<std::string> written = {(fs::path(o.out) / "robot.xml").string()};
  for (const MjcfMesh& m : robot.meshes) {
    written.push_back((fs::path(o.out) / "meshes" / m.file_name).string());
  }
  printWritten(o.out, written);
  std::fflush(stdout);
  if (std::ferror(stdout)) throw std::runtime_error("cannot write to standard output");
  return 0;
}

#else

int simulate(const SimulateOptions&) {
  throw UsageError("this gaitstudio-cli was built without MuJoCo (GAITSTUDIO_WITH_MUJOCO=OFF)");
}
int exportMjcf(const ExportMjcfOptions&) {
  throw UsageError("this gaitstudio-cli was built without MuJoCo (GAITSTUDIO_WITH_MUJOCO=OFF)");
}

#endif

}  // namespace

Command addSimulate(CLI::App& cli) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* c = cli.add_subcommand(
      "simulate", "Walk a solved gait in MuJoCo, an independent contact simulator");
  c->footer(
      "The robot starts at the plan's state at t = 0+ with the stance sole flat on the floor and\n"
      "follows the gait over --steps half steps under joint control only:\n"
      "  tau = Gamma_planned + Kp (q_ref - q) + Kd (qd_ref - qd), clamped to the effort limits.\n"
      "No balance controller: what it reports is the plan's own quality. docs/simulation.md.\n"
      "Exit 0: walked every half step; 1: fell (or interrupted); 2: bad input.\n");
  c->add_option("--result", o->result, "A result.json written by optimize, sweep or the app")
      ->type_name("RESULT.json");
  c->add_option("--study", o->study, "A study file: solved first, then simulated")
      ->type_name("STUDY.json");
  addPackagePathOption(*c, o->package_paths);
  c->add_option("--steps", o->steps, "Half steps (footfalls) to walk")
      ->type_name("N")
      ->transform(decimalInteger())
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  c->add_option("--timestep-ms", o->timestep_ms,
                "MuJoCo's timestep (ms, at most 1); 0: the largest of 0.5, 0.25, 0.1, ... that "
                "keeps the joint loops stable")
      ->type_name("MS")
      ->capture_default_str();
  c->add_option("--kp", o->kp, "Position gain, N m/rad: one for every joint or 12 (chain order)")
      ->type_name("KP")
      ->delimiter(',');
  c->add_option("--kd", o->kd, "Rate gain, N m s/rad: one for every joint or 12 (chain order)")
      ->type_name("KD")
      ->delimiter(',');
  c->add_option("--friction-scale", o->friction_scale, "The study's mu times this (e.g. 0.5)")
      ->type_name("X")
      ->capture_default_str();
  c->add_option("--trunk-mass-scale", o->trunk_mass_scale,
                "The trunk's mass and inertia times this (e.g. 1.1)")
      ->type_name("X")
      ->capture_default_str();
  c->add_option("--delay-ms", o->delay_ms, "Actuator delay: the torque applied lags by this (ms)")
      ->type_name("MS")
      ->capture_default_str();
  c->add_option("--armature", o->armature,
                "Rotor inertia at each leg joint, kg m^2 (rotor inertia x gear ratio^2)")
      ->type_name("KGM2")
      ->capture_default_str();
  c->add_option("--out", o->out, "Write sim.json and sim.csv to this folder")->type_name("DIR");
  c->add_option("--rate", o->rate_Hz, "Rows of sim.csv per second (default: every MuJoCo step)")
      ->type_name("HZ");
  c->add_flag("--plots", o->plots,
              "Also write the charts (tracking error, CoP x and y, normal force) as PNG and SVG");
  refuseEmpty(*c);
  return {c, [o] { return simulate(*o); }};
}

Command addExportMjcf(CLI::App& cli) {
  auto o = std::make_shared<ExportMjcfOptions>();
  CLI::App* c = cli.add_subcommand(
      "export-mjcf", "Write the study's robot as a MuJoCo model (MJCF) with its meshes");
  c->footer(
      "DIR/robot.xml: a free joint on the trunk, every body with the URDF's merged mass, COM\n"
      "and inertia (locked joints welded at their posture), hinges with the URDF axes and\n"
      "ranges, a box per sole (the study's size and friction), a floor, one torque motor per\n"
      "leg joint limited to its effort; DIR/meshes/*.stl: the visual meshes, in metres.\n"
      "Exit 0: written; 2: bad input (nothing written).\n");
  c->add_option("--study", o->study, "The study file")->type_name("STUDY.json")->required();
  c->add_option("--out", o->out, "The folder to write")->type_name("DIR")->required();
  addPackagePathOption(*c, o->package_paths);
  c->add_option("--timestep-ms", o->timestep_ms, "The model's timestep (ms, at most 1)")
      ->type_name("MS")
      ->capture_default_str();
  refuseEmpty(*c);
  return {c, [o] { return exportMjcf(*o); }};
}

}  // namespace gs::cli
