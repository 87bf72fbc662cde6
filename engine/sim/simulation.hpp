#pragma once
// The planned gait walked in MuJoCo (docs/simulation.md): the robot of sim/mjcf.hpp starts at
// the plan's state at t = 0⁺ with the stance sole flat on the ground and follows the cyclic
// half step over N half steps (the leg exchange, world positions, continuous time, as the
// trajectory export walks it) under joint-level control only:
//     τ = Γ_planned(t) + Kp (q_ref − q) + Kd (q̇_ref − q̇), clamped to the effort limits,
// with no balance controller, so that what the report shows is the plan's own quality.
// Plain C++: the MuJoCo calls are inside simulation.cpp.

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "optim/solver.hpp"
#include "run/prepared_study.hpp"

namespace gs {

struct SimulationOptions {
  int steps = 4;  ///< half steps (footfalls) to walk, 1 … 1000
      /// MuJoCo's step, (0, 1 ms]; 0: chosen for the gains, the largest of 0.5, 0.25, 0.1, 0.05,
  /// 0.025, 0.01 ms that keeps every joint loop stable (SimulationGains) and divides the
  /// actuator delay. SimulationResult::options holds the one used.
  double timestep_s = 0.0;
  /// Per leg joint gains in chain order; empty: the defaults (defaultSimulationGains).
  std::vector<double> kp_Nm_per_rad, kd_Nms_per_rad;
  double friction_scale = 1.0;    ///< μ in the simulation = this · the study's μ
  double trunk_mass_scale = 1.0;  ///< the trunk body's mass and inertia times this
  double actuator_delay_s = 0.0;  ///< the torque applied at t is the one computed at t − delay
  double armature_kgm2 = 0.0;     ///< rotor inertia at each leg hinge (MjcfOptions)
  /// A fall: the trunk below this fraction of its planned height, or tilted (its z axis
  /// from the plan's) by more than fall_tilt_rad.
  double fall_height_fraction = 0.6;
  double fall_tilt_rad = 0.7853981633974483;  // 45°
  double record_rate_Hz = 0.0;  ///< rows of the trace per second; 0: every MuJoCo step
};

/// The default gains, scaled to the robot (docs/simulation.md, "Gains"): with m the total
/// mass, h the trunk's planned height above the stance sole at t = 0 and g = 9.81 m/s²,
///     Kp = 8 m g h (N m/rad)  (a 1 rad error makes 8 times the robot's tipping moment)
///     Kd_i = 2 ζ sqrt(Kp M_ii), ζ = 1, M_ii the joint's diagonal entry of MuJoCo's joint-space
///            inertia at the start posture (the free-floating robot: what the joint moves
///            alone), capped by the step's stability, Kd_i ≤ M_ii / Δt.
struct SimulationGains {
  std::vector<double> kp_Nm_per_rad, kd_Nms_per_rad;  ///< chain order
  /// m_i = 1 / (M⁻¹)_ii of each joint at the start (kg m²): what the defaults and the
  /// stability check (the explicit loop, 2 Kd dt / m_i + Kp dt² / m_i ≤ 1) use.
  std::vector<double> effective_inertia_kgm2;
  std::string how;  ///< one line: how they were chosen
};

/// What was measured for one leg joint.
struct JointTracking {
  std::string joint;
  double kp_Nm_per_rad = 0.0, kd_Nms_per_rad = 0.0;
  double rms_error_rad = 0.0, peak_error_rad = 0.0;  ///< q − q_ref
  double rms_torque_difference_Nm = 0.0;             ///< applied − planned
  double peak_applied_torque_Nm = 0.0, peak_planned_torque_Nm = 0.0;
  double effort_limit_Nm = 0.0;
  double clipped_fraction = 0.0;  ///< of the steps where the command exceeded the limit
};

struct SimulationReport {
  bool completed = false;   ///< ran to the end (not cancelled)
  bool walked_all = false;  ///< all N half steps without a fall
  int steps_requested = 0;
  int steps_walked = 0;  ///< half steps finished before a fall
  double simulated_time_s = 0.0;
  std::optional<double> fall_time_s;
  std::string fall_reason;  ///< "trunk height 0.12 m < 60 % of the planned 0.25 m", …
  std::string verdict;      ///< one line
      /// The trunk's travel from the start: the plan's length, and how far it got along the plan's
  /// direction of travel.
  double planned_distance_m = 0.0, reached_distance_m = 0.0;
  /// The trunk's yaw at the end (it swings within a half step, so read it with the direction).
  double planned_heading_rad = 0.0, reached_heading_rad = 0.0;
  /// The direction of travel: atan2(Δy, Δx) of the trunk from the start to the end.
  double planned_direction_rad = 0.0, reached_direction_rad = 0.0;
  /// Where the trunk ended across the plan's direction of travel, from the plan's end
  /// (positive: to the left).
  double lateral_deviation_m = 0.0;
  std::vector<JointTracking> joints;  ///< chain order
  /// Stance foot slip: how far the stance sole's centre moved on the ground (x-y) during a
  /// half step, from where it was when it first carried load (1 % of the weight) in that half
  /// step; the largest over the half steps.
  double max_slip_m = 0.0;
  std::vector<double> slip_per_step_m;
  /// The stance sole's contact force and CoP (in the sole's own frame, from MuJoCo's contact
  /// forces) against the plan's, over the samples where both exist.
  double cop_rms_difference_m = 0.0, cop_peak_difference_m = 0.0;
  double force_rms_difference_N = 0.0, force_peak_difference_N = 0.0;
  /// Share of the samples where the planned stance foot carried no load in MuJoCo.
  double stance_unloaded_fraction = 0.0;
  double clipped_fraction = 0.0;  ///< of all joint-steps (the mean of the joints' fractions)
  double any_joint_clipped_fraction = 0.0;  ///< of the steps where at least one joint clipped
  double wall_time_s = 0.0;
};

/// The simulation at the trace's rate. Vectors of 12 are in chain order (the study's stance
/// chain: the URDF joint named joints[i] is the one of chain index i in every half step).
struct SimulationTrace {
  std::vector<std::string> joints;  ///< 12 leg joints, chain order
  std::vector<double> t_s;
  std::vector<int> step;    ///< half step m, 0-based
  std::vector<int> stance;  ///< 0: the study's stance sole (even m), 1: the other
  std::vector<Vector12d> q_ref_rad, q_rad, qd_ref_radps, qd_radps;
  std::vector<Vector12d> torque_planned_Nm, torque_applied_Nm;
  std::vector<Pose> X_W_trunk, X_W_trunk_planned;
  /// Stance sole: MuJoCo's contact force (in the actual sole frame) and CoP (NaN: no load),
  /// the plan's (in S).
  std::vector<Eigen::Vector3d> force_sole_N, force_planned_N;
  std::vector<Eigen::Vector2d> cop_sole_m, cop_planned_m;
  std::vector<double> swing_contact_force_N;  ///< normal force on the swing sole
};

struct SimulationResult {
  SimulationOptions options;
  std::string solve_status;  ///< of the solve simulated ("converged", "infeasible", …)
  std::string first_stance_sole, second_stance_sole;  ///< of even and of odd half steps
  double cost_J = 0.0;                                ///< its J
  SimulationGains gains;
  SimulationReport report;
  SimulationTrace trace;
};

/// Called about every 10 ms of simulated time with the time reached and the end time; return
/// false to cancel (the result then has report.completed = false and the trace so far).
using SimulationProgress = std::function<bool(double t_s, double t_end_s)>;

/// Throws std::invalid_argument, naming the option and its value (times in ms), for options out
/// of range, a gain that is negative or not finite (naming the joint of `joints`, chain order),
/// or an actuator delay that is not a whole number of timesteps.
void checkSimulationOptions(const SimulationOptions& options,
                            const std::vector<std::string>& joints = {});

/// Throws std::invalid_argument for bad options (checkSimulationOptions), gains too high for the
/// timestep (the explicit joint loop's stability, SimulationGains) or a result without a gait,
/// std::runtime_error when MuJoCo refuses the model (its message).
SimulationResult simulateGait(const PreparedStudy& prepared, const SolveResult& result,
                              const SimulationOptions& options,
                              const SimulationProgress& progress = {});

/// The default gains for `prepared`'s robot at the plan's start (see SimulationGains).
SimulationGains defaultSimulationGains(const PreparedStudy& prepared, const SolveResult& result,
                                       double timestep_s, double armature_kgm2 = 0.0);

/// The standing check (docs/simulation.md): the robot at the zero posture, both soles flat on
/// the floor, under PD alone (τ = −Kp q − Kd q̇, no feed-forward; the default gains at that
/// posture unless `options` gives some), for `duration_s`.
struct StandingReport {
  double duration_s = 0.0;
  double timestep_s = 0.0;             ///< the step used
  double max_joint_error_rad = 0.0;    ///< largest |q| over the joints and the run
  double final_joint_error_rad = 0.0;  ///< largest |q| at the end
  double trunk_drift_m = 0.0;          ///< the trunk's largest distance from where it started
  double trunk_tilt_rad = 0.0;         ///< its largest tilt from its start attitude
  double final_trunk_speed_mps = 0.0;
  double min_sole_force_z_N[2] = {0.0, 0.0};  ///< the least normal force of r_sole, l_sole
                                              ///< over the last second
  SimulationGains gains;
};
/// `posture_rad` (chain order; default the zero posture) must put both soles flat on the
/// floor with the study's stance sole at the origin (a double-support posture).
StandingReport simulateStanding(const PreparedStudy& prepared, double duration_s,
                                const SimulationOptions& options = {},
                                const std::optional<Vector12d>& posture_rad = std::nullopt);

/// sim.json's text ("gaitstudio.simulation" version 1: options, gains, report).
std::string simulationJson(const PreparedStudy& prepared, const SimulationResult& sim);
/// sim.csv's text: one row per trace sample, every column named with its unit.
std::string simulationCsv(const SimulationResult& sim);
/// The one-screen summary the CLI prints.
std::string simulationSummary(const SimulationResult& sim);
/// Writes `dir`/sim.json and `dir`/sim.csv atomically (the folder created if missing).
void writeSimulationFiles(const PreparedStudy& prepared, const SimulationResult& sim,
                          const std::string& dir);

}  // namespace gs
