// The Fig. 8 sweep over 16 imposed speeds (0.10 … 0.40 m/s, the paper study) on one thread
// and on two, side by side: the same deterministic schedule (run/sweep.hpp), so the two runs
// do the same solves and only the wall time may differ. One iteration each
// (`--benchmark_repetitions` for more). And issue #16's design maps, on one thread and on
// two: a 10 x 10 map of J (sole length x every joint's velocity limit) and a 6 x 6 map of
// the largest feasible speed (`--benchmark_filter=Map`).

#include <benchmark/benchmark.h>

#include "run/design_map.hpp"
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

void runMap(benchmark::State& state, MapSettings m) {
  m.jobs = static_cast<int>(state.range(0));
  MapResult r;
  for (auto _ : state) {
    r = runDesignMap(paperStudy(), m);
    benchmark::DoNotOptimize(r.points.data());
  }
  int feasible = 0;
  for (const MapPoint& p : r.points) feasible += p.solve.feasible ? 1 : 0;
  state.counters["points"] = static_cast<double>(r.points.size());
  state.counters["feasible"] = feasible;
  state.counters["rounds"] = r.rounds;
  state.counters["solves"] = r.solves;
}

void BM_Map10x10J(benchmark::State& state) {
  MapSettings m;
  m.axes = {parseMapAxis("contact.sole_length_m=0.14:0.23:0.01"),
            parseMapAxis("joints.*.velocity_radps=3:7.5:0.5")};
  runMap(state, m);
}
BENCHMARK(BM_Map10x10J)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

void BM_Map6x6LargestSpeed(benchmark::State& state) {
  MapSettings m;
  m.axes = {parseMapAxis("contact.sole_length_m=0.14:0.24:0.02"),
            parseMapAxis("joints.*.velocity_radps=3:5.5:0.5")};
  m.max_speed = true;
  m.speed_sweep.speeds_mps = parseSpeedRange("0.05:0.6:0.05");
  runMap(state, m);
}
BENCHMARK(BM_Map6x6LargestSpeed)
    ->Arg(1)
    ->Arg(2)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
}  // namespace gs::bench

BENCHMARK_MAIN();
