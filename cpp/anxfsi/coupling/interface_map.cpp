// Rendezvous set-up and neighbourhood exchanges of the Γ_FSI map.
#include "anxfsi/coupling/interface_map.h"
#include <algorithm>
#include <dolfinx/common/IndexMap.h>
#include <dolfinx/common/Timer.h>
#include <dolfinx/fem/DofMap.h>
#include <dolfinx/mesh/Mesh.h>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <tuple>

namespace anxfsi::coupling
{
namespace
{
constexpr int fluid = 0;
constexpr int solid = 1;
/// Exchanges built by the post office: (source side, target side).
constexpr std::array<std::array<int, 2>, 3> patterns{
    {{fluid, solid}, {solid, fluid}, {solid, solid}}};

/// Block dof of each local geometry node. Geometry nodes and P1 dofs are
/// numbered independently, but both dofmaps list a cell's vertices in the
/// same reference order, so the cell-by-cell pairing is exact.
std::vector<std::int32_t> node_to_dof(const dolfinx::fem::FunctionSpace& V)
{
  const dolfinx::mesh::Mesh& mesh = *V.mesh();
  const auto& x_dofmap = mesh.geometry().dofmap();
  const dolfinx::fem::DofMap& dofmap = *V.dofmap();
  const std::size_t num_nodes = mesh.geometry().input_global_indices().size();
  std::vector<std::int32_t> map(num_nodes, -1);
  for (std::int32_t c = 0; c < x_dofmap.num_nodes(); ++c)
  {
    auto nodes = x_dofmap.links(c);
    auto dofs = dofmap.cell_dofs(c);
    if (nodes.size() != 4 || dofs.size() != 4)
      throw std::runtime_error("InterfaceMap: needs a P1 space on an affine "
                               "tetrahedral mesh (cell has " +
                               std::to_string(dofs.size()) + " dofs, " +
                               std::to_string(nodes.size()) + " nodes)");
    for (std::size_t j = 0; j < 4; ++j)
      map[nodes[j]] = dofs[j];
  }
  return map;
}

/// Rank that matches interface node i (blocks of about N / P nodes).
int post_office(std::int64_t i, std::int64_t n, int size)
{
  return static_cast<int>((i * size) / n);
}

/// All-to-all of int64 records of `width` values, grouped by destination.
std::pair<std::vector<std::int64_t>, std::vector<int>>
exchange_records(MPI_Comm comm,
                 const std::vector<std::vector<std::int64_t>>& by_destination)
{
  const int size = by_destination.size();
  std::vector<int> send_counts(size), recv_counts(size);
  for (int r = 0; r < size; ++r)
    send_counts[r] = by_destination[r].size();
  MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT,
               comm);
  std::vector<int> send_offsets(size + 1, 0), recv_offsets(size + 1, 0);
  for (int r = 0; r < size; ++r)
  {
    send_offsets[r + 1] = send_offsets[r] + send_counts[r];
    recv_offsets[r + 1] = recv_offsets[r] + recv_counts[r];
  }
  std::vector<std::int64_t> send(send_offsets[size]);
  for (int r = 0; r < size; ++r)
    std::copy(by_destination[r].begin(), by_destination[r].end(),
              send.begin() + send_offsets[r]);
  std::vector<std::int64_t> recv(recv_offsets[size]);
  MPI_Alltoallv(send.data(), send_counts.data(), send_offsets.data(),
                MPI_INT64_T, recv.data(), recv_counts.data(),
                recv_offsets.data(), MPI_INT64_T, comm);
  return {std::move(recv), std::move(recv_offsets)};
}

/// (peer rank, interface index, local block position) of one role.
using Entry = std::tuple<int, std::int64_t, std::int32_t>;

/// Counts, offsets and indices per peer, ordered by (peer, interface index)
/// on both ends so that the messages line up without carrying indices.
void group_by_peer(std::vector<Entry>& entries, std::vector<int>& peers,
                   std::vector<int>& counts, std::vector<int>& offsets,
                   std::vector<std::int32_t>& index)
{
  std::sort(entries.begin(), entries.end());
  index.clear();
  for (const auto& [peer, node, position] : entries)
  {
    if (peers.empty() || peers.back() != peer)
    {
      peers.push_back(peer);
      counts.push_back(0);
    }
    ++counts.back();
    index.push_back(position);
  }
  offsets.assign(counts.size() + 1, 0);
  for (std::size_t p = 0; p < counts.size(); ++p)
    offsets[p + 1] = offsets[p] + counts[p];
}
/// One posted Γ_FSI node at its post office.
struct Holder
{
  std::int64_t node;
  int side;
  int not_owned; // owners sort first
  int rank;
  std::int32_t dof;
  auto key() const { return std::tie(node, side, not_owned, rank); }
};

void check_communicators(const dolfinx::fem::FunctionSpace& fluid_space,
                         const dolfinx::fem::FunctionSpace& solid_space,
                         std::int64_t num_interface_nodes)
{
  int same = MPI_UNEQUAL;
  MPI_Comm_compare(fluid_space.mesh()->comm(), solid_space.mesh()->comm(),
                   &same);
  if (same != MPI_IDENT && same != MPI_CONGRUENT)
    throw std::runtime_error(
        "InterfaceMap: fluid and solid meshes live on different processes");
  if (num_interface_nodes <= 0)
    throw std::runtime_error("InterfaceMap: no interface nodes");
}

/// The posted (node, dof, side + 2 owned) records as holders, sorted by
/// node, side, owners first, rank.
std::vector<Holder> collect_holders(std::span<const std::int64_t> posted,
                                    std::span<const int> posted_offsets,
                                    int size)
{
  std::vector<Holder> holders;
  holders.reserve(posted.size() / 3);
  for (int r = 0; r < size; ++r)
    for (int k = posted_offsets[r]; k < posted_offsets[r + 1]; k += 3)
      holders.push_back({posted[k], int(posted[k + 2] % 2),
                         int(posted[k + 2] < 2), r,
                         static_cast<std::int32_t>(posted[k + 1])});
  std::sort(holders.begin(), holders.end(),
            [](const Holder& a, const Holder& b) { return a.key() < b.key(); });
  return holders;
}

/// The post office's replies: for each node with exactly one owner per
/// side, both ends of every edge of each pattern get (pattern, role 0 send
/// / 1 recv, node, local dof, peer). Counts the matched nodes and keeps
/// the smallest node without unique owners.
std::vector<std::vector<std::int64_t>>
match_holders(const std::vector<Holder>& holders, int size,
              std::int64_t& matched, std::int64_t& bad_node)
{
  std::vector<std::vector<std::int64_t>> replies(size);
  matched = 0;
  bad_node = std::numeric_limits<std::int64_t>::max();
  for (std::size_t begin = 0; begin < holders.size();)
  {
    std::size_t end = begin;
    while (end < holders.size() && holders[end].node == holders[begin].node)
      ++end;
    // [side_begin[s], side_begin[s + 1]) are the holders of side s.
    std::array<std::size_t, 3> side_begin{begin, begin, end};
    while (side_begin[1] < end && holders[side_begin[1]].side == fluid)
      ++side_begin[1];
    std::array<int, 2> owners{0, 0};
    for (std::size_t k = begin; k < end; ++k)
      owners[holders[k].side] += holders[k].not_owned == 0;
    if (owners[fluid] != 1 || owners[solid] != 1)
    {
      bad_node = std::min(bad_node, holders[begin].node);
      begin = end;
      continue;
    }
    ++matched;
    const std::int64_t node = holders[begin].node;
    for (std::size_t p = 0; p < patterns.size(); ++p)
    {
      const auto [from, to] = patterns[p];
      const Holder& owner = holders[side_begin[from]];
      for (std::size_t k = side_begin[to]; k < side_begin[to + 1]; ++k)
      {
        const Holder& h = holders[k];
        replies[owner.rank].insert(
            replies[owner.rank].end(),
            {std::int64_t(p), 0, node, owner.dof, h.rank});
        replies[h.rank].insert(replies[h.rank].end(),
                               {std::int64_t(p), 1, node, h.dof, owner.rank});
      }
    }
    begin = end;
  }
  return replies;
}

/// Every interface node found once on each side, on all ranks.
void check_matches(MPI_Comm comm, std::int64_t matched, std::int64_t bad_node,
                   std::int64_t num_interface_nodes)
{
  std::int64_t total_matched = 0, first_bad = 0;
  MPI_Allreduce(&matched, &total_matched, 1, MPI_INT64_T, MPI_SUM, comm);
  MPI_Allreduce(&bad_node, &first_bad, 1, MPI_INT64_T, MPI_MIN, comm);
  if (first_bad != std::numeric_limits<std::int64_t>::max())
    throw std::runtime_error("InterfaceMap: interface node " +
                             std::to_string(first_bad) +
                             " has no unique owner on the fluid or the "
                             "solid side (is it on both meshes?)");
  if (total_matched != num_interface_nodes)
    throw std::runtime_error("InterfaceMap: " + std::to_string(total_matched) +
                             " of " + std::to_string(num_interface_nodes) +
                             " interface nodes found on both meshes");
}
} // namespace

