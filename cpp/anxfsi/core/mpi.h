// Small MPI conveniences shared by the components.
#pragma once

#include <mpi.h>

namespace anxfsi
{
/// This process's rank in `comm`.
inline int mpi_rank(MPI_Comm comm)
{
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  return rank;
}
} // namespace anxfsi
