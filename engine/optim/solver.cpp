#include "optim/solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include <nlopt.hpp>

#include "optim/sqp.hpp"

namespace gs {

const char* toString(SolverAlgorithm a) {
  switch (a) {
    case SolverAlgorithm::Sqp: return "sqp";
    case SolverAlgorithm::Slsqp: return "slsqp";
  }
  return "sqp";
}

std::optional<SolverAlgorithm> solverAlgorithmFromString(const std::string& name) {
  if (name == "sqp") return SolverAlgorithm::Sqp;
  if (name == "slsqp") return SolverAlgorithm::Slsqp;
  return std::nullopt;
}

const char* toString(SolveStatus s) {
  switch (s) {
    case SolveStatus::Converged: return "converged";
    case SolveStatus::Infeasible: return "infeasible";
    case SolveStatus::IterationLimit: return "iteration limit";
    case SolveStatus::Cancelled: return "cancelled";
    case SolveStatus::Failed: return "failed";
  }
  return "failed";
}

namespace {

/// NLopt's result code in words, with the code for those who know NLopt.
std::string nloptResultInWords(nlopt::result res, const SolverSettings& settings) {
  std::ostringstream m;
  const bool own = settings.algorithm == SolverAlgorithm::Sqp;
  switch (res) {
    case nlopt::SUCCESS:
      m << (own ? "the SQP step is zero at a feasible point (a KKT point)"
                : "SLSQP reports success");
      break;
    case nlopt::STOPVAL_REACHED: m << "the cost reached the requested stop value"; break;
    case nlopt::FTOL_REACHED:
      m << "J changed by less than ftol_rel × |J| (ftol_rel " << settings.ftol_rel
        << ") in an iteration";
      break;
    case nlopt::XTOL_REACHED:
      m << "the parameters changed by less than xtol_rel × |P| (xtol_rel " << settings.xtol_rel
        << ") in an iteration";
      break;
    case nlopt::MAXEVAL_REACHED: m << "the evaluation limit was reached"; break;
    case nlopt::MAXTIME_REACHED: m << "the time limit was reached"; break;
    case nlopt::FAILURE:
      m << (own ? "the SQP subproblem could not be solved, not even relaxed"
                : "NLopt failed without saying why");
      break;
    case nlopt::INVALID_ARGS: m << "NLopt refused its arguments"; break;
    case nlopt::OUT_OF_MEMORY: m << "NLopt ran out of memory"; break;
    case nlopt::ROUNDOFF_LIMITED:
      m << (own ? "the SQP line search found no decrease, even with a fresh quasi-Newton model"
                : "SLSQP could make no more progress (roundoff)");
      break;
    case nlopt::FORCED_STOP: m << "the solve was stopped"; break;
    default: m << "NLopt ended"; break;
  }
  if (!own) m << " (NLopt result " << static_cast<int>(res) << ")";
  return m.str();
}

/// The two iterations behind one interface: GaitStudio's own SQP (optim/sqp.hpp) and NLopt's
/// SLSQP, with NLopt's callback signatures and result codes, so that the restarts and the
/// feasibility phases below drive either.
class Optimizer {
 public:
  Optimizer(SolverAlgorithm algorithm, unsigned n) {
    if (algorithm == SolverAlgorithm::Slsqp) {
      nlopt_.emplace(nlopt::LD_SLSQP, n);
    } else {
      own_.emplace(n);
    }
  }
  void setBounds(const std::vector<double>& lower, const std::vector<double>& upper) {
    if (nlopt_) {
      nlopt_->set_lower_bounds(lower);
      nlopt_->set_upper_bounds(upper);
    } else {
      own_->setBounds(lower, upper);
    }
  }
  void setObjective(nlopt::func f, void* data) {
    if (nlopt_) {
      nlopt_->set_min_objective(f, data);
    } else {
      own_->setObjective(f, data);
    }
  }
  void addInequalities(nlopt::mfunc c, void* data, unsigned m, double tol) {
    if (nlopt_) {
      nlopt_->add_inequality_mconstraint(c, data, std::vector<double>(m, tol));
    } else {
      own_->setInequalities(c, data, m, tol);
    }
  }
  void addEqualities(nlopt::mfunc h, void* data, unsigned m, double tol) {
    if (nlopt_) {
      nlopt_->add_equality_mconstraint(h, data, std::vector<double>(m, tol));
    } else {
      own_->setEqualities(h, data, m, tol);
    }
  }
  void setTolerances(double ftol_rel, double xtol_rel) {
    if (nlopt_) {
      nlopt_->set_ftol_rel(ftol_rel);
      nlopt_->set_xtol_rel(xtol_rel);
    } else {
      own_->setFtolRel(ftol_rel);
      own_->setXtolRel(xtol_rel);
    }
  }
  void setMaxEval(int n) {
    if (nlopt_) {
      nlopt_->set_maxeval(n);
    } else {
      own_->setMaxEval(n);
    }
  }
  void forceStop() {
    if (nlopt_) {
      nlopt_->force_stop();
    } else {
      own_->forceStop();
    }
  }
  /// NLopt's optimize (its exceptions pass through), or the own SQP's end as NLopt's code.
  nlopt::result optimize(std::vector<double>& x, double& f) {
    if (nlopt_) return nlopt_->optimize(x, f);
    switch (own_->optimize(x, f)) {
      case SqpEnd::FtolReached: return nlopt::FTOL_REACHED;
      case SqpEnd::XtolReached: return nlopt::XTOL_REACHED;
      case SqpEnd::Stationary: return nlopt::SUCCESS;
      case SqpEnd::Roundoff: return nlopt::ROUNDOFF_LIMITED;
      case SqpEnd::MaxEval: return nlopt::MAXEVAL_REACHED;
      case SqpEnd::ForcedStop: return nlopt::FORCED_STOP;
      case SqpEnd::Failure: return nlopt::FAILURE;
    }
    return nlopt::FAILURE;
  }

