// ctest-ranks: 1 2
// ctest-libs: anxfsi_coupling anxfsi_meshing
// ctest-timeout: 300
// The Γ_FSI map moves nodal values between independently partitioned fluid
// and solid meshes exactly: the dof coordinates (and a scalar of them),
// sampled on the fluid, must arrive at every solid interface dof (owned and
// ghost) as the solid dof's own coordinates to 1e-14 m, and back; dofs off
// Γ_FSI stay untouched. Dof coordinates come from DOLFINx, independently of
// the map's geometry-node-to-dof pairing.
#include "anxfsi/core/tagged_mesh.h"
#include "anxfsi/core/tet_mesh.h"
#include "anxfsi/coupling/interface_map.h"
#include "anxfsi/coupling/utils.h"
#include "meshing/benchmark_family.h"
#include <basix/finite-element.h>
#include <cmath>
#include <dolfinx/common/IndexMap.h>
#include <dolfinx/fem/DofMap.h>
#include <dolfinx/fem/utils.h>
#include <dolfinx/la/Vector.h>
#include <gtest/gtest.h>
#include <iostream>
#include <limits>

using namespace anxfsi;
using coupling::InterfaceMap;

namespace
{
constexpr double sentinel = -12345.0;

/// The field transferred: the position itself (m) for vectors, a linear
/// combination of it for scalars. Distinct nodes differ by a mesh size
/// (>= 1e-5 m), so any mismatched pair shows far above the 1e-14 threshold,
/// while the round-off of DOLFINx's own dof coordinates stays near 1e-18.
double field(const double* p, int c)
{
  return c < 3 ? p[c] : p[0] - 2 * p[1] + 3 * p[2];
}

/// |a - b| (values are O(1e-2) m).
double transfer_error(double a, double b) { return std::abs(a - b); }

/// A P1 space; `reversed` numbers its dofs backwards so that they cannot
/// coincide with the geometry nodes (DOLFINx 0.5 happens to number both
/// alike for P1, which would hide a wrong node-to-dof pairing).
std::shared_ptr<dolfinx::fem::FunctionSpace>
p1_space(const TaggedMesh& m, int bs, bool reversed = false)
{
  auto reverse = [](const dolfinx::graph::AdjacencyList<std::int32_t>& g)
  {
    std::vector<int> p(g.num_nodes());
    for (std::size_t i = 0; i < p.size(); ++i)
      p[i] = p.size() - 1 - i;
    return p;
  };
  const basix::FiniteElement e = basix::create_element(
      basix::element::family::P, basix::cell::type::tetrahedron, 1,
      basix::element::lagrange_variant::equispaced, false);
  return std::make_shared<dolfinx::fem::FunctionSpace>(
      dolfinx::fem::create_functionspace(
          m.mesh, e, bs,
          reversed ? std::function<std::vector<int>(
                         const dolfinx::graph::AdjacencyList<std::int32_t>&)>(
                         reverse)
                   : nullptr));
}

/// Owned + ghost blocks and the field at each block's coordinates, from
/// DOLFINx's own dof coordinates (independent of the map's node pairing).
struct Sampled
{
  std::vector<double> coordinates; ///< 3 per block
  std::size_t num_owned = 0, num_blocks = 0;
  std::vector<double> values(int bs) const
  {
    std::vector<double> v(num_blocks * bs);
    for (std::size_t d = 0; d < num_blocks; ++d)
      for (int c = 0; c < bs; ++c)
        v[d * bs + c] = field(&coordinates[3 * d], bs == 1 ? 3 : c);
    return v;
  }
};

Sampled sample(const dolfinx::fem::FunctionSpace& V)
{
  Sampled s;
  s.coordinates = V.tabulate_dof_coordinates(false);
  s.num_owned = V.dofmap()->index_map->size_local();
  s.num_blocks = s.num_owned + V.dofmap()->index_map->num_ghosts();
  EXPECT_EQ(s.coordinates.size(), 3 * s.num_blocks);
  return s;
}

/// Checks a target array after a transfer: every written block holds the
/// field at its coordinates (to 1e-14), the rest the sentinel; ghosts agree
/// with their owners; the written owned blocks number N over all ranks.
void check_target(const dolfinx::fem::FunctionSpace& V, const Sampled& s,
                  std::span<const double> got, int bs, std::int64_t n,
                  const std::string& what)
{
  const std::vector<double> expected = s.values(bs);
  std::int64_t written_owned = 0;
  double worst = 0;
  for (std::size_t d = 0; d < s.num_blocks; ++d)
  {
    if (got[d * bs] == sentinel)
    {
      for (int c = 1; c < bs; ++c)
        EXPECT_EQ(got[d * bs + c], sentinel) << what << " block " << d;
      continue;
    }
    written_owned += d < s.num_owned;
    for (int c = 0; c < bs; ++c)
      worst = std::max(worst,
                       transfer_error(got[d * bs + c], expected[d * bs + c]));
  }
  EXPECT_LE(worst, 1e-14) << what;
  std::int64_t total = 0;
  MPI_Allreduce(&written_owned, &total, 1, MPI_INT64_T, MPI_SUM,
                MPI_COMM_WORLD);
  EXPECT_EQ(total, n) << what;

  // Ghost consistency: a forward scatter must not change anything.
  dolfinx::la::Vector<double> v(V.dofmap()->index_map, bs);
  std::copy(got.begin(), got.end(), v.mutable_array().begin());
  v.scatter_fwd();
  std::size_t changed = 0;
  for (std::size_t j = 0; j < got.size(); ++j)
    changed += v.array()[j] != got[j];
  EXPECT_EQ(changed, 0u) << what << ": ghosts disagree with owners";
}

void check_domain(const std::string& name, const TetMesh& whole)
{
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  DomainMeshes serial;
  if (rank == 0)
    serial = split_fluid_solid(whole);
  std::int64_t n = serial.num_interface_nodes;
  MPI_Bcast(&n, 1, MPI_INT64_T, 0, MPI_COMM_WORLD);
  const TaggedMesh fluid = distribute(MPI_COMM_WORLD, serial.fluid, 1e-3);
  const TaggedMesh solid = distribute(MPI_COMM_WORLD, serial.solid, 1e-3);

  for (auto [bs, reversed] :
       {std::pair{3, false}, std::pair{1, false}, std::pair{3, true}})
  {
    const std::string tag =
        name + " bs " + std::to_string(bs) + (reversed ? " reversed dofs" : "");
    auto Vf = p1_space(fluid, bs, reversed);
    auto Vs = p1_space(solid, bs, reversed);
    const double t0 = MPI_Wtime();
    InterfaceMap map(*Vf, *Vs, n);
    const double setup = MPI_Wtime() - t0;
    if (rank == 0)
      std::cout << tag << ": N = " << n << ", set-up " << setup << " s\n";
    EXPECT_LT(coupling::interface_node_mismatch(map, *Vf, *Vs), 1e-15) << tag;
    const Sampled sf = sample(*Vf), ss = sample(*Vs);
    const std::vector<double> f_fluid = sf.values(bs), f_solid = ss.values(bs);

    std::vector<double> to_solid(ss.num_blocks * bs, sentinel);
    map.fluid_to_solid(f_fluid, to_solid, bs);
    check_target(*Vs, ss, to_solid, bs, n, tag + " fluid_to_solid");

    std::vector<double> to_fluid(sf.num_blocks * bs, sentinel);
    map.solid_to_fluid(to_solid, to_fluid, bs);
    check_target(*Vf, sf, to_fluid, bs, n, tag + " solid_to_fluid");

    // The interface vector: owned solid Γ dofs in interface order.
    std::int64_t local = map.owned_solid_dofs().size(), total = 0;
    MPI_Allreduce(&local, &total, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
    EXPECT_EQ(total, n) << tag;
    local = map.owned_fluid_dofs().size();
    MPI_Allreduce(&local, &total, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
    EXPECT_EQ(total, n) << tag;
    EXPECT_TRUE(std::is_sorted(map.owned_solid_nodes().begin(),
                               map.owned_solid_nodes().end()));

    std::vector<double> iface(map.interface_size(bs), sentinel);
    map.fluid_to_interface(f_fluid, iface, bs);
    double worst = 0;
    for (std::size_t j = 0; j < map.owned_solid_dofs().size(); ++j)
      for (int c = 0; c < bs; ++c)
        worst = std::max(
            worst, transfer_error(iface[j * bs + c],
                                  f_solid[map.owned_solid_dofs()[j] * bs + c]));
    EXPECT_LE(worst, 1e-14) << tag << " fluid_to_interface";

    std::vector<double> from_solid(map.interface_size(bs), sentinel);
    map.solid_to_interface(f_solid, from_solid, bs);
    // Not bitwise: the tabulated dof coordinates carry their own round-off.
    worst = 0;
    for (std::size_t j = 0; j < iface.size(); ++j)
      worst = std::max(worst, transfer_error(from_solid[j], iface[j]));
    EXPECT_LE(worst, 1e-14) << tag << " solid_to_interface";

    std::fill(to_solid.begin(), to_solid.end(), sentinel);
    map.interface_to_solid(iface, to_solid, bs);
    check_target(*Vs, ss, to_solid, bs, n, tag + " interface_to_solid");

    std::fill(to_fluid.begin(), to_fluid.end(), sentinel);
    map.interface_to_fluid(iface, to_fluid, bs);
    check_target(*Vf, sf, to_fluid, bs, n, tag + " interface_to_fluid");
  }
}
} // namespace

TEST(CouplingInterfaceMap, TinyTubeExactBothWays)
{
  TetMesh whole;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    whole = meshing::mesh_tube({}, meshing::tube_sizes("tiny"));
  check_domain("tube tiny", whole);
}

TEST(CouplingInterfaceMap, CoarseAneurysmExactBothWays)
{
  TetMesh whole;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    whole = meshing::mesh_aneurysm({}, meshing::aneurysm_sizes("coarse"));
  check_domain("R coarse", whole);
}

TEST(CouplingInterfaceMap, WrongInterfaceSizeThrows)
{
  TetMesh whole;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  DomainMeshes serial;
  if (rank == 0)
    serial =
        split_fluid_solid(meshing::mesh_tube({}, meshing::tube_sizes("tiny")));
  std::int64_t n = serial.num_interface_nodes;
  MPI_Bcast(&n, 1, MPI_INT64_T, 0, MPI_COMM_WORLD);
  const TaggedMesh fluid = distribute(MPI_COMM_WORLD, serial.fluid, 1e-3);
  const TaggedMesh solid = distribute(MPI_COMM_WORLD, serial.solid, 1e-3);
  // Indices beyond both meshes' node counts have no holder at all.
  auto Vf = p1_space(fluid, 3);
  auto Vs = p1_space(solid, 3);
  EXPECT_THROW(InterfaceMap(*Vf, *Vs, n + 1000000), std::runtime_error);
}
