// The MPI side of a campaign (built with ERMCSI_WITH_MPI): rank 0's dispatcher and the workers.
// Protocol on MPI_COMM_WORLD: a worker sends kReady once, then kResult (a results-file line)
// after each task; rank 0 answers every message with kTask (the task index) or kStop. Waiting is
// MPI_Iprobe plus a 1 ms sleep, not a blocking receive: Open MPI's blocking calls spin and would
// take a core from the simulations on a small machine.
#define OMPI_SKIP_MPICXX 1  // the C API only
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <chrono>
#include <cstdlib>
#include <mutex>
#include <thread>

#include "ermcsi/campaign/mpi.h"
#include "ermcsi/campaign/results_file.h"
#include "task_runner.h"

namespace ermcsi {

namespace {

enum Tag : int { kReady = 1, kResult = 2, kTask = 3, kStop = 4 };
bool g_started = false;

void wait_for_message(int source, MPI_Status* status) {
  for (int flag = 0;;) {
    MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, status);
    if (flag) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

std::string receive_string(const MPI_Status& status) {
  int n = 0;
  MPI_Get_count(&status, MPI_CHAR, &n);
  std::string s(static_cast<size_t>(n), '\0');
  MPI_Recv(s.data(), n, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return s;
}

int world_size() {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

}  // namespace

bool mpi_built() { return true; }

bool mpi_launched() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE"})
    if (const char* v = std::getenv(var)) return std::atoi(v) > 1;
  return false;
}

Expected<MpiWorld> mpi_start(int* argc, char*** argv) {
  MpiWorld w;
  if (!mpi_launched()) return w;
  int provided = 0;
  if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
    return Error{ErrorCode::kIoError, "MPI_Init_thread failed"};
  g_started = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &w.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &w.size);
  return w;
}

void mpi_stop() {
  if (g_started) MPI_Finalize();
  g_started = false;
}

void mpi_release_workers() {
  if (g_started) detail::run_tasks_distributed({}, 0, {}, {});
}

Status run_campaign_worker(const CampaignSpec& spec) {
  ERMCSI_RETURN_IF_ERROR(spec.Validate());
  auto values = campaign_samples(spec);
  if (!values) return values.error();
  MPI_Send(nullptr, 0, MPI_CHAR, 0, kReady, MPI_COMM_WORLD);
  for (;;) {
    MPI_Status status;
    wait_for_message(0, &status);
    long task = -1;
    MPI_Recv(&task, 1, MPI_LONG, 0, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (status.MPI_TAG == kStop) return Status::Ok();
    const SampleRecord r = detail::evaluate_task(spec, *values, task);
    const std::string line = results_record_line(r, spec.controllers[r.controller].name);
    MPI_Send(line.data(), static_cast<int>(line.size()), MPI_CHAR, 0, kResult, MPI_COMM_WORLD);
  }
}

namespace detail {

void run_tasks_distributed(const std::vector<long>& tasks, int threads, const TaskHooks& hooks,
                           const std::vector<std::string>& controllers) {
  TaskQueue queue(tasks, static_cast<int>(controllers.size()));
  std::mutex done_mutex;
  const auto take = [&]() -> long {
    if (hooks.stop && hooks.stop()) return -1;
    return queue.take();
  };
  std::vector<std::thread> pool;  // this rank's simulations; the main thread serves the others
  for (int t = 0; t < threads && !tasks.empty(); ++t)
    pool.emplace_back([&]() {
      for (long task; (task = take()) >= 0;) {
        SampleRecord r = hooks.evaluate(task);
        queue.finished(task, r.cpu_seconds);
        std::lock_guard<std::mutex> lock(done_mutex);
        hooks.finished(std::move(r));
      }
    });
  for (int active = world_size() - 1; active > 0;) {
    MPI_Status status;
    wait_for_message(MPI_ANY_SOURCE, &status);
    const std::string line = receive_string(status);
    if (status.MPI_TAG == kResult) {
      auto r = parse_results_record(line, controllers);
      if (r) queue.finished(r->sample * static_cast<long>(controllers.size()) + r->controller,
                            r->cpu_seconds);
      std::lock_guard<std::mutex> lock(done_mutex);
      if (r) hooks.finished(std::move(*r));
    }
    long task = take();
    MPI_Send(&task, 1, MPI_LONG, status.MPI_SOURCE, task >= 0 ? kTask : kStop, MPI_COMM_WORLD);
    if (task < 0) --active;
  }
  for (auto& t : pool) t.join();
}

}  // namespace detail

}  // namespace ermcsi
