// Our on-disk domain layout: one XDMF/HDF5 pair with a grid per mesh and per
// tag set (read in parallel by DOLFINx, opened by ParaView), plus a TOML
// sidecar with the interface size and the generation metadata.
#include "anxfsi/core/mesh_io.h"
#include "anxfsi/core/errors.h"
#include "anxfsi/core/mpi.h"
#include "anxfsi/core/tags.h"
#include <algorithm>
#include <array>
#include <cmath>
#include <dolfinx/fem/CoordinateElement.h>
#include <dolfinx/io/XDMFFile.h>
#include <fstream>
#include <hdf5.h>
#include <memory>
#include <pugixml.hpp>
#include <sstream>
#include <stdexcept>
#include <toml++/toml.h>
#include <tuple>
#include <unistd.h>

namespace anxfsi
{
namespace
{
namespace fs = std::filesystem;

/// Write a row-major 2D dataset, creating parent groups as needed.
template <typename T>
void write_dataset(hid_t file, const std::string& path,
                   const std::vector<T>& data, hsize_t cols)
{
  hid_t type;
  if constexpr (std::is_same_v<T, double>)
    type = H5T_NATIVE_DOUBLE;
  else if constexpr (std::is_same_v<T, std::int64_t>)
    type = H5T_NATIVE_INT64;
  else
    type = H5T_NATIVE_INT32;
  hsize_t dims[2] = {data.size() / cols, cols};
  hid_t space = H5Screate_simple(2, dims, nullptr);
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  hid_t set = H5Dcreate2(file, path.c_str(), type, space, lcpl, H5P_DEFAULT,
                         H5P_DEFAULT);
  if (set < 0)
    throw std::runtime_error("cannot create HDF5 dataset " + path);
  if (!data.empty())
    H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
  H5Dclose(set);
  H5Pclose(lcpl);
  H5Sclose(space);
}

std::string data_item(const std::string& h5, const std::string& path,
                      std::size_t rows, std::size_t cols, const char* type,
                      int precision)
{
  std::ostringstream s;
  s << "<DataItem Dimensions=\"" << rows << " " << cols << "\" NumberType=\""
    << type << "\" Precision=\"" << precision << "\" Format=\"HDF\">" << h5
    << ":" << path << "</DataItem>";
  return s.str();
}

/// XDMF grids for one mesh ("fluid" or "solid") and its two tag sets.
std::string write_part(hid_t file, const std::string& h5,
                       const std::string& name, const TetMesh& m)
{
  const std::string g = "/Mesh/" + name, t = "/MeshTags/" + name;
  write_dataset(file, g + "/geometry", m.x, 3);
  write_dataset(file, g + "/topology", m.cells, 4);
  write_dataset(file, t + "_cells/values", m.cell_tags, 1);
  write_dataset(file, t + "_facets/topology", m.facets, 3);
  write_dataset(file, t + "_facets/values", m.facet_tags, 1);

  const std::size_t nc = m.num_cells(), nf = m.num_facets();
  const std::string geometry_ref =
      "<xi:include xpointer=\"xpointer(/Xdmf/Domain/Grid[@Name='" + name +
      "']/Geometry)\"/>";
  std::ostringstream s;
  s << "<Grid Name=\"" << name << "\" GridType=\"Uniform\">\n"
    << "<Topology TopologyType=\"Tetrahedron\" NumberOfElements=\"" << nc
    << "\" NodesPerElement=\"4\">"
    << data_item(h5, g + "/topology", nc, 4, "Int", 8) << "</Topology>\n"
    << "<Geometry GeometryType=\"XYZ\">"
    << data_item(h5, g + "/geometry", m.num_nodes(), 3, "Float", 8)
    << "</Geometry>\n</Grid>\n";
  // Cell tags share the mesh's topology dataset.
  s << "<Grid Name=\"" << name << "_cells\" GridType=\"Uniform\">\n"
    << geometry_ref << "\n<Topology TopologyType=\"Tetrahedron\" "
    << "NumberOfElements=\"" << nc << "\" NodesPerElement=\"4\">"
    << data_item(h5, g + "/topology", nc, 4, "Int", 8) << "</Topology>\n"
    << "<Attribute Name=\"" << name
    << "_cells\" AttributeType=\"Scalar\" Center=\"Cell\">"
    << data_item(h5, t + "_cells/values", nc, 1, "Int", 4)
    << "</Attribute>\n</Grid>\n";
  s << "<Grid Name=\"" << name << "_facets\" GridType=\"Uniform\">\n"
    << geometry_ref << "\n<Topology TopologyType=\"Triangle\" "
    << "NumberOfElements=\"" << nf << "\" NodesPerElement=\"3\">"
    << data_item(h5, t + "_facets/topology", nf, 3, "Int", 8) << "</Topology>\n"
    << "<Attribute Name=\"" << name
    << "_facets\" AttributeType=\"Scalar\" Center=\"Cell\">"
    << data_item(h5, t + "_facets/values", nf, 1, "Int", 4)
    << "</Attribute>\n</Grid>\n";
  return s.str();
}

fs::path with_suffix(const fs::path& stem, const std::string& suffix)
{
  return fs::path(stem.string() + suffix);
}

//-----------------------------------------------------------------------------
// Checking a domain file before DOLFINx reads it. DOLFINx trusts the file:
// node indices out of range, garbage from a damaged HDF5 file or a grid
// without cells make it hang, crash or corrupt memory. So rank 0 first reads
// what the XDMF grids point to and checks shapes, types and values.

/// An HDF5 handle closed on scope exit.
struct H5Closer
{
  hid_t id;
  herr_t (*close)(hid_t);
  ~H5Closer()
  {
    if (id >= 0)
      close(id);
  }
};

/// One <DataItem>: its stated dimensions and the HDF5 dataset it names.
struct DataItem
{
  std::vector<std::int64_t> dims;
  fs::path h5;
  std::string dataset;
};

class DomainChecker
{
public:
  explicit DomainChecker(const fs::path& xdmf) : _xdmf(xdmf)
  {
    const pugi::xml_parse_result r = _doc.load_file(xdmf.c_str());
    if (!r)
      fail("not a readable XDMF file (" + std::string(r.description()) + ")");
  }

