// Failing together: an exception on one rank alone would leave the others
// waiting in the next collective call.
#pragma once

#include "anxfsi/checkpoint/errors.h"
#include "anxfsi/core/mpi.h"
#include <functional>
#include <mpi.h>
#include <string>

namespace anxfsi::checkpoint
{
/// Run `step` on every rank of `comm`; if it throws on any rank, throw a
/// CheckpointError with the message of the lowest failing rank on all of
/// them. Collective.
inline void together(MPI_Comm comm, const std::function<void()>& step)
{
  std::string error;
  try
  {
    step();
  }
  catch (const std::exception& e)
  {
    error = e.what();
    if (error.empty())
      error = "unknown failure";
  }
  int rank, size;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  int failed = error.empty() ? size : rank, first = size;
  MPI_Allreduce(&failed, &first, 1, MPI_INT, MPI_MIN, comm);
  if (first == size)
    return;
  throw CheckpointError(broadcast_string(comm, std::move(error), first));
}
} // namespace anxfsi::checkpoint
