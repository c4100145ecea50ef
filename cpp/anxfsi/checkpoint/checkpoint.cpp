// Writing and reading checkpoints.
#include "anxfsi/checkpoint/checkpoint.h"
#include "anxfsi/checkpoint/collective.h"
#include "anxfsi/checkpoint/function_keys.h"
#include "anxfsi/checkpoint/keyed_rows.h"
#include "anxfsi/core/mpi.h"
#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstring>
#include <dolfinx/fem/FiniteElement.h>
#include <fcntl.h>
#include <iomanip>
#include <iostream>
#include <regex>
#include <sstream>
#include <unistd.h>

namespace anxfsi::checkpoint
{
namespace fs = std::filesystem;
namespace
{
constexpr const char* format_name = "anxfsi-checkpoint";

int rank_of(MPI_Comm comm)
{
  int rank;
  MPI_Comm_rank(comm, &rank);
  return rank;
}

int size_of(MPI_Comm comm)
{
  int size;
  MPI_Comm_size(comm, &size);
  return size;
}

/// Push a file's (or folder's) data to the disk.
void sync(const fs::path& p, bool directory)
{
  const int fd =
      ::open(p.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0 || ::fsync(fd) != 0)
  {
    const std::string reason = std::strerror(errno);
    if (fd >= 0)
      ::close(fd);
    throw CheckpointError(p.string() + ": cannot sync to disk (" + reason +
                          ")");
  }
  ::close(fd);
}

/// Checks the root attributes; returns (identity, ranks).
std::pair<std::string, int> check_header(const Hdf5File& file)
{
  const std::string where = file.path().string() + ": ";
  if (!file.has_attribute("/", "format") ||
      file.string_attribute("/", "format") != format_name)
    throw CheckpointError(where + "not an anxfsi checkpoint");
  const std::int64_t version = file.integer_attribute("/", "version");
  if (version != format_version)
    throw CheckpointError(where + "checkpoint format version " +
                          std::to_string(version) + ", this build reads " +
                          std::to_string(format_version));
  if (!file.has_attribute("/", "complete") ||
      file.integer_attribute("/", "complete") != 1)
    throw CheckpointError(where + "incomplete checkpoint");
  return {file.string_attribute("/", "identity"),
          static_cast<int>(file.integer_attribute("/", "ranks"))};
}

std::string describe(const MeshFingerprint& f)
{
  return std::to_string(f.nodes) + " nodes, " + std::to_string(f.cells) +
         " cells";
}
} // namespace

//-----------------------------------------------------------------------------
Writer::Writer(MPI_Comm comm, fs::path path, std::string identity)
    : _comm(comm), _path(std::move(path)), _temporary(_path.string() + ".tmp")
{
  together(_comm,
           [&]
           {
             if (rank_of(_comm) == 0 && _path.has_parent_path())
               fs::create_directories(_path.parent_path());
           });
  together(_comm,
           [&]
           {
             _file = std::make_unique<Hdf5File>(
                 Hdf5File::create(_comm, _temporary));
             _file->set_attribute("/", "format", format_name);
             _file->set_attribute("/", "version", format_version);
             _file->set_attribute("/", "identity", identity);
             _file->set_attribute("/", "ranks", std::int64_t(size_of(_comm)));
             _file->create_group("/data");
           });
}

Writer::~Writer()
{
  if (_committed)
    return;
  if (_file)
    _file->discard();
  if (rank_of(_comm) == 0)
  {
    std::error_code ignored;
    fs::remove(_temporary, ignored);
  }
}

std::string Writer::claim(const std::string& name)
{
  // Parts start with a letter, digit, _ or -: no "." or ".." parts.
  static const std::regex valid(
      "[A-Za-z0-9_-][A-Za-z0-9_.-]*(/[A-Za-z0-9_-][A-Za-z0-9_.-]*)*");
  if (!std::regex_match(name, valid))
    throw CheckpointError("checkpoint entry name '" + name +
                          "': use letters, digits, _ . - and / between "
                          "parts, no part starting with '.'");
  if (_committed)
    throw CheckpointError(_path.string() + ": already committed");
  for (const std::string& n : _names)
    if (n == name || n.rfind(name + "/", 0) == 0 || name.rfind(n + "/", 0) == 0)
      throw CheckpointError("checkpoint entry '" + name +
                            "' clashes with entry '" + n + "'");
  _names.insert(name);
  return "/data/" + name;
}

void Writer::write_rows(const std::string& group,
                        std::span<const std::int64_t> keys,
                        std::span<const double> values, int width)
{
  const KeyedRows sorted = sort_by_key(_comm, keys, values, width);
  std::int64_t rows = sorted.keys.size(), offset = 0, total = 0;
  MPI_Exscan(&rows, &offset, 1, MPI_INT64_T, MPI_SUM, _comm);
  if (rank_of(_comm) == 0)
    offset = 0;
  MPI_Allreduce(&rows, &total, 1, MPI_INT64_T, MPI_SUM, _comm);
  std::uint64_t local = row_checksum(sorted.keys, sorted.values, width), sum;
  MPI_Allreduce(&local, &sum, 1, MPI_UINT64_T, MPI_SUM, _comm);
  together(_comm,
           [&]
           {
             _file->write<std::int64_t>(group + "/keys", sorted.keys, offset,
                                        total, 1);
             _file->write<double>(group + "/values", sorted.values, offset,
                                  total, width);
             _file->set_attribute(group, "width", std::int64_t(width));
             _file->set_attribute(group, "checksum",
                                  std::bit_cast<std::int64_t>(sum));
           });
}

void Writer::add(const std::string& name,
                 const dolfinx::fem::Function<double>& u)
{
  const std::string group = claim(name);
  const dolfinx::fem::FunctionSpace& V = *u.function_space();
  FunctionKeys keys;
  together(_comm, [&] { keys = function_keys(V, true); });
  const MeshFingerprint mesh = mesh_fingerprint(*V.mesh());
  together(_comm,
           [&]
           {
             _file->create_group(group);
             _file->set_attribute(group, "kind", "function");
             _file->set_attribute(group, "element", V.element()->signature());
             _file->set_attribute(group, "mesh_nodes", mesh.nodes);
             _file->set_attribute(group, "mesh_cells", mesh.cells);
             _file->set_attribute(group, "mesh_hash",
                                  std::bit_cast<std::int64_t>(mesh.hash));
           });
  std::span<const double> x = u.x()->array();
  for (auto [rows, part] :
       {std::pair{&keys.vertices, "/vertex"}, std::pair{&keys.edges, "/edge"},
        std::pair{&keys.cells, "/cell"}})
  {
    if (rows->width == 0)
      continue;
    std::vector<double> values(rows->positions.size());
    for (std::size_t i = 0; i < values.size(); ++i)
      values[i] = x[rows->positions[i]];
    write_rows(group + part, rows->keys, values, rows->width);
  }
}

void Writer::add_rows(const std::string& name,
                      std::span<const std::int64_t> keys,
                      std::span<const double> values, int width)
{
  const std::string group = claim(name);
  int lo, hi;
  MPI_Allreduce(&width, &lo, 1, MPI_INT, MPI_MIN, _comm);
  MPI_Allreduce(&width, &hi, 1, MPI_INT, MPI_MAX, _comm);
  together(_comm,
           [&]
           {
             if (lo != hi || width < 1)
               throw CheckpointError("checkpoint entry '" + name +
                                     "': width must be >= 1 and equal on "
                                     "every rank");
             if (values.size() != keys.size() * width)
               throw CheckpointError("checkpoint entry '" + name +
                                     "': needs keys.size() x width values");
             _file->create_group(group);
             _file->set_attribute(group, "kind", "rows");
           });
  write_rows(group, keys, values, width);
}

void Writer::add_scalar(const std::string& name, double value)
{
  write_values(claim(name), std::span<const double>(&value, 1), "scalar");
}

void Writer::add_integer(const std::string& name, std::int64_t value)
{
  const std::string path = claim(name);
  const bool root = rank_of(_comm) == 0;
  together(_comm,
           [&]
           {
             _file->write<std::int64_t>(
                 path,
                 root ? std::span<const std::int64_t>(&value, 1)
                      : std::span<const std::int64_t>(),
                 0, 1, 1);
             _file->set_attribute(path, "kind", "integer");
           });
}

void Writer::add_vector(const std::string& name, std::span<const double> values)
{
  write_values(claim(name), values, "vector");
}

void Writer::write_values(const std::string& path,
                          std::span<const double> values,
                          const std::string& kind)
{
  const bool root = rank_of(_comm) == 0;
  std::int64_t n = values.size();
  MPI_Bcast(&n, 1, MPI_INT64_T, 0, _comm);
  std::vector<std::int64_t> index(root ? n : 0);
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(index.size()); ++i)
    index[i] = i;
  std::uint64_t sum = root ? row_checksum(index, values, 1) : std::uint64_t(0);
  MPI_Bcast(&sum, 1, MPI_UINT64_T, 0, _comm);
  together(_comm,
           [&]
           {
             _file->write<double>(
                 path, root ? values : std::span<const double>(), 0, n, 1);
             _file->set_attribute(path, "kind", kind);
             _file->set_attribute(path, "checksum",
                                  std::bit_cast<std::int64_t>(sum));
           });
}

