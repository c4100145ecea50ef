// Checkpoints: the state of a run in one HDF5 file that a run on any number
// of ranks can read back exactly, written so that a kill at any moment
// leaves the previous checkpoint intact.
//
//   checkpoint::Writer w(comm, checkpoint::step_file(dir, step), identity);
//   w.add("fluid/u", u);                 // a Function (P1, DG, mixed)
//   w.add_rows("coupling/V", interface_keys, V, columns);  // keyed rows
//   w.add_scalar("time", t);
//   w.add_integer("step", step);
//   w.commit();                          // fsync, then rename into place
//
//   checkpoint::Reader r(comm, checkpoint::latest(comm, dir));
//   r.require_identity(identity);
//   r.restore("fluid/u", u);             // checks element and mesh
//   double t = r.scalar("time");
//
// Layout (format version 1): root attributes format = "anxfsi-checkpoint",
// version, identity, ranks, complete; one group or dataset per name under
// /data with an attribute kind. A Function is stored as rows keyed by input
// node index (dofs at vertices) and by original cell index (dofs inside
// cells), sorted by key, with the element signature and a fingerprint of
// the mesh topology; every array carries an order-independent checksum.
#pragma once

#include "anxfsi/checkpoint/errors.h"
#include "anxfsi/checkpoint/hdf5_file.h"
#include <dolfinx/fem/Function.h>
#include <filesystem>
#include <memory>
#include <set>
#include <span>
#include <string>
#include <vector>

namespace anxfsi::checkpoint
{
/// The file layout this build writes and reads.
constexpr std::int64_t format_version = 1;

/// Writes one checkpoint. Everything added goes at once into `<path>.tmp`;
/// commit() flushes it to disk (fsync), renames it to `path` and syncs the
/// folder, so `path` is either the previous file or the complete new one.
/// A Writer destroyed before commit() deletes the temporary file. All
/// members are collective; failures throw CheckpointError on every rank.
class Writer
{
public:
  /// @param[in] identity what the state belongs to (e.g. a hash of the
  /// case's physics), compared by Reader::require_identity
  Writer(MPI_Comm comm, std::filesystem::path path, std::string identity);
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  ~Writer();

  /// A Function's values (owned dofs) in partition-independent form, with
  /// its element signature and its mesh's fingerprint.
  void add(const std::string& name, const dolfinx::fem::Function<double>& u);

  /// A distributed array: row i (width values) is named by keys[i], a global
  /// index that does not depend on the partition (e.g. the interface node
  /// index of the rows of IQN-ILS's V and W). Each key on one rank only;
  /// width equal on all ranks.
  void add_rows(const std::string& name, std::span<const std::int64_t> keys,
                std::span<const double> values, int width);

  /// Values every rank holds alike (rank 0's copy is written).
  void add_scalar(const std::string& name, double value);
  void add_integer(const std::string& name, std::int64_t value);
  void add_vector(const std::string& name, std::span<const double> values);

  /// Make the checkpoint durable and visible at path(). Call once.
  void commit();

  const std::filesystem::path& path() const { return _path; }

private:
  std::string claim(const std::string& name);
  void write_rows(const std::string& group, std::span<const std::int64_t> keys,
                  std::span<const double> values, int width);
  void write_values(const std::string& path, std::span<const double> values,
                    const std::string& kind);

  MPI_Comm _comm;
  std::filesystem::path _path, _temporary;
  std::unique_ptr<Hdf5File> _file;
  std::set<std::string> _names;
  bool _committed = false;
};

/// Reads a checkpoint written by Writer, on any number of ranks. The
/// constructor checks the format, version and completeness; every read
/// checks shapes, checksums and (for Functions) element and mesh. All
/// members are collective; failures throw CheckpointError naming the file
/// and the entry.
class Reader
{
public:
  Reader(MPI_Comm comm, const std::filesystem::path& path);

  /// The identity given to the Writer.
  const std::string& identity() const { return _identity; }
  /// @throws CheckpointError if identity() differs from `expected`
  void require_identity(const std::string& expected) const;

  /// True if the checkpoint holds an entry of that name.
  bool has(const std::string& name) const;
  /// The names of all entries, sorted.
  std::vector<std::string> names() const;

  /// Set every dof (owned and ghost) of `u` from entry `name`. `u` must live
  /// on the same mesh file (any partition) and the same element.
  void restore(const std::string& name,
               dolfinx::fem::Function<double>& u) const;

  /// The rows of `keys` of an add_rows entry: keys.size() x width values.
  std::vector<double> rows(const std::string& name,
                           std::span<const std::int64_t> keys) const;
  /// Columns per row of an add_rows entry.
  int row_width(const std::string& name) const;

  double scalar(const std::string& name) const;
  std::int64_t integer(const std::string& name) const;
  std::vector<double> vector(const std::string& name) const;

  /// The number of ranks that wrote the checkpoint.
  int written_on_ranks() const { return _ranks; }
  const std::filesystem::path& path() const { return _file->path(); }

private:
  std::string entry(const std::string& name, const std::string& kind) const;
  std::vector<double> read_rows(const std::string& group,
                                std::span<const std::int64_t> keys, int width,
                                const std::string& what) const;

  MPI_Comm _comm;
  std::unique_ptr<Hdf5File> _file;
  std::string _identity;
  int _ranks = 0;
};

/// `<directory>/checkpoint_<step, 8 digits>.h5`.
std::filesystem::path step_file(const std::filesystem::path& directory,
                                std::int64_t step);

/// The checkpoint_<step>.h5 files in `directory` with their steps, newest
/// first (none if it does not exist). Local, not collective.
/// @throws CheckpointError if the folder exists but cannot be listed
std::vector<std::pair<std::int64_t, std::filesystem::path>>
list_checkpoints(const std::filesystem::path& directory);

/// The checkpoint of the highest step in `directory` that opens and is
/// complete (corrupt ones are skipped with a warning on stderr), the same
/// on every rank. Collective.
/// @throws CheckpointError if there is none
std::filesystem::path latest(MPI_Comm comm,
                             const std::filesystem::path& directory);
} // namespace anxfsi::checkpoint
