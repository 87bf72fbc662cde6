#pragma once
// Result files of a solve (docs/file-formats.md): result.json ("gaitstudio.result" version
// 1, whose key names are a public contract) and samples.csv (one row per sample, every
// column named with its unit). Texts are built in memory; writeResultFiles writes them
// atomically, all or nothing.

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "optim/limits.hpp"
#include "run/energy.hpp"
#include "run/prepared_study.hpp"

namespace gs {

/// Figures of a solved half step worth reading first (result.json's "summary" block and
/// what `optimize` prints): how the ground carries the robot and how far the CoP stays from
/// the sole's edges.
struct ResultSummary {
  double mean_ground_force_z_N = 0.0;  ///< (1/T_s) ∫ F_z dt (trapezoid rule)
  double weight_N = 0.0;               ///< m g
  double impulse_z_N_s = 0.0;          ///< vertical impact impulse on the landing sole
  /// (∫ F_z dt + impulse_z) / (m g T_s): 1 for a periodic gait (vertical momentum balance).
  double vertical_momentum_balance = 0.0;
  double min_cop_margin_m =
      0.0;  ///< smallest distance from the CoP to a sole edge, over the samples
  double max_abs_torque_Nm = 0.0;  ///< over joints and samples
  double max_abs_joint_rate_radps = 0.0;
  /// Work, electrical energy (with motor constants), cost of transport (run/energy.hpp).
  GaitEnergy energy;
};
ResultSummary summarizeResult(const PreparedStudy& prepared, const GaitEvaluation& evaluation);
/// The energy figures as result.json's summary.energy (and map.json's) writes them: each key
/// of GaitEnergy, null where it is NaN (no motor constants, no distance walked).
nlohmann::json energyJson(const GaitEnergy& energy);

/// What limits `result`, a solve of `prepared`'s problem (optim/limits.hpp): its groups, with
/// the multipliers' cost_drop_percent when the solve converged. The one list result.json,
/// optimize, sweep.json and the app show.
std::vector<LimitingGroup> limitsOfSolve(const PreparedStudy& prepared, const SolveResult& result);

/// result.json's text for `result`, a solve of `prepared`'s problem.
std::string resultToJson(const PreparedStudy& prepared, const SolveResult& result);
/// result.json's "solution" block alone (a JSON object's text, the same keys and values as in
/// resultToJson): what a map file records for each point.
std::string resultSolutionJson(const PreparedStudy& prepared, const SolveResult& result);

/// samples.csv's text: t_s, then q, qd, qdd and torque of each joint (chain order, URDF
/// names), ground force and moment (in S, about S's origin) and the CoP (x, y in S; empty
/// where the foot carries no load).
std::string samplesToCsv(const PreparedStudy& prepared, const SolveResult& result);

/// A number for a CSV field: `significant` digits (17 reads back exactly), −0 as 0, and an
/// empty field when it is not finite.
std::string csvNumber(double x, int significant = 17);

/// Writes `dir`/result.json and `dir`/samples.csv (the folder is created if missing).
void writeResultFiles(const PreparedStudy& prepared, const SolveResult& result,
                      const std::string& dir);

/// What a warm start needs from a result file: its parameter vector and the model it was
/// solved for. Throws std::invalid_argument naming the file and the key at fault.
struct ResultParameters {
  Eigen::VectorXd parameters;
  std::vector<std::string> joints;
  std::string stance_sole;
  int segments = 0;
};
ResultParameters readResultParameters(const std::string& path);
/// The same from result.json's text; `source` names it in messages. readResultParameters
/// reads the file (regular, at most 256 MiB) and calls this.
ResultParameters parseResultParameters(const std::string& text, const std::string& source);

/// readResultParameters, then checks it fits `prepared` (same joints in the same order,
/// same stance sole, same n); returns the parameter vector.
Eigen::VectorXd warmStartFromResult(const PreparedStudy& prepared, const std::string& path);
/// The same check on parameters already read; `source` names the result in messages.
Eigen::VectorXd warmStartFromParameters(const PreparedStudy& prepared,
                                        const ResultParameters& parameters,
                                        const std::string& source);

/// A result file (`optimize`'s result.json, a sweep's result-v*.json, the app's export)
/// opened to be looked at: its own study ($.study, with the model $.model.urdf names),
/// prepared, and the solve re-evaluated at $.solution.parameters; the status, message,
/// iterations, evaluations, restarts and wall time are the file's. Throws
/// std::invalid_argument naming the file and the key at fault, or what in the model no
/// longer fits the file (another chain, stance sole or n).
struct OpenedResult {
  std::shared_ptr<const PreparedStudy> prepared;
  SolveResult result;
};
OpenedResult openResultFile(const std::string& path);

}  // namespace gs
