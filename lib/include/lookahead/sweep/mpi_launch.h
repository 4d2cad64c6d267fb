#pragma once
/// @file
/// Whether this process was started by an MPI launcher (mpirun, mpiexec, srun), from the
/// environment the launchers set, without initialising MPI: a sweep program decides with it
/// whether to run on MPI ranks or on threads alone, and one built without MPI refuses to run
/// as one of several ranks (each would compute the whole sweep).

namespace lookahead {

/// The number of ranks the launcher started (OMPI_COMM_WORLD_SIZE of OpenMPI, PMI_SIZE of
/// MPICH and Slurm; 0 when not launched by MPI).
int MpiLaunchedWorldSize();

}  // namespace lookahead