 private:
  std::optional<nlopt::opt> nlopt_;
  std::optional<Sqp> own_;
};

struct Context {
  const GaitProblem* problem;
  const SolverSettings* settings;
  const std::function<void(const IterationReport&)>* progress;
  const std::atomic<bool>* cancel;
  Optimizer* opt;
  ChainData data;
  // The point evaluated last. NLopt asks for cost and constraints separately at the same
  // point, and for gradients only at iterations (line-search trials need values only).
  Eigen::VectorXd x;
  bool valid = false;
  bool have_gradients = false;
  std::string error;
  GaitEvaluation ev;  // unnamed, storage reused from one evaluation to the next
  GaitGradients grad;
  Vector12d warm;       // IK seed for the next point
  Vector12d warm_used;  // the seed ev was computed with, to add its gradients bit-identically
  int evaluations = 0;
  int iterations = 0;
  std::chrono::steady_clock::time_point start;
  // Best feasible point seen.
  double best_cost = std::numeric_limits<double>::infinity();
  double best_violation = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_x;
  Vector12d
      best_seed;  // the IK seed best_x was evaluated with (re-evaluating gives the same point)
  bool cancelled = false;
  // A non-finite cost, constraint value or gradient entry stops the solve (status Failed):
  // SLSQP would carry it into its quasi-Newton matrix and every later step.
  bool nonfinite = false;
  // The last point whose evaluation was finite, and its IK seed: returned when no feasible
  // point was seen before the solve failed.
  Eigen::VectorXd last_finite_x;
  Vector12d last_finite_seed;
  // The point with the smallest max violation seen, and its IK seed: where a restart after an
  // infeasible end begins (SLSQP's own end can be far worse: from a poor cold start its steps
  // can diverge to violations of 1e15 before its line search gives up).
  double least_violation = std::numeric_limits<double>::infinity();
  Eigen::VectorXd least_violation_x;
  Vector12d least_violation_seed;
  // Phase 1 (solveGait): minimise the slack t, the last of NLopt's n + 1 variables, over
  // every scaled row ≤ t; stops at the first point feasible on the unscaled values.
  bool phase1 = false;
  bool phase1_reached = false;
  double phase1_cost_weight = 0.0;  // the elastic phase's objective w J + t; 0: pure phase, t
  Eigen::VectorXd phase1_point;     // where the pure phase reached feasibility, and its seed
  Vector12d phase1_seed;
  // A phase's stall: iterations since its max violation last fell by kStallFraction.
  double phase1_least_violation = std::numeric_limits<double>::infinity();
  int phase1_stalled_iterations = 0;
  // NLopt's rows. An equality row or a one-sided inequality row is one constraint: its
  // index and the sign that turns it into h(x) = 0 or c(x) ≤ 0. A two-sided row is a pair of
  // constraints on the same value (a joint range's lower and upper bound at one sample, the
  // CoP's front and heel bound), passed as the single row |v − mid| − half ≤ 0: the same
  // feasible set with one row instead of two, and SLSQP's QP subproblem costs in proportion
  // to its rows.
  struct Row {
    Eigen::Index index = 0;
    double sign = 1.0;        // one-sided: sign (v − bound) ≤ 0
    Eigen::Index upper = -1;  // two-sided: the index of the upper bound (index is the lower)
    double inv_scale = 1.0;   // NLopt sees the row divided by its family's typical magnitude
  };
  std::vector<Row> ineq_rows, eq_rows;
  // Subproblem rows (SolverSettings::subproblem_rows = R > 0): NLopt's inequality rows are
  // the R slots of work_rows, each holding one row of ineq_rows (slots[k] its index). At every
  // iteration (refillSlots) they hold the R rows with the largest scaled values; a slot keeps
  // its row while that row stays among them, so that the row SLSQP's multiplier and merit
  // weight for a slot belong to does not change near an optimum. The slots are re-filled
  // wherever NLopt asks for gradients: at each iterate and at the first trial point of each
  // line search (NLopt evaluates it with gradients, so that an accepted full step needs no
  // second call); later trial points of a line search see the rows of the last such point.
  // Without R, work_rows is ineq_rows.
  std::vector<Row> work_rows;
  std::vector<int> slots;
  std::vector<std::pair<double, int>> ranked;  // scratch of refillSlots: (−value, row)
  std::vector<char> kept, taken;               // scratch of refillSlots
  // NLopt works on x = P / scale (each entry divided by its box width), so that SLSQP's
  // first quasi-Newton steps are not dominated by the entries with the widest ranges.
  Eigen::VectorXd scale;
};

/// Between two feasible points: the cheaper, unless the costs agree to kSameCost (relative,
/// far below what a design decision rests on),
/// then the one further inside the constraints. SLSQP's last iterates differ in J by ~1e-8
/// while their violations differ by orders of magnitude (1e-7 against 1e-10).
constexpr double kSameCost = 1e-6;
bool betterFeasible(double cost, double violation, double best_cost, double best_violation) {
  if (!std::isfinite(best_cost)) return true;
  const double margin = kSameCost * std::abs(best_cost);
  if (cost < best_cost - margin) return true;
  return cost <= best_cost + margin && violation < best_violation;
}

/// "" if the evaluation (and the gradients, when given) holds only finite numbers; else what
/// is not finite, by name: the cost, a constraint ("constraint 'torque r_knee t=0.116s' is
/// nan"), or a gradient row.
std::string nonFiniteEntry(const GaitEvaluation& ev, const GaitGradients* g,
                           const ConstraintLayout& layout) {
  // The common case in one pass each: a sum is finite when every entry is (a sum that
  // overflows with finite entries falls through to the search below, which finds nothing).
  if (std::isfinite(ev.cost_J) && std::isfinite(ev.constraint_values.sum()) &&
      (g == nullptr ||
       (std::isfinite(g->dcost_dP.sum()) && std::isfinite(g->dconstraints_dP.sum()))))
    return {};
  std::ostringstream m;
  if (!std::isfinite(ev.cost_J)) {
    m << "the cost J is " << ev.cost_J;
    return m.str();
  }
  for (Eigen::Index i = 0; i < ev.constraint_values.size(); ++i) {
    if (!std::isfinite(ev.constraint_values[i])) {
      m << "constraint '" << layout[static_cast<size_t>(i)].name << "' is "
        << ev.constraint_values[i];
      return m.str();
    }
  }
  if (g == nullptr) return {};
  if (!g->dcost_dP.allFinite()) return "the gradient of the cost J has a non-finite entry";
  if (!g->dconstraints_dP.allFinite()) {
    for (Eigen::Index i = 0; i < g->dconstraints_dP.rows(); ++i) {
      if (!g->dconstraints_dP.row(i).allFinite()) {
        return "the gradient of constraint '" + layout[static_cast<size_t>(i)].name +
               "' has a non-finite entry";
      }
    }
  }
  return {};
}

/// Marks the point just evaluated as invalid when something in it is not finite, and stops
/// NLopt; returns whether it was finite.
bool checkFinite(Context& c, bool with_gradients) {
  const std::string what =
      nonFiniteEntry(c.ev, with_gradients ? &c.grad : nullptr, c.problem->constraintLayout());
  if (what.empty()) return true;
  c.valid = false;
  c.nonfinite = true;
  c.error = "evaluation " + std::to_string(c.evaluations) + " gave a non-finite value: " + what;
  c.opt->forceStop();
  return false;
}

void rowValue(const Context& c, const Context::Row& row, double* result, double* grad,
              unsigned n_x);

/// Subproblem rows, where NLopt asks for gradients (c.ev): the slots get the R rows of largest
/// scaled value (ties to the earlier row). A slot whose row is still among them keeps it; the others take
/// the rows that entered, largest first.
void refillSlots(Context& c) {
  const size_t R = c.slots.size();
  if (R == 0) return;
  c.ranked.clear();
  for (size_t r = 0; r < c.ineq_rows.size(); ++r) {
    double v = 0;
    rowValue(c, c.ineq_rows[r], &v, nullptr, 0);
    c.ranked.emplace_back(-v, static_cast<int>(r));
  }
  std::partial_sort(c.ranked.begin(), c.ranked.begin() + static_cast<std::ptrdiff_t>(R),
                    c.ranked.end());
  c.ranked.resize(R);
  if (c.slots.front() < 0) {  // the first fill
    for (size_t k = 0; k < R; ++k) c.slots[k] = c.ranked[k].second;
  } else {
    // Marked by row rather than searched (R² comparisons).
    c.kept.assign(c.ineq_rows.size(), 0);  // row is in the new top R
    for (const auto& e : c.ranked) c.kept[static_cast<size_t>(e.second)] = 1;
    c.taken.assign(c.ineq_rows.size(), 0);  // row keeps its slot
    for (int& r : c.slots) {
      if (c.kept[static_cast<size_t>(r)]) {
        c.taken[static_cast<size_t>(r)] = 1;
      } else {
        r = -1;
      }
    }
    size_t j = 0;
    for (int& r : c.slots) {
      if (r >= 0) continue;
      while (c.taken[static_cast<size_t>(c.ranked[j].second)]) ++j;
      r = c.ranked[j++].second;
    }
  }
  for (size_t k = 0; k < R; ++k) c.work_rows[k] = c.ineq_rows[static_cast<size_t>(c.slots[k])];
}

/// Evaluates at x (with gradients if `want_gradients`) unless it is the point evaluated last.
bool evaluateAt(Context& c, const double* x, unsigned n, bool want_gradients) {
  if (c.nonfinite) return false;  // stopping: NLopt may still ask for the constraints of this point
  const Eigen::VectorXd X = Eigen::Map<const Eigen::VectorXd>(x, n).cwiseProduct(c.scale);
  const bool same = c.evaluations > 0 && c.x.size() == X.size() && c.x == X;
  if (same && (!c.valid || c.have_gradients || !want_gradients)) return c.valid;
  EvaluationOptions unnamed;
  unnamed.named_constraints = false;
  if (same) {  // the gradients of the point already evaluated: same seed, same values
    try {
      c.problem->evaluate(c.x, c.data, unnamed, c.ev, &c.grad, &c.warm_used);
      c.have_gradients = true;
      if (checkFinite(c, true)) refillSlots(c);  // an iterate
    } catch (const std::exception& e) {  // not expected: the same evaluation succeeded before
      c.valid = false;
      c.error = e.what();
    }
    return c.valid;
  }
  c.x = X;
  ++c.evaluations;
  c.warm_used = c.warm;
  try {
    c.problem->evaluate(c.x, c.data, unnamed, c.ev, want_gradients ? &c.grad : nullptr,
                        &c.warm_used);
    c.valid = true;
    c.have_gradients = want_gradients;
    if (checkFinite(c, want_gradients)) {
      c.warm = c.ev.step.q0;
      c.last_finite_x = c.x;
      c.last_finite_seed = c.warm_used;
      if (want_gradients) refillSlots(c);  // an iterate
    }
  } catch (const std::exception& e) {  // e.g. an unreachable double-support pose mid-line-search
    c.valid = false;
    c.error = e.what();
  }
  if (c.valid) {
    const double viol = c.ev.maxViolation();
    if (viol <= c.settings->feasibility_tolerance &&
        betterFeasible(c.ev.cost_J, viol, c.best_cost, c.best_violation)) {
      c.best_cost = c.ev.cost_J;
      c.best_violation = viol;
      c.best_x = c.x;
      c.best_seed = c.warm_used;
    }
    if (viol < c.least_violation) {
      c.least_violation = viol;
      c.least_violation_x = c.x;
      c.least_violation_seed = c.warm_used;
    }
    if (c.phase1 && c.phase1_cost_weight == 0 && viol <= c.settings->feasibility_tolerance &&
        !c.phase1_reached) {
      c.phase1_reached = true;  // the pure phase has done its work
      c.phase1_point = c.x;
      c.phase1_seed = c.warm_used;
      c.opt->forceStop();
    }
  }
  if (c.cancel != nullptr && c.cancel->load()) {
    c.cancelled = true;
    c.opt->forceStop();
  }
  return c.valid;
}

/// One SLSQP iteration done (NLopt asked for the cost's gradient): counted, reported to the
/// progress callback, and a cancel from the callback itself stops NLopt now.
void iterationDone(Context& c, bool ok) {
  ++c.iterations;
  if (*c.progress) {
    (*c.progress)(
        {c.iterations, c.evaluations, ok ? c.ev.cost_J : std::nan(""),
         ok ? c.ev.maxViolation() : std::numeric_limits<double>::infinity(),
         std::chrono::duration<double>(std::chrono::steady_clock::now() - c.start).count()});
  }
  if (c.cancel != nullptr && c.cancel->load()) {
    c.cancelled = true;
    c.opt->forceStop();
  }
}

double objective(unsigned n, const double* x, double* grad, void* p) {
  Context& c = *static_cast<Context*>(p);
  const bool ok = evaluateAt(c, x, n, grad != nullptr);
  if (grad) iterationDone(c, ok);  // NLopt's SLSQP asks for gradients exactly once per iteration
  if (!ok) {
    if (grad) std::fill(grad, grad + n, 0.0);
    return 1e10;  // outside the reachable set: steer the line search back
  }
  if (grad)
    Eigen::Map<Eigen::RowVectorXd>(grad, n) = c.grad.dcost_dP.cwiseProduct(c.scale.transpose());
  return c.ev.cost_J;
}

/// One NLopt row, scaled, at the point evaluated last: its value into *result and, when
/// `grad` is given, its gradient with respect to NLopt's first n_x variables.
void rowValue(const Context& c, const Context::Row& row, double* result, double* grad,
              unsigned n_x) {
  const ConstraintLayout& layout = c.problem->constraintLayout();
  const double v = c.ev.constraint_values[row.index];
  double sign = row.sign;
  if (row.upper < 0) {
    *result = sign * (v - layout[static_cast<size_t>(row.index)].bound);
  } else {
    const double lo = layout[static_cast<size_t>(row.index)].bound,
                 hi = layout[static_cast<size_t>(row.upper)].bound;
    const double mid = 0.5 * (lo + hi);
    sign = v >= mid ? 1.0 : -1.0;
    *result = std::abs(v - mid) - 0.5 * (hi - lo);
  }
  *result *= row.inv_scale;
  sign *= row.inv_scale;
  if (grad) {
    Eigen::Map<Eigen::RowVectorXd>(grad, n_x) =
        sign * c.grad.dconstraints_dP.row(row.index).cwiseProduct(c.scale.transpose());
  }
}

/// NLopt wants c(x) ≤ 0 (inequalities) and h(x) = 0 (equalities); `equality` picks which.
/// Values and gradient rows are copied from the unnamed evaluation, row by row.
template <bool equality>
void constraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* p) {
  Context& c = *static_cast<Context*>(p);
  if (!evaluateAt(c, x, n, grad != nullptr)) {
    std::fill(result, result + m, 1.0);
    if (grad) std::fill(grad, grad + static_cast<size_t>(m) * n, 0.0);
    return;
  }
  const std::vector<Context::Row>& rows = equality ? c.eq_rows : c.work_rows;
  for (unsigned r = 0; r < m; ++r)
    rowValue(c, rows[r], result + r, grad ? grad + static_cast<size_t>(r) * n : nullptr, n);
}

constexpr double kStallFraction = 0.01;
constexpr int kStallIterations = 30;

/// Phase 1's cost: the slack t, NLopt's last variable. The point is still evaluated, for the
/// progress report and so that the first feasible point ends the phase (evaluateAt).
double phase1Objective(unsigned n, const double* x, double* grad, void* p) {
  Context& c = *static_cast<Context*>(p);
  const bool ok = evaluateAt(c, x, n - 1, grad != nullptr);
  if (grad) {
    iterationDone(c, ok);
    // While infeasible, a phase whose violation has not fallen by kStallFraction in
    // kStallIterations iterations has stalled (at 2 m/s the elastic phase crept along at a
    // max violation of 4.0 for 240 evaluations): stop it.
    if (ok) {
      const double viol = c.ev.maxViolation();
      if (viol < (1.0 - kStallFraction) * c.phase1_least_violation) {
        c.phase1_least_violation = viol;
        c.phase1_stalled_iterations = 0;
      } else if (viol > c.settings->feasibility_tolerance &&
                 ++c.phase1_stalled_iterations >= kStallIterations) {
        c.opt->forceStop();
      }
    }
    std::fill(grad, grad + n, 0.0);
    if (ok && c.phase1_cost_weight > 0)
      Eigen::Map<Eigen::RowVectorXd>(grad, n - 1) =
          c.phase1_cost_weight * c.grad.dcost_dP.cwiseProduct(c.scale.transpose());
    grad[n - 1] = 1.0;
  }
  return ok ? x[n - 1] + c.phase1_cost_weight * c.ev.cost_J : 1e10;
}

/// Phase 1's rows: every inequality row c ≤ t, every equality row as −t ≤ h ≤ t.
void phase1Constraints(unsigned m, double* result, unsigned n, const double* x, double* grad,
                       void* p) {
  Context& c = *static_cast<Context*>(p);
  const unsigned n_x = n - 1;
  if (!evaluateAt(c, x, n_x, grad != nullptr)) {
    std::fill(result, result + m, 1.0);
    if (grad) std::fill(grad, grad + static_cast<size_t>(m) * n, 0.0);
    return;
  }
  const double t = x[n_x];
  auto at = [&](unsigned r) { return grad ? grad + static_cast<size_t>(r) * n : nullptr; };
  unsigned r = 0;
  for (const Context::Row& row : c.ineq_rows) {
    rowValue(c, row, result + r, at(r), n_x);
    result[r] -= t;
    if (grad) at(r)[n_x] = -1.0;
    ++r;
  }
  for (const Context::Row& row : c.eq_rows) {
    rowValue(c, row, result + r, at(r), n_x);
    result[r + 1] = -result[r];
    result[r] -= t;
    result[r + 1] -= t;
    if (grad) {
      Eigen::Map<Eigen::RowVectorXd>(at(r + 1), n_x) = -Eigen::Map<Eigen::RowVectorXd>(at(r), n_x);
      at(r)[n_x] = at(r + 1)[n_x] = -1.0;
    }
    r += 2;
  }
}

}  // namespace

