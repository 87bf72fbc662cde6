#pragma once
// Solving the optimal-gait problem with NLopt's SLSQP (sequential quadratic programming, as
// the paper's fmincon) and exact gradients. The problem knows parameters, cost and
// constraints; this file knows NLopt.

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "optim/gait_problem.hpp"

namespace gs {

/// Which iteration solves the problem. Both are the method of the paper's fmincon (SQP with a
/// quasi-Newton model and an L1 merit line search) on the same scaled rows:
///   - Sqp: GaitStudio's own (optim/sqp.hpp), whose subproblem works on the rows near
///     activity and checks every row; the default;
///   - Slsqp: NLopt's SLSQP, whose subproblem transforms every row at every iteration (or
///     SolverSettings::subproblem_rows of them); the baseline of bench_gait.
enum class SolverAlgorithm { Sqp, Slsqp };
const char* toString(SolverAlgorithm a);  ///< "sqp", "slsqp": the study file's words
std::optional<SolverAlgorithm> solverAlgorithmFromString(const std::string& name);

enum class SolveStatus { Converged, Infeasible, IterationLimit, Cancelled, Failed };
const char* toString(SolveStatus s);

/// One report per SLSQP iteration: the point where NLopt asks for gradients, i.e. the start
/// and the end of every line search (line-search trial points are evaluations, not iterations).
struct IterationReport {
  int iteration = 0;
  int evaluation = 0;
  double cost_J = 0.0;
  double max_violation = 0.0;
  double elapsed_s = 0.0;
};

struct SolverSettings {
  SolverAlgorithm algorithm = SolverAlgorithm::Sqp;
  int max_evaluations = 500;
  double ftol_rel = 1e-10;
  double xtol_rel = 1e-8;
  double feasibility_tolerance = 1e-6;  ///< a point is feasible when every margin ≥ −this
  /// After a first SLSQP run that ends infeasible, look for a feasible point with the
  /// feasibility phases (solver.cpp). Not a study setting: a sweep turns it off for warm
  /// starts at speeds that already have a feasible gait, where an infeasible end only means
  /// that the neighbour's gait was not a better start.
  bool feasibility_phases = true;
  /// How many inequality rows SLSQP's subproblem sees. 0: every row (the default, and the
  /// baseline of bench_gait). R > 0: R slots, re-filled at every SLSQP iteration with the rows
  /// of largest scaled value (the most nearly active or most violated); a slot keeps its row
  /// while that row stays among the R largest (solver.cpp, "Subproblem rows"). Feasibility is
  /// still judged on every row. Faster per iteration (the subproblem costs in proportion to
  /// its rows) but, from a cold start, a different path: docs/performance.md.
  /// SLSQP only: the own SQP's subproblem always answers for every row.
  int subproblem_rows = 0;
};
/// The largest SolverSettings::subproblem_rows a study may ask for (more than any problem has:
/// every row is then handed on).
inline constexpr int kMaxSubproblemRows = 1000000;

// The parameter box and the default start: gait/gait_start.hpp (ParameterBounds,
// defaultInitialGuess) and their forms for a GaitProblem in optim/gait_problem.hpp.

struct SolveResult {
  SolveStatus status = SolveStatus::Failed;
  std::string message;        ///< NLopt's reason, or the violated constraints
  Eigen::VectorXd P;          ///< the returned point (best feasible one seen, if any)
  GaitEvaluation evaluation;  ///< at P
  int iterations = 0;         ///< SQP iterations (gradient evaluations)
  int evaluations = 0;        ///< evaluations of cost and constraints (distinct points)
  int restarts = 0;           ///< runs after an infeasible first end (solver.cpp)
  SolverAlgorithm algorithm = SolverAlgorithm::Sqp;  ///< which iteration solved it
  /// The inequality rows the subproblem had: SLSQP's SolverSettings::subproblem_rows, or every
  /// row.
  int subproblem_rows = 0;
  double wall_time_s = 0.0;
};

/// Minimises J from P0 (clamped into defaultParameterBounds). `progress` is called once
/// per iteration; setting `*cancel` stops the solve at the next evaluation (status
/// Cancelled, best feasible point so far). Inside NLopt's loop the problem is evaluated
/// unnamed, with gradients only where NLopt asks for them; SolveResult::evaluation is the
/// named evaluation of the returned point.
///
/// Trouble ends the solve with status Failed and a message naming the cause, never an
/// exception (only a P0 of the wrong size throws std::invalid_argument):
///   - the start cannot be evaluated (an unreachable double-support pose, a singular inertia
///     matrix at the impact, a non-finite P0) or its evaluation is not finite: message
///     "the starting point cannot be evaluated: …" / "… is not finite: …", P = P0 (as
///     given: it is evaluated before it is clamped into the box), `evaluation` empty;
///   - an evaluation inside the loop gives a non-finite cost, constraint value or gradient
///     entry: the solve stops at once ("evaluation k gave a non-finite value: constraint
///     'torque r_knee t=0.116s' is nan; …"), P the best feasible point seen, else the last
///     point with finite values, and `evaluation` its (finite) evaluation;
///   - NLopt reports an internal error: its text, with the evaluation count.
/// A line-search trial point that cannot be evaluated (an unreachable pose) is not trouble:
/// SLSQP is steered back from it.
SolveResult solveGait(const StanceChain& chain, const GaitProblem& problem,
                      const Eigen::VectorXd& P0, const SolverSettings& settings,
                      const std::function<void(const IterationReport&)>& progress = {},
                      const std::atomic<bool>* cancel = nullptr);

}  // namespace gs
