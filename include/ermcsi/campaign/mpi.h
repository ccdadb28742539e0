// MPI for campaigns (Open MPI): when the tool is started by `mpirun -np N`, rank 0 runs the
// campaign and hands out tasks one at a time to whichever rank asks (dynamic load balancing:
// sample costs differ by 10x and more), ranks 1..N-1 simulate what they are given. A plain start
// (no mpirun) never initialises MPI and is one rank. Results are identical either way: a task's
// result does not depend on where it ran, and rank 0 stores them by index.
#pragma once

#include "ermcsi/campaign/campaign.h"
#include "ermcsi/core/status.h"

namespace ermcsi {

/// Whether this build has MPI (CMake option ERMCSI_WITH_MPI).
bool mpi_built();

/// Whether the process was started by an MPI launcher with more than one rank (the launcher's
/// environment: OMPI_COMM_WORLD_SIZE, PMIX/PMI sizes). Does not initialise MPI.
bool mpi_launched();

struct MpiWorld {
  int rank = 0, size = 1;
};

/// Initialises MPI (thread level FUNNELED: only the calling thread talks MPI) when mpi_launched();
/// otherwise returns {0, 1}. Call once from a tool's main thread, never from library code.
/// Errors: kInvalidInput when launched by mpirun but built without MPI.
Expected<MpiWorld> mpi_start(int* argc, char*** argv);
/// Finalises MPI if mpi_start initialised it.
void mpi_stop();

/// Rank 0, when it cannot run a campaign the other ranks are ready for (an output it cannot
/// write): answers each worker's request with stop, so no rank waits for ever.
void mpi_release_workers();

/// Rank > 0 of a distributed campaign: asks rank 0 for tasks of `spec`, simulates them and sends
/// the records back until told to stop. `spec` must be the one rank 0 runs (every rank reads the
/// same command line and files). Errors: kInvalidInput for a spec that does not validate.
Status run_campaign_worker(const CampaignSpec& spec);

}  // namespace ermcsi