SolveResult solveGait(const StanceChain& chain, const GaitProblem& problem,
                      const Eigen::VectorXd& P0, const SolverSettings& settings,
                      const std::function<void(const IterationReport&)>& progress,
                      const std::atomic<bool>* cancel) {
  const int np = problem.parametrization().parameterCount();
  SolveResult out;
  out.algorithm = settings.algorithm;
  Context c;
  c.problem = &problem;
  c.settings = &settings;
  c.progress = &progress;
  c.cancel = cancel;
  c.start = std::chrono::steady_clock::now();
  auto finish = [&](SolveStatus status, const std::string& message) {
    out.status = status;
    out.message = message;
    out.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - c.start).count();
    return out;
  };
  if (P0.size() != np) {
    throw std::invalid_argument("solveGait: the starting point has " + std::to_string(P0.size()) +
                                " parameters, the problem " + std::to_string(np));
  }
  ParameterBounds b = defaultParameterBounds(chain, problem);
  // A box narrower than 1e-9 (a joint range or velocity limit of 1e-320) is a fixed value:
  // NLopt's bound check fails on such widths once divided by the scale below.
  for (int i = 0; i < np; ++i) {
    if (b.upper[i] - b.lower[i] < 1e-9) b.lower[i] = b.upper[i] = 0.5 * (b.lower[i] + b.upper[i]);
  }
  // The start as given must evaluate (a start outside the box that cannot is reported, not
  // silently moved); NLopt then starts from it clamped into the box.
  EvaluationOptions unnamed;
  unnamed.named_constraints = false;
  try {
    problem.evaluate(P0, c.data, unnamed, c.ev);
  } catch (const std::exception&
               e) {  // e.g. an unreachable double-support pose, a singular inertia matrix
    out.P = P0;
    return finish(SolveStatus::Failed,
                  std::string("the starting point cannot be evaluated: ") + e.what());
  }
  if (const std::string what = nonFiniteEntry(c.ev, nullptr, problem.constraintLayout());
      !what.empty()) {
    out.P = P0;
    return finish(SolveStatus::Failed, "the starting point's evaluation is not finite: " + what);
  }
  const Eigen::VectorXd P_start = P0.cwiseMax(b.lower).cwiseMin(b.upper);
  c.warm = c.ev.step.q0;
  c.last_finite_x = P0;
  c.last_finite_seed = c.warm;
  const ConstraintLayout& layout = problem.constraintLayout();
  // Each row divided by its scale (ConstraintInfo::scale, declared by its family): SLSQP's QP
  // subproblem and its line search compare rows in their own units, and torques (N m), rates
  // (rad/s), forces (N) and lengths (m) differ by up to three orders of magnitude; unscaled
  // rows cost the QP more work per iteration (docs/performance-history.md, "The paper
  // solve"). Feasibility is still judged on the unscaled values
  // (GaitEvaluation::maxViolation).
  for (size_t i = 0; i < layout.size(); ++i) {
    const Sense sense = layout[i].sense;
    const auto index = static_cast<Eigen::Index>(i);
    // A lower and an upper bound on one value that its family declared as a pair are one
    // row (RowDeclarations::interval).
    if (layout[i].pairs_with_next && i + 1 < layout.size()) {
      const Eigen::Index lo = sense == Sense::AtLeast ? index : index + 1,
                         hi = lo == index ? index + 1 : index;
      c.ineq_rows.push_back({lo, 1.0, hi, 1.0 / layout[static_cast<size_t>(lo)].scale});
      ++i;
      continue;
    }
    const double sign = sense == Sense::AtLeast ? -1.0 : 1.0;  // value ≥ b  ⇔  b − value ≤ 0
    (sense == Sense::Equal ? c.eq_rows : c.ineq_rows)
        .push_back({index, sign, -1, 1.0 / layout[i].scale});
  }
  const auto n_eq = static_cast<unsigned>(c.eq_rows.size()),
             n_ineq = static_cast<unsigned>(c.ineq_rows.size());
  // The own SQP's subproblem is solved over every row at the cost of the few near activity
  // (optim/sqp.hpp), so slots are SLSQP's alone.
  if (settings.algorithm == SolverAlgorithm::Slsqp && settings.subproblem_rows > 0 &&
      static_cast<size_t>(settings.subproblem_rows) < n_ineq) {
    c.slots.assign(static_cast<size_t>(settings.subproblem_rows), -1);
    c.work_rows.resize(c.slots.size());
    refillSlots(c);  // c.ev is the start's evaluation
  } else {
    c.work_rows = c.ineq_rows;
  }
  const auto n_work = static_cast<unsigned>(c.work_rows.size());
  out.subproblem_rows = static_cast<int>(n_work);

  Optimizer opt(settings.algorithm, static_cast<unsigned>(np));
  c.opt = &opt;
  c.scale = (b.upper - b.lower).cwiseMax(1e-6);
  const Eigen::VectorXd lo = b.lower.cwiseQuotient(c.scale), hi = b.upper.cwiseQuotient(c.scale);
  opt.setBounds(std::vector<double>(lo.data(), lo.data() + np),
                std::vector<double>(hi.data(), hi.data() + np));
  opt.setObjective(objective, &c);
  opt.addInequalities(constraints<false>, &c, n_work, 1e-9);
  if (n_eq > 0) opt.addEqualities(constraints<true>, &c, n_eq, 1e-9);
  opt.setTolerances(settings.ftol_rel, settings.xtol_rel);

  std::vector<double> x(np);
  for (int i = 0; i < np; ++i) x[i] = P_start[i] / c.scale[i];
  double f = 0;
  nlopt::result res = nlopt::FAILURE;
  std::string nlopt_error;
  // One SLSQP run of `o` from xs, within the evaluations left. NLopt's roundoff end is a normal
  // end of the iteration. An error in the first run fails the solve (nlopt_error); one in a
  // restart (NLopt's SLSQP can report an internal failure from a badly infeasible point) ends
  // the iteration with the points found so far.
  std::string restart_error;         // an error in a restart's SLSQP: the points found so far stand
  bool phase1_failed = false;        // a phase 1 ended without a feasible point
  bool no_converged_branch = false;  // a phase found a feasible point, SLSQP converged from none
  bool limit_hit = false;  // a run stopped at the evaluation limit, or none was left to start one
  auto run = [&](Optimizer& o, std::vector<double>& xs, double& fs) {
    // NLopt takes a limit ≤ 0 as no limit at all.
    const int left = settings.max_evaluations - c.evaluations;
    if (left <= 0) {
      limit_hit = true;
      return nlopt::MAXEVAL_REACHED;
    }
    c.opt = &o;
    o.setMaxEval(left);
    nlopt::result r = nlopt::FAILURE;
    try {
      r = o.optimize(xs, fs);
    } catch (const nlopt::forced_stop&) {
      r = nlopt::FORCED_STOP;
    } catch (const nlopt::roundoff_limited&) {
      // SLSQP's subproblem became singular or its line search made no progress: the returned
      // point decides the status.
      r = nlopt::ROUNDOFF_LIMITED;
    } catch (const std::exception& e) {
      if (out.restarts == 0) {
        nlopt_error = e.what();
        r = nlopt::FAILURE;
      } else {
        restart_error = e.what();  // that run's end is not an optimum
        r = nlopt::FAILURE;
      }
    }
    c.opt = &opt;
    if (r == nlopt::MAXEVAL_REACHED) limit_hit = true;
    return r;
  };
  res = run(opt, x, f);
  // From a poor start SLSQP can end infeasible: its linearised rows contradict each other
  // (its QP is then inconsistent and it stops after an evaluation or two), or its steps
  // diverge. Then, while evaluations remain, two feasibility phases start from the least
  // violated point seen, each a SLSQP run on (x, t) with every scaled row ≤ t (equality rows
  // −t ≤ h ≤ t) and t starting at that point's largest scaled row. Their linearisation is
  // always consistent (t can grow).
  //   - elastic: minimise J / (kElasticRho |J₀|) + t, J₀ the cost at that point. The cost
  //     keeps the phase among good gaits; the penalty is not exact, so where it ends with
  //     t > 0 a pure phase follows from its least violated point;
  //   - pure: minimise t alone, stopping at the first point feasible on the unscaled values;
  //     not tried when the elastic branch found no feasible point.
  // Each feasible end is handed to SLSQP on the gait problem with a fresh quasi-Newton matrix
  // (phase 2), and the better of the two gaits is kept. Neither dominates (measured from cold
  // starts, docs/performance-history.md "Cold starts"): on valkyrie35 the pure phase lands among
  // gaits ten times as costly, on SPEJBL at some imposed speeds the elastic one does. A
  // phase that ends without a feasible point has found a local minimum of the violation:
  // the study is infeasible from this start, and the solve ends instead of spending the
  // evaluation limit.
  const char* const solver_name = settings.algorithm == SolverAlgorithm::Sqp ? "SQP" : "SLSQP";
  constexpr double kElasticRho = 10.0;
  int phases = 0;
  std::vector<std::string> branch_notes;
  if (settings.feasibility_phases && settings.max_evaluations - c.evaluations > 0 &&
      nlopt_error.empty() && !c.cancelled && res != nlopt::FORCED_STOP &&
      res != nlopt::MAXEVAL_REACHED && c.best_x.size() != np && c.least_violation_x.size() == np) {
    const Eigen::VectorXd from = c.least_violation_x;
    const Vector12d from_seed = c.least_violation_seed;
    // The cost and max violation at P (evaluated from the IK seed), or none if P cannot be
    // evaluated.
    struct Measure {
      double cost, violation;
    };
    auto measure = [&](const Eigen::VectorXd& P, const Vector12d& seed) -> std::optional<Measure> {
      ChainData d;
      EvaluationOptions o;
      o.named_constraints = false;
      GaitEvaluation ev;
      try {
        problem.evaluate(P, d, o, ev, nullptr, &seed);
      } catch (const std::exception&) {
        return std::nullopt;
      }
      return Measure{ev.cost_J, ev.maxViolation()};
    };
    // One feasibility phase from (P, seed); returns whether it reached a feasible point and
    // leaves its end in P and seed.
    auto phase1 = [&](Eigen::VectorXd& P, Vector12d& seed, bool elastic) {
      ++phases;
      ++out.restarts;
      std::vector<double> y(np + 1);
      for (int i = 0; i < np; ++i) y[i] = P[i] / c.scale[i];
      c.warm = seed;
      std::vector<double> rows0(n_ineq + 2 * n_eq);
      y[np] = 0.0;  // t's start: the largest scaled row at P (evaluated with t = 0)
      phase1Constraints(static_cast<unsigned>(rows0.size()), rows0.data(),
                        static_cast<unsigned>(np + 1), y.data(), nullptr, &c);
      if (!c.valid) return false;
      // A start that is feasible already (the elastic phase passed through a feasible point
      // and ended elsewhere) needs no phase.
      if (c.ev.maxViolation() <= settings.feasibility_tolerance) {
        seed = c.warm_used;
        return true;
      }
      if (settings.max_evaluations - c.evaluations <= 0) {
        limit_hit = true;
        return false;
      }
      const double t0 = std::max(1e-9, *std::max_element(rows0.begin(), rows0.end()));
      y[np] = t0;
      Optimizer p1(settings.algorithm, static_cast<unsigned>(np + 1));
      std::vector<double> lo1(lo.data(), lo.data() + np), hi1(hi.data(), hi.data() + np);
      lo1.push_back(0.0);
      hi1.push_back(std::max(1.0, 2.0 * t0));
      p1.setBounds(lo1, hi1);
      p1.setObjective(phase1Objective, &c);
      p1.addInequalities(phase1Constraints, &c, static_cast<unsigned>(rows0.size()), 1e-9);
      p1.setTolerances(settings.ftol_rel, settings.xtol_rel);
      c.phase1_cost_weight =
          elastic ? 1.0 / (kElasticRho * std::max(1e-9, std::abs(c.ev.cost_J))) : 0.0;
      c.phase1 = true;
      c.phase1_reached = false;
      c.phase1_least_violation = std::numeric_limits<double>::infinity();
      c.phase1_stalled_iterations = 0;
      c.phase1_point.resize(0);
      double t = 0;
      const nlopt::result r1 = run(p1, y, t);
      c.phase1 = false;
      if (r1 == nlopt::MAXEVAL_REACHED && !c.phase1_reached)
        return false;  // cut short, not a local minimum
      if (c.cancelled || !restart_error.empty()) return false;
      if (elastic) {
        // Its end, where t has come down to 0 if the phase succeeded.
        for (int i = 0; i < np; ++i) P[i] = y[i] * c.scale[i];
        seed = c.warm;
        const std::optional<Measure> m = measure(P, seed);
        if (!m) return false;
        if (m->violation <= settings.feasibility_tolerance) return true;
        P = c.least_violation_x;
        seed = c.least_violation_seed;
        return false;
      }
      if (!c.phase1_reached) {
        P = c.least_violation_x;
        seed = c.least_violation_seed;
        return false;
      }
      P = c.phase1_point;
      seed = c.phase1_seed;
      return true;
    };
    // Phase 2 from a feasible P: the gait problem's end (its status and point) for the
    // branch.
    struct End {
      nlopt::result res = nlopt::FAILURE;
      std::vector<double> x;
      Vector12d seed;
      double cost = std::numeric_limits<double>::infinity();
      double violation = std::numeric_limits<double>::infinity();
      bool converged() const {
        return (res > 0 && res != nlopt::MAXEVAL_REACHED && res != nlopt::MAXTIME_REACHED) ||
               res == nlopt::ROUNDOFF_LIMITED;
      }
    };
    auto phase2 = [&](const Eigen::VectorXd& P, const Vector12d& seed) {
      End e;
      e.x.resize(np);
      for (int i = 0; i < np; ++i) e.x[i] = P[i] / c.scale[i];
      c.warm = seed;
      ++out.restarts;
      e.res = run(opt, e.x, f);
      e.seed = c.warm;
      if (const std::optional<Measure> m = measure(
              Eigen::Map<const Eigen::VectorXd>(e.x.data(), np).cwiseProduct(c.scale), e.seed)) {
        e.cost = m->cost;
        e.violation = m->violation;
      }
      return e;
    };
    auto stop = [&] {
      return c.cancelled || !restart_error.empty() || limit_hit ||
             settings.max_evaluations - c.evaluations <= 0;
    };
    std::vector<End> ends;
    for (const bool elastic : {true, false}) {
      // The elastic branch's pure phase started from a point at most as violated as `from`
      // (the least violated point seen) and found no feasible point: a second pure phase
      // is not tried (at 2 m/s it took another 130 evaluations to fail).
      if (stop() || (!elastic && ends.empty())) {
        if (!elastic && !ends.empty() && limit_hit)
          branch_notes.push_back("pure not tried: the evaluation limit was reached");
        break;
      }
      Eigen::VectorXd P = from;
      Vector12d seed = from_seed;
      std::string name = elastic ? "elastic" : "pure";
      bool feasible = phase1(P, seed, elastic);
      if (!feasible && elastic && !stop()) {
        name = "elastic then pure";
        feasible = phase1(P, seed, false);
      }
      std::ostringstream note;
      note << name;
      if (feasible && !stop()) {
        ends.push_back(phase2(P, seed));
        const End& e = ends.back();
        if (e.violation > settings.feasibility_tolerance) {
          note << " led to a feasible point, and " << solver_name << " from there to max violation "
               << e.violation;
        } else if (!e.converged()) {
          note << " led to J " << e.cost
               << (e.res == nlopt::MAXEVAL_REACHED
                       ? " when the evaluation limit was reached"
                       : std::string(" when ") + solver_name + " stopped with an error");
        } else {
          note << " led to J " << e.cost;
        }
      } else if (feasible) {
        note << " reached a feasible point as the solve stopped";
      } else if (limit_hit) {
        note << " was cut short by the evaluation limit";
      } else {
        note << " found no feasible point";
      }
      branch_notes.push_back(note.str());
    }
    // The best branch end: converged, feasible and cheapest (betterFeasible); its point and
    // status stand for the solve's.
    const End* best = nullptr;
    for (const End& e : ends) {
      if (e.converged() && e.violation <= settings.feasibility_tolerance &&
          (best == nullptr || betterFeasible(e.cost, e.violation, best->cost, best->violation))) {
        best = &e;
      }
    }
    if (!ends.empty()) x = ends.back().x;
    if (c.cancelled) {
      res = nlopt::FORCED_STOP;
    } else if (best != nullptr) {
      res = best->res;
      x = best->x;
      c.warm = best->seed;
    } else if (limit_hit) {
      // Cut short by the evaluation limit: the best feasible point seen, if any, else the
      // least violated one (below), with the status IterationLimit.
      res = nlopt::MAXEVAL_REACHED;
    } else if (c.best_x.size() == np) {
      // A phase reached a feasible point, but SLSQP converged from none: its steps diverged
      // from there, or it stopped with an error. The best feasible point seen is returned.
      res = nlopt::FAILURE;
      no_converged_branch = true;
    } else {
      res = nlopt::ROUNDOFF_LIMITED;
      phase1_failed = restart_error.empty();
    }
  }
  out.evaluations = c.evaluations;
  out.iterations = c.iterations;
  // The returned point: NLopt's, or the best feasible one if NLopt's is worse or infeasible;
  // after a non-finite evaluation, the best feasible point or else the last finite one.
  ChainData d;
  bool have = false;
  std::string final_error;  // why the returned point's evaluation is unusable
  auto evaluateReturned = [&](const Vector12d* seed) {
    try {
      out.evaluation = problem.evaluate(out.P, d, seed);
      final_error = nonFiniteEntry(out.evaluation, nullptr, layout);
      have = final_error.empty();
    } catch (const std::exception& e) {
      have = false;
      final_error = e.what();
    }
  };
  if (c.nonfinite) {
    const bool feasible_seen = c.best_x.size() == np;
    out.P = feasible_seen ? c.best_x : c.last_finite_x;
    evaluateReturned(feasible_seen ? &c.best_seed : &c.last_finite_seed);
    if (!have) out.evaluation = GaitEvaluation{};
    std::ostringstream msg;
    msg << c.error << "; stopped after " << c.evaluations << " evaluations, "
        << (!have           ? "and no point could be re-evaluated"
            : feasible_seen ? "returning the best feasible point seen"
                            : "returning the last point with finite values (not feasible)");
    return finish(SolveStatus::Failed, msg.str());
  }
  if (c.best_x.size() != np && c.least_violation_x.size() == np) {
    // No feasible point: the least violated one, not SLSQP's end (which may have diverged).
    out.P = c.least_violation_x;
    evaluateReturned(&c.least_violation_seed);
  } else {
    out.P = Eigen::Map<Eigen::VectorXd>(x.data(), np).cwiseProduct(c.scale);
    evaluateReturned(&c.warm);
  }
  if (!have && c.best_x.size() != np) {
    // NLopt stopped on a point that cannot be evaluated (the evaluation limit reached on an
    // unreachable line-search trial point): the last point that could.
    out.P = c.last_finite_x;
    evaluateReturned(&c.last_finite_seed);
  }
  // NLopt's point unless it is unusable, infeasible, or not the best feasible point seen
  // (betterFeasible: NLopt's own choice can be an iterate just inside our tolerance, cheaper
  // by rounding than a later one well inside it).
  if (c.best_x.size() == np &&
      (!have || out.evaluation.maxViolation() > settings.feasibility_tolerance ||
       betterFeasible(c.best_cost, c.best_violation, out.evaluation.cost_J,
                      out.evaluation.maxViolation()))) {
    out.P = c.best_x;
    evaluateReturned(&c.best_seed);  // not expected to fail: this point was evaluated before
  }
  if (!have) out.evaluation = GaitEvaluation{};  // nothing half-valid reaches a result file
  const double viol =
      have ? out.evaluation.maxViolation() : std::numeric_limits<double>::infinity();
  std::ostringstream msg;
  if (c.cancelled || res == nlopt::FORCED_STOP) {
    out.status = SolveStatus::Cancelled;
    msg << "cancelled after " << c.evaluations << " evaluations";
  } else if (!nlopt_error.empty()) {
    out.status = SolveStatus::Failed;
    if (settings.algorithm == SolverAlgorithm::Slsqp)
      msg << "NLopt's SLSQP stopped with an error after " << c.evaluations
          << " evaluations (NLopt: " << nlopt_error << ")";
    else
      msg << "the SQP stopped with an error after " << c.evaluations << " evaluations ("
          << nlopt_error << ")";
    if (have) msg << "; the returned point has max violation " << viol;
  } else if (!have) {
    out.status = SolveStatus::Failed;
    msg << "the point " << solver_name << " returned cannot be evaluated: " << final_error;
  } else if (viol > settings.feasibility_tolerance) {
    out.status =
        res == nlopt::MAXEVAL_REACHED ? SolveStatus::IterationLimit : SolveStatus::Infeasible;
    msg << "max violation " << viol << "; violated:";
    int listed = 0;
    for (const Constraint& k : out.evaluation.constraints) {
      if (-k.margin() > settings.feasibility_tolerance && listed++ < 8) msg << " " << k.name << ";";
    }
  } else if (res == nlopt::MAXEVAL_REACHED) {
    out.status = SolveStatus::IterationLimit;
    msg << "feasible, but the evaluation limit " << settings.max_evaluations << " was reached";
  } else if (no_converged_branch) {
    out.status = SolveStatus::Failed;
    msg << solver_name
        << " did not converge from the feasible points the feasibility phases found; "
           "returning the best "
           "feasible point seen, which is not an optimum";
  } else if (res > 0) {
    out.status = SolveStatus::Converged;
    msg << nloptResultInWords(res, settings);
  } else if (res == nlopt::ROUNDOFF_LIMITED) {
    out.status = SolveStatus::Converged;
    msg << (settings.algorithm == SolverAlgorithm::Sqp
                ? "the SQP line search found no decrease at a feasible point"
                : "NLopt stopped by roundoff (SLSQP could make no more progress) at a feasible "
                  "point");
  } else {
    out.status = SolveStatus::Failed;
    msg << nloptResultInWords(res, settings);
  }
  if (phases > 0) {
    msg << " (" << solver_name << " ended infeasible from the start; " << phases
        << (phases == 1 ? " feasibility phase" : " feasibility phases")
        << " from its least violated point:";
    for (size_t k = 0; k < branch_notes.size(); ++k) msg << (k ? ", " : " ") << branch_notes[k];
    if (phase1_failed)
      msg << "; the violation has a local minimum there, so the study looks infeasible from this "
             "start";
    if (!restart_error.empty()) msg << "; a restart stopped with NLopt's error: " << restart_error;
    msg << ")";
  }
  out.message = msg.str();
  out.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - c.start).count();
  return out;
}

}  // namespace gs
