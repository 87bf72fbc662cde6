// gaitstudio-cli init: a study for any robot's URDF (docs/own-robot.md, "A study for any
// robot"). Analyses the URDF as a solve would, scales the paper's study to the robot, checks
// that the study prepares, writes it atomically and says what it found and what is left.

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>
#include <stdexcept>

#include "cli.hpp"
#include "io/study.hpp"
#include "model/biped.hpp"
#include "model/chain.hpp"
#include "model/mesh.hpp"
#include "model/summary.hpp"
#include "model/symmetry.hpp"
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

}  // namespace

int init(const std::vector<std::string>& args) {
  std::optional<std::string> urdf, out;
  std::vector<std::string> package_paths;
  bool force = false;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--urdf") urdf = optionValue(args, i);
    else if (args[i] == "--package-path") package_paths.push_back(optionValue(args, i));
    else if (args[i] == "--out") out = optionValue(args, i);
    else if (args[i] == "--force") force = true;
    else throw UsageError("unknown option '" + args[i] + "' for init");
  }
  if (!urdf) throw UsageError("init needs --urdf PATH (the robot's URDF)");

  // The analysis, as a solve does it; anything refused here is bad input and writes nothing.
  const Model urdf_model = Model::loadUrdfFile(*urdf, package_paths);
  Biped biped = analyseBiped(urdf_model);
  const StanceChain chain = StanceChain::build(biped.model, "r_sole");
  SymmetryReport sym;
  (void)symmetrise(biped.model, chain, &sym);  // throws for a robot beyond the tolerances
  std::vector<std::string> mesh_warnings;
  const auto meshes = loadModelMeshes(biped.model, &mesh_warnings);
  const ModelSummary summary = summarize(biped.model, chain, meshes);
  ScaledStudy scaled = scaledStudy(biped.report, summary.sole_length_m.value_or(0.0), summary.sole_width_m.value_or(0.0));

  // The default name is the robot's, as a file name in the working folder (never a path).
  std::string name = fs::path(urdf_model.name()).filename().string();
  if (name.empty() || name == "." || name == "..") name = "study";
  const fs::path out_path = out ? fs::path(*out) : fs::path(name + ".json");
  std::error_code ec;
  if (fs::exists(out_path, ec) && !force) {
    throw std::invalid_argument(out_path.string() + " exists; init does not replace a study unless --force is given");
  }
  const fs::path out_dir = out_path.has_parent_path() ? out_path.parent_path() : fs::path(".");
  checkOutputFolder(out_dir.string());
  Study& s = scaled.study;
  s.urdf_path = relativeTo(*urdf, out_dir);
  for (const std::string& d : package_paths) s.package_paths.push_back(relativeTo(d, out_dir));

  // The study must prepare as written; only the leg limits the URDF leaves out may be left
  // for the user (exit 1), anything else is refused before a file is written.
  const std::vector<LimitIssue> unsettled = s.unsettledLimits(biped.report.limit_issues);
  (void)PreparedStudy::prepare(s, out_dir.string(), PreparedStudy::Purpose::Edit);
  saveStudyFile(s, out_path.string());

  BipedReport report = biped.report;
  report.warnings.insert(report.warnings.end(), mesh_warnings.begin(), mesh_warnings.end());
  printBiped(report, sym);
  std::cout << std::fixed << std::setprecision(4) << "study defaults, scaled from the paper's SPEJBL study by the leg length L = "
            << biped.report.leg_length_m << " m (" << std::setprecision(3) << scaled.scale << " x 0.24 m)\n";
  for (const std::string& r : scaled.rules) std::cout << "  " << r << "\n";
  std::cout << "\nwrote " << out_path.string() << "\n";
  if (!unsettled.empty()) {
    std::cout << "not ready to solve: " << unsettledLimitsMessage(unsettled) << "\n";
  } else {
    std::cout << "next: gaitstudio-cli optimize --study " << out_path.string() << "\n";
  }
  std::cout.flush();
  if (!std::cout) throw std::runtime_error("cannot write the report to standard output");
  return unsettled.empty() ? 0 : kExitNotConverged;
}

}  // namespace gs::cli