InterfaceMap::InterfaceMap(const dolfinx::fem::FunctionSpace& fluid_space,
                           const dolfinx::fem::FunctionSpace& solid_space,
                           std::int64_t num_interface_nodes)
    : _comm(fluid_space.mesh()->comm()),
      _num_interface_nodes(num_interface_nodes)
{
  dolfinx::common::Timer timer("InterfaceMap: set-up");
  check_communicators(fluid_space, solid_space, num_interface_nodes);
  MPI_Comm comm = _comm.comm();
  int size = 1;
  MPI_Comm_size(comm, &size);

  // 1. Each side posts its local Γ_FSI nodes to their post offices.
  const auto [posted, posted_offsets] =
      exchange_records(comm, post_local_nodes({&fluid_space, &solid_space}));

  // 2. The post office matches each node's owners and holders and tells
  //    both ends of every edge.
  std::int64_t matched = 0, bad_node = 0;
  const std::vector<std::vector<std::int64_t>> replies = match_holders(
      collect_holders(posted, posted_offsets, size), size, matched, bad_node);
  check_matches(comm, matched, bad_node, num_interface_nodes);
  const auto [edges, edge_offsets] = exchange_records(comm, replies);

  // 3. Each rank turns its edges into neighbourhood exchanges.
  build_exchanges(edges);
  build_interface_views();
}

