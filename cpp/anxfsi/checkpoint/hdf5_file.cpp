// Checkpoint files through the HDF5 C API with the MPI-IO driver.
#include "anxfsi/checkpoint/hdf5_file.h"
#include "anxfsi/checkpoint/errors.h"
#include <algorithm>
#include <unistd.h>

namespace anxfsi::checkpoint
{
namespace
{
/// An HDF5 identifier closed by the matching H5?close on scope exit.
class Handle
{
public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : _id(id), _close(close) {}
  Handle(Handle&& other) noexcept : _id(other._id), _close(other._close)
  {
    other._id = -1;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle()
  {
    if (_id >= 0)
      _close(_id);
  }
  hid_t get() const { return _id; }
  bool valid() const { return _id >= 0; }

private:
  hid_t _id;
  herr_t (*_close)(hid_t);
};

/// Keeps HDF5 from printing its error stack while in scope: failures are
/// reported through exceptions carrying hdf5_error_stack().
class Quiet
{
public:
  Quiet()
  {
    H5Eget_auto2(H5E_DEFAULT, &_function, &_data);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~Quiet() { H5Eset_auto2(H5E_DEFAULT, _function, _data); }
  Quiet(const Quiet&) = delete;
  Quiet& operator=(const Quiet&) = delete;

private:
  H5E_auto2_t _function = nullptr;
  void* _data = nullptr;
};

herr_t collect_error(unsigned, const H5E_error2_t* e, void* data)
{
  auto& out = *static_cast<std::vector<std::string>*>(data);
  if (e->desc && *e->desc &&
      std::find(out.begin(), out.end(), e->desc) == out.end() && out.size() < 3)
    out.emplace_back(e->desc);
  return 0;
}

template <typename T>
hid_t memory_type()
{
  if constexpr (std::is_same_v<T, double>)
    return H5T_NATIVE_DOUBLE;
  else
  {
    static_assert(std::is_same_v<T, std::int64_t>);
    return H5T_NATIVE_INT64;
  }
}

/// File access: MPI-IO on `comm`, and the newer file format, whose
/// metadata carries checksums, so a corrupt header is detected on open.
Handle file_access(MPI_Comm comm)
{
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  H5Pset_fapl_mpio(fapl.get(), comm, MPI_INFO_NULL);
  H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_LATEST);
  return fapl;
}
} // namespace

std::string hdf5_error_stack()
{
  std::vector<std::string> messages;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collect_error, &messages);
  std::string s;
  for (auto& m : messages)
    s += (s.empty() ? "" : "; ") + m;
  return s;
}

Hdf5File::Hdf5File(MPI_Comm comm, std::filesystem::path path, hid_t id)
    : _comm(comm), _path(std::move(path)), _id(id)
{
}

Hdf5File::Hdf5File(Hdf5File&& other) noexcept
    : _comm(other._comm), _path(std::move(other._path)), _id(other._id)
{
  other._id = -1;
}

Hdf5File::~Hdf5File()
{
  Quiet quiet;
  if (_id >= 0)
    H5Fclose(_id);
}

void Hdf5File::fail(const std::string& what) const
{
  const std::string stack = hdf5_error_stack();
  throw CheckpointError(_path.string() + ": " + what +
                        (stack.empty() ? "" : " (HDF5: " + stack + ")"));
}

Hdf5File Hdf5File::create(MPI_Comm comm, const std::filesystem::path& path)
{
  Quiet quiet;
  Handle fapl = file_access(comm);
  hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get());
  Hdf5File file(comm, path, id);
  if (id < 0)
    file.fail("cannot create the file");
  return file;
}

Hdf5File Hdf5File::open(MPI_Comm comm, const std::filesystem::path& path)
{
  Quiet quiet;
  if (!std::filesystem::is_regular_file(path))
    throw CheckpointError(path.string() + ": no such checkpoint file");
  Handle fapl = file_access(comm);
  hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get());
  Hdf5File file(comm, path, id);
  if (id < 0)
    file.fail("not a readable HDF5 file (truncated or corrupt)");
  return file;
}

void Hdf5File::close()
{
  Quiet quiet;
  if (_id < 0)
    return;
  // Flushed first: a close that fails leaves a dangling id (discard()).
  if (H5Fflush(_id, H5F_SCOPE_GLOBAL) < 0)
  {
    const std::string stack = hdf5_error_stack();
    discard();
    throw CheckpointError(_path.string() +
                          ": closing failed, the file is incomplete (disk "
                          "full?)" +
                          (stack.empty() ? "" : " (HDF5: " + stack + ")"));
  }
  const herr_t status = H5Fclose(_id);
  _id = -1;
  if (status < 0)
    fail("closing failed, the file is incomplete (disk full?)");
}

