// Key-ordered redistribution and look-up of rows with all-to-all exchanges.
#include "anxfsi/checkpoint/keyed_rows.h"
#include "anxfsi/checkpoint/errors.h"
#include <algorithm>
#include <array>
#include <cstring>
#include <dolfinx/common/MPI.h>
#include <limits>
#include <numeric>

namespace anxfsi::checkpoint
{
namespace
{
/// Send `out[r]` to rank r; returns what every rank sent here, in rank
/// order, and the number of entries from each rank.
template <typename T>
std::vector<T> exchange(MPI_Comm comm, const std::vector<std::vector<T>>& out,
                        std::vector<int>& received_counts)
{
  const int size = out.size();
  std::vector<int> send_counts(size), send_offsets(size + 1, 0);
  for (int r = 0; r < size; ++r)
  {
    send_counts[r] = out[r].size();
    send_offsets[r + 1] = send_offsets[r] + send_counts[r];
  }
  received_counts.assign(size, 0);
  MPI_Alltoall(send_counts.data(), 1, MPI_INT, received_counts.data(), 1,
               MPI_INT, comm);
  std::vector<int> receive_offsets(size + 1, 0);
  std::partial_sum(received_counts.begin(), received_counts.end(),
                   receive_offsets.begin() + 1);
  std::vector<T> send;
  send.reserve(send_offsets.back());
  for (auto& o : out)
    send.insert(send.end(), o.begin(), o.end());
  std::vector<T> received(receive_offsets.back());
  MPI_Alltoallv(send.data(), send_counts.data(), send_offsets.data(),
                dolfinx::MPI::mpi_type<T>(), received.data(),
                received_counts.data(), receive_offsets.data(),
                dolfinx::MPI::mpi_type<T>(), comm);
  return received;
}

std::uint64_t fnv1a(const void* data, std::size_t bytes, std::uint64_t h)
{
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < bytes; ++i)
  {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

/// No key: above every key, so that min() over ranks finds a real one.
constexpr std::int64_t no_key = std::numeric_limits<std::int64_t>::max();

/// Which rank's block holds a key, from every rank's key range.
class BlockHolders
{
public:
  /// Collective.
  BlockHolders(MPI_Comm comm, const KeyedRows& block)
  {
    int size;
    MPI_Comm_size(comm, &size);
    // Every rank's key range; empty blocks get an empty range.
    std::array<std::int64_t, 2> range = {no_key, -1};
    if (!block.keys.empty())
      range = {block.keys.front(), block.keys.back()};
    _ranges.resize(2 * size);
    MPI_Allgather(range.data(), 2, MPI_INT64_T, _ranges.data(), 2, MPI_INT64_T,
                  comm);
    for (int r = 0; r < size; ++r)
      if (_ranges[2 * r + 1] >= 0)
      {
        _holders.push_back(r);
        _starts.push_back(_ranges[2 * r]);
      }
  }

  /// The rank whose block holds `key`, -1 if none. The blocks are in key
  /// order: the holder of a key is the last non-empty block starting at or
  /// before it, if the key is within that block.
  int holder(std::int64_t key) const
  {
    auto it = std::upper_bound(_starts.begin(), _starts.end(), key);
    if (it == _starts.begin())
      return -1;
    const int r = _holders[it - _starts.begin() - 1];
    return key <= _ranges[2 * r + 1] ? r : -1;
  }

private:
  std::vector<std::int64_t> _ranges; ///< first and last key of each rank
  std::vector<int> _holders;         ///< the ranks with a non-empty block
  std::vector<std::int64_t> _starts; ///< their first keys
};

/// The rows of `block` for the keys `asked` (counts[r] of them from rank r,
/// in rank order), one list per asking rank; a key not in the block gets
/// a row of zeros and lowers `missing` to it.
std::vector<std::vector<double>> answers(const KeyedRows& block, int width,
                                         const std::vector<std::int64_t>& asked,
                                         const std::vector<int>& counts,
                                         std::int64_t& missing)
{
  std::vector<std::vector<double>> out(counts.size());
  std::size_t at = 0;
  for (std::size_t r = 0; r < counts.size(); ++r)
    for (int j = 0; j < counts[r]; ++j, ++at)
    {
      auto it =
          std::lower_bound(block.keys.begin(), block.keys.end(), asked[at]);
      if (it == block.keys.end() || *it != asked[at])
      {
        missing = std::min(missing, asked[at]);
        out[r].insert(out[r].end(), width, 0.0);
        continue;
      }
      const std::size_t row = it - block.keys.begin();
      out[r].insert(out[r].end(), block.values.begin() + row * width,
                    block.values.begin() + (row + 1) * width);
    }
  return out;
}

/// The replies (counts[r] values from rank r, in rank order, each rank's
/// in the order it was asked) as the rows of the wanted keys, key i asked
/// of rank asked_of[i].
std::vector<double> in_wanted_order(const std::vector<double>& replies,
                                    const std::vector<int>& counts,
                                    const std::vector<int>& asked_of, int width)
{
  const std::size_t size = counts.size();
  std::vector<int> reply_offsets(size + 1, 0);
  for (std::size_t r = 0; r < size; ++r)
    reply_offsets[r + 1] = reply_offsets[r] + counts[r];
  std::vector<int> next(size, 0);
  std::vector<double> out(asked_of.size() * width);
  for (std::size_t i = 0; i < asked_of.size(); ++i)
  {
    const int r = asked_of[i];
    const int row = reply_offsets[r] / width + next[r]++;
    std::copy_n(replies.begin() + row * width, width, out.begin() + i * width);
  }
  return out;
}
} // namespace

KeyedRows sort_by_key(MPI_Comm comm, std::span<const std::int64_t> keys,
                      std::span<const double> values, int width)
{
  int size;
  MPI_Comm_size(comm, &size);
  std::int64_t local_max = -1, local_min = 0, max_key, min_key;
  for (std::int64_t k : keys)
  {
    local_max = std::max(local_max, k);
    local_min = std::min(local_min, k);
  }
  MPI_Allreduce(&local_max, &max_key, 1, MPI_INT64_T, MPI_MAX, comm);
  MPI_Allreduce(&local_min, &min_key, 1, MPI_INT64_T, MPI_MIN, comm);
  if (min_key < 0)
    throw CheckpointError("negative key in a checkpoint array");

  // Rank r receives the keys [r * block, (r + 1) * block).
  const std::int64_t block = max_key / size + 1;
  std::vector<std::vector<std::int64_t>> key_out(size);
  std::vector<std::vector<double>> value_out(size);
  for (std::size_t i = 0; i < keys.size(); ++i)
  {
    const int r = keys[i] / block;
    key_out[r].push_back(keys[i]);
    value_out[r].insert(value_out[r].end(), values.begin() + i * width,
                        values.begin() + (i + 1) * width);
  }
  std::vector<int> counts;
  const std::vector<std::int64_t> k = exchange(comm, key_out, counts);
  const std::vector<double> v = exchange(comm, value_out, counts);

  std::vector<std::size_t> order(k.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return k[a] < k[b]; });
  KeyedRows sorted;
  sorted.keys.reserve(k.size());
  sorted.values.reserve(v.size());
  bool duplicate = false;
  for (std::size_t i : order)
  {
    duplicate |= !sorted.keys.empty() && sorted.keys.back() == k[i];
    sorted.keys.push_back(k[i]);
    sorted.values.insert(sorted.values.end(), v.begin() + i * width,
                         v.begin() + (i + 1) * width);
  }
  int any = duplicate, any_global;
  MPI_Allreduce(&any, &any_global, 1, MPI_INT, MPI_MAX, comm);
  if (any_global)
    throw CheckpointError("a key of a checkpoint array is given twice");
  return sorted;
}

std::vector<double> look_up(MPI_Comm comm, const KeyedRows& block, int width,
                            std::span<const std::int64_t> wanted,
                            const std::string& what)
{
  int size;
  MPI_Comm_size(comm, &size);
  const BlockHolders holders(comm, block);
  std::int64_t missing = no_key;
  std::vector<std::vector<std::int64_t>> requests(size);
  std::vector<int> asked_of(wanted.size());
  for (std::size_t i = 0; i < wanted.size(); ++i)
  {
    const int r = holders.holder(wanted[i]);
    asked_of[i] = r;
    if (r < 0)
      missing = std::min(missing, wanted[i]);
    else
      requests[r].push_back(wanted[i]);
  }

  // Answer the requests from the local block (zero rows for absent keys).
  std::vector<int> asked_counts, reply_counts;
  const std::vector<std::int64_t> asked =
      exchange(comm, requests, asked_counts);
  const std::vector<double> replies = exchange(
      comm, answers(block, width, asked, asked_counts, missing), reply_counts);
  std::int64_t first_missing;
  MPI_Allreduce(&missing, &first_missing, 1, MPI_INT64_T, MPI_MIN, comm);
  if (first_missing != no_key)
    throw CheckpointError(what + ": key " + std::to_string(first_missing) +
                          " is missing");
  return in_wanted_order(replies, reply_counts, asked_of, width);
}

std::uint64_t row_checksum(std::span<const std::int64_t> keys,
                           std::span<const double> values, int width)
{
  std::uint64_t sum = 0;
  for (std::size_t i = 0; i < keys.size(); ++i)
  {
    std::uint64_t h =
        fnv1a(&keys[i], sizeof(std::int64_t), 1469598103934665603ull);
    h = fnv1a(values.data() + i * width, width * sizeof(double), h);
    sum += h;
  }
  return sum;
}
} // namespace anxfsi::checkpoint