std::vector<std::vector<std::int64_t>> InterfaceMap::post_local_nodes(
    const std::array<const dolfinx::fem::FunctionSpace*, 2>& spaces)
{
  const int size = dolfinx::MPI::size(_comm.comm());
  std::vector<std::vector<std::int64_t>> to_office(size);
  for (int side : {fluid, solid})
  {
    const dolfinx::fem::FunctionSpace& V = *spaces[side];
    const auto& input = V.mesh()->geometry().input_global_indices();
    const std::vector<std::int32_t> dof_of = node_to_dof(V);
    const auto index_map = V.dofmap()->index_map;
    const std::int32_t num_owned = index_map->size_local();
    _num_blocks[side] = index_map->size_local() + index_map->num_ghosts();
    std::vector<std::pair<std::int64_t, std::int32_t>> owned;
    for (std::size_t n = 0; n < input.size(); ++n)
    {
      const std::int64_t i = input[n];
      if (i < 0 || i >= _num_interface_nodes)
        continue;
      const bool is_owned = dof_of[n] < num_owned;
      if (is_owned)
        owned.emplace_back(i, dof_of[n]);
      std::vector<std::int64_t>& office =
          to_office[post_office(i, _num_interface_nodes, size)];
      office.insert(office.end(),
                    {i, dof_of[n], side + 2 * std::int64_t(is_owned)});
    }
    std::sort(owned.begin(), owned.end());
    for (const auto& [i, dof] : owned)
    {
      _owned_nodes[side].push_back(i);
      _owned_dofs[side].push_back(dof);
    }
  }
  return to_office;
}

