// ctest-ranks: 1 2
// ctest-libs: anxfsi_core anxfsi_meshing
// Domains written by `anxfsi mesh` load in serial and on 2 ranks with the
// global counts and tagged measures of the serial mesh, and the fluid and
// solid Γ_FSI nodes coincide node for node (the interface map).
#include "anxfsi/core/mesh_io.h"
#include "anxfsi/core/mesh_measures.h"
#include "anxfsi/core/tags.h"
#include "meshing/benchmark_family.h"
#include "meshing/mesh_quality.h"
#include <array>
#include <cmath>
#include <gtest/gtest.h>
#include <iostream>

using namespace anxfsi;
namespace fs = std::filesystem;

namespace
{
/// (input index, x, y, z) of the local interface nodes, gathered on all ranks.
std::map<std::int64_t, std::array<double, 3>>
interface_nodes(const dolfinx::mesh::Mesh& mesh, std::int64_t num_interface)
{
  const auto& input = mesh.geometry().input_global_indices();
  std::span<const double> x = mesh.geometry().x();
  std::vector<double> local;
  for (std::size_t i = 0; i < input.size(); ++i)
    if (input[i] < num_interface)
      local.insert(local.end(),
                   {double(input[i]), x[3 * i], x[3 * i + 1], x[3 * i + 2]});
  int n = local.size(), size;
  MPI_Comm_size(mesh.comm(), &size);
  std::vector<int> counts(size), displs(size + 1, 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, mesh.comm());
  for (int r = 0; r < size; ++r)
    displs[r + 1] = displs[r] + counts[r];
  std::vector<double> all(displs[size]);
  MPI_Allgatherv(local.data(), n, MPI_DOUBLE, all.data(), counts.data(),
                 displs.data(), MPI_DOUBLE, mesh.comm());
  std::map<std::int64_t, std::array<double, 3>> nodes;
  for (std::size_t i = 0; i < all.size(); i += 4)
    nodes[static_cast<std::int64_t>(all[i])] = {all[i + 1], all[i + 2],
                                                all[i + 3]};
  return nodes;
}

void check_domain(const std::string& name, const TetMesh& whole)
{
  int rank, size;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const fs::path stem = fs::path(ANXFSI_BINARY_DIR) / "tests" / "domains" /
                        (name + "_np" + std::to_string(size));
  DomainMeshes serial = split_fluid_solid(whole);
  if (rank == 0)
    write_domain(stem, serial);
  MPI_Barrier(MPI_COMM_WORLD);

  Domain d = read_domain(MPI_COMM_WORLD, stem, {}, 1.0);
  ASSERT_EQ(d.num_interface_nodes, serial.num_interface_nodes);
  for (auto [part, ref_mesh] : {std::pair{&*d.fluid, &serial.fluid},
                                std::pair{&*d.solid, &serial.solid}})
  {
    // The serial reference, from the TetMesh arrays (no DOLFINx involved).
    const meshing::MeshStatistics ref = meshing::mesh_statistics(*ref_mesh);
    const MeshMeasures got = measure(*part);
    EXPECT_EQ(got.num_cells, ref_mesh->num_cells());
    EXPECT_EQ(got.num_vertices, ref_mesh->num_nodes());
    EXPECT_EQ(got.cells_per_tag, ref.cells);
    EXPECT_EQ(got.num_vertices, ref.nodes);
    EXPECT_EQ(got.facets_per_tag, ref.facets);
    for (auto& [tag, v] : ref.volume)
      EXPECT_NEAR(got.volume_per_tag.at(tag), std::abs(v), 1e-12 * std::abs(v))
          << "cell tag " << tag;
    for (auto& [tag, a] : ref.area)
      EXPECT_NEAR(got.area_per_tag.at(tag), a, 1e-12 * a)
          << "facet tag " << tag;
    EXPECT_EQ(got.quality.num_inverted, 0);
    EXPECT_GT(got.quality.min_dihedral_deg, 3.0);
    if (rank == 0)
      std::cout << name << ": " << got.num_cells << " cells, min dihedral "
                << got.quality.min_dihedral_deg << " deg, min mean-ratio "
                << got.quality.min_shape << " on " << size << " rank(s)\n";
  }

  auto fluid = interface_nodes(*d.fluid->mesh, d.num_interface_nodes);
  auto solid = interface_nodes(*d.solid->mesh, d.num_interface_nodes);
  ASSERT_EQ(fluid.size(), std::size_t(d.num_interface_nodes));
  ASSERT_EQ(solid.size(), std::size_t(d.num_interface_nodes));
  double worst = 0;
  for (auto& [i, xf] : fluid)
  {
    auto& xs = solid.at(i);
    worst = std::max(worst,
                     std::hypot(xf[0] - xs[0], xf[1] - xs[1], xf[2] - xs[2]));
  }
  if (rank == 0)
    std::cout << name << ": " << fluid.size()
              << " interface nodes, max fluid-solid distance " << worst
              << " mm\n";
  EXPECT_LT(worst, 1e-12);
}

TetMesh on_root(const std::function<TetMesh()>& make)
{
  int rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  // Every rank builds the same serial reference (gmsh is deterministic with
  // one thread), so each can compare against it.
  (void)rank;
  return make();
}
} // namespace

TEST(DomainIO, AneurysmCoarseLoadsTheSameEverywhere)
{
  TetMesh whole = on_root(
      [] {
        return meshing::mesh_aneurysm({}, meshing::aneurysm_sizes("coarse"));
      });
  check_domain("aneurysm_coarse", whole);
}

TEST(DomainIO, PressureWaveTubeLoadsTheSameEverywhere)
{
  TetMesh whole = on_root(
      [] { return meshing::mesh_tube({}, meshing::tube_sizes("tiny")); });
  check_domain("tube_tiny", whole);
}

TEST(DomainIO, MissingFilesAreNamed)
{
  try
  {
    read_domain(MPI_COMM_WORLD, "/nonexistent/domain", {}, 1.0);
    FAIL() << "read a domain that does not exist";
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(
        std::string(e.what()).find("/nonexistent/domain.xdmf does not exist"),
        std::string::npos)
        << e.what();
  }
}

TEST(DomainIO, SplitRejectsFacetsOffTheirMesh)
{
  // One fluid tetrahedron, with an "exterior" facet (a solid tag) but no
  // solid cell: not a valid domain.
  TetMesh m;
  m.x = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  m.cells = {0, 1, 2, 3};
  m.cell_tags = {tags::fluid};
  m.facets = {0, 1, 2};
  m.facet_tags = {tags::fsi};
  EXPECT_NO_THROW(split_fluid_solid(m));
  m.cell_tags = {tags::artery};
  m.facet_tags = {tags::inlet};
  EXPECT_THROW(split_fluid_solid(m), std::runtime_error);
}
