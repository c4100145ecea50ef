// XDMF time series of fields that stay readable when a run is killed and
// continue where a restarted run picks up.
#pragma once

#include <dolfinx/fem/Function.h>
#include <dolfinx/io/XDMFFile.h>
#include <dolfinx/mesh/Mesh.h>
#include <filesystem>
#include <memory>
#include <mpi.h>
#include <optional>
#include <string>
#include <vector>

namespace anxfsi::output
{
/// An XDMF file (and its HDF5 data) of Functions on one mesh, written
/// time level by time level.
///
/// Durability: DOLFINx's XDMFFile rewrites the XML after each Function but
/// keeps the HDF5 file open, so a killed run leaves HDF5 metadata that
/// were never written (the file does not open: "file signature not
/// found"). flush() closes the HDF5 file and reopens it for appending:
/// after it, every level written so far is on disk and readable. A kill
/// during the write of a level can lose that level only.
///
/// Resuming (a restarted run): the levels with time > resume_after and
/// those whose data are missing are removed from the XML and their HDF5
/// datasets unlinked (rank 0, before the collective open); writing then
/// appends to the same file, so ParaView sees one series. The mesh is
/// written again (as <name>_restart<k>) and the new levels refer to it:
/// the restarted run may have another partition, hence another node order.
///
/// Markers: fields that describe the mesh rather than a time level (e.g.
/// the aneurysm region), written once: a new file gets them as its first
/// level (t = 0); a continued file keeps its level of each, or gets it at
/// the resume time if it has none (a run folder older than the markers).
class FieldSeries
{
public:
  using Function = dolfinx::fem::Function<double>;

  /// Create `file` with `mesh` in it or, with resume_after, continue it
  /// (if it is missing or unreadable a new file is started, with a warning
  /// on stderr). Collective.
  /// @param[in] rewritten series (Function names) the run writes anew
  /// at its end, e.g. time averages: dropped whole when resuming
  /// @param[in] markers the markers, Functions on `mesh` (null entries are
  /// skipped)
  /// @throws std::invalid_argument for a marker on another mesh
  FieldSeries(MPI_Comm comm, std::filesystem::path file,
              const dolfinx::mesh::Mesh& mesh,
              std::optional<double> resume_after = std::nullopt,
              const std::vector<std::string>& rewritten = {},
              const std::vector<std::shared_ptr<const Function>>& markers = {});
  ~FieldSeries();
  FieldSeries(const FieldSeries&) = delete;
  FieldSeries& operator=(const FieldSeries&) = delete;

  /// Add `u` at time t (collective). Not durable until flush().
  void write(const Function& u, double t);

  /// Make everything written durable (collective).
  void flush();

  /// Flush and close; write() is refused afterwards (collective).
  void close();

  const std::filesystem::path& path() const { return _path; }

private:
  MPI_Comm _comm;
  std::filesystem::path _path;
  std::unique_ptr<dolfinx::io::XDMFFile> _file;
  std::string _mesh_xpath; ///< the mesh grid the levels written refer to
  bool _dirty = false;
};

/// Rank 0's part of resuming: drop from the XDMF file `file` every
/// temporal level with time > t_keep (relative tolerance 1e-9) and every
/// level whose HDF5 dataset is missing, and the series named in
/// `rewritten` entirely; unlink the dropped datasets.
/// Returns false (leaving the files alone) if the XML or the HDF5 file
/// cannot be read. Serial; call on one rank with no other handle open.
bool truncate_xdmf_series(const std::filesystem::path& file, double t_keep,
                          const std::vector<std::string>& rewritten = {});
} // namespace anxfsi::output
