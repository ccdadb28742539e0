// Rank 0's dispatch cost per campaign task on this machine's MPI: the round trip of a worker's
// request (a result line of typical size) and rank 0's reply (a task index), with the same
// MPI_Iprobe loop the campaign uses. Run: mpirun -np 2 build/bench/mpi_dispatch_pingpong
#define OMPI_SKIP_MPICXX 1  // the C API only
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  int provided = 0, rank = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size != 2) {
    if (rank == 0) std::fprintf(stderr, "run with mpirun -np 2\n");
    MPI_Finalize();
    return 2;
  }
  const int rounds = 20000;
  std::string line(600, 'x');  // a results-file line is ~600 bytes
  long task = 0;
  MPI_Barrier(MPI_COMM_WORLD);
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < rounds; ++i) {
    if (rank == 1) {
      MPI_Send(line.data(), static_cast<int>(line.size()), MPI_CHAR, 0, 2, MPI_COMM_WORLD);
      MPI_Recv(&task, 1, MPI_LONG, 0, 3, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    } else if (rank == 0) {
      MPI_Status status;
      for (int flag = 0; !flag;) MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
      MPI_Recv(line.data(), static_cast<int>(line.size()), MPI_CHAR, status.MPI_SOURCE, 2,
               MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      task = i;
      MPI_Send(&task, 1, MPI_LONG, status.MPI_SOURCE, 3, MPI_COMM_WORLD);
    }
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (rank == 0) std::printf("dispatch round trip: %.2f us per task (%d rounds)\n", 1e6 * s / rounds, rounds);
  MPI_Finalize();
  return 0;
}
