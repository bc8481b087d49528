#pragma once
// A sweep across MPI ranks (built with ENMPC_WITH_MPI): rank 0 owns the store and hands out
// point ids one at a time as ranks ask for work (dynamic distribution: an Nu = 5 point costs
// 100 Nu = 1 points); every other rank runs the points it is given and sends back their rows.

#include <memory>
#include <string>

#include "sweep_runner.hpp"

namespace enmpc::sim {

// Whether this build has MPI and this process was started by mpirun / srun (an MPI
// environment is present): otherwise a sweep runs locally and never initialises MPI.
bool mpi_available();
bool mpi_launched();
// The number of ranks a launcher (mpirun, srun) started, from its environment; 0 if none.
int launcher_ranks();

class MpiSession {
 public:
  MpiSession();   // MPI_Init_thread (funneled: only the main thread calls MPI)
  ~MpiSession();  // MPI_Finalize
  int rank() const { return rank_; }
  int size() const { return size_; }
  // Collective: true on every rank iff `ok` on every rank.
  bool all(bool ok) const;
  // Collective: rank 0's text on every rank.
  std::string broadcast(const std::string& text) const;

 private:
  int rank_ = 0, size_ = 1;
};

// Rank 0's view of ranks 1..size-1.
std::unique_ptr<RemoteWorkers> mpi_workers(const MpiSession& session);

// Ranks other than 0: ask for ids, run them, send back rows, until told to stop.
void mpi_worker_loop(const SweepSpec& spec, const SweepColumns& columns,
                     const SweepRunOptions& options);

}  // namespace enmpc::sim
