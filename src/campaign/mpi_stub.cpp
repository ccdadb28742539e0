// A build without MPI: every start is one rank; a start under mpirun is refused, since N copies
// would each run the whole campaign.
#include <cstdlib>

#include "ermcsi/campaign/mpi.h"
#include "task_runner.h"

namespace ermcsi {

bool mpi_built() { return false; }

bool mpi_launched() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE"})
    if (const char* v = std::getenv(var)) return std::atoi(v) > 1;
  return false;
}

Expected<MpiWorld> mpi_start(int*, char***) {
  if (mpi_launched())
    return invalid_input("started by mpirun, but this build has no MPI (configure with "
                         "-DERMCSI_WITH_MPI=ON and libopenmpi-dev installed)");
  return MpiWorld{};
}

void mpi_stop() {}

void mpi_release_workers() {}

Status run_campaign_worker(const CampaignSpec&) {
  return invalid_input("run_campaign_worker: this build has no MPI");
}

namespace detail {

void run_tasks_distributed(const std::vector<long>& tasks, int threads, const TaskHooks& hooks,
                           const std::vector<std::string>& controllers) {
  if (!tasks.empty())
    run_tasks_on_threads(tasks, static_cast<int>(controllers.size()), threads, hooks);
}

}  // namespace detail

}  // namespace ermcsi
