#pragma once
// A study for any robot (`gaitstudio-cli init`, docs/own-robot.md "A study for any robot"):
// the paper's SPEJBL study scaled to the robot by its leg length L (hip to ankle at the zero
// posture) under dynamic similarity. Lengths scale with L; times with sqrt(L / g), so that the
// Froude number v² / (g L) of the reference gait is kept. SPEJBL itself (L = 0.24 m) gets
// the paper's study back, number for number.

#include <string>
#include <vector>

#include "io/study.hpp"
#include "model/biped.hpp"
#include "model/symmetry.hpp"

namespace gs {

/// The reference: SPEJBL and the paper's study (resources/studies/spejbl-paper.json).
struct ReferenceGait {
  static constexpr double leg_length_m = 0.24;     ///< SPEJBL, hip to ankle
  static constexpr double step_duration_s = 0.58;  ///< T_s
  static constexpr double max_hip_ankle_distance_m = 0.235;
  static constexpr double min_lateral_gap_m = 0.01;
  static constexpr double swing_clearance_m = 0.01;
  static constexpr double sole_length_m = 0.18, sole_width_m = 0.11;
};

struct ScaledStudy {
  Study study;
  double scale = 1.0;  ///< L / 0.24 m
  std::vector<std::string>
      rules;  ///< one line per scaled setting: "T_s 0.79 s = 0.58 s x sqrt(1.875), to 0.01 s"
};

/// The study for `report`'s robot, scaled from the reference. Rounding: T_s to 0.01 s,
/// l_hip to 5 mm, gap and clearance to 1 mm, the sole to 1 mm. The sole is the derived one
/// (`report.soles`), else `mesh_sole_length_m` x `mesh_sole_width_m` (the stance foot's
/// meshes, run/model_summary.hpp) when > 0, else SPEJBL's scaled. The locked joints are written
/// at the postures the analysis used (mimic joints follow their leader and are left out).
/// Throws std::invalid_argument for a leg length that is not positive and finite.
ScaledStudy scaledStudy(const BipedReport& report, double mesh_sole_length_m = 0.0,
                        double mesh_sole_width_m = 0.0);

}  // namespace gs

namespace gs {

/// What `gaitstudio-cli init` and the app's File ▸ New Study from URDF make of a URDF: the
/// analysis a solve would do, and the scaled study for it (its model and package paths
/// absolute; written relative by whoever saves it). The study prepares for editing as it
/// is; `unsettled` lists the leg limits the user must still set before it solves.
struct NewStudy {
  ScaledStudy scaled;
  BipedReport report;  ///< with the mesh warnings appended
  SymmetryReport symmetry;
  std::vector<LimitIssue> unsettled;
  std::string robot_name;  ///< the URDF's <robot name>
  /// The default study file name: the robot's name as a file name ("study.json" if none).
  std::string defaultFileName() const;
  /// describeBiped() of the report, then the scaled settings and what is left to do.
  std::string describe() const;
};

/// Throws std::invalid_argument naming the URDF and what is wrong (the same refusals as a
/// solve: malformed URDF, no two six-joint legs, asymmetric beyond the tolerances, …).
NewStudy newStudyForUrdf(const std::string& urdf_path,
                         const std::vector<std::string>& package_paths = {});

/// The analysis as text, one fact a line: trunk, free base, each leg's joints with their
/// axes and classes, the soles, the locked joints, the symmetry, the warnings.
std::string describeBiped(const BipedReport& report, const SymmetryReport& symmetry);

}  // namespace gs