void Hdf5File::discard() noexcept
{
  Quiet quiet;
  if (_id < 0)
    return;
  int rank = 0;
  MPI_Comm_rank(_comm, &rank);
  if (rank == 0 && ::truncate(_path.c_str(), 0) != 0)
  {
    // Closing may still find room; the caller removes the file.
  }
  MPI_Barrier(_comm);
  H5Fclose(_id);
  _id = -1;
}

template <typename T>
void Hdf5File::write(const std::string& dataset, std::span<const T> values,
                     std::int64_t offset, std::int64_t global_rows, int width)
{
  Quiet quiet;
  const hsize_t rows = values.size() / width;
  const hsize_t dims[2] = {static_cast<hsize_t>(global_rows),
                           static_cast<hsize_t>(width)};
  Handle space(H5Screate_simple(2, dims, nullptr), H5Sclose);
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle set(H5Dcreate2(_id, dataset.c_str(), memory_type<T>(), space.get(),
                        lcpl.get(), H5P_DEFAULT, H5P_DEFAULT),
             H5Dclose);
  if (!set.valid())
    fail("cannot create dataset " + dataset);

  Handle file_space(H5Dget_space(set.get()), H5Sclose);
  const hsize_t start[2] = {static_cast<hsize_t>(offset), 0};
  const hsize_t count[2] = {rows, static_cast<hsize_t>(width)};
  if (rows > 0)
    H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count,
                        nullptr);
  else
    H5Sselect_none(file_space.get());
  Handle memory_space(H5Screate_simple(2, count, nullptr), H5Sclose);
  Handle xfer(H5Pcreate(H5P_DATASET_XFER), H5Pclose);
  H5Pset_dxpl_mpio(xfer.get(), H5FD_MPIO_COLLECTIVE);
  static const T none{};
  if (H5Dwrite(set.get(), memory_type<T>(), memory_space.get(),
               file_space.get(), xfer.get(),
               values.empty() ? &none : values.data()) < 0)
    fail("cannot write dataset " + dataset + " (disk full?)");
}

