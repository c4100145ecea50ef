// ctest-ranks: 1 2
// ctest-libs: anxfsi_core anxfsi_meshing
// Domains written by `anxfsi mesh` load in serial and on 2 ranks with the
// global counts and tagged measures of the serial mesh, and the fluid and
// solid Γ_FSI nodes coincide node for node (the interface map).
#include "anxfsi/core/mesh_io.h"
#include "anxfsi/core/mesh_measures.h"
#include "anxfsi/core/mpi.h"
#include "anxfsi/core/tags.h"
#include "meshing/benchmark_family.h"
#include "meshing/mesh_quality.h"
#include <array>
#include <cmath>
#include <functional>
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
  const std::vector<double> all = all_gather(mesh.comm(), local);
  std::map<std::int64_t, std::array<double, 3>> nodes;
  for (std::size_t i = 0; i < all.size(); i += 4)
    nodes[static_cast<std::int64_t>(all[i])] = {all[i + 1], all[i + 2],
                                                all[i + 3]};
  return nodes;
}

/// What the serial TetMesh arrays of one part say (no DOLFINx involved).
struct PartReference
{
  std::int64_t num_cells = 0, num_nodes = 0;
  std::map<std::int32_t, std::int64_t> cells, facets; ///< per tag
  std::map<std::int32_t, double> volume, area;        ///< per tag
};

struct DomainReference
{
  std::int64_t num_interface_nodes = 0;
  std::array<PartReference, 2> parts; ///< fluid, solid
};

PartReference part_reference(const TetMesh& part)
{
  const meshing::MeshStatistics s = meshing::mesh_statistics(part);
  EXPECT_EQ(s.nodes, part.num_nodes());
  std::map<std::int32_t, double> volume;
  for (auto& [tag, v] : s.volume)
    volume[tag] = std::abs(v);
  return {part.num_cells(), part.num_nodes(), s.cells,
          s.facets,         volume,           s.area};
}

/// The reference of rank 0, on every rank, through one flat array of
/// doubles (counts are exact below 2^53). Collective.
DomainReference broadcast(const DomainReference& on_root)
{
  std::vector<double> flat{double(on_root.num_interface_nodes)};
  auto put_map = [&](const auto& m)
  {
    flat.push_back(double(m.size()));
    for (auto& [tag, v] : m)
      flat.insert(flat.end(), {double(tag), double(v)});
  };
  for (const PartReference& p : on_root.parts)
  {
    flat.insert(flat.end(), {double(p.num_cells), double(p.num_nodes)});
    put_map(p.cells);
    put_map(p.facets);
    put_map(p.volume);
    put_map(p.area);
  }
  int n = flat.size();
  MPI_Bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD);
  flat.resize(n);
  MPI_Bcast(flat.data(), n, MPI_DOUBLE, 0, MPI_COMM_WORLD);

  std::size_t at = 0;
  auto take = [&] { return flat.at(at++); };
  auto get_map = [&](auto& m)
  {
    m.clear();
    for (std::int64_t k = 0, size = take(); k < size; ++k)
    {
      const auto tag = static_cast<std::int32_t>(take());
      m[tag] =
          static_cast<typename std::decay_t<decltype(m)>::mapped_type>(take());
    }
  };
  DomainReference r;
  r.num_interface_nodes = take();
  for (PartReference& p : r.parts)
  {
    p.num_cells = take();
    p.num_nodes = take();
    get_map(p.cells);
    get_map(p.facets);
    get_map(p.volume);
    get_map(p.area);
  }
  return r;
}

/// Builds the mesh on rank 0 only (as `anxfsi mesh` does), writes the
/// domain there and returns the serial reference on every rank; the other
/// ranks never see the TetMesh. Collective.
DomainReference write_on_root(const std::function<TetMesh()>& make,
                              const fs::path& stem)
{
  DomainReference reference;
  const std::string error =
      failure_on_root(MPI_COMM_WORLD,
                      [&]
                      {
                        const DomainMeshes serial = split_fluid_solid(make());
                        write_domain(stem, serial);
                        reference.num_interface_nodes =
                            serial.num_interface_nodes;
                        reference.parts = {part_reference(serial.fluid),
                                           part_reference(serial.solid)};
                      });
  if (!error.empty())
    throw std::runtime_error("rank 0 could not write the domain: " + error);
  return broadcast(reference);
}

void check_domain(const std::string& name, const std::function<TetMesh()>& make)
{
  int rank, size;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const fs::path stem = fs::path(ANXFSI_BINARY_DIR) / "tests" / "domains" /
                        (name + "_np" + std::to_string(size));
  const DomainReference serial = write_on_root(make, stem);
  // A reference that lost its way to a rank would compare empty with
  // empty. Decided together, so that no rank goes on alone into the
  // collective read.
  const int whole =
      serial.parts[0].num_cells > 1000 && serial.parts[1].num_cells > 1000 &&
      serial.num_interface_nodes > 100 && !serial.parts[0].area.empty() &&
      !serial.parts[1].volume.empty();
  int on_every_rank = 0;
  MPI_Allreduce(&whole, &on_every_rank, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  ASSERT_EQ(on_every_rank, 1)
      << "this rank's reference: " << serial.parts[0].num_cells
      << " fluid cells, " << serial.num_interface_nodes << " interface nodes";

  Domain d = read_domain(MPI_COMM_WORLD, stem, {}, 1.0);
  ASSERT_EQ(d.num_interface_nodes, serial.num_interface_nodes);
  for (auto [part, ref] : {std::pair{&*d.fluid, &serial.parts[0]},
                           std::pair{&*d.solid, &serial.parts[1]}})
  {
    const MeshMeasures got = measure(*part);
    EXPECT_EQ(got.num_cells, ref->num_cells);
    EXPECT_EQ(got.num_vertices, ref->num_nodes);
    EXPECT_EQ(got.cells_per_tag, ref->cells);
    EXPECT_EQ(got.facets_per_tag, ref->facets);
    for (auto& [tag, v] : ref->volume)
      EXPECT_NEAR(got.volume_per_tag.at(tag), v, 1e-12 * v)
          << "cell tag " << tag;
    for (auto& [tag, a] : ref->area)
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
} // namespace

TEST(DomainIO, AneurysmCoarseLoadsTheSameEverywhere)
{
  check_domain("aneurysm_coarse",
               [] {
                 return meshing::mesh_aneurysm(
                     {}, meshing::aneurysm_sizes("coarse"));
               });
}

TEST(DomainIO, PressureWaveTubeLoadsTheSameEverywhere)
{
  check_domain("tube_tiny", []
               { return meshing::mesh_tube({}, meshing::tube_sizes("tiny")); });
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
