#pragma once
// Long runs in one process, for tests/test_long_run.cpp (a cheap study, in the suite) and
// bench/long_run.cpp (the paper's study, full size): many consecutive optimisations and
// repeated speed sweeps, with resident memory and heap in use sampled after each.

#include <malloc.h>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "memory_probe.hpp"
#include "run/prepared_study.hpp"
#include "run/result.hpp"
#include "run/sweep.hpp"
#include "run/worker_pool.hpp"

namespace gs::test {

struct MemorySample {
  long resident_bytes = 0, heap_bytes = 0;
};

/// Memory now. malloc_trim first returns the free pages glibc's arenas keep cached (which
/// pages stay cached depends on which thread freed what, and so on scheduling), so that the
/// resident size counts pages that hold live data; the heap in use is the leak check.
inline MemorySample sampleMemory() {
  ::malloc_trim(0);
  return {residentBytes(), heapInUseBytes()};
}

/// `count` optimisations one after the other, as the app and the CLI run them: each solve
/// from the study's start, its result written to text (result.json and samples.csv, in
/// memory), and every `prepare_every`-th one on a freshly prepared study (URDF, meshes,
/// problem; 0: never). Returns the memory after each solve, everything of that solve freed.
inline std::vector<MemorySample> consecutiveSolves(const Study& study, const std::string& study_dir,
                                                   int count, int prepare_every) {
  std::vector<MemorySample> samples;
  samples.reserve(static_cast<size_t>(count));
  std::unique_ptr<PreparedStudy> prepared = PreparedStudy::prepare(study, study_dir);
  for (int i = 0; i < count; ++i) {
    if (prepare_every > 0 && i > 0 && i % prepare_every == 0)
      prepared = PreparedStudy::prepare(study, study_dir);
    {
      const SolveResult r = solveGait(prepared->chain(), prepared->problem(),
                                      prepared->startingPoint(), prepared->study().solver);
      const std::string json = resultToJson(*prepared, r), csv = samplesToCsv(*prepared, r);
      if (json.empty() || csv.empty()) throw std::logic_error("no result text");
    }
    samples.push_back(sampleMemory());
  }
  return samples;
}

/// `repeats` speed sweeps of `prepared` one after the other; returns the memory after each,
/// its result freed, the solves of each in `solves` and the worker pool's thread count after
/// each in `pool_threads` (if given).
inline std::vector<MemorySample> repeatedSweeps(const PreparedStudy& prepared,
                                                const SweepSettings& settings, int repeats,
                                                std::vector<int>* solves = nullptr,
                                                std::vector<int>* pool_threads = nullptr) {
  std::vector<MemorySample> samples;
  for (int i = 0; i < repeats; ++i) {
    {
      const SweepResult r = runSpeedSweep(prepared, settings);
      if (solves) solves->push_back(r.solves);
    }
    if (pool_threads) pool_threads->push_back(workerPoolThreads());
    samples.push_back(sampleMemory());
  }
  return samples;
}

}  // namespace gs::test
