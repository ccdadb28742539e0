#include "task_runner.h"

#include <atomic>
#include <mutex>
#include <thread>

namespace ermcsi::detail {

void run_tasks_on_threads(const std::vector<long>& tasks, int threads, const TaskHooks& hooks) {
  std::atomic<size_t> next{0};
  std::mutex done_mutex;
  const auto work = [&]() {
    for (;;) {
      if (hooks.stop()) return;
      const size_t i = next.fetch_add(1);
      if (i >= tasks.size()) return;
      SampleRecord r = hooks.evaluate(tasks[i]);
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
