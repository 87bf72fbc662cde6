// gaitstudio-cli export: a result file's gait as trajectory.csv (the robot-ready export:
// run/trajectory_export.hpp), without solving again.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "cli.hpp"
#include "io/atomic_file.hpp"
#include "run/result.hpp"
#include "run/trajectory_export.hpp"

namespace gs::cli {
namespace {

namespace fs = std::filesystem;

struct ExportOptions {
  std::string result, out;  // out empty: trajectory.csv beside the result file
  TrajectoryExportOptions trajectory;
};

int exportResult(const ExportOptions& o) {
  const OpenedResult opened = openResultFile(o.result);
  const std::string out =
      o.out.empty() ? (fs::path(o.result).parent_path() / "trajectory.csv").string() : o.out;
  std::error_code ec;
  if (fs::is_directory(out, ec)) throw std::invalid_argument("--out " + out + ": is a folder");
  if (fs::equivalent(out, o.result, ec))
    throw std::invalid_argument("--out " + out + ": is the result file itself");
  const fs::path parent = fs::path(out).parent_path();
  checkOutputFolder(parent.empty() ? "." : parent.string());
  std::string text;
  try {
    text = trajectoryCsv(exportTrajectory(*opened.prepared, opened.result, o.trajectory));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(o.result + ": " + e.what());
  }
  if (!parent.empty()) {
    fs::create_directories(parent, ec);
    if (ec || !fs::is_directory(parent, ec))
      throw std::runtime_error(parent.string() + ": cannot create the output folder");
  }
  writeFileAtomically(out, text);
  std::printf("%s: %d step%s of %.4f s at %g Hz, %s; base pose of link '%s'\n", o.result.c_str(),
              o.trajectory.steps, o.trajectory.steps == 1 ? "" : "s",
              opened.prepared->study().problem.timing.step_duration_s, o.trajectory.rate_Hz,
              o.trajectory.degrees ? "deg and deg/s" : "rad and rad/s",
              opened.prepared->model()
                  .links()[static_cast<std::size_t>(opened.prepared->model().rootLink())]
                  .name.c_str());
  printWritten(parent.empty() ? "." : parent.string(), {out});
  std::fflush(stdout);
  if (std::ferror(stdout)) throw std::runtime_error("cannot write to standard output");
  return 0;
}

}  // namespace

Command addExport(CLI::App& cli) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* c = cli.add_subcommand(
      "export", "Write a result file's gait as trajectory.csv for a robot, without solving");
  c->footer(
      "The gait walked over --steps steps (leg exchange applied) in continuous time, in the\n"
      "world frame W (the first stance sole at t = 0: x forward, y left, z up), resampled from\n"
      "its splines: one column per URDF joint (locked ones at their lock values), the root\n"
      "link's pose and the centre of mass in W. docs/file-formats.md has every column.\n"
      "Exit 0: written; 2: bad input (nothing written).\n");
  c->add_option("result", o->result, "A result.json written by optimize or sweep")
      ->type_name("RESULT.json")
      ->required();
  c->add_option("--rate", o->trajectory.rate_Hz, "Samples per second (e.g. 100, 500, 1000)")
      ->type_name("HZ")
      ->capture_default_str();
  c->add_option("--steps", o->trajectory.steps, "Steps (footfalls); 2 is one period")
      ->type_name("N")
      ->transform(decimalInteger())
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  c->add_flag("--degrees", o->trajectory.degrees, "Deg and deg/s instead of rad and rad/s");
  c->add_option("--out", o->out, "The file to write (default: trajectory.csv beside RESULT)")
      ->type_name("FILE");
  refuseEmpty(*c);
  return {c, [o] { return exportResult(*o); }};
}

}  // namespace gs::cli
