// Process-wide set-up that must happen before any library initialises.
#pragma once

#include <cstdlib>
#include <unistd.h>

namespace anxfsi
{
/// Make the mesh partition the same in every run. PT-SCOTCH partitions
/// with several threads whose timing changes the result, so each run got
/// another partition, another order of every parallel sum and, through a
/// coupling loop converged to its tolerance, results that differ at the
/// 1e-7 level; restarts could not be exact. One thread is deterministic,
/// but SCOTCH reads SCOTCH_PTHREAD_NUMBER when it is loaded, before main():
/// so if the variable is unset, set it and re-execute this program (before
/// MPI_Init, which is safe under mpirun). A user's own setting is kept.
inline void ensure_reproducible_partitioning(char** argv)
{
  if (std::getenv("SCOTCH_PTHREAD_NUMBER"))
    return;
  setenv("SCOTCH_PTHREAD_NUMBER", "1", 1);
  execv("/proc/self/exe", argv);
  // execv returned: carry on with the (non-deterministic) default.
}
} // namespace anxfsi
