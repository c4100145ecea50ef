// A CSV file of one row per time step, written by rank 0, flushed per row
// and continued by a restarted run.
#pragma once

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

namespace anxfsi::output
{
/// Rows go to disk as they are written (each row is flushed), so a killed
/// run leaves every completed step in the file. Only the process that
/// constructs it with `active` writes (rank 0).
class CsvSeries
{
public:
  /// Start `file` with `header` (one line, no newline) or, with
  /// keep_rows, continue it: its header and first keep_rows data rows are
  /// kept (rows of steps a restarted run does again are dropped). A
  /// missing file, a different header or fewer rows is reported on stderr
  /// and the file continues with what there is.
  CsvSeries(bool active, std::filesystem::path file, const std::string& header,
            std::optional<std::size_t> keep_rows = std::nullopt);

  /// Append one row (no newline) and flush it.
  void row(const std::string& values);

  bool active() const { return _out.is_open(); }

private:
  std::filesystem::path _path;
  std::ofstream _out;
};
} // namespace anxfsi::output
