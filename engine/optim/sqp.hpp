#pragma once
// GaitStudio's own sequential quadratic programming solver: the method of NLopt's SLSQP
// (Kraft 1988: a quasi-Newton model of the Lagrangian, a quadratic subproblem over the
// linearised rows, an L1 merit line search), with the subproblem solved by a dual active-set
// method (Goldfarb & Idnani 1983) that looks at every row but works on few.
//
// Why: the gait problem has ~2,400 inequality rows on ~43 variables and ~25 of them active.
// SLSQP's subproblem (LSQ → LSI → LDP → NNLS) transforms every row at every iteration and
// costs ~8 ms; this one starts from the unconstrained step, adds one violated row at a time,
// and looks for violated rows among the few near activity first, checking all of them only
// when those hold (docs/performance.md, "The own SQP"). Its answer is the subproblem's unique
// solution over every row: which rows are looked at first changes the work, not the step.
//
// The callbacks have NLopt's signatures, so that the gait solver hands both solvers the same
// functions: the objective (n, x, grad, data) and row blocks (m, result, n, x, grad, data)
// with `grad` row-major m × n, null when only values are wanted.

#include <atomic>
#include <limits>
#include <vector>

#include <Eigen/Core>

namespace gs {

using SqpObjective = double (*)(unsigned n, const double* x, double* grad, void* data);
using SqpRows = void (*)(unsigned m, double* result, unsigned n, const double* x, double* grad,
                         void* data);

enum class SqpEnd {
  FtolReached,  ///< feasible, J changed by less than ftol_rel in an iteration
  XtolReached,  ///< feasible, Σ|Δx_i| below xtol_rel × Σ|x_i| in an iteration (NLopt 2.7's test)
  Stationary,   ///< feasible and the subproblem's step is zero: a KKT point
  Roundoff,     ///< no decrease along the step even after a quasi-Newton reset, or an
                ///< infeasible point where the (relaxed) subproblem's step is zero
  MaxEval,      ///< the evaluation limit was reached
  ForcedStop,   ///< forceStop() was called (from a callback)
  Failure,      ///< the subproblem could not be solved (not even relaxed)
};

/// Counters of one optimize() call, for the benchmark and the notes.
struct SqpStats {
  int iterations = 0;           ///< subproblems solved
  int evaluations = 0;          ///< objective calls (points)
  int qp_steps = 0;             ///< active-set steps over all subproblems
  int qp_full_checks = 0;       ///< times every row was checked against a subproblem step
  int relaxed_subproblems = 0;  ///< inconsistent linearisations solved with the relaxation
  int hessian_resets = 0;
};

class Sqp {
 public:
  explicit Sqp(unsigned n);

  void setBounds(std::vector<double> lower, std::vector<double> upper);
  void setObjective(SqpObjective f, void* data);
  /// c(x) ≤ 0, m rows; `tol` the feasibility tolerance of the stopping tests.
  void setInequalities(SqpRows c, void* data, unsigned m, double tol);
  /// h(x) = 0, m rows.
  void setEqualities(SqpRows h, void* data, unsigned m, double tol);
  void setFtolRel(double v) { ftol_rel_ = v; }
  void setXtolRel(double v) { xtol_rel_ = v; }
  void setMaxEval(int v) { max_eval_ = v; }
  /// Stops optimize() after the callback in progress returns (any thread).
  void forceStop() { stop_ = true; }

  /// Minimises from x (clamped into the box); leaves the last accepted iterate in x and its
  /// objective in f.
  SqpEnd optimize(std::vector<double>& x, double& f);
  const SqpStats& stats() const { return stats_; }

 private:
  unsigned n_;
  std::vector<double> lower_, upper_;
  SqpObjective f_ = nullptr;
  void* f_data_ = nullptr;
  SqpRows c_ = nullptr, h_ = nullptr;
  void* c_data_ = nullptr;
  void* h_data_ = nullptr;
  unsigned mi_ = 0, me_ = 0;
  double tol_ = 0.0;  ///< the largest of the rows' tolerances
  double ftol_rel_ = 0, xtol_rel_ = 0;
  int max_eval_ = std::numeric_limits<int>::max();
  std::atomic<bool> stop_{false};
  SqpStats stats_;
};

// ---- The subproblem, public for its tests ------------------------------------------------

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// min ½ dᵀ B d + gᵀ d  subject to  AE d + cE = 0,  AI d + cI ≤ 0,  lo ≤ d ≤ hi
/// (B symmetric positive definite; ±infinity for an absent bound).
struct QpProblem {
  const Eigen::MatrixXd* B = nullptr;
  const Eigen::VectorXd* g = nullptr;
  const RowMatrix* AE = nullptr;
  const Eigen::VectorXd* cE = nullptr;
  const RowMatrix* AI = nullptr;
  const Eigen::VectorXd* cI = nullptr;
  Eigen::VectorXd lo, hi;
  /// Rows of AI to look at first (any order; the answer does not depend on it).
  std::vector<int> hint;
};

struct QpSolution {
  enum class Status { Solved, Infeasible, NotPositiveDefinite, Stalled } status = Status::Stalled;
  Eigen::VectorXd d;
  Eigen::VectorXd lambda_E;  ///< multipliers: B d + g + AEᵀ λE + AIᵀ λI + (bound terms) = 0
  Eigen::VectorXd lambda_I;  ///< ≥ 0, zero for inactive rows
  std::vector<int> active;   ///< rows of AI active at d
  int steps = 0;
  int full_checks = 0;
};

/// The dual active-set method of Goldfarb & Idnani on a QpProblem: the unique minimiser, or
/// Infeasible when the rows contradict each other.
QpSolution solveQp(const QpProblem& p);

}  // namespace gs
