#pragma once
// The robot-ready export of a solved gait (docs/file-formats.md, "trajectory.csv"): the
// cyclic half step walked over N steps with the leg exchange applied (gait/walk.hpp), in
// continuous time and in a world frame, resampled at a chosen rate from the half step's
// splines themselves (not interpolated between the solve's samples), one column per URDF
// joint by name. A step is one of the paper's half steps: one stance phase, one footfall; the
// gait's period is two steps.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "run/prepared_study.hpp"

namespace gs {

struct TrajectoryExportOptions {
  double rate_Hz = 500.0;  ///< samples per second, in (0, 100 kHz]
  int steps = 2;           ///< half steps (footfalls), 1 … 1000
  bool degrees = false;    ///< revolute joints in deg and deg/s instead of rad and rad/s
};

/// Throws std::invalid_argument saying which option is wrong and why, in words (a rate that
/// is not a positive number, a step count out of range, more than 10⁷ rows), for a gait of
/// half step duration `step_duration_s`.
void checkTrajectoryExportOptions(const TrajectoryExportOptions& options, double step_duration_s);

/// The rows an export of these options has: t = k / rate_Hz for k = 0 … while t ≤ steps · T_s.
/// For options that checkTrajectoryExportOptions accepts (at most 10⁷).
long long trajectorySampleCount(const TrajectoryExportOptions& options, double step_duration_s);

struct ExportedTrajectory {
  TrajectoryExportOptions options;
  double step_duration_s = 0.0;                       ///< T_s
  std::string first_stance_sole, second_stance_sole;  ///< of even and of odd steps
  /// The leg joints, the right leg's six from the trunk to the foot, then the left leg's;
  /// then the joints the biped analysis locked (arms, head, waist; not the free base) at
  /// their lock values. Rows below index joints like this.
  std::vector<std::string> joint_names;
  int leg_joints = 0;                    ///< the first leg_joints names are the legs'
  std::vector<bool> joint_is_prismatic;  ///< in m and m/s whatever options.degrees says
  // Per sample k: t = k / rate_Hz, from 0 to the last such time at or before steps · T_s.
  std::vector<double> t_s;
  std::vector<int> step;     ///< m, 0-based: the step the sample belongs to (a sample at t = m T_s
                             ///< exactly is step m's first, after the impact; the last one is
                             ///< the end of the last step)
  Eigen::MatrixXd position;  ///< samples x joints: rad (or deg), m for prismatic joints
  Eigen::MatrixXd velocity;  ///< rad/s (or deg/s), m/s
  /// The link the base pose is of: the gait model's root, the trunk link the legs hang from
  /// (BipedReport::trunk; a massless dummy root link of the URDF is dropped before).
  std::string base_link;
  std::vector<Pose> X_W_base;  ///< base_link's pose in W
  /// The whole robot's centre of mass in W, from the URDF's masses (the solve uses the mirror
  /// average of a nearly symmetric robot; model/symmetry.hpp).
  std::vector<Eigen::Vector3d> p_W_com_m;
};

/// Walks `result`, a solve of `prepared`'s problem. Throws std::invalid_argument for bad
/// options (checkTrajectoryExportOptions) or a result without a gait (a solve that stopped
/// before its first evaluation).
ExportedTrajectory exportTrajectory(const PreparedStudy& prepared, const SolveResult& result,
                                    const TrajectoryExportOptions& options);

/// trajectory.csv's text: t_s, step, stance_sole, then q_<joint>_rad (or _deg / _m) and
/// qd_<joint>_radps (or _degps / _mps) of every joint, the root link's pose in W
/// (base_x_m, base_y_m, base_z_m, base_qw, base_qx, base_qy, base_qz) and the centre of mass
/// in W (com_x_m, com_y_m, com_z_m).
std::string trajectoryCsv(const ExportedTrajectory& trajectory);

}  // namespace gs
