// The gait problem's evaluation (cost and every constraint of a half step, paper set-up:
// T_s = 0.58 s, n = 3, 50 samples) side by side in one run, in the form the solver's loop
// uses (unnamed, storage reused): plain; with exact gradients (analytic dynamics derivatives
// + chain rule); with forward-difference gradients (1 + 43 plain evaluations), the baseline
// the exact gradients must beat. For scale, the named form that reports and files use, and
// the full paper solve (SLSQP from the default start). Then the cold-start grid of imposed
// speeds with and without the solver's feasibility phases.

#include <benchmark/benchmark.h>

#include "gait_fixtures.hpp"
#include "model/model.hpp"
#include "optim/gait_problem.hpp"
#include "optim/solver.hpp"

namespace gs::bench {
namespace {

struct Fixture {
  Model model = Model::loadUrdfFile(GAITSTUDIO_SPEJBL_URDF);
  StanceChain chain = StanceChain::build(model);
  GaitProblem problem{model, chain, GaitProblemSettings{}, JointLimitSet::fromChain(chain)};
  Eigen::VectorXd P;
  Vector12d warm;
  Fixture() {
    ChainData d;
    P = test::plausibleParameters(chain, d, problem.parametrization());
    warm = problem.evaluate(P, d).step.q0;
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

EvaluationOptions unnamed() {
  EvaluationOptions o;
  o.named_constraints = false;
  return o;
}

void BM_Gait_Evaluate(benchmark::State& state) {
  const Fixture& f = fixture();
  ChainData d;
  GaitEvaluation ev;
  for (auto _ : state) {
    f.problem.evaluate(f.P, d, unnamed(), ev, nullptr, &f.warm);
    benchmark::DoNotOptimize(ev.constraint_values.data());
    benchmark::ClobberMemory();
  }
  state.counters["constraints"] = static_cast<double>(ev.constraint_values.size());
}
BENCHMARK(BM_Gait_Evaluate)->Unit(benchmark::kMicrosecond);

void BM_Gait_EvaluateExactGradients(benchmark::State& state) {
  const Fixture& f = fixture();
  ChainData d;
  GaitEvaluation ev;
  GaitGradients g;
  for (auto _ : state) {
    f.problem.evaluate(f.P, d, unnamed(), ev, &g, &f.warm);
    benchmark::DoNotOptimize(g.dconstraints_dP.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Gait_EvaluateExactGradients)->Unit(benchmark::kMicrosecond);

// The same gradients (cost and all 3,051 constraints) by forward differences.
void BM_Gait_EvaluateForwardDifferences(benchmark::State& state) {
  const Fixture& f = fixture();
  ChainData d;
  GaitEvaluation base, e;
  GaitGradients g;
  const double h = 1e-7;
  Eigen::VectorXd Pj = f.P;
  for (auto _ : state) {
    f.problem.evaluate(f.P, d, unnamed(), base, nullptr, &f.warm);
    g.dcost_dP.resize(f.P.size());
    g.dconstraints_dP.resize(base.constraint_values.size(), f.P.size());
    for (int j = 0; j < f.P.size(); ++j) {
      Pj[j] = f.P[j] + h;
      f.problem.evaluate(Pj, d, unnamed(), e, nullptr, &f.warm);
      Pj[j] = f.P[j];
      g.dcost_dP[j] = (e.cost_J - base.cost_J) / h;
      g.dconstraints_dP.col(j) = (e.constraint_values - base.constraint_values) / h;
    }
    benchmark::DoNotOptimize(g.dconstraints_dP.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Gait_EvaluateForwardDifferences)->Unit(benchmark::kMicrosecond);

// The plain evaluation with every constraint named (GaitEvaluation::constraints), as reports
// and result files get it: for scale, not part of the ratios.
void BM_Gait_EvaluateNamed(benchmark::State& state) {
  const Fixture& f = fixture();
  ChainData d;
  for (auto _ : state) {
    GaitEvaluation ev = f.problem.evaluate(f.P, d, &f.warm);
    benchmark::DoNotOptimize(ev.constraints.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Gait_EvaluateNamed)->Unit(benchmark::kMicrosecond);

// The paper solve of tests/test_solver.cpp from defaultInitialGuess, side by side: the own
// SQP (sqp:1, the default) and NLopt's SLSQP (sqp:0, the baseline) with every row in its
// subproblem (rows:0) or the 250 of SolverSettings::subproblem_rows (rows:250).
void BM_Gait_SolvePaper(benchmark::State& state) {
  const Fixture& f = fixture();
  const Eigen::VectorXd P0 = defaultInitialGuess(f.chain, f.problem);
  SolverSettings settings;
  settings.algorithm = state.range(0) != 0 ? SolverAlgorithm::Sqp : SolverAlgorithm::Slsqp;
  settings.subproblem_rows = static_cast<int>(state.range(1));
  SolveResult r;
  for (auto _ : state) {
    r = solveGait(f.chain, f.problem, P0, settings);
    // Not r.evaluation.cost_J: with GCC 12 and benchmark 1.7.1 its "+m,r" asm garbled that
    // double here (the counter below read 4.6e-310).
    benchmark::DoNotOptimize(r.P.data());
  }
  if (r.status != SolveStatus::Converged)
    state.SkipWithError(("not converged: " + r.message).c_str());
  state.counters["evaluations"] = r.evaluations;
  state.counters["iterations"] = r.iterations;
  state.counters["cost_J"] = r.evaluation.cost_J;
  state.counters["max_violation"] = r.evaluation.maxViolation();
}
BENCHMARK(BM_Gait_SolvePaper)
    ->ArgNames({"sqp", "rows"})
    ->Args({1, 0})
    ->Args({0, 0})
    ->Args({0, 250})
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond);

// Issue #14, part 4: every imposed speed 0.05, 0.06, ..., 0.46 m/s solved from the default
// start (no warm start), with the feasibility phases (phases:1) and without them (phases:0: the
// first run's end is the answer), by the own SQP (sqp:1) or NLopt's SLSQP (sqp:0) with every
// row in its subproblem (rows:0) or 250 (SolverSettings::subproblem_rows). Counters: how many of the 42 converge, the evaluations
// they took in all, and the mean J of the converged ones (a path that lands on costlier local
// optima shows there). One pass of the grid per iteration.
void BM_Gait_ColdStartGrid(benchmark::State& state) {
  const Fixture& f = fixture();
  SolverSettings settings;
  settings.feasibility_phases = state.range(0) != 0;
  settings.algorithm = state.range(1) != 0 ? SolverAlgorithm::Sqp : SolverAlgorithm::Slsqp;
  settings.subproblem_rows = static_cast<int>(state.range(2));
  int converged = 0;
  long evaluations = 0;
  double cost_sum = 0;
  for (auto _ : state) {
    converged = 0;
    evaluations = 0;
    cost_sum = 0;
    for (int k = 0; k < 42; ++k) {
      GaitProblemSettings s;
      s.imposed_speed_mps = 0.05 + 0.01 * k;
      const GaitProblem p(f.model, f.chain, s, JointLimitSet::fromChain(f.chain));
      const SolveResult r = solveGait(f.chain, p, defaultInitialGuess(f.chain, p), settings);
      converged += r.status == SolveStatus::Converged;
      if (r.status == SolveStatus::Converged) cost_sum += r.evaluation.cost_J;
      evaluations += r.evaluations;
      benchmark::DoNotOptimize(r.P.data());
    }
  }
  state.counters["speeds"] = 42;
  state.counters["converged"] = converged;
  state.counters["evaluations"] = static_cast<double>(evaluations);
  state.counters["mean_cost_J"] = converged > 0 ? cost_sum / converged : 0.0;
}
BENCHMARK(BM_Gait_ColdStartGrid)
    ->ArgNames({"phases", "sqp", "rows"})
    ->Args({1, 1, 0})
    ->Args({0, 1, 0})
    ->Args({1, 0, 0})
    ->Args({0, 0, 0})
    ->Args({1, 0, 250})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace gs::bench

BENCHMARK_MAIN();
