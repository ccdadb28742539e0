// A fixed pool of std::threads that runs the tasks of one candidate in parallel. Results are
// written by index, so the outcome never depends on scheduling.
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace ermcsi {

class ThreadPool {
 public:
  /// `threads` >= 1; with 1 everything runs on the calling thread.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return threads_; }

  /// Calls fn(0) … fn(n − 1), each exactly once, on up to `threads` threads (the caller's
  /// included), and returns when all have finished. `fn` must not throw.
  void run(int n, const std::function<void(int)>& fn);

  /// Number of hardware threads (at least 1).
  static int hardware_threads();

 private:
  void worker();
  void drain();

  int threads_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(int)>* job_ = nullptr;
  int next_ = 0, total_ = 0, finished_ = 0;
  long generation_ = 0;
  bool stop_ = false;
};

}  // namespace ermcsi
