// The gait problem's evaluation (cost and every constraint of a half step, paper set-up:
// T_s = 0.58 s, n = 3, 50 samples) three ways, side by side in one run: plain, with exact
// gradients (dual-number dynamics + chain rule), and with forward-difference gradients
// (1 + 43 plain evaluations), the baseline the exact gradients must beat.

#include <benchmark/benchmark.h>

#include "gait_fixtures.hpp"
#include "model/model.hpp"
#include "optim/gait_problem.hpp"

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

void BM_Gait_Evaluate(benchmark::State& state) {
  const Fixture& f = fixture();
  ChainData d;
  for (auto _ : state) {
    GaitEvaluation ev = f.problem.evaluate(f.P, d, &f.warm);
    benchmark::DoNotOptimize(ev.cost_J);
  }
  state.counters["constraints"] = static_cast<double>(f.problem.evaluate(f.P, d).constraints.size());
}
BENCHMARK(BM_Gait_Evaluate)->Unit(benchmark::kMicrosecond);

void BM_Gait_EvaluateExactGradients(benchmark::State& state) {
  const Fixture& f = fixture();
  ChainData d;
  DerivativeWorkspace ws;
  GaitGradients g;
  for (auto _ : state) {
    GaitEvaluation ev = f.problem.evaluate(f.P, d, ws, g, &f.warm);
    benchmark::DoNotOptimize(ev.cost_J);
    benchmark::DoNotOptimize(g.dconstraints_dP.data());
  }
}
BENCHMARK(BM_Gait_EvaluateExactGradients)->Unit(benchmark::kMicrosecond);

void BM_Gait_EvaluateForwardDifferences(benchmark::State& state) {
  const Fixture& f = fixture();
  ChainData d;
  const double h = 1e-7;
  for (auto _ : state) {
    const GaitEvaluation base = f.problem.evaluate(f.P, d, &f.warm);
    double sink = base.cost_J;
    for (int j = 0; j < f.P.size(); ++j) {
      Eigen::VectorXd Pj = f.P;
      Pj[j] += h;
      const GaitEvaluation e = f.problem.evaluate(Pj, d, &f.warm);
      sink += (e.cost_J - base.cost_J) / h + (e.constraints[0].value - base.constraints[0].value) / h;
    }
    benchmark::DoNotOptimize(sink);
  }
}
BENCHMARK(BM_Gait_EvaluateForwardDifferences)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace gs::bench

BENCHMARK_MAIN();
