#include "task_runner.h"

#include <algorithm>
#include <utility>
#include <thread>

namespace ermcsi::detail {

TaskQueue::TaskQueue(const std::vector<long>& tasks, int groups)
    : pending_(static_cast<size_t>(std::max(groups, 1))),
      cpu_(pending_.size(), 0.0),
      done_(pending_.size(), 0),
      started_(pending_.size(), 0) {
  for (long t : tasks) pending_[static_cast<size_t>(t) % pending_.size()].push_back(t);
}

long TaskQueue::take() {
  std::lock_guard<std::mutex> lock(mutex_);
  // Priority: a group never started (so each is measured early), then one started but not yet
  // measured (unknown: assumed expensive), then the largest mean CPU time per finished task.
  long best = -1;
  std::pair<int, double> best_key{-1, 0.0};
  for (size_t g = 0; g < pending_.size(); ++g) {
    if (pending_[g].empty()) continue;
    const std::pair<int, double> key =
        started_[g] == 0 ? std::pair{2, 0.0}
        : done_[g] == 0  ? std::pair{1, 0.0}
                         : std::pair{0, cpu_[g] / static_cast<double>(done_[g])};
    if (key > best_key) {
      best_key = key;
      best = static_cast<long>(g);
    }
  }
  if (best < 0) return -1;
  const size_t g = static_cast<size_t>(best);
  const long task = pending_[g].front();
  pending_[g].pop_front();
  ++started_[g];
  return task;
}

void TaskQueue::finished(long task, double cpu_seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  const size_t g = static_cast<size_t>(task) % pending_.size();
  cpu_[g] += cpu_seconds;
  ++done_[g];
}

void run_tasks_on_threads(const std::vector<long>& tasks, int groups, int threads,
                          const TaskHooks& hooks) {
  TaskQueue queue(tasks, groups);
  std::mutex done_mutex;
  const auto work = [&]() {
    for (;;) {
      if (hooks.stop()) return;
      const long task = queue.take();
      if (task < 0) return;
      SampleRecord r = hooks.evaluate(task);
      queue.finished(task, r.cpu_seconds);
      std::lock_guard<std::mutex> lock(done_mutex);
      hooks.finished(std::move(r));
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
}

}  // namespace ermcsi::detail
