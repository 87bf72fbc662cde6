// The process's worker pool (engine/run/worker_pool.hpp): every index runs exactly once, the
// same threads serve every call (no thread is started after the pool has grown to the
// largest `jobs` asked for, which is what keeps repeated sweeps' resident memory flat),
// exceptions reach the caller, and nested and concurrent calls finish. Run under TSan by the
// tsan preset.

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "run/worker_pool.hpp"

namespace gs::test {
namespace {

/// Runs parallelFor(n, jobs) and returns how often each index ran and the threads used.
struct Trace {
  std::vector<int> runs;
  std::set<std::thread::id> threads;
};

Trace trace(int n, int jobs) {
  Trace t;
  t.runs.assign(static_cast<size_t>(n), 0);
  std::mutex m;
  parallelFor(n, jobs, [&](int i) {
    std::lock_guard<std::mutex> lock(m);
    ++t.runs[static_cast<size_t>(i)];
    t.threads.insert(std::this_thread::get_id());
  });
  return t;
}

TEST(WorkerPool, EveryIndexRunsExactlyOnce) {
  for (int jobs : {1, 2, 3, 8}) {
    for (int n : {0, 1, 2, 7, 100}) {
      const Trace t = trace(n, jobs);
      for (int i = 0; i < n; ++i)
        EXPECT_EQ(t.runs[static_cast<size_t>(i)], 1)
            << "n " << n << ", jobs " << jobs << ", index " << i;
      EXPECT_LE(static_cast<int>(t.threads.size()), std::max(1, jobs))
          << "n " << n << ", jobs " << jobs;
    }
  }
}

TEST(WorkerPool, OneJobRunsOnTheCallingThread) {
  const Trace t = trace(50, 1);
  ASSERT_EQ(t.threads.size(), 1u);
  EXPECT_EQ(*t.threads.begin(), std::this_thread::get_id());
}

TEST(WorkerPool, RepeatedCallsReuseTheSameThreads) {
  std::set<std::thread::id> all;
  trace(64, 4);  // grows the pool to (at least) three threads
  const int started = workerPoolThreads();
  EXPECT_GE(started, 3);
  for (int k = 0; k < 200; ++k) {
    const Trace t = trace(64, 4);
    all.insert(t.threads.begin(), t.threads.end());
  }
  EXPECT_EQ(workerPoolThreads(), started) << "threads were started after the pool had grown";
  // The calling thread and the pool's: no other thread ever ran a task.
  EXPECT_LE(static_cast<int>(all.size()), started + 1);
}

TEST(WorkerPool, AJobsCountAboveTheCapRunsOnTheCappedPool) {
  const Trace t = trace(1000, 10'000);
  for (int r : t.runs) ASSERT_EQ(r, 1);
  EXPECT_LE(workerPoolThreads(), kMaxWorkerThreads);
}

TEST(WorkerPool, TheFirstExceptionReachesTheCallerAndTheOtherIndicesStillRun) {
  std::atomic<int> ran{0};
  EXPECT_THROW(parallelFor(40, 4,
                           [&](int i) {
                             ++ran;
                             if (i % 10 == 3) throw std::runtime_error("task " + std::to_string(i));
                           }),
               std::runtime_error);
  EXPECT_EQ(ran.load(), 40);
  // The pool still works afterwards.
  const Trace t = trace(10, 4);
  for (int r : t.runs) EXPECT_EQ(r, 1);
}

TEST(WorkerPool, NestedCallsFinish) {
  // Every pool thread busy in an outer task that itself calls parallelFor: the inner calls
  // run on their callers, and nothing waits for a helper that cannot start.
  std::vector<std::atomic<int>> inner(16 * 16);
  parallelFor(16, 4, [&](int i) {
    parallelFor(16, 4, [&](int j) { ++inner[static_cast<size_t>(16 * i + j)]; });
  });
  for (const auto& c : inner) EXPECT_EQ(c.load(), 1);
}

TEST(WorkerPool, ConcurrentCallersEachGetTheirOwnIndices) {
  constexpr int kCallers = 4, kN = 500;
  std::vector<std::vector<std::atomic<int>>> runs(kCallers);
  for (auto& r : runs) r = std::vector<std::atomic<int>>(kN);
  std::vector<std::thread> callers;
  for (int c = 0; c < kCallers; ++c) {
    callers.emplace_back([&, c] {
      for (int rep = 0; rep < 5; ++rep)
        parallelFor(kN / 5, 3, [&](int i) { ++runs[c][static_cast<size_t>(rep * (kN / 5) + i)]; });
    });
  }
  for (auto& t : callers) t.join();
  for (const auto& r : runs) {
    for (const auto& c : r) EXPECT_EQ(c.load(), 1);
  }
}

}  // namespace
}  // namespace gs::test
