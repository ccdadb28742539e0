#include "ermcsi/tune/thread_pool.h"

#include <algorithm>

namespace ermcsi {

ThreadPool::ThreadPool(int threads) : threads_(std::max(1, threads)) {
  if (threads_ > 1)
    for (int i = 0; i < threads_; ++i) workers_.emplace_back([this] { worker(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& t : workers_) t.join();
}

int ThreadPool::hardware_threads() {
  return std::max(1u, std::thread::hardware_concurrency());
}

void ThreadPool::worker() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || !queue_.empty(); });
    if (stop_) return;
    Batch* b = queue_.front();
    const int k = b->next++;
    if (b->next == b->total) queue_.pop_front();
    const int index = b->order ? (*b->order)[static_cast<std::size_t>(k)] : k;
    const std::function<void(int)>* fn = b->fn;
    lock.unlock();
    (*fn)(index);
    lock.lock();
    if (++b->finished == b->total) done_.notify_all();
  }
}

void ThreadPool::run(int n, const std::function<void(int)>& fn, const std::vector<int>& order) {
  if (n <= 0) return;
  const std::vector<int>* ord =
      order.size() == static_cast<std::size_t>(n) ? &order : nullptr;
  if (threads_ == 1) {
    for (int k = 0; k < n; ++k) fn(ord ? (*ord)[static_cast<std::size_t>(k)] : k);
    return;
  }
  Batch batch;
  batch.fn = &fn;
  batch.order = ord;
  batch.total = n;
  std::unique_lock<std::mutex> lock(mutex_);
  queue_.push_back(&batch);
  wake_.notify_all();
  done_.wait(lock, [&] { return batch.finished == batch.total; });
}

}  // namespace ermcsi
