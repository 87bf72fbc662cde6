// gaitstudio-cli init: a study for any robot's URDF (docs/own-robot.md, "A study for any
// robot"). Analyses the URDF as a solve would, scales the paper's study to the robot, checks
// that the study prepares, writes it atomically and says what it found and what is left.

#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>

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

}  // namespace

int init(const std::vector<std::string>& args) {
  std::optional<std::string> urdf, out;
  std::vector<std::string> package_paths;
  bool force = false;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--urdf")
      urdf = optionValue(args, i);
    else if (args[i] == "--package-path")
      package_paths.push_back(optionValue(args, i));
    else if (args[i] == "--out")
      out = optionValue(args, i);
    else if (args[i] == "--force")
      force = true;
    else
      throw UsageError("unknown option '" + args[i] + "' for init");
  }
  if (!urdf) throw UsageError("init needs --urdf PATH (the robot's URDF)");

  // The analysis, as a solve does it; anything refused here is bad input and writes nothing.
  NewStudy made = newStudyForUrdf(*urdf, package_paths);
  const fs::path out_path = out ? fs::path(*out) : fs::path(made.defaultFileName());
  std::error_code ec;
  if (fs::exists(out_path, ec) && !force) {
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

}  // namespace gs::cli
