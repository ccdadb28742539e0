// The shared thread pool: every job runs exactly once, in the requested order when there is one
// worker's worth of choice, and several callers may submit batches at once.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "ermcsi/tune/thread_pool.h"

using namespace ermcsi;

TEST_CASE("thread pool: one thread runs the jobs in the given order on the caller", "[tune]") {
  ThreadPool pool(1);
  std::vector<int> seen;
  const auto me = std::this_thread::get_id();
  bool on_caller = true;
  pool.run(4, [&](int i) {
    seen.push_back(i);
    on_caller = on_caller && std::this_thread::get_id() == me;
  }, {2, 0, 3, 1});
  CHECK(seen == std::vector<int>{2, 0, 3, 1});
  CHECK(on_caller);
}

TEST_CASE("thread pool: concurrent callers each get all their jobs done exactly once", "[tune]") {
  ThreadPool pool(2);
  constexpr int kCallers = 4, kJobs = 50;
  std::vector<std::vector<std::atomic<int>>> counts(kCallers);
  for (auto& c : counts) c = std::vector<std::atomic<int>>(kJobs);
  std::vector<std::thread> callers;
  for (int c = 0; c < kCallers; ++c)
    callers.emplace_back([&, c] {
      for (int round = 0; round < 3; ++round)
        pool.run(kJobs, [&](int i) { ++counts[static_cast<std::size_t>(c)][static_cast<std::size_t>(i)]; });
    });
  for (auto& t : callers) t.join();
  for (const auto& c : counts)
    for (const auto& n : c) CHECK(n.load() == 3);
}

TEST_CASE("thread pool: with two workers the first jobs of the order start first", "[tune]") {
  ThreadPool pool(2);
  std::mutex m;
  std::condition_variable cv;
  std::vector<int> started;
  pool.run(6, [&](int i) {
    std::unique_lock<std::mutex> lock(m);
    started.push_back(i);
    cv.notify_all();
    // The first two jobs hold their worker until both have started, so no third job can start
    // before them whatever the scheduling (bounded wait: a broken pool fails, not hangs).
    if (i >= 4) cv.wait_for(lock, std::chrono::seconds(10), [&] { return started.size() >= 2; });
  }, {5, 4, 3, 2, 1, 0});
  REQUIRE(started.size() == 6);
  CHECK(((started[0] == 5 && started[1] == 4) || (started[0] == 4 && started[1] == 5)));
}
