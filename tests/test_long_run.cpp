// Long runs without leaks: 500 consecutive optimisations and repeated 40-speed sweeps in one
// process keep the heap in use where it was after warm-up, and resident memory within a
// stated bound. A cheap study (12 samples, 15 evaluations a solve): the allocation pattern
// is that of the paper's solve (every buffer of the problem, the solver and the result
// writer), not its convergence. The full-size runs are bench/long_run.cpp
// (docs/performance.md, "Long runs").

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "long_run.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

#ifdef GAITSTUDIO_SANITIZER_BUILD
constexpr int kSolves = 100,
              kSweeps = 2;  // ASan is ~3-5x slower; its quarantine holds freed memory
#else
constexpr int kSolves = 500, kSweeps = 4;
#endif
constexpr int kWarmUp = 20;
/// Bounds after warm-up: the heap in use may differ by what the allocator keeps for its own
/// books (CTest runs these with glibc's per-thread caches off, GLIBC_TUNABLES in
/// tests/CMakeLists.txt: their parked chunks count as in use, up to ~120 KiB between two
/// sweeps of the own SQP, and a program run by hand without it can fail here); resident memory, sampled
/// after malloc_trim has handed the arenas' free pages back (long_run.hpp), by the pages
/// that freed and live chunks share. A leak grows both without bound.
constexpr long kHeapBoundBytes = 64 * 1024;
[[maybe_unused]] constexpr long kResidentBoundBytes =
    4 * 1024 * 1024;  // not asserted under sanitizers

Study cheapStudy() {
  Study s = loadStudyFile(paperStudyPath());
  s.problem.timing.samples = 12;
  s.solver.max_evaluations = 15;
  return s;
}

std::string studyDir() {
  return std::filesystem::path(paperStudyPath()).parent_path().string();
}

void report(const char* what, const std::vector<MemorySample>& m, int warm) {
  const MemorySample& a = m[static_cast<size_t>(warm)];
  const MemorySample& b = m.back();
  const double n = static_cast<double>(m.size() - 1 - static_cast<size_t>(warm));
  std::printf(
      "[          ] %s: after warm-up RSS %.1f MiB, heap %.1f KiB; at the end RSS %.1f MiB, heap "
      "%.1f KiB; "
      "per run %+.1f B RSS, %+.1f B heap\n",
      what, a.resident_bytes / 1048576.0, a.heap_bytes / 1024.0, b.resident_bytes / 1048576.0,
      b.heap_bytes / 1024.0, (b.resident_bytes - a.resident_bytes) / n,
      (b.heap_bytes - a.heap_bytes) / n);
}

TEST(LongRun, FiveHundredConsecutiveOptimisationsKeepTheHeapFlat) {
  // Every 25th solve prepares the study afresh (URDF, meshes), as each run of the app does.
  const std::vector<MemorySample> m = consecutiveSolves(cheapStudy(), studyDir(), kSolves, 25);
  ASSERT_EQ(m.size(), static_cast<size_t>(kSolves));
  report("consecutive solves", m, kWarmUp);
  const MemorySample& warm = m[kWarmUp];
  long max_heap_growth = 0;
  for (size_t i = kWarmUp; i < m.size(); ++i)
    max_heap_growth = std::max(max_heap_growth, m[i].heap_bytes - warm.heap_bytes);
  EXPECT_LE(max_heap_growth, kHeapBoundBytes);
  EXPECT_LE(m.back().heap_bytes - warm.heap_bytes, kHeapBoundBytes);
#ifndef GAITSTUDIO_SANITIZER_BUILD
  EXPECT_LE(m.back().resident_bytes - warm.resident_bytes, kResidentBoundBytes);
#endif
}

TEST(LongRun, RepeatedFortySpeedSweepsKeepTheHeapFlat) {
  const auto prepared = PreparedStudy::prepare(cheapStudy(), studyDir());
  SweepSettings s;
  for (int i = 1; i <= 40; ++i) s.speeds_mps.push_back(0.02 * i);
  s.jobs = 2;
  s.max_rounds = 2;
  s.refine_steps = 3;
  std::vector<int> solves;
  std::vector<int> pool_threads;
  const std::vector<MemorySample> m = repeatedSweeps(*prepared, s, kSweeps, &solves, &pool_threads);
  std::printf("[          ] %d sweeps of 40 speeds, %d solves each\n", kSweeps, solves.front());
  report("40-speed sweeps", m, 0);
  // The cause of issue #12: every sweep round started threads of its own, and glibc gave each
  // new thread a new arena. The process's worker pool starts them once (first sweep).
  EXPECT_EQ(pool_threads.back(), pool_threads.front()) << "the sweeps started new threads";
  for (int k : solves) EXPECT_EQ(k, solves.front());  // the same work each time
  EXPECT_LE(m.back().heap_bytes - m.front().heap_bytes, kHeapBoundBytes);
#ifndef GAITSTUDIO_SANITIZER_BUILD
  EXPECT_LE(m.back().resident_bytes - m.front().resident_bytes, kResidentBoundBytes);
#endif
}

}  // namespace
}  // namespace gs::test
