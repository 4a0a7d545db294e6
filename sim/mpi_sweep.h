// Sweeps over many processes with MPI (built only with -DWASHBOARD_MPI=ON, which defines
// WASHBOARD_HAVE_MPI).
//
// `mpirun -np N washboard sweep ...` runs the same command in N processes; each computes the
// cells i with i % N == rank (sim::SweepOptions::rank/ranks), and rank 0 gathers them and
// writes the files, which are then the same as a one-process run's. A process that no MPI
// launcher started does not initialise MPI at all: it is the plain one-process program.
#pragma once

#include "sim/sweep.h"

namespace washboard::sim::mpi {

// MPI for the life of main(). Initialises MPI only when an MPI launcher (mpirun, mpiexec,
// srun) started this process, and finalises it on destruction.
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
};

// Of the running Session: 0 and 1 when MPI is not in use.
int rank();
int ranks();

// Worker threads per rank when --jobs is not given: this process's CPUs, shared with the
// other ranks on the same machine unless the launcher gave each rank CPUs of its own
// (binding, Slurm's --cpus-per-task). 0 (all CPUs) when MPI is not in use.
int default_jobs();

// sim::run_sweep on every rank (options.rank/ranks say which cells), then the finished cells
// of all ranks gathered on rank 0. A collective call: every rank must make it. On rank 0 the
// result is the whole sweep (done, counters and `interrupted` over all ranks); on the others
// only `interrupted` is meaningful. A failure on any rank is rethrown on every rank with the
// same type and message (the first failing rank's), so that all ranks exit alike.
sim::SweepResult run_sweep(const sim::SweepInputs& inputs, const sim::SweepOptions& options);

}  // namespace washboard::sim::mpi
