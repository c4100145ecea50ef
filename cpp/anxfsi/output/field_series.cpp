// FieldSeries: XDMF output that survives kills and restarts.
#include "anxfsi/output/field_series.h"
#include <algorithm>
#include <cmath>
#include <hdf5.h>
#include <iostream>
#include <pugixml.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace anxfsi::output
{
namespace fs = std::filesystem;

namespace
{
int rank_of(MPI_Comm comm)
{
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  return rank;
}

/// True if every group on the way to `path` and the object itself exist.
bool h5_path_exists(hid_t file, const std::string& path)
{
  std::size_t from = 1;
  while (from <= path.size())
  {
    std::size_t to = path.find('/', from);
    if (to == std::string::npos)
      to = path.size();
    if (H5Lexists(file, path.substr(0, to).c_str(), H5P_DEFAULT) <= 0)
      return false;
    from = to + 1;
  }
  return true;
}

/// The HDF5 paths ("/Function/u/0_1") a Grid's DataItems point to.
std::vector<std::string> dataset_paths(const pugi::xml_node& grid)
{
  std::vector<std::string> paths;
  for (pugi::xpath_node item : grid.select_nodes(".//DataItem"))
  {
    const std::string text = item.node().child_value();
    const std::size_t colon = text.find(':');
    if (colon != std::string::npos)
      paths.push_back(text.substr(colon + 1));
  }
  return paths;
}
} // namespace

bool truncate_xdmf_series(const fs::path& file, double t_keep,
                          const std::vector<std::string>& rewritten)
{
  pugi::xml_document xml;
  if (!xml.load_file(file.c_str()) ||
      xml.select_node("/Xdmf/Domain/Grid[@GridType='Uniform']").node().empty())
    return false;
  fs::path h5 = file;
  h5.replace_extension(".h5");
  hid_t id = -1;
  H5E_BEGIN_TRY { id = H5Fopen(h5.c_str(), H5F_ACC_RDWR, H5P_DEFAULT); }
  H5E_END_TRY;
  if (id < 0)
    return false;

  const double tolerance = 1e-9 * std::max(1.0, std::abs(t_keep));
  for (pugi::xpath_node series :
       xml.select_nodes("/Xdmf/Domain/Grid[@GridType='Collection']"))
  {
    const std::string name = series.node().attribute("Name").value();
    const bool drop_all =
        std::find(rewritten.begin(), rewritten.end(), name) != rewritten.end();
    std::vector<pugi::xml_node> dropped;
    for (pugi::xml_node level : series.node().children("Grid"))
    {
      const double t = level.child("Time").attribute("Value").as_double(NAN);
      bool keep = !drop_all && std::isfinite(t) && t <= t_keep + tolerance;
      for (const std::string& path : dataset_paths(level))
        keep = keep && h5_path_exists(id, path);
      if (!keep)
        dropped.push_back(level);
    }
    for (pugi::xml_node level : dropped)
    {
      for (const std::string& path : dataset_paths(level))
        if (h5_path_exists(id, path))
          H5Ldelete(id, path.c_str(), H5P_DEFAULT);
      series.node().remove_child(level);
    }
  }
  H5Fclose(id);
  const fs::path temporary = file.string() + ".tmp";
  if (!xml.save_file(temporary.c_str(), "  "))
    return false;
  fs::rename(temporary, file);
  return true;
}

FieldSeries::FieldSeries(
    MPI_Comm comm, fs::path file, const dolfinx::mesh::Mesh& mesh,
    std::optional<double> resume_after,
    const std::vector<std::string>& rewritten,
    const std::vector<std::shared_ptr<const Function>>& markers)
    : _comm(comm), _path(std::move(file))
{
  std::vector<std::shared_ptr<const Function>> on_mesh; // the non-null markers
  for (const auto& m : markers)
  {
    if (!m)
      continue;
    if (m->function_space()->mesh().get() != &mesh)
      throw std::invalid_argument(_path.string() + ": the marker '" + m->name +
                                  "' is not on the file's mesh");
    on_mesh.push_back(m);
  }
  // Per marker: 1 if the continued file holds a level of it already.
  std::vector<int> kept(on_mesh.size(), 0);
  int resumed = 0, meshes = 0;
  if (resume_after && rank_of(comm) == 0)
  {
    resumed = fs::exists(_path) &&
              truncate_xdmf_series(_path, *resume_after, rewritten);
    pugi::xml_document xml;
    if (resumed && xml.load_file(_path.c_str()))
    {
      meshes = static_cast<int>(
          xml.select_nodes("/Xdmf/Domain/Grid[@GridType='Uniform']").size());
      for (std::size_t i = 0; i < on_mesh.size(); ++i)
        kept[i] = !xml.select_nodes(("/Xdmf/Domain/Grid[@GridType="
                                     "'Collection'][@Name='" +
                                     on_mesh[i]->name + "']/Grid")
                                        .c_str())
                       .empty();
    }
    if (!resumed)
      std::cerr << "anxfsi: warning: " << _path.string()
                << (fs::exists(_path) ? " cannot be read (a kill during a "
                                        "write?)"
                                      : " does not exist")
                << "; the restarted run starts it anew\n";
  }
  MPI_Bcast(&resumed, 1, MPI_INT, 0, comm);
  MPI_Bcast(&meshes, 1, MPI_INT, 0, comm);
  MPI_Bcast(kept.data(), static_cast<int>(kept.size()), MPI_INT, 0, comm);
  dolfinx::mesh::Mesh named = mesh; // shares the topology
  if (resumed)
    named.name = mesh.name + "_restart" + std::to_string(meshes);
  _file =
      std::make_unique<dolfinx::io::XDMFFile>(comm, _path, resumed ? "a" : "w");
  _file->write_mesh(named);
  _mesh_xpath =
      "/Xdmf/Domain/Grid[@GridType='Uniform'][@Name='" + named.name + "']";
  const double t_first = resumed ? *resume_after : 0.0;
  for (std::size_t i = 0; i < on_mesh.size(); ++i)
    if (!resumed || !kept[i])
      _file->write_function(*on_mesh[i], t_first, _mesh_xpath);
  _dirty = true;
  flush();
}

FieldSeries::~FieldSeries()
{
  try
  {
    close();
  }
  catch (...)
  {
    // A destructor must not throw (e.g. while a failure unwinds); the
    // levels flushed before stay readable.
  }
}

void FieldSeries::write(const Function& u, double t)
{
  if (!_file)
    throw std::runtime_error("FieldSeries: " + _path.string() + " was closed");
  _file->write_function(u, t, _mesh_xpath);
  _dirty = true;
}

void FieldSeries::flush()
{
  if (!_file || !_dirty)
    return;
  _file->close();
  _file = std::make_unique<dolfinx::io::XDMFFile>(_comm, _path, "a");
  _dirty = false;
}

void FieldSeries::close()
{
  if (!_file)
    return;
  _file->close();
  _file.reset();
}
} // namespace anxfsi::output
