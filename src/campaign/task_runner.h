// How a campaign's tasks (one (sample, controller) simulation each) are spread over the threads of
// this process and, with MPI, over ranks. Results come back through `finished`, one at a time;
// where a task ran never changes its result.
#pragma once

#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "ermcsi/campaign/campaign.h"

namespace ermcsi::detail {

struct TaskHooks {
  std::function<SampleRecord(long task)> evaluate;  ///< thread-safe
  std::function<void(SampleRecord&&)> finished;     ///< called serialized
  std::function<bool()> stop;                       ///< true: hand out no further task
};

/// Hands out a campaign's tasks longest-expected-first, to shorten the tail where one core works
/// and the others idle (task costs differ 10x and more, largely by controller: an adaptive law
/// against a PID). Tasks are grouped by controller (task % groups), each group in sample order;
/// take() serves a group not started yet first (so each is measured early), then one started
/// but with no finished task (unknown cost counts as expensive), then the group with the largest
/// mean CPU time per finished task; ties go to the lower group. The order
/// never changes a result: records are stored by task index. Thread-safe.
class TaskQueue {
 public:
  TaskQueue(const std::vector<long>& tasks, int groups);
  /// The next task, or −1 when none is left.
  long take();
  /// A task of this queue finished after `cpu_seconds` of CPU time.
  void finished(long task, double cpu_seconds);

 private:
  std::mutex mutex_;
  std::vector<std::deque<long>> pending_;  // per group, in sample order
  std::vector<double> cpu_;                // per group: Σ CPU s of finished tasks
  std::vector<long> done_;                 // per group: finished tasks
  std::vector<long> started_;              // per group: tasks handed out
};

/// The simulation of task `task` (= sample · controllers + controller).
SampleRecord evaluate_task(const CampaignSpec& spec, const std::vector<SampleValues>& values,
                           long task);

/// Runs `tasks` on `threads` threads (the caller's included), each task once, in dynamic order.
/// `groups` is the number of controllers (TaskQueue).
void run_tasks_on_threads(const std::vector<long>& tasks, int groups, int threads,
                          const TaskHooks& hooks);

/// Rank 0 of an MPI world: `threads` threads here and every other rank (run_campaign_worker)
/// take tasks from one queue; remote records arrive as result lines. Returns when every rank has
/// been told to stop. Without MPI this is run_tasks_on_threads.
void run_tasks_distributed(const std::vector<long>& tasks, int threads, const TaskHooks& hooks,
                           const std::vector<std::string>& controllers);
// (The controllers' count is the TaskQueue's group count.)

}  // namespace ermcsi::detail
