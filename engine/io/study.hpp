#pragma once
// Study files (JSON, "gaitstudio.study" version 1; docs/file-formats.md): everything needed to
// pose the optimal-gait problem. Loading is strict: unknown keys, wrong types and
// out-of-range values are refused with the key path named ("$.contact.friction_coefficient").

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "model/biped.hpp"
#include "optim/solver.hpp"

namespace gs {

struct JointLimitOverride {
  std::optional<double> lower_rad, upper_rad, velocity_radps, effort_Nm;
  /// The actuator model (docs/design-studies.md, "Servos and energy"): the envelope's stall
  /// torque and no-load speed (both or neither), the motor's gear ratio, torque constant and
  /// winding resistance (k_t and R both or neither; N defaults to 1).
  std::optional<double> stall_torque_Nm, no_load_speed_radps, gear_ratio, torque_constant_NmpA,
      winding_resistance_ohm;
};

struct Study {
  std::string urdf_path;  ///< as written: relative to the study file's folder, or absolute
  std::string stance_sole = "r_sole";
  /// model.locked_joints and model.feet: how the biped is found in the URDF (model/biped.hpp).
  BipedSettings biped;
  /// model.package_paths: folders for package://NAME/… URIs, relative to the study's folder.
  std::vector<std::string> package_paths;
  GaitProblemSettings problem;  ///< timing, contact, geometry, imposed speed (0 = free)
  std::map<std::string, JointLimitOverride> joints;  ///< per URDF joint name
  SolverSettings solver;
  std::optional<std::vector<double>> initial_guess;  ///< a parameter vector P, if given

  /// The URDF path resolved against `study_dir` (the study file's folder).
  std::string resolvedUrdf(const std::string& study_dir) const;
  /// package_paths resolved against `study_dir`.
  std::vector<std::string> resolvedPackagePaths(const std::string& study_dir) const;
  /// URDF limits with this study's overrides; throws naming an override for a joint that is
  /// not on the chain.
  JointLimitSet limits(const StanceChain& chain) const;
  /// The leg joints' missing or placeholder limits (BipedReport::limit_issues) that this
  /// study's "joints" section does not set: what a solve waits for.
  std::vector<LimitIssue> unsettledLimits(const std::vector<LimitIssue>& issues) const;
  /// `report`'s warnings without those about limits this study sets (settled: no longer news).
  std::vector<std::string> unsettledWarnings(const BipedReport& report) const;
};

/// "the solve needs ... : 'j' (why; set $.joints.j.velocity_radps), ..." for `unsettled`.
std::string unsettledLimitsMessage(const std::vector<LimitIssue>& unsettled);

/// Parses study JSON; `source` names it in messages. Throws std::invalid_argument.
Study parseStudy(const std::string& json_text, const std::string& source);
/// Reads and parses a study file (regular file, at most 4 MiB).
Study loadStudyFile(const std::string& path);
/// The study as JSON text (the format parseStudy reads).
std::string studyToJson(const Study& study);
/// Writes atomically (temporary file in the same folder, then rename); throws on failure
/// and leaves no partial file.
void saveStudyFile(const Study& study, const std::string& path);

}  // namespace gs
