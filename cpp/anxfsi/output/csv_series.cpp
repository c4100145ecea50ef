// CsvSeries: per-step CSV files that survive kills and restarts.
#include "anxfsi/output/csv_series.h"
#include <iostream>
#include <stdexcept>
#include <vector>

namespace anxfsi::output
{
namespace fs = std::filesystem;

CsvSeries::CsvSeries(bool active, fs::path file, const std::string& header,
                     std::optional<std::size_t> keep_rows)
    : _path(std::move(file))
{
  if (!active)
    return;
  std::vector<std::string> rows;
  if (keep_rows)
  {
    std::ifstream in(_path);
    std::string line, old_header;
    if (!in || !std::getline(in, old_header))
      std::cerr << "anxfsi: warning: " << _path.string()
                << " is missing; the restarted run starts it anew\n";
    else if (old_header != header)
      std::cerr << "anxfsi: warning: " << _path.string()
                << " has other columns; the restarted run starts it anew\n";
    else
    {
      while (rows.size() < *keep_rows && std::getline(in, line))
        rows.push_back(line);
      if (rows.size() < *keep_rows)
        std::cerr << "anxfsi: warning: " << _path.string() << " holds "
                  << rows.size() << " rows, the checkpoint " << *keep_rows
                  << " steps\n";
    }
  }
  // Rewritten through a temporary file so that a kill now keeps the old.
  const fs::path temporary = _path.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    out << header << '\n';
    for (const std::string& r : rows)
      out << r << '\n';
    if (!out.flush())
      throw std::runtime_error("cannot write " + temporary.string());
  }
  fs::rename(temporary, _path);
  _out.open(_path, std::ios::app);
  if (!_out)
    throw std::runtime_error("cannot open " + _path.string());
}

void CsvSeries::row(const std::string& values)
{
  if (!_out.is_open())
    return;
  _out << values << '\n';
  _out.flush();
  if (!_out)
    throw std::runtime_error("cannot write " + _path.string());
}
} // namespace anxfsi::output