void Writer::commit()
{
  together(_comm,
           [&]
           {
             _file->set_attribute("/", "complete", std::int64_t(1));
             _file->close();
           });
  together(_comm,
           [&]
           {
             if (rank_of(_comm) != 0)
               return;
             sync(_temporary, false);
             fs::rename(_temporary, _path);
             sync(_path.has_parent_path() ? _path.parent_path() : ".", true);
           });
  _committed = true;
}

//-----------------------------------------------------------------------------
Reader::Reader(MPI_Comm comm, const fs::path& path) : _comm(comm)
{
  together(_comm,
           [&]
           {
             _file = std::make_unique<Hdf5File>(Hdf5File::open(_comm, path));
             std::tie(_identity, _ranks) = check_header(*_file);
           });
}

namespace
{
/// The "key = value" lines of a TOML document, each with the table it is
/// in ("[time] dt = 0.005"), keyed by "[table] key"; empty if a line is
/// neither a table, a key nor blank (the identity is not a document).
std::vector<std::pair<std::string, std::string>>
document_entries(const std::string& text)
{
  std::vector<std::pair<std::string, std::string>> out;
  std::istringstream in(text);
  std::string line, table;
  while (std::getline(in, line))
  {
    line.erase(0, line.find_first_not_of(" \t"));
    if (line.empty())
      continue;
    if (line.starts_with("["))
    {
      table = line + " ";
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos)
      return {};
    std::string key = line.substr(0, eq);
    key.erase(key.find_last_not_of(" \t") + 1);
    out.emplace_back(table + key, table + line);
  }
  return out;
}
} // namespace

