// gaitstudio-cli init: a study for any robot's URDF (docs/own-robot.md, "A study for any
// robot"). Analyses the URDF as a solve would, scales the paper's study to the robot, checks
// that the study prepares, writes it atomically and says what it found and what is left.

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "cli.hpp"
#include "io/study.hpp"
#include "run/prepared_study.hpp"
#include "run/study_defaults.hpp"

namespace gs::cli {

namespace fs = std::filesystem;

namespace {

/// `p` relative to `base` when it can be written so, else absolute (both made absolute first).
std::string relativeTo(const fs::path& p, const fs::path& base) {
  std::error_code ec;
  const fs::path abs = fs::absolute(p, ec).lexically_normal();
  const fs::path rel = abs.lexically_relative(fs::absolute(base, ec).lexically_normal());
  return rel.empty() ? abs.string() : rel.string();
}

struct InitOptions {
  std::string urdf;
  std::string out;  // empty: ROBOT.json here
  std::vector<std::string> package_paths;
  bool force = false;
};

int init(const InitOptions& o) {
  // The analysis, as a solve does it; anything refused here is bad input and writes nothing.
  NewStudy made = newStudyForUrdf(o.urdf, o.package_paths);
  const fs::path out_path = !o.out.empty() ? fs::path(o.out) : fs::path(made.defaultFileName());
  std::error_code ec;
  if (fs::exists(out_path, ec) && !o.force) {
    throw std::invalid_argument(out_path.string() +
                                " exists; init does not replace a study unless --force is given");
  }
  const fs::path out_dir = out_path.has_parent_path() ? out_path.parent_path() : fs::path(".");
  checkOutputFolder(out_dir.string());
  Study& s = made.scaled.study;
  s.urdf_path = relativeTo(s.urdf_path, out_dir);
  for (std::string& d : s.package_paths) d = relativeTo(d, out_dir);
  // The study must prepare as written from where it is written.
  (void)PreparedStudy::prepare(s, out_dir.string(), PreparedStudy::Purpose::Edit);
  saveStudyFile(s, out_path.string());

  std::cout << made.describe();
  std::cout << "\nwrote " << out_path.string() << "\n";
  if (!made.unsettled.empty()) {
    std::cout << "not ready to solve: " << unsettledLimitsMessage(made.unsettled) << "\n";
  } else {
    std::cout << "next: gaitstudio-cli optimize --study " << out_path.string() << "\n";
  }
  std::cout.flush();
  if (!std::cout) throw std::runtime_error("cannot write the report to standard output");
  return made.unsettled.empty() ? 0 : kExitNotConverged;
}

}  // namespace

Command addInit(CLI::App& cli) {
  auto o = std::make_shared<InitOptions>();
  CLI::App* c =
      cli.add_subcommand("init", "Write a study for a robot's URDF, scaled from the paper's");
  c->footer(
      "The paper's study scaled to the robot: its legs, soles and locked joints found as a\n"
      "solve finds them, the limits the URDF leaves out listed (docs/own-robot.md). Exit 0:\n"
      "ready to solve; 1: written, leg limits still to set; 2: bad input, nothing written.\n");
  c->add_option("--urdf", o->urdf, "The robot's URDF")->type_name("PATH")->required();
  addPackagePathOption(*c, o->package_paths);
  c->add_option("--out", o->out, "The study file to write (default: ROBOT.json here)")
      ->type_name("STUDY.json");
  c->add_flag("--force", o->force, "Replace an existing study file");
  refuseEmpty(*c);
  return {c, [o] { return init(*o); }};
}

}  // namespace gs::cli
