// How a campaign's tasks (one (sample, controller) simulation each) are spread over the threads of
// this process and, with MPI, over ranks. Results come back through `finished`, one at a time;
// where a task ran never changes its result.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "ermcsi/campaign/campaign.h"

namespace ermcsi::detail {

struct TaskHooks {
  std::function<SampleRecord(long task)> evaluate;  ///< thread-safe
  std::function<void(SampleRecord&&)> finished;     ///< called serialized
  std::function<bool()> stop;                       ///< true: hand out no further task
};

/// The simulation of task `task` (= sample · controllers + controller).
SampleRecord evaluate_task(const CampaignSpec& spec, const std::vector<SampleValues>& values,
                           long task);

/// Runs `tasks` on `threads` threads (the caller's included), each task once, in dynamic order.
void run_tasks_on_threads(const std::vector<long>& tasks, int threads, const TaskHooks& hooks);

/// Rank 0 of an MPI world: `threads` threads here and every other rank (run_campaign_worker)
/// take tasks from one queue; remote records arrive as result lines. Returns when every rank has
/// been told to stop. Without MPI this is run_tasks_on_threads.
void run_tasks_distributed(const std::vector<long>& tasks, int threads, const TaskHooks& hooks,
                           const std::vector<std::string>& controllers);

}  // namespace ermcsi::detail