  /// The number of geometry nodes of grid `name`, after checking its
  /// tetrahedra, coordinates and its cell and facet tag grids.
  std::int64_t check_part(const std::string& name)
  {
    pugi::xml_node grid = find_grid(name);
    const std::string where = "grid '" + name + "'";
    const DataItem x = item(grid.child("Geometry"), where + " geometry");
    if (x.dims.size() != 2 || x.dims[1] != 3)
      fail(where + ": geometry must have 3 columns");
    const std::vector<double> coordinates = read<double>(x, where);
    for (std::size_t i = 0; i < coordinates.size(); ++i)
      if (!std::isfinite(coordinates[i]))
        fail(where + ": node " + std::to_string(i / 3) +
             " has a non-finite coordinate");
    const std::int64_t nodes = x.dims[0];
    const std::int64_t cells =
        check_topology(grid, where, "Tetrahedron", 4, nodes);
    if (cells == 0)
      fail(where + " has no cells");
    for (auto [suffix, type, columns] : {std::tuple{"_cells", "Tetrahedron", 4},
                                         std::tuple{"_facets", "Triangle", 3}})
    {
      const std::string tags = name + suffix;
      pugi::xml_node g = find_grid(tags);
      const std::int64_t n =
          check_topology(g, "grid '" + tags + "'", type, columns, nodes);
      const DataItem values =
          item(g.child("Attribute"), "grid '" + tags + "' values");
      if (values.dims.empty() || values.dims[0] != n ||
          (values.dims.size() == 2 && values.dims[1] != 1) ||
          values.dims.size() > 2)
        fail("grid '" + tags + "': needs one tag value per entity");
      read<std::int64_t>(values, "grid '" + tags + "'");
    }
    return nodes;
  }

