// Our on-disk domain layout: one XDMF/HDF5 pair with a grid per mesh and per
// tag set (read in parallel by DOLFINx, opened by ParaView), plus a TOML
// sidecar with the interface size and the generation metadata.
#include "anxfsi/core/mesh_io.h"
#include "anxfsi/core/errors.h"
#include "anxfsi/core/tags.h"
#include <dolfinx/fem/CoordinateElement.h>
#include <dolfinx/io/XDMFFile.h>
#include <fstream>
#include <hdf5.h>
#include <sstream>
#include <stdexcept>
#include <toml++/toml.h>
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