void InterfaceMap::build_exchanges(std::span<const std::int64_t> edges)
{
  std::array<std::array<std::vector<Entry>, 2>, patterns.size()> entries;
  for (std::size_t k = 0; k < edges.size(); k += 5)
    entries[edges[k]][edges[k + 1]].emplace_back(
        static_cast<int>(edges[k + 4]), edges[k + 2],
        static_cast<std::int32_t>(edges[k + 3]));
  std::array<Exchange*, patterns.size()> exchanges{
      &_fluid_to_solid, &_solid_to_fluid, &_solid_to_solid};
  for (std::size_t p = 0; p < patterns.size(); ++p)
  {
    Exchange& e = *exchanges[p];
    std::vector<int> destinations, sources;
    group_by_peer(entries[p][0], destinations, e.send_counts, e.send_offsets,
                  e.send_index);
    group_by_peer(entries[p][1], sources, e.recv_counts, e.recv_offsets,
                  e.recv_index);
    MPI_Comm graph;
    MPI_Dist_graph_create_adjacent(_comm.comm(), sources.size(), sources.data(),
                                   MPI_UNWEIGHTED, destinations.size(),
                                   destinations.data(), MPI_UNWEIGHTED,
                                   MPI_INFO_NULL, false, &graph);
    e.comm = dolfinx::MPI::Comm(graph, false);
  }
}

void InterfaceMap::build_interface_views()
{
  // Solid owned dof -> interface vector position.
  std::vector<std::int32_t> position(_num_blocks[solid], -1);
  for (std::size_t j = 0; j < _owned_dofs[solid].size(); ++j)
    position[_owned_dofs[solid][j]] = j;
  auto to_interface = [&position](const std::vector<std::int32_t>& dofs)
  {
    std::vector<std::int32_t> out(dofs.size());
    std::transform(dofs.begin(), dofs.end(), out.begin(),
                   [&position](std::int32_t d) { return position[d]; });
    return out;
  };
  _f2s_recv_interface = to_interface(_fluid_to_solid.recv_index);
  _s2f_send_interface = to_interface(_solid_to_fluid.send_index);
  _s2s_send_interface = to_interface(_solid_to_solid.send_index);
}

void InterfaceMap::Exchange::run(std::span<const double> src,
                                 std::span<double> dst, int bs,
                                 std::span<const std::int32_t> send,
                                 std::span<const std::int32_t> recv) const
{
  std::vector<double> send_buffer(send.size() * bs);
  for (std::size_t j = 0; j < send.size(); ++j)
    std::copy_n(src.begin() + std::size_t(send[j]) * bs, bs,
                send_buffer.begin() + j * bs);
  std::vector<double> recv_buffer(recv.size() * bs);
  auto scaled = [bs](const std::vector<int>& v)
  {
    std::vector<int> out(v);
    for (int& x : out)
      x *= bs;
    return out;
  };
  const std::vector<int> sc = scaled(send_counts), so = scaled(send_offsets),
                         rc = scaled(recv_counts), ro = scaled(recv_offsets);
  MPI_Neighbor_alltoallv(send_buffer.data(), sc.data(), so.data(), MPI_DOUBLE,
                         recv_buffer.data(), rc.data(), ro.data(), MPI_DOUBLE,
                         comm.comm());
  for (std::size_t j = 0; j < recv.size(); ++j)
    if (recv[j] >= 0)
      std::copy_n(recv_buffer.begin() + j * bs, bs,
                  dst.begin() + std::size_t(recv[j]) * bs);
}

