#pragma once
/// @file
/// A sweep over MPI ranks (target lookahead::sweep_mpi, built when MPI is found; the MPI C
/// API of OpenMPI or any MPI-3 library). Rank 0 owns the grid's pending points, the
/// checkpoint and the output: it hands out points to the ranks that ask (dynamic load
/// balancing), computes on its own threads as well, and receives every row. Each rank runs
/// `threads` evaluation threads; its main thread alone talks MPI (MPI_THREAD_FUNNELED), and it
/// polls with short sleeps instead of blocking so that it does not take a core from them.
///
/// What travels per point: one request and a reply of 8-byte indices (a few points per
/// message, fetched ahead so that no thread waits), and the row back as text (index, status,
/// the values as shortest decimals, the reason: about 20 bytes per value). Rank 0 does all
/// the bookkeeping; see studies/README.md ("Sweeps") for where that becomes the limit.

#include <stdexcept>

#include "lookahead/sweep/sweep_runner.h"

namespace lookahead {

/// MPI for the life of the object: MPI_Init_thread (MPI_THREAD_FUNNELED) and MPI_Finalize.
/// Create one, in main, only when MpiLaunchedWorldSize() > 0.
class MpiSession {
 public:
  /// Initialises MPI. Under OpenMPI with every rank on this machine it first sets
  /// OMPI_MCA_pml=ob1 unless the environment sets OMPI_MCA_pml (shared memory instead of UCX,
  /// whose start-up costs a quarter second and brings nothing on one machine).
  /// @throws std::runtime_error when MPI cannot be initialised at the needed thread level.
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  /// This process's rank in MPI_COMM_WORLD, 0 .. size() - 1.
  int rank() const { return rank_; }
  /// The number of ranks.
  int size() const { return size_; }
  /// The ranks on this machine (a shared-memory communicator): the default threads per rank
  /// are the cores divided by it.
  int local_size() const { return local_size_; }
  /// Rank 0's status reaches every rank: rank 0 passes its status, the others any value; all
  /// return rank 0's. Called once per run (rank 0 before it hands out work, or when it stops
  /// before the sweep).
  int BroadcastStatus(int status) const;

 private:
  int rank_ = 0;
  int size_ = 1;
  int local_size_ = 1;
};

/// A rank other than 0 learned that rank 0 stopped before the sweep (a refused checkpoint, an
/// output directory in use): status() is rank 0's exit status.
class MpiSweepAborted : public std::runtime_error {
 public:
  /// The error for rank 0's exit status.
  explicit MpiSweepAborted(int status);
  /// Rank 0's exit status.
  int status() const { return status_; }

 private:
  int status_;
};

/// RunSweep across the ranks of `session`, every rank calling it with the same grid, columns
/// and evaluator. Rank 0 opens the checkpoint (options.checkpoint) and broadcasts whether it
/// could (BroadcastStatus), then serves points; the result's rows are complete on rank 0 and
/// empty on the others. options.threads 0: the cores of the machine over its ranks (at least
/// 1). Progress is printed by rank 0.
/// @throws on rank 0 what RunSweep throws before the sweep starts; MpiSweepAborted on the
///   other ranks then. A failure on rank 0 after the start aborts every rank (MPI_Abort).
SweepResult RunSweepMpi(const MpiSession& session, const SweepGrid& grid,
                        std::size_t value_count, const SweepEvaluator& evaluate,
                        const SweepRunOptions& options);

}  // namespace lookahead
