#include "run/worker_pool.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace gs {
namespace {

class WorkerPool {
 public:
  static WorkerPool& instance() {
    static WorkerPool pool;  // joined at exit, after main returns
    return pool;
  }

  ~WorkerPool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : threads_) t.join();
  }

  /// Starts threads until there are at least `count` (at most kMaxWorkerThreads).
  void reserve(int count) {
    std::lock_guard<std::mutex> lock(mutex_);
    count = std::min(count, kMaxWorkerThreads);
    while (static_cast<int>(threads_.size()) < count) threads_.emplace_back([this] { run(); });
  }

  void post(std::function<void()> job) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back(std::move(job));
    }
    wake_.notify_one();
  }

  int threads() {
    std::lock_guard<std::mutex> lock(mutex_);
    return static_cast<int>(threads_.size());
  }

 private:
  void run() {
    for (;;) {
      std::function<void()> job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [this] { return stop_ || !queue_.empty(); });
        if (queue_.empty()) return;  // stopping, nothing left
        job = std::move(queue_.front());
        queue_.pop_front();
      }
      job();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> queue_;
  std::vector<std::thread> threads_;
  bool stop_ = false;
};

/// One parallelFor call's state, shared with the helpers it posted: a helper that starts
/// after the caller has finished finds it closed and returns without touching the task.
struct Run {
  std::atomic<int> next{0};
  std::mutex mutex;
  std::condition_variable idle;
  int active = 0;       ///< helpers inside the task loop
  bool closed = false;  ///< the caller is done; no helper may enter
  std::exception_ptr error;
};

void work(Run& run, int n, const std::function<void(int)>& task) {
  for (int i = run.next++; i < n; i = run.next++) {
    try {
      task(i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(run.mutex);
      if (!run.error) run.error = std::current_exception();
    }
  }
}

}  // namespace

void parallelFor(int n, int jobs, const std::function<void(int)>& task) {
  if (n <= 0) return;
  const int helpers = std::min({jobs, n, kMaxWorkerThreads + 1}) - 1;
  const auto run = std::make_shared<Run>();
  if (helpers > 0) {
    WorkerPool& pool = WorkerPool::instance();
    pool.reserve(helpers);
    for (int k = 0; k < helpers; ++k) {
      pool.post([run, n, &task] {
        {
          std::lock_guard<std::mutex> lock(run->mutex);
          if (run->closed) return;
          ++run->active;
        }
        work(*run, n, task);
        {
          std::lock_guard<std::mutex> lock(run->mutex);
          --run->active;
        }
        run->idle.notify_all();
      });
    }
  }
  work(*run, n, task);
  std::exception_ptr error;
  {
    std::unique_lock<std::mutex> lock(run->mutex);
    run->closed = true;
    run->idle.wait(lock, [&] { return run->active == 0; });
    error = run->error;
  }
  if (error) std::rethrow_exception(error);
}

int workerPoolThreads() {
  return WorkerPool::instance().threads();
}

}  // namespace gs
