// Node-to-node transfer of nodal values across Γ_FSI between the fluid and
// the solid meshes, which are distributed independently of each other.
#pragma once

#include <array>
#include <cstdint>
#include <dolfinx/common/MPI.h>
#include <dolfinx/fem/Function.h>
#include <dolfinx/fem/FunctionSpace.h>
#include <span>
#include <vector>

namespace anxfsi::coupling
{
/// Matches the Γ_FSI dofs of a fluid and a solid P1 space and moves nodal
/// values between them, and to and from the *interface vector*.
///
/// Interface node i (0 <= i < N) is the geometry node with input index i on
/// both meshes (see DomainMeshes). The set-up is a rendezvous: node i is
/// handled by rank i P / N, which learns every (rank, dof) holding the node
/// on both sides and tells each owner whom to send to. A transfer is then one
/// neighbourhood all-to-all from the owners of the source side to every rank
/// holding the node on the target side, so owned and ghost values agree
/// afterwards without a ghost update. Set-up cost per rank: one pass over
/// the local cells (geometry node -> dof), O((N / P) log N) for matching,
/// and two all-to-alls.
///
/// The interface vector is the coupling unknown: the solid's owned Γ_FSI
/// dofs in increasing interface index, `bs` values each.
///
/// Value arrays are laid out like a collapsed P1 Function: block dof d,
/// component c at d * bs + c, ghosts after owned. Any bs is accepted, so a
/// map built on scalar P1 spaces moves vector fields numbered like them and
/// vice versa; build one map per dof numbering (spaces created alike on the
/// same mesh share it).
/// @note Source values are read at owned dofs only: an assembled vector
/// (e.g. the fluid residual as the consistent interface force) needs its
/// reverse scatter first, its ghosts may be stale. Dofs off Γ_FSI are never
/// read nor written. Mixed spaces: transfer through the collapsed subspace.
class InterfaceMap
{
public:
  /// @param[in] fluid_space P1 space (any block size) on the fluid mesh
  /// @param[in] solid_space P1 space on the solid mesh (same communicator)
  /// @param[in] num_interface_nodes N, the number of Γ_FSI nodes
  /// @pre Collective on the meshes' communicator
  /// @throws std::runtime_error if a space is not P1 on an affine mesh, or
  /// if an interface node is missing or has no unique owner on one side
  InterfaceMap(const dolfinx::fem::FunctionSpace& fluid_space,
               const dolfinx::fem::FunctionSpace& solid_space,
               std::int64_t num_interface_nodes);

  /// Copy fluid Γ_FSI values to the solid (owned and ghost dofs). Collective.
  void fluid_to_solid(std::span<const double> fluid, std::span<double> solid,
                      int bs) const;
  /// Copy solid Γ_FSI values to the fluid (owned and ghost dofs). Collective.
  void solid_to_fluid(std::span<const double> solid, std::span<double> fluid,
                      int bs) const;
  /// Fluid Γ_FSI values into the interface vector. Collective.
  void fluid_to_interface(std::span<const double> fluid,
                          std::span<double> interface, int bs) const;
  /// Interface vector into the fluid Γ_FSI dofs (owned and ghost). Collective.
  void interface_to_fluid(std::span<const double> interface,
                          std::span<double> fluid, int bs) const;
  /// Solid owned Γ_FSI values into the interface vector (local, no
  /// communication).
  void solid_to_interface(std::span<const double> solid,
                          std::span<double> interface, int bs) const;
  /// Interface vector into the solid Γ_FSI dofs (owned and ghost). Collective.
  void interface_to_solid(std::span<const double> interface,
                          std::span<double> solid, int bs) const;

  /// Function versions (block size from the Functions' spaces, which must be
  /// the spaces given to the constructor or share their dofmaps).
  void fluid_to_solid(const dolfinx::fem::Function<double>& fluid,
                      dolfinx::fem::Function<double>& solid) const;
  void solid_to_fluid(const dolfinx::fem::Function<double>& solid,
                      dolfinx::fem::Function<double>& fluid) const;

  /// Local owned fluid Γ_FSI block dofs, in increasing interface index.
  std::span<const std::int32_t> owned_fluid_dofs() const
  {
    return _owned_dofs[0];
  }
  /// Local owned solid Γ_FSI block dofs, in increasing interface index: the
  /// layout of the interface vector.
  std::span<const std::int32_t> owned_solid_dofs() const
  {
    return _owned_dofs[1];
  }
  /// Interface indices of owned_fluid_dofs().
  std::span<const std::int64_t> owned_fluid_nodes() const
  {
    return _owned_nodes[0];
  }
  /// Interface indices of owned_solid_dofs() (for partition-independent
  /// checkpoints of interface vectors).
  std::span<const std::int64_t> owned_solid_nodes() const
  {
    return _owned_nodes[1];
  }
  /// Local length of an interface vector with `bs` values per node.
  std::size_t interface_size(int bs = 3) const
  {
    return _owned_dofs[1].size() * bs;
  }
  /// N, the global number of Γ_FSI nodes.
  std::int64_t num_interface_nodes() const { return _num_interface_nodes; }
  /// The communicator of both meshes.
  MPI_Comm comm() const { return _comm.comm(); }

private:
  /// One communication pattern: the owners of one side send to the holders
  /// of the other, grouped by neighbour and ordered by interface index.
  struct Exchange
  {
    dolfinx::MPI::Comm comm{MPI_COMM_NULL, false}; ///< neighbourhood graph
    std::vector<int> send_counts, send_offsets, recv_counts, recv_offsets;
    std::vector<std::int32_t> send_index, recv_index; ///< block positions
    /// dst[recv[j] bs + c] = src[send[j'] bs + c]; a recv position < 0 is
    /// received and dropped.
    void run(std::span<const double> src, std::span<double> dst, int bs,
             std::span<const std::int32_t> send,
             std::span<const std::int32_t> recv) const;
  };

  /// Set-up phase 1: the (node, dof, side + 2 owned) records of the local
  /// Γ_FSI nodes of both sides, by post office (rank); fills _num_blocks,
  /// _owned_dofs and _owned_nodes.
  std::vector<std::vector<std::int64_t>> post_local_nodes(
      const std::array<const dolfinx::fem::FunctionSpace*, 2>& spaces);
  /// Set-up phase 3: the three exchanges from this rank's edges
  /// (pattern, role, node, local dof, peer; 5 values each).
  void build_exchanges(std::span<const std::int64_t> edges);
  /// The exchanges' solid dofs as interface vector positions.
  void build_interface_views();

  dolfinx::MPI::Comm _comm;
  std::int64_t _num_interface_nodes;
  std::array<std::size_t, 2> _num_blocks; ///< owned + ghost, fluid, solid
  std::array<std::vector<std::int32_t>, 2> _owned_dofs;  ///< fluid, solid
  std::array<std::vector<std::int64_t>, 2> _owned_nodes; ///< fluid, solid
  Exchange _fluid_to_solid, _solid_to_fluid, _solid_to_solid;
  /// The same exchanges with solid owned dofs replaced by their positions
  /// in the interface vector (-1 for solid ghosts on the receiving side).
  std::vector<std::int32_t> _f2s_recv_interface, _s2f_send_interface,
      _s2s_send_interface;
};
} // namespace anxfsi::coupling