  /// The connectivity (row after row) and the tag values of a tag grid.
  std::pair<std::vector<std::int64_t>, std::vector<std::int64_t>>
  tagged_entities(const std::string& name)
  {
    pugi::xml_node grid = find_grid(name);
    const std::string where = "grid '" + name + "'";
    return {read<std::int64_t>(item(grid.child("Topology"), where), where),
            read<std::int64_t>(item(grid.child("Attribute"), where), where)};
  }

private:
  [[noreturn]] void fail(const std::string& what) const
  {
    throw InputError(_xdmf.string() + ": " + what);
  }

  pugi::xml_node find_grid(const std::string& name) const
  {
    for (pugi::xml_node g : _doc.child("Xdmf").child("Domain").children("Grid"))
      if (name == g.attribute("Name").value())
        return g;
    fail("no grid '" + name + "'");
  }

  /// Rows of the topology of `grid` (checked: type, shape, node indices).
  std::int64_t check_topology(pugi::xml_node grid, const std::string& where,
                              const std::string& type, std::int64_t columns,
                              std::int64_t nodes)
  {
    pugi::xml_node t = grid.child("Topology");
    if (type != t.attribute("TopologyType").value())
      fail(where + ": expected TopologyType \"" + type + "\"");
    const DataItem d = item(t, where + " topology");
    if (d.dims.size() != 2 || d.dims[1] != columns)
      fail(where + ": topology must have " + std::to_string(columns) +
           " columns");
    const std::vector<std::int64_t> v = read<std::int64_t>(d, where);
    for (std::size_t i = 0; i < v.size(); ++i)
    {
      const std::string entity =
          where + ": entity " + std::to_string(i / columns);
      if (v[i] < 0 || v[i] >= nodes)
        fail(entity + " references node " + std::to_string(v[i]) +
             ", the mesh has " + std::to_string(nodes) + " nodes");
      // A repeated node (e.g. a zeroed block) breaks DOLFINx's topology.
      for (std::size_t j = i - i % columns; j < i; ++j)
        if (v[j] == v[i])
          fail(entity + " uses node " + std::to_string(v[i]) + " twice");
    }
    if (type == "Tetrahedron")
    {
      // DOLFINx refuses duplicate cells deep inside; name them here.
      std::vector<std::array<std::int64_t, 4>> cells(d.dims[0]);
      for (std::size_t c = 0; c < cells.size(); ++c)
      {
        std::copy_n(v.begin() + 4 * c, 4, cells[c].begin());
        std::sort(cells[c].begin(), cells[c].end());
      }
      std::sort(cells.begin(), cells.end());
      if (std::adjacent_find(cells.begin(), cells.end()) != cells.end())
        fail(where + ": two cells have the same nodes");
    }
    return d.dims[0];
  }

  DataItem item(pugi::xml_node parent, const std::string& where) const
  {
    pugi::xml_node d = parent.child("DataItem");
    if (!d)
      fail(where + ": missing");
    if (std::string(d.attribute("Format").value()) != "HDF")
      fail(where + ": only HDF data items are supported");
    DataItem out;
    std::istringstream dims(d.attribute("Dimensions").value());
    for (std::string word; dims >> word;)
    {
      char* end = nullptr;
      const long long n = std::strtoll(word.c_str(), &end, 10);
      if (*end != '\0' || n < 0)
        fail(where + ": bad Dimensions \"" + d.attribute("Dimensions").value() +
             "\"");
      out.dims.push_back(n);
    }
    std::string text = d.text().get();
    text.erase(0, text.find_first_not_of(" \t\r\n"));
    text.erase(text.find_last_not_of(" \t\r\n") + 1);
    const auto colon = text.rfind(':');
    if (colon == std::string::npos || colon == 0)
      fail(where + ": expected FILE.h5:/dataset, got \"" + text + "\"");
    out.h5 = text.substr(0, colon);
    if (out.h5.is_relative())
      out.h5 = _xdmf.parent_path() / out.h5;
    out.dataset = text.substr(colon + 1);
    return out;
  }

