// A fixed pool of std::threads that runs batches of independent jobs. Results are written by
// index, so the outcome never depends on scheduling. Several threads may submit batches at the
// same time (e.g. two optimisations sharing the machine's cores); the workers serve the batches
// in submission order, each batch in its own priority order.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace ermcsi {

class ThreadPool {
 public:
  /// `threads` >= 1 workers. With 1, a batch runs on the calling thread (so a single caller
  /// uses exactly one core); with more, callers wait while the workers run the jobs.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return threads_; }

  /// Calls fn(0) … fn(n − 1), each exactly once, and returns when all have finished. `order`,
  /// when given, is a permutation of 0 … n − 1: the jobs start in that order (longest first
  /// keeps the cores busy to the end of a batch). `fn` must not throw. Safe to call from several
  /// threads at once when threads() > 1.
  void run(int n, const std::function<void(int)>& fn, const std::vector<int>& order = {});

  /// Number of hardware threads (at least 1).
  static int hardware_threads();

 private:
  struct Batch {
    const std::function<void(int)>* fn = nullptr;
    const std::vector<int>* order = nullptr;
    int next = 0, total = 0, finished = 0;
  };
  void worker();

  int threads_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::deque<Batch*> queue_;  ///< batches with jobs left to start, in submission order
  bool stop_ = false;
};

}  // namespace ermcsi