void Reader::require_identity(const std::string& expected) const
{
  if (_identity == expected)
    return;
  // Identities are documents (a case's configuration): name the first key
  // whose value differs, or that only one side has (a key added to anxfsi
  // since the checkpoint was written reads so, not as a changed value).
  const auto ours = document_entries(expected);
  const auto theirs = document_entries(_identity);
  auto fail = [&](const std::string& what)
  {
    throw CheckpointError(path().string() +
                          ": written for another case: " + what);
  };
  auto find = [](const auto& entries, const std::string& key)
  {
    return std::ranges::find(entries, key,
                             &std::pair<std::string, std::string>::first);
  };
  if (!ours.empty() && !theirs.empty())
  {
    for (const auto& [key, line] : ours)
    {
      auto it = find(theirs, key);
      if (it == theirs.end())
        fail("'" + line +
             "' in this run, not in the checkpoint (written by a version "
             "without that key: restart with that version or run again)");
      if (it->second != line)
        fail("'" + it->second + "' in the checkpoint, '" + line +
             "' in this run");
    }
    for (const auto& [key, line] : theirs)
      if (find(ours, key) == ours.end())
        fail("'" + line + "' in the checkpoint, not in this run");
    return; // the same keys and values, written in another order
  }
  // Not documents: name the first line that differs.
  std::istringstream a(_identity), b(expected);
  std::string line_a, line_b;
  while (true)
  {
    const bool more_a = bool(std::getline(a, line_a));
    const bool more_b = bool(std::getline(b, line_b));
    line_a = more_a ? line_a : "(nothing)";
    line_b = more_b ? line_b : "(nothing)";
    if (line_a != line_b || !(more_a || more_b))
      break;
  }
  fail("'" + line_a + "' in the checkpoint, '" + line_b + "' in this run");
}

bool Reader::has(const std::string& name) const
{
  const std::string p = "/data/" + name;
  return _file->has(p) && _file->has_attribute(p, "kind");
}

