// gmsh session handling and TetMesh <-> gmsh model conversion.
#include "meshing/gmsh_model.h"
#include "anxfsi/core/tags.h"
#include <algorithm>
#include <gmsh.h>
#include <map>
#include <set>
#include <stdexcept>

namespace anxfsi::meshing
{
namespace
{
constexpr int gmsh_triangle = 2;
constexpr int gmsh_tetrahedron = 4;

// Elements of all entities of the physical groups of one dimension, per
// group name, as gmsh node tags.
std::map<std::string, std::vector<std::size_t>>
group_elements(int dim, int element_type, const std::string& source)
{
  std::map<std::string, std::vector<std::size_t>> groups;
  gmsh::vectorpair physicals;
  gmsh::model::getPhysicalGroups(physicals, dim);
  for (auto [d, tag] : physicals)
  {
    std::string name;
    gmsh::model::getPhysicalName(d, tag, name);
    auto& nodes = groups[name];
    std::vector<int> entities;
    gmsh::model::getEntitiesForPhysicalGroup(d, tag, entities);
    for (int e : entities)
    {
      std::vector<int> types;
      std::vector<std::vector<std::size_t>> element_tags, element_nodes;
      gmsh::model::mesh::getElements(types, element_tags, element_nodes, d, e);
      for (std::size_t i = 0; i < types.size(); ++i)
      {
        if (types[i] != element_type)
        {
          throw std::runtime_error(source + ": physical group \"" + name +
                                   "\" holds gmsh elements"
                                   " of type " +
                                   std::to_string(types[i]) + "; only linear " +
                                   (dim == 3 ? "tetrahedra" : "triangles") +
                                   " are supported");
        }
        nodes.insert(nodes.end(), element_nodes[i].begin(),
                     element_nodes[i].end());
      }
    }
  }
  return groups;
}
} // namespace

GmshSession::GmshSession(const GmshOptions& options)
{
  gmsh::initialize();
  gmsh::option::setNumber("General.Terminal", options.verbosity > 0 ? 1 : 0);
  gmsh::option::setNumber("General.Verbosity", options.verbosity);
  gmsh::option::setNumber("General.NumThreads", options.num_threads);
}

GmshSession::~GmshSession() { gmsh::finalize(); }

TetMesh tet_mesh_from_model(const std::vector<std::string>& required_cells,
                            const std::vector<std::string>& required_facets,
                            const std::string& source)
{
  auto cell_groups = group_elements(3, gmsh_tetrahedron, source);
  auto facet_groups = group_elements(2, gmsh_triangle, source);
  auto require = [&](const auto& groups, const std::vector<std::string>& names,
                     const char* kind)
  {
    for (auto& name : names)
    {
      auto it = groups.find(name);
      if (it == groups.end() || it->second.empty())
      {
        throw std::runtime_error(source + ": required " + kind +
                                 " physical group \"" + name +
                                 "\" is missing or empty");
      }
    }
  };
  require(cell_groups, required_cells, "cell");
  require(facet_groups, required_facets, "facet");

  std::vector<std::size_t> node_tags;
  std::vector<double> coords, parametric;
  gmsh::model::mesh::getNodes(node_tags, coords, parametric, -1, -1, false,
                              false);
  const std::size_t max_tag =
      node_tags.empty() ? 0
                        : *std::max_element(node_tags.begin(), node_tags.end());
  std::vector<std::int64_t> position(max_tag + 1, -1);
  for (std::size_t i = 0; i < node_tags.size(); ++i)
    position[node_tags[i]] = i;

  // Renumber the nodes in order of first use by a tetrahedron.
  TetMesh mesh;
  std::vector<std::int64_t> index(max_tag + 1, -1);
  auto node_index = [&](std::size_t tag) -> std::int64_t
  {
    if (tag > max_tag || position[tag] < 0)
      throw std::runtime_error(source + ": element uses unknown node " +
                               std::to_string(tag));
    if (index[tag] < 0)
    {
      index[tag] = mesh.num_nodes();
      for (int k = 0; k < 3; ++k)
        mesh.x.push_back(coords[3 * position[tag] + k]);
    }
    return index[tag];
  };
  for (auto& [name, value] : tags::cell_names)
  {
    auto it = cell_groups.find(std::string(name));
    if (it == cell_groups.end())
      continue;
    for (std::size_t tag : it->second)
      mesh.cells.push_back(node_index(tag));
    mesh.cell_tags.insert(mesh.cell_tags.end(), it->second.size() / 4, value);
  }
  // The table's groups first, then outlet_2, outlet_3, ... ("outlet_1"
  // is "outlet": a file may name it either way, not both).
  if (facet_groups.count("outlet") && facet_groups.count("outlet_1"))
    throw std::runtime_error(source + ": physical groups \"outlet\" and "
                                      "\"outlet_1\" name the same outlet");
  std::vector<std::pair<std::string, std::int32_t>> facet_order;
  facet_order.reserve(tags::facet_names.size() + facet_groups.size());
  for (auto& [name, value] : tags::facet_names)
    facet_order.emplace_back(name, value);
  facet_order.emplace_back("outlet_1", tags::outlet);
  for (int k = 2; facet_groups.count("outlet_" + std::to_string(k)); ++k)
    facet_order.emplace_back("outlet_" + std::to_string(k),
                             tags::outlet_tag(k));
  for (const auto& group : facet_groups)
    if (const std::string& name = group.first;
        name.rfind("outlet_", 0) == 0 && tags::facet_tag(name) &&
        std::none_of(facet_order.begin(), facet_order.end(),
                     [&](const auto& o) { return o.first == name; }))
      throw std::runtime_error(source + ": physical group \"" + name +
                               "\": outlets are numbered 1, 2, ... "
                               "without gaps");
  for (auto& [name, value] : facet_order)
  {
    auto it = facet_groups.find(name);
    if (it == facet_groups.end())
      continue;
    for (std::size_t tag : it->second)
    {
      if (tag > max_tag || index[tag] < 0)
      {
        throw std::runtime_error(source + ": a triangle of group \"" + name +
                                 "\" uses a node of no tetrahedron");
      }
      mesh.facets.push_back(index[tag]);
    }
    mesh.facet_tags.insert(mesh.facet_tags.end(), it->second.size() / 3, value);
  }
  return mesh;
}

TetMesh read_gmsh(const std::filesystem::path& file, const GmshOptions& options)
{
  if (!std::filesystem::exists(file))
    throw std::runtime_error(file.string() + ": no such mesh file");
  GmshSession session(options);
  try
  {
    gmsh::open(file.string());
  }
  catch (const std::string& error) // how gmsh 4.8 reports its errors
  {
    throw std::runtime_error(file.string() + ": gmsh cannot read it: " + error);
  }
  std::set<std::string> names;
  gmsh::vectorpair physicals;
  gmsh::model::getPhysicalGroups(physicals, 3);
  for (auto [d, tag] : physicals)
  {
    std::string name;
    gmsh::model::getPhysicalName(d, tag, name);
    names.insert(name);
  }
  std::vector<std::string> facets{"inlet", "fsi"};
  if (names.count("artery") || names.count("aneurysm"))
    facets.push_back("exterior");
  TetMesh mesh = tet_mesh_from_model({"fluid"}, facets, file.string());
  if (std::find(mesh.facet_tags.begin(), mesh.facet_tags.end(), tags::outlet) ==
      mesh.facet_tags.end())
    throw std::runtime_error(file.string() +
                             ": required facet physical group \"outlet\" "
                             "(or \"outlet_1\") is missing or empty");
  return mesh;
}

void write_gmsh(const TetMesh& mesh, const std::filesystem::path& file,
                const GmshOptions& options)
{
  GmshSession session(options);
  gmsh::model::add("anxfsi");
  std::vector<std::size_t> node_tags(mesh.num_nodes());
  for (std::size_t i = 0; i < node_tags.size(); ++i)
    node_tags[i] = i + 1;
  bool nodes_added = false;
  std::size_t element_tag = 1;
  auto add_group = [&](int dim, int type, int tag, std::string_view name,
                       const std::vector<std::int64_t>& connectivity,
                       const std::vector<std::int32_t>& values,
                       std::size_t nodes_per_element)
  {
    std::vector<std::size_t> nodes, elements;
    for (std::size_t e = 0; e < values.size(); ++e)
    {
      if (values[e] != tag)
        continue;
      elements.push_back(element_tag++);
      for (std::size_t k = 0; k < nodes_per_element; ++k)
        nodes.push_back(connectivity[nodes_per_element * e + k] + 1);
    }
    if (elements.empty())
      return;
    gmsh::model::addDiscreteEntity(dim, tag);
    if (!nodes_added)
    {
      // All nodes live on the first entity: the file needs no topology.
      gmsh::model::mesh::addNodes(dim, tag, node_tags, mesh.x);
      nodes_added = true;
    }
    gmsh::model::mesh::addElementsByType(tag, type, elements, nodes);
    gmsh::model::addPhysicalGroup(dim, {tag}, tag);
    gmsh::model::setPhysicalName(dim, tag, std::string(name));
  };
  for (auto& [name, value] : tags::cell_names)
    add_group(3, gmsh_tetrahedron, value, name, mesh.cells, mesh.cell_tags, 4);
  for (auto& [name, value] : tags::facet_names)
    add_group(2, gmsh_triangle, value, name, mesh.facets, mesh.facet_tags, 3);
  for (int k = 2; std::find(mesh.facet_tags.begin(), mesh.facet_tags.end(),
                            tags::outlet_tag(k)) != mesh.facet_tags.end();
       ++k)
    add_group(2, gmsh_triangle, tags::outlet_tag(k),
              tags::facet_name(tags::outlet_tag(k)), mesh.facets,
              mesh.facet_tags, 3);
  gmsh::write(file.string());
}
} // namespace anxfsi::meshing