template <typename T>
std::vector<T> Hdf5File::read(const std::string& dataset, std::int64_t begin,
                              std::int64_t end, int width) const
{
  Quiet quiet;
  const std::array<std::int64_t, 2> dims = shape(dataset);
  if (dims[1] != width || dims[0] < end || begin < 0 || begin > end)
  {
    throw CheckpointError(_path.string() + ": dataset " + dataset +
                          " has shape (" + std::to_string(dims[0]) + ", " +
                          std::to_string(dims[1]) + "), expected " +
                          std::to_string(width) + " columns and at least " +
                          std::to_string(end) + " rows");
  }
  Handle set(H5Dopen2(_id, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  Handle type(H5Dget_type(set.get()), H5Tclose);
  const H5T_class_t expected =
      std::is_same_v<T, double> ? H5T_FLOAT : H5T_INTEGER;
  if (H5Tget_class(type.get()) != expected || H5Tget_size(type.get()) != 8)
    throw CheckpointError(_path.string() + ": dataset " + dataset +
                          " has the wrong element type");

  const hsize_t rows = end - begin;
  std::vector<T> values(rows * width);
  Handle file_space(H5Dget_space(set.get()), H5Sclose);
  const hsize_t start[2] = {static_cast<hsize_t>(begin), 0};
  const hsize_t count[2] = {rows, static_cast<hsize_t>(width)};
  if (rows == 0)
    return values;
  H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count,
                      nullptr);
  Handle memory_space(H5Screate_simple(2, count, nullptr), H5Sclose);
  if (H5Dread(set.get(), memory_type<T>(), memory_space.get(), file_space.get(),
              H5P_DEFAULT, values.data()) < 0)
    fail("cannot read dataset " + dataset);
  return values;
}

std::array<std::int64_t, 2> Hdf5File::shape(const std::string& dataset) const
{
  Quiet quiet;
  if (!has(dataset))
    throw CheckpointError(_path.string() + ": no dataset " + dataset);
  Handle set(H5Dopen2(_id, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!set.valid())
    fail(dataset + " is not a readable dataset");
  Handle space(H5Dget_space(set.get()), H5Sclose);
  hsize_t dims[2] = {0, 0};
  if (H5Sget_simple_extent_ndims(space.get()) != 2)
    throw CheckpointError(_path.string() + ": dataset " + dataset +
                          " is not two-dimensional");
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  return {static_cast<std::int64_t>(dims[0]),
          static_cast<std::int64_t>(dims[1])};
}

bool Hdf5File::has(const std::string& path) const
{
  Quiet quiet;
  // H5Lexists needs every parent to exist: check the path step by step.
  std::size_t at = 0;
  while (at != std::string::npos)
  {
    at = path.find('/', at + 1);
    const std::string prefix = path.substr(0, at);
    if (prefix.empty() || prefix == "/")
      continue;
    if (H5Lexists(_id, prefix.c_str(), H5P_DEFAULT) <= 0)
      return false;
  }
  return true;
}

std::vector<std::string> Hdf5File::list(const std::string& group) const
{
  Quiet quiet;
  std::vector<std::string> names;
  if (!has(group))
    return names;
  auto add = [](hid_t, const char* name, const H5L_info_t*, void* data)
  {
    static_cast<std::vector<std::string>*>(data)->emplace_back(name);
    return herr_t(0);
  };
  if (H5Literate_by_name(_id, group.c_str(), H5_INDEX_NAME, H5_ITER_INC,
                         nullptr, add, &names, H5P_DEFAULT) < 0)
    fail("cannot list group " + group);
  return names;
}

void Hdf5File::create_group(const std::string& group)
{
  Quiet quiet;
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle g(H5Gcreate2(_id, group.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT),
           H5Gclose);
  if (!g.valid())
    fail("cannot create group " + group);
}

bool Hdf5File::has_attribute(const std::string& object,
                             const std::string& name) const
{
  Quiet quiet;
  return has(object) &&
         H5Aexists_by_name(_id, object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

void Hdf5File::set_attribute(const std::string& object, const std::string& name,
                             const std::string& value)
{
  Quiet quiet;
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), std::max<std::size_t>(value.size(), 1));
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attribute(H5Acreate_by_name(_id, object.c_str(), name.c_str(),
                                     type.get(), space.get(), H5P_DEFAULT,
                                     H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose);
  const std::string padded = value.empty() ? std::string(1, '\0') : value;
  if (!attribute.valid() ||
      H5Awrite(attribute.get(), type.get(), padded.data()) < 0)
    fail("cannot write attribute " + name + " of " + object);
}

void Hdf5File::set_attribute(const std::string& object, const std::string& name,
                             std::int64_t value)
{
  Quiet quiet;
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attribute(H5Acreate_by_name(_id, object.c_str(), name.c_str(),
                                     H5T_STD_I64LE, space.get(), H5P_DEFAULT,
                                     H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose);
  if (!attribute.valid() ||
      H5Awrite(attribute.get(), H5T_NATIVE_INT64, &value) < 0)
    fail("cannot write attribute " + name + " of " + object);
}

std::string Hdf5File::string_attribute(const std::string& object,
                                       const std::string& name) const
{
  Quiet quiet;
  if (!has_attribute(object, name))
    throw CheckpointError(_path.string() + ": " + object +
                          " has no attribute " + name);
  Handle attribute(H5Aopen_by_name(_id, object.c_str(), name.c_str(),
                                   H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose);
  Handle type(H5Aget_type(attribute.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING ||
      H5Tis_variable_str(type.get()) != 0)
    throw CheckpointError(_path.string() + ": attribute " + name + " of " +
                          object + " is not a string");
  std::string value(H5Tget_size(type.get()), '\0');
  if (H5Aread(attribute.get(), type.get(), value.data()) < 0)
    fail("cannot read attribute " + name + " of " + object);
  value.resize(value.find('\0') == std::string::npos ? value.size()
                                                     : value.find('\0'));
  return value;
}

std::int64_t Hdf5File::integer_attribute(const std::string& object,
                                         const std::string& name) const
{
  Quiet quiet;
  if (!has_attribute(object, name))
    throw CheckpointError(_path.string() + ": " + object +
                          " has no attribute " + name);
  Handle attribute(H5Aopen_by_name(_id, object.c_str(), name.c_str(),
                                   H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose);
  Handle type(H5Aget_type(attribute.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_INTEGER)
    throw CheckpointError(_path.string() + ": attribute " + name + " of " +
                          object + " is not an integer");
  std::int64_t value = 0;
  if (H5Aread(attribute.get(), H5T_NATIVE_INT64, &value) < 0)
    fail("cannot read attribute " + name + " of " + object);
  return value;
}

template void Hdf5File::write(const std::string&, std::span<const double>,
                              std::int64_t, std::int64_t, int);
template void Hdf5File::write(const std::string&, std::span<const std::int64_t>,
                              std::int64_t, std::int64_t, int);
template std::vector<double> Hdf5File::read(const std::string&, std::int64_t,
                                            std::int64_t, int) const;
template std::vector<std::int64_t>
Hdf5File::read(const std::string&, std::int64_t, std::int64_t, int) const;
} // namespace anxfsi::checkpoint