std::vector<std::string> Reader::names() const
{
  std::vector<std::string> out;
  // Entries carry a "kind"; groups without one only hold longer names.
  std::function<void(const std::string&)> walk = [&](const std::string& name)
  {
    const std::string p = "/data" + (name.empty() ? "" : "/" + name);
    if (!name.empty() && _file->has_attribute(p, "kind"))
    {
      out.push_back(name);
      return;
    }
    for (const std::string& child : _file->list(p))
      walk(name.empty() ? child : name + "/" + child);
  };
  walk("");
  std::sort(out.begin(), out.end());
  return out;
}

std::string Reader::entry(const std::string& name,
                          const std::string& kind) const
{
  std::string p = "/data/" + name;
  if (!has(name))
  {
    std::string list;
    for (const std::string& n : names())
      list += (list.empty() ? "" : ", ") + n;
    throw CheckpointError(path().string() + ": no entry '" + name +
                          "' (it holds: " + (list.empty() ? "nothing" : list) +
                          ")");
  }
  const std::string stored = _file->string_attribute(p, "kind");
  if (stored != kind)
    throw CheckpointError(path().string() + ": entry '" + name + "' is a " +
                          stored + ", not a " + kind);
  return p;
}

std::vector<double> Reader::read_rows(const std::string& group,
                                      std::span<const std::int64_t> keys,
                                      int width, const std::string& what) const
{
  // Each rank reads one contiguous block of the sorted rows, checks it, and
  // answers the others' look-ups from it.
  KeyedRows block;
  std::uint64_t local = 0, stored = 0;
  together(_comm,
           [&]
           {
             const std::int64_t total = _file->shape(group + "/keys")[0];
             if (_file->shape(group + "/values")[0] != total)
               throw CheckpointError(what + ": keys and values differ in "
                                            "length");
             const std::int64_t rank = rank_of(_comm), size = size_of(_comm);
             const std::int64_t begin = total * rank / size,
                                end = total * (rank + 1) / size;
             block.keys =
                 _file->read<std::int64_t>(group + "/keys", begin, end, 1);
             block.values =
                 _file->read<double>(group + "/values", begin, end, width);
             if (!std::is_sorted(block.keys.begin(), block.keys.end()))
               throw CheckpointError(what + ": keys out of order (corrupt)");
             local = row_checksum(block.keys, block.values, width);
             stored = std::bit_cast<std::uint64_t>(
                 _file->integer_attribute(group, "checksum"));
           });
  std::uint64_t sum;
  MPI_Allreduce(&local, &sum, 1, MPI_UINT64_T, MPI_SUM, _comm);
  if (sum != stored)
    throw CheckpointError(what + ": checksum mismatch, the data is corrupt");
  return look_up(_comm, block, width, keys, what);
}

void Reader::restore(const std::string& name,
                     dolfinx::fem::Function<double>& u) const
{
  const std::string group = entry(name, "function");
  const std::string what = path().string() + ": entry '" + name + "'";
  const dolfinx::fem::FunctionSpace& V = *u.function_space();
  const std::string element = _file->string_attribute(group, "element");
  if (element != V.element()->signature())
    throw CheckpointError(what + " holds element " + element +
                          ", the Function has " + V.element()->signature());
  MeshFingerprint stored;
  stored.nodes = _file->integer_attribute(group, "mesh_nodes");
  stored.cells = _file->integer_attribute(group, "mesh_cells");
  stored.hash = std::bit_cast<std::uint64_t>(
      _file->integer_attribute(group, "mesh_hash"));
  const MeshFingerprint mesh = mesh_fingerprint(*V.mesh());
  if (!(stored == mesh))
    throw CheckpointError(
        what + " was written on another mesh (" + describe(stored) +
        ", this mesh: " + describe(mesh) +
        (stored.nodes == mesh.nodes && stored.cells == mesh.cells
             ? ", same counts but other cells"
             : "") +
        ")");

  FunctionKeys keys;
  together(_comm, [&] { keys = function_keys(V, false); });
  std::span<double> x = u.x()->mutable_array();
  for (auto [rows, part] :
       {std::pair{&keys.vertices, "/vertex"}, std::pair{&keys.edges, "/edge"},
        std::pair{&keys.cells, "/cell"}})
  {
    if (rows->width == 0)
      continue;
    const std::string sub = group + part;
    if (!_file->has(sub) ||
        _file->integer_attribute(sub, "width") != rows->width)
      throw CheckpointError(what + ": no " + std::string(part + 1) +
                            " values of width " + std::to_string(rows->width));
    const std::vector<double> values =
        read_rows(sub, rows->keys, rows->width, what);
    for (std::size_t i = 0; i < values.size(); ++i)
      x[rows->positions[i]] = values[i];
  }
  u.x()->scatter_fwd();
}

