// The Fig. 8 sweep over 16 imposed speeds (0.10 … 0.40 m/s, the paper study) on one thread
// and on two, side by side: the same deterministic schedule (run/sweep.hpp), so the two runs
// do the same solves and only the wall time may differ. Each run takes about a minute; one
// iteration each (`--benchmark_repetitions` for more).

#include <benchmark/benchmark.h>

#include "run/sweep.hpp"

namespace gs::bench {
namespace {

const PreparedStudy& paperStudy() {
  static const auto p = PreparedStudy::loadFile(GAITSTUDIO_PAPER_STUDY);
  return *p;
}

void BM_Sweep16(benchmark::State& state) {
  SweepSettings s;
  s.speeds_mps = parseSpeedRange("0.10:0.40:0.02");
  s.jobs = static_cast<int>(state.range(0));
  s.refine_steps = 0;  // the grid only: the bisection is sequential whatever the jobs
  SweepResult r;
  for (auto _ : state) {
    r = runSpeedSweep(paperStudy(), s);
    benchmark::DoNotOptimize(r.points.data());
  }
  int feasible = 0;
  for (const SweepPoint& p : r.points) feasible += p.feasible ? 1 : 0;
  state.counters["speeds"] = static_cast<double>(r.points.size());
  state.counters["feasible"] = feasible;
  state.counters["rounds"] = r.rounds;
  state.counters["solves"] = r.solves;
  state.counters["evaluations"] = static_cast<double>(r.evaluations);
}
BENCHMARK(BM_Sweep16)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
}  // namespace gs::bench

BENCHMARK_MAIN();