  /// The whole dataset, after checking it exists with the stated shape and
  /// a matching element class.
  template <typename T>
  std::vector<T> read(const DataItem& d, const std::string& where)
  {
    hid_t file = open(d.h5, where);
    // H5Dopen needs every parent group to exist.
    for (std::size_t at = d.dataset.find('/', 1);;
         at = d.dataset.find('/', at + 1))
    {
      const std::string prefix = d.dataset.substr(0, at);
      if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0)
        fail(where + ": " + d.h5.filename().string() + " has no dataset " +
             d.dataset);
      if (at == std::string::npos)
        break;
    }
    H5Closer set{H5Dopen2(file, d.dataset.c_str(), H5P_DEFAULT), H5Dclose};
    H5Closer space{set.id < 0 ? -1 : H5Dget_space(set.id), H5Sclose};
    H5Closer type{set.id < 0 ? -1 : H5Dget_type(set.id), H5Tclose};
    if (set.id < 0 || space.id < 0 || type.id < 0)
      fail(where + ": cannot open dataset " + d.dataset + " of " +
           d.h5.filename().string());
    const int rank = H5Sget_simple_extent_ndims(space.id);
    std::vector<hsize_t> dims(std::max(rank, 0));
    H5Sget_simple_extent_dims(space.id, dims.data(), nullptr);
    bool same = rank >= 1 && static_cast<std::size_t>(rank) == d.dims.size();
    for (std::size_t i = 0; same && i < dims.size(); ++i)
      same = static_cast<std::int64_t>(dims[i]) == d.dims[i];
    if (!same)
      fail(where + ": dataset " + d.dataset +
           " does not have the shape the XDMF file states");
    const H5T_class_t cls = H5Tget_class(type.id);
    if (cls != (std::is_same_v<T, double> ? H5T_FLOAT : H5T_INTEGER))
      fail(where + ": dataset " + d.dataset + " has the wrong element type");
    std::size_t count = 1;
    for (hsize_t n : dims)
      count *= n;
    std::vector<T> values(count);
    if (count > 0 && H5Dread(set.id,
                             std::is_same_v<T, double> ? H5T_NATIVE_DOUBLE
                                                       : H5T_NATIVE_INT64,
                             H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
      fail(where + ": cannot read dataset " + d.dataset + " of " +
           d.h5.filename().string() + " (truncated or corrupt)");
    return values;
  }

  hid_t open(const fs::path& h5, const std::string& where)
  {
    const std::string key = fs::absolute(h5).lexically_normal().string();
    auto it = _files.find(key);
    if (it != _files.end())
      return it->second->id;
    if (!fs::is_regular_file(h5))
      fail(where + ": HDF5 file " + h5.string() + " does not exist");
    const hid_t id = H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (id < 0)
      fail(where + ": " + h5.string() +
           " is not a readable HDF5 file (truncated or corrupt)");
    _files[key].reset(new H5Closer{id, H5Fclose});
    return id;
  }

  fs::path _xdmf;
  pugi::xml_document _doc;
  std::map<std::string, std::unique_ptr<H5Closer>> _files;
};

/// The aneurysm wall's Γ_FSI facets and their nodes (Domain) of a checked
/// domain file with a solid. Serial.
std::pair<std::vector<std::int64_t>, std::int64_t>
read_aneurysm_wall(const fs::path& xdmf, std::int64_t interface_nodes)
{
  DomainChecker file(xdmf);
  const auto [cells, cell_tags] = file.tagged_entities("solid_cells");
  const auto [facets, facet_tags] = file.tagged_entities("solid_facets");
  using Face = std::array<std::int64_t, 3>;
  auto sorted = [](Face f)
  {
    std::sort(f.begin(), f.end());
    return f;
  };
  std::vector<Face> faces; // of the aneurysm cells
  for (std::size_t c = 0; c < cell_tags.size(); ++c)
    if (cell_tags[c] == tags::aneurysm)
      for (int skip = 0; skip < 4; ++skip)
      {
        Face f{};
        for (int i = 0, k = 0; i < 4; ++i)
          if (i != skip)
            f[k++] = cells[4 * c + i];
        faces.push_back(sorted(f));
      }
  std::sort(faces.begin(), faces.end());
  std::vector<std::int64_t> nodes;
  std::int64_t count = 0;
  for (std::size_t f = 0; f < facet_tags.size(); ++f)
  {
    const Face face{facets[3 * f], facets[3 * f + 1], facets[3 * f + 2]};
    if (facet_tags[f] != tags::fsi ||
        !std::binary_search(faces.begin(), faces.end(), sorted(face)))
      continue;
    ++count;
    for (std::int64_t n : face)
    {
      if (n >= interface_nodes)
        throw InputError(xdmf.string() + ": solid fsi facet " +
                         std::to_string(f) + " has a node off the interface");
      nodes.push_back(n);
    }
  }
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  return {nodes, count};
}

/// Check the parts of a domain on rank 0; every rank throws the same
/// InputError if the file is unfit.
void check_domain_file(MPI_Comm comm, const fs::path& xdmf,
                       std::int64_t interface_nodes, DomainParts parts)
{
  const std::string error = failure_on_root(
      comm,
      [&]
      {
        DomainChecker checker(xdmf);
        for (auto [wanted, name] :
             {std::pair{parts.fluid, "fluid"}, std::pair{parts.solid, "solid"}})
          if (wanted && checker.check_part(name) < interface_nodes)
            throw InputError(xdmf.string() + ": the " + name + " mesh has " +
                             "fewer nodes than the interface (" +
                             std::to_string(interface_nodes) + ")");
      });
  if (!error.empty())
    throw InputError(error);
}

/// read_aneurysm_wall on rank 0, broadcast into `domain` (collective).
void read_aneurysm_wall_on_root(MPI_Comm comm, const fs::path& xdmf,
                                Domain& domain)
{
  std::vector<std::int64_t>& nodes = domain.aneurysm_wall_nodes;
  std::int64_t sizes[2] = {0, 0};
  const std::string error = failure_on_root(
      comm,
      [&]
      {
        std::tie(nodes, domain.aneurysm_wall_facets) =
            read_aneurysm_wall(xdmf, domain.num_interface_nodes);
        sizes[0] = static_cast<std::int64_t>(nodes.size());
        sizes[1] = domain.aneurysm_wall_facets;
      });
  if (!error.empty())
    throw InputError(error);
  MPI_Bcast(sizes, 2, MPI_INT64_T, 0, comm);
  nodes.resize(sizes[0]);
  domain.aneurysm_wall_facets = sizes[1];
  MPI_Bcast(nodes.data(), static_cast<int>(sizes[0]), MPI_INT64_T, 0, comm);
}
} // namespace

void write_domain(const fs::path& stem, const DomainMeshes& domain)
{
  if (stem.has_parent_path())
    fs::create_directories(stem.parent_path());
  const fs::path h5_path = with_suffix(stem, ".h5");
  // Write to temporaries and rename, so a reader never sees half a mesh.
  // Temporaries unique to this process: several runs may fill the same
  // cache entry at once, and the last rename simply wins.
  const std::string tmp = ".tmp" + std::to_string(::getpid());
  const fs::path h5_tmp = with_suffix(stem, ".h5" + tmp);
  hid_t file =
      H5Fcreate(h5_tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0)
    throw std::runtime_error("cannot create " + h5_tmp.string());
  const std::string h5 = h5_path.filename().string();
  std::string grids = write_part(file, h5, "fluid", domain.fluid);
  if (domain.solid.num_cells() > 0)
    grids += write_part(file, h5, "solid", domain.solid);
  H5Fclose(file);

  {
    std::ofstream xdmf(with_suffix(stem, ".xdmf" + tmp));
    xdmf << "<?xml version=\"1.0\"?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
         << "<Xdmf Version=\"3.0\" "
            "xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n<Domain>\n"
         << grids << "</Domain>\n</Xdmf>\n";
    toml::table meta;
    meta.insert("num_interface_nodes", domain.num_interface_nodes);
    toml::table counts;
    counts.insert("fluid_cells", domain.fluid.num_cells());
    counts.insert("fluid_nodes", domain.fluid.num_nodes());
    counts.insert("solid_cells", domain.solid.num_cells());
    counts.insert("solid_nodes", domain.solid.num_nodes());
    meta.insert("counts", counts);
    toml::table m;
    for (auto& [k, v] : domain.metadata)
      m.insert(k, v);
    meta.insert("metadata", m);
    std::ofstream side(with_suffix(stem, ".mesh.toml" + tmp));
    side << "# anxfsi domain: " << stem.filename().string()
         << ".xdmf (lengths in the generator's unit)\n"
         << meta << "\n";
    if (!xdmf || !side)
      throw std::runtime_error("cannot write " + stem.string() + ".xdmf");
  }
  fs::rename(h5_tmp, h5_path);
  fs::rename(with_suffix(stem, ".xdmf" + tmp), with_suffix(stem, ".xdmf"));
  fs::rename(with_suffix(stem, ".mesh.toml" + tmp),
             with_suffix(stem, ".mesh.toml"));
}

Domain read_domain(MPI_Comm comm, const fs::path& stem, DomainParts parts,
                   double length_scale)
{
  const fs::path xdmf = with_suffix(stem, ".xdmf");
  const fs::path side = with_suffix(stem, ".mesh.toml");
  for (const fs::path& p : {xdmf, with_suffix(stem, ".h5"), side})
    if (!fs::exists(p))
      throw InputError("mesh file " + p.string() + " does not exist");

  Domain domain;
  try
  {
    toml::table meta = toml::parse_file(side.string());
    auto n = meta["num_interface_nodes"].value<std::int64_t>();
    if (!n || *n < 0)
      throw std::runtime_error("missing num_interface_nodes");
    domain.num_interface_nodes = *n;
    if (auto* m = meta["metadata"].as_table())
      for (auto& [k, v] : *m)
        domain.metadata[std::string(k.str())] = v.value_or<std::string>("");
  }
  catch (const std::exception& e)
  {
    throw InputError(side.string() + ": " + e.what());
  }

  if (parts.solid && domain.num_interface_nodes == 0)
    throw InputError(xdmf.string() + " has no solid mesh");
  check_domain_file(comm, xdmf, domain.num_interface_nodes, parts);
  if (domain.num_interface_nodes > 0)
    read_aneurysm_wall_on_root(comm, xdmf, domain);

  std::unique_ptr<dolfinx::io::XDMFFile> opened;
  try
  {
    opened = std::make_unique<dolfinx::io::XDMFFile>(comm, xdmf, "r");
  }
  catch (const std::exception& e)
  {
    throw InputError(xdmf.string() + ": not a readable XDMF file (" + e.what() +
                     ")");
  }
  dolfinx::io::XDMFFile& file = *opened;
  dolfinx::fem::CoordinateElement cmap(dolfinx::mesh::CellType::tetrahedron, 1);
  auto read_part = [&](const std::string& name)
  {
    TaggedMesh part;
    try
    {
      part.mesh = std::make_shared<dolfinx::mesh::Mesh>(
          file.read_mesh(cmap, dolfinx::mesh::GhostMode::shared_facet, name));
      part.mesh->topology_mutable().create_entities(2);
      part.mesh->topology_mutable().create_connectivity(2, 3);
      part.cell_tags = std::make_shared<dolfinx::mesh::MeshTags<std::int32_t>>(
          file.read_meshtags(part.mesh, name + "_cells"));
      part.facet_tags = std::make_shared<dolfinx::mesh::MeshTags<std::int32_t>>(
          file.read_meshtags(part.mesh, name + "_facets"));
    }
    catch (const std::exception& e)
    {
      throw InputError(xdmf.string() + ": cannot read the '" + name +
                       "' mesh (" + e.what() + ")");
    }
    for (double& x : part.mesh->geometry().x())
      x *= length_scale;
    return part;
  };
  if (parts.fluid)
    domain.fluid = read_part("fluid");
  if (parts.solid)
  {
    if (domain.num_interface_nodes == 0)
      throw InputError(xdmf.string() + " has no solid mesh");
    domain.solid = read_part("solid");
  }
  return domain;
}
} // namespace anxfsi