int Reader::row_width(const std::string& name) const
{
  return _file->integer_attribute(entry(name, "rows"), "width");
}

std::vector<double> Reader::rows(const std::string& name,
                                 std::span<const std::int64_t> keys) const
{
  const std::string group = entry(name, "rows");
  return read_rows(group, keys, row_width(name),
                   path().string() + ": entry '" + name + "'");
}

std::vector<double> Reader::vector(const std::string& name) const
{
  const std::string p = entry(name, "vector");
  std::vector<double> values;
  together(_comm,
           [&]
           {
             const std::int64_t n = _file->shape(p)[0];
             values = _file->read<double>(p, 0, n, 1);
             std::vector<std::int64_t> index(n);
             for (std::int64_t i = 0; i < n; ++i)
               index[i] = i;
             if (row_checksum(index, values, 1) !=
                 std::bit_cast<std::uint64_t>(
                     _file->integer_attribute(p, "checksum")))
               throw CheckpointError(path().string() + ": entry '" + name +
                                     "': checksum mismatch, the data is "
                                     "corrupt");
           });
  return values;
}

double Reader::scalar(const std::string& name) const
{
  entry(name, "scalar");
  // Stored as a vector of one value with its checksum.
  const std::string p = "/data/" + name;
  std::vector<double> v;
  together(_comm,
           [&]
           {
             v = _file->read<double>(p, 0, 1, 1);
             const std::int64_t index = 0;
             if (row_checksum(std::span(&index, 1), v, 1) !=
                 std::bit_cast<std::uint64_t>(
                     _file->integer_attribute(p, "checksum")))
               throw CheckpointError(path().string() + ": entry '" + name +
                                     "': checksum mismatch, the data is "
                                     "corrupt");
           });
  return v[0];
}

std::int64_t Reader::integer(const std::string& name) const
{
  const std::string p = entry(name, "integer");
  std::vector<std::int64_t> v;
  together(_comm, [&] { v = _file->read<std::int64_t>(p, 0, 1, 1); });
  return v[0];
}

//-----------------------------------------------------------------------------
fs::path step_file(const fs::path& directory, std::int64_t step)
{
  std::ostringstream name;
  name << "checkpoint_" << std::setw(8) << std::setfill('0') << step << ".h5";
  return directory / name.str();
}

std::vector<std::pair<std::int64_t, fs::path>>
list_checkpoints(const fs::path& directory)
{
  static const std::regex pattern("checkpoint_([0-9]{1,18})\\.h5");
  std::vector<std::pair<std::int64_t, fs::path>> found;
  std::error_code error;
  for (const auto& e : fs::directory_iterator(directory, error))
  {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (std::regex_match(name, m, pattern))
      found.emplace_back(std::stoll(m[1]), e.path());
  }
  if (error && error != std::errc::no_such_file_or_directory)
    throw CheckpointError(directory.string() + ": cannot list checkpoints (" +
                          error.message() + ")");
  std::sort(found.rbegin(), found.rend());
  return found;
}

fs::path latest(MPI_Comm comm, const fs::path& directory)
{
  fs::path found;
  together(
      comm,
      [&]
      {
        if (rank_of(comm) != 0)
          return;
        if (!fs::exists(directory))
          throw CheckpointError(directory.string() +
                                ": no checkpoint (the folder does not exist)");
        const auto candidates = list_checkpoints(directory);
        for (auto& [step, file] : candidates)
        {
          try
          {
            check_header(Hdf5File::open(MPI_COMM_SELF, file));
            found = file;
            return;
          }
          catch (const CheckpointError& e)
          {
            std::cerr << "anxfsi: warning: skipping checkpoint: " << e.what()
                      << "\n";
          }
        }
        throw CheckpointError(directory.string() + ": no readable checkpoint");
      });
  return broadcast_string(comm, found.string());
}
} // namespace anxfsi::checkpoint
