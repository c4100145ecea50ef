// A parallel HDF5 file for checkpoints: owned handles, collective writes of
// row blocks, reads that check the shape first, and HDF5's error stack
// turned into the message (the CLI silences HDF5's own printing).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <hdf5.h>
#include <mpi.h>
#include <span>
#include <string>
#include <vector>

namespace anxfsi::checkpoint
{
/// One open checkpoint file (MPI-IO driver) on a communicator. Every member
/// is collective unless it says otherwise; failures throw CheckpointError
/// naming the file, the dataset and HDF5's innermost reason.
class Hdf5File
{
public:
  /// Create (truncate) `path` for writing.
  static Hdf5File create(MPI_Comm comm, const std::filesystem::path& path);
  /// Open `path` read-only.
  static Hdf5File open(MPI_Comm comm, const std::filesystem::path& path);

  Hdf5File(Hdf5File&& other) noexcept;
  Hdf5File& operator=(Hdf5File&&) = delete;
  Hdf5File(const Hdf5File&) = delete;
  ~Hdf5File(); ///< closes without reporting (use close() to see failures)

  /// Flush and close; throws if HDF5 could not write everything (a file
  /// that could not be flushed is discarded, as by discard()).
  void close();

  /// Close a file whose contents are thrown away (a checkpoint that failed
  /// half-way), without reporting: rank 0 first truncates it to nothing so
  /// that on a full disk the metadata HDF5 writes while closing find room.
  /// A close that fails would leave a dangling file id behind: HDF5 1.10
  /// frees the file's structure but keeps its id (HDFFV-11052), and its
  /// clean-up at MPI_Finalize then reads freed memory (a segmentation fault
  /// after the run has reported its error).
  void discard() noexcept;

  /// Write this rank's rows [offset, offset + rows) of a dataset of global
  /// shape (global_rows, width), creating its groups. `values` holds rows x
  /// width entries, row-major.
  template <typename T>
  void write(const std::string& dataset, std::span<const T> values,
             std::int64_t offset, std::int64_t global_rows, int width);

  /// Rows [begin, end) of a dataset that must have exactly `width` columns
  /// and at least `end` rows and element type T. Independent (not
  /// collective), so ranks may read different blocks.
  template <typename T>
  std::vector<T> read(const std::string& dataset, std::int64_t begin,
                      std::int64_t end, int width) const;

  /// Shape (rows, columns) of a 2D dataset; throws if it is missing.
  std::array<std::int64_t, 2> shape(const std::string& dataset) const;
  /// True if the link exists (a group or a dataset).
  bool has(const std::string& path) const;
  /// Names of the links in a group (empty if the group is absent).
  std::vector<std::string> list(const std::string& group) const;
  /// Create a group and any missing parents.
  void create_group(const std::string& group);

  /// Attributes on an existing object ("/" for the file). Writing needs
  /// the same value on every rank.
  void set_attribute(const std::string& object, const std::string& name,
                     const std::string& value);
  void set_attribute(const std::string& object, const std::string& name,
                     std::int64_t value);
  bool has_attribute(const std::string& object, const std::string& name) const;
  std::string string_attribute(const std::string& object,
                               const std::string& name) const;
  std::int64_t integer_attribute(const std::string& object,
                                 const std::string& name) const;

  const std::filesystem::path& path() const { return _path; }
  MPI_Comm comm() const { return _comm; }

private:
  Hdf5File(MPI_Comm comm, std::filesystem::path path, hid_t id);
  [[noreturn]] void fail(const std::string& what) const;

  MPI_Comm _comm;
  std::filesystem::path _path;
  hid_t _id;
};

/// The descriptions on HDF5's current error stack, innermost first, joined
/// by "; " (empty if there is none). Not collective.
std::string hdf5_error_stack();
} // namespace anxfsi::checkpoint
