// Rows of values named by a global key that does not depend on the
// partition (an input node index, an original cell index, an interface node
// index): moved into key order for writing, and found again by key on any
// number of ranks for reading.
#pragma once

#include <cstdint>
#include <mpi.h>
#include <span>
#include <string>
#include <vector>

namespace anxfsi::checkpoint
{
/// This rank's block of a globally sorted keyed array: the blocks of ranks
/// 0, 1, ... concatenated are sorted by key, each key once.
struct KeyedRows
{
  std::vector<std::int64_t> keys;
  std::vector<double> values; ///< keys.size() x width, row-major
};

/// Move rows (keys[i], values[i * width, (i + 1) * width)) to the ranks
/// holding their key range and sort them. Collective.
/// @throws CheckpointError if a key is negative or given twice
KeyedRows sort_by_key(MPI_Comm comm, std::span<const std::int64_t> keys,
                      std::span<const double> values, int width);

/// The rows of `wanted` keys from a sorted array distributed as `block`
/// (any contiguous split over the ranks). Collective.
/// @return wanted.size() x width values
/// @throws CheckpointError "<what>: key K is missing" if a key is absent
std::vector<double> look_up(MPI_Comm comm, const KeyedRows& block, int width,
                            std::span<const std::int64_t> wanted,
                            const std::string& what);

/// Order-independent checksum of rows: the sum of a hash of each row's key
/// and value bits (the same for any split of the rows). Local.
std::uint64_t row_checksum(std::span<const std::int64_t> keys,
                           std::span<const double> values, int width);
} // namespace anxfsi::checkpoint