namespace
{
void check_size(std::span<const double> values, std::size_t blocks, int bs,
                const char* what)
{
  if (bs < 1 || values.size() < blocks * bs)
    throw std::runtime_error(std::string("InterfaceMap: ") + what + " has " +
                             std::to_string(values.size()) +
                             " values, expected " +
                             std::to_string(blocks * bs));
}
} // namespace

void InterfaceMap::fluid_to_solid(std::span<const double> fluid,
                                  std::span<double> solid, int bs) const
{
  check_size(fluid, _num_blocks[0], bs, "fluid array");
  check_size(solid, _num_blocks[1], bs, "solid array");
  _fluid_to_solid.run(fluid, solid, bs, _fluid_to_solid.send_index,
                      _fluid_to_solid.recv_index);
}

void InterfaceMap::solid_to_fluid(std::span<const double> solid,
                                  std::span<double> fluid, int bs) const
{
  check_size(solid, _num_blocks[1], bs, "solid array");
  check_size(fluid, _num_blocks[0], bs, "fluid array");
  _solid_to_fluid.run(solid, fluid, bs, _solid_to_fluid.send_index,
                      _solid_to_fluid.recv_index);
}

void InterfaceMap::fluid_to_interface(std::span<const double> fluid,
                                      std::span<double> interface, int bs) const
{
  check_size(fluid, _num_blocks[0], bs, "fluid array");
  check_size(interface, _owned_dofs[1].size(), bs, "interface vector");
  _fluid_to_solid.run(fluid, interface, bs, _fluid_to_solid.send_index,
                      _f2s_recv_interface);
}

void InterfaceMap::interface_to_fluid(std::span<const double> interface,
                                      std::span<double> fluid, int bs) const
{
  check_size(interface, _owned_dofs[1].size(), bs, "interface vector");
  check_size(fluid, _num_blocks[0], bs, "fluid array");
  _solid_to_fluid.run(interface, fluid, bs, _s2f_send_interface,
                      _solid_to_fluid.recv_index);
}

void InterfaceMap::solid_to_interface(std::span<const double> solid,
                                      std::span<double> interface, int bs) const
{
  check_size(solid, _num_blocks[1], bs, "solid array");
  check_size(interface, _owned_dofs[1].size(), bs, "interface vector");
  for (std::size_t j = 0; j < _owned_dofs[1].size(); ++j)
    std::copy_n(solid.begin() + std::size_t(_owned_dofs[1][j]) * bs, bs,
                interface.begin() + j * bs);
}

void InterfaceMap::interface_to_solid(std::span<const double> interface,
                                      std::span<double> solid, int bs) const
{
  check_size(interface, _owned_dofs[1].size(), bs, "interface vector");
  check_size(solid, _num_blocks[1], bs, "solid array");
  _solid_to_solid.run(interface, solid, bs, _s2s_send_interface,
                      _solid_to_solid.recv_index);
}

void InterfaceMap::fluid_to_solid(const dolfinx::fem::Function<double>& fluid,
                                  dolfinx::fem::Function<double>& solid) const
{
  const int bs = fluid.function_space()->dofmap()->index_map_bs();
  if (solid.function_space()->dofmap()->index_map_bs() != bs)
    throw std::runtime_error("InterfaceMap: block sizes differ");
  fluid_to_solid(fluid.x()->array(), solid.x()->mutable_array(), bs);
}

void InterfaceMap::solid_to_fluid(const dolfinx::fem::Function<double>& solid,
                                  dolfinx::fem::Function<double>& fluid) const
{
  const int bs = solid.function_space()->dofmap()->index_map_bs();
  if (fluid.function_space()->dofmap()->index_map_bs() != bs)
    throw std::runtime_error("InterfaceMap: block sizes differ");
  solid_to_fluid(solid.x()->array(), fluid.x()->mutable_array(), bs);
}
} // namespace anxfsi::coupling
