#pragma once
// One pool of worker threads per process, for the sweeps (and every later parallel study).
//
// Threads are started when first needed and live until the process ends, so repeated
// sweeps reuse the same threads: glibc gives every new thread its own malloc arena (up to
// 8 per core), and threads created afresh for each sweep round left resident memory
// growing with every sweep (issue #12) although nothing leaked. With one pool the set of
// threads, and so of arenas, is fixed after the first parallel run.
//
// parallelFor is safe to call from several threads at once and from inside a task: the
// calling thread always works through the indices itself, and pool threads help when they
// are free, so a busy or nested call degrades to fewer helpers, never to a deadlock.

#include <functional>

namespace gs {

/// The pool's largest size: a `jobs` above it runs on this many threads.
inline constexpr int kMaxWorkerThreads = 64;

/// Runs task(i) for every i in [0, n), each exactly once, on at most `jobs` threads: the
/// calling thread and up to jobs − 1 pool threads. Returns when every task has finished;
/// the first exception a task threw is rethrown then (the other indices still run).
/// Tasks must write only their own results.
void parallelFor(int n, int jobs, const std::function<void(int)>& task);

/// Pool threads started so far in this process (the pool never shrinks).
int workerPoolThreads();

}  // namespace gs
