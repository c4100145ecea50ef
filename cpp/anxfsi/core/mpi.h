// Small MPI conveniences shared by the components.
#pragma once

#include <chrono>
#include <cmath>
#include <dolfinx/common/MPI.h>
#include <exception>
#include <mpi.h>
#include <span>
#include <string>
#include <thread>
#include <vector>

namespace anxfsi
{
/// This process's rank in `comm`.
inline int mpi_rank(MPI_Comm comm)
{
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  return rank;
}

/// The string `s` of rank `root`, on every rank. Collective.
inline std::string broadcast_string(MPI_Comm comm, std::string s, int root = 0)
{
  int length = s.size();
  MPI_Bcast(&length, 1, MPI_INT, root, comm);
  s.resize(length);
  MPI_Bcast(s.data(), length, MPI_CHAR, root, comm);
  return s;
}

/// Run `work` on rank 0 only and return, on every rank, the message of the
/// exception it threw there ("" if it succeeded), so that all ranks can
/// fail together instead of leaving the others waiting. Collective.
template <typename F>
std::string failure_on_root(MPI_Comm comm, F&& work)
{
  std::string error;
  if (mpi_rank(comm) == 0)
  {
    try
    {
      work();
    }
    catch (const std::exception& e)
    {
      error = e.what();
      if (error.empty())
        error = "unknown failure";
    }
  }
  return broadcast_string(comm, std::move(error));
}

/// Every rank's `mine`, concatenated in rank order, on every rank.
/// Collective. T: an arithmetic type with an MPI datatype.
template <typename T>
std::vector<T> all_gather(MPI_Comm comm, const std::vector<T>& mine)
{
  int size = 0;
  MPI_Comm_size(comm, &size);
  const int count = static_cast<int>(mine.size());
  std::vector<int> counts(size), offsets(size + 1, 0);
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  for (int r = 0; r < size; ++r)
    offsets[r + 1] = offsets[r] + counts[r];
  std::vector<T> all(offsets[size]);
  MPI_Allgatherv(mine.data(), count, dolfinx::MPI::mpi_type<T>(), all.data(),
                 counts.data(), offsets.data(), dolfinx::MPI::mpi_type<T>(),
                 comm);
  return all;
}

/// True if every value on every rank is finite (collective).
inline bool all_finite(MPI_Comm comm, std::span<const double> values)
{
  int finite = 1;
  for (double v : values)
    if (!std::isfinite(v))
    {
      finite = 0;
      break;
    }
  int everywhere = 0;
  MPI_Allreduce(&finite, &everywhere, 1, MPI_INT, MPI_MIN, comm);
  return everywhere == 1;
}
/// After a failure on this rank: true if every rank of `comm` arrives here
/// within `wait` (they failed too, a collective failure), false if not
/// (they wait in some collective call for this rank, which must then end
/// the job). A non-blocking barrier, so that a late rank cannot hang it.
inline bool all_ranks_failed(MPI_Comm comm, std::chrono::milliseconds wait)
{
  int size = 1;
  MPI_Comm_size(comm, &size);
  if (size == 1)
    return true;
  MPI_Request request;
  MPI_Ibarrier(comm, &request);
  const auto deadline = std::chrono::steady_clock::now() + wait;
  int done = 0;
  while (!done && std::chrono::steady_clock::now() < deadline)
  {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (!done)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done != 0;
}
} // namespace anxfsi
