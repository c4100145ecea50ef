// The transfer of vertex forces on Γ_FSI (the P1 fluid's consistent
// interface forces) to the load of a P2 wall: it conserves the total force
// to round-off for any nodal forces, and for a uniform traction it also
// reproduces the load's first moment, sum_j X_j b_j = \int X dA t0, exactly.
// ctest-ranks: 1 2
// ctest-libs: anxfsi_solid anxfsi_meshing
#include "anxfsi/core/tagged_mesh.h"
#include "anxfsi/solid/interface_load.h"
#include "anxfsi/solid/wall_laws.h"
#include "meshing/spherical_shell.h"
#include "wall_interface_load.h"
#include <array>
#include <cmath>
#include <dolfinx/fem/assembler.h>
#include <dolfinx/fem/utils.h>
#include <gtest/gtest.h>
#include <iostream>

using namespace anxfsi;
using Function = dolfinx::fem::Function<double>;
using FunctionSpace = dolfinx::fem::FunctionSpace;

namespace
{
struct ShellInterface
{
  TaggedMesh mesh;
  std::shared_ptr<FunctionSpace> V1, V2;
  std::unique_ptr<solid::InterfaceLoadTransfer> transfer;
  std::vector<std::int8_t> on_interface; ///< per owned P1 block dof
};

ShellInterface make_shell_interface()
{
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  TetMesh serial;
  if (rank == 0)
  {
    meshing::SphericalShellOptions options;
    options.mesh_size = 0.2;
    serial = meshing::spherical_shell(options);
  }
  ShellInterface s;
  s.mesh = distribute(MPI_COMM_WORLD, serial, 1e-3);
  auto space = [&](const char* name)
  {
    return std::make_shared<FunctionSpace>(dolfinx::fem::create_functionspace(
        solid::find_wall_law("neo_hookean")->p2.space, name, s.mesh.mesh));
  };
  s.V1 = space("traction");
  s.V2 = space("u_n");
  s.transfer = std::make_unique<solid::InterfaceLoadTransfer>(
      s.V1, s.V2, *s.mesh.facet_tags);
  // Γ_FSI vertices: the dofs of the tagged facets' closure.
  s.mesh.mesh->topology_mutable().create_connectivity(2, 3);
  std::vector<std::int32_t> facets;
  for (std::size_t k = 0; k < s.mesh.facet_tags->values().size(); ++k)
    if (s.mesh.facet_tags->values()[k] == tags::fsi)
      facets.push_back(s.mesh.facet_tags->indices()[k]);
  const std::vector<std::int32_t> dofs =
      dolfinx::fem::locate_dofs_topological(*s.V1, 2, facets);
  const std::int32_t owned = s.V1->dofmap()->index_map->size_local();
  s.on_interface.assign(owned, 0);
  for (std::int32_t d : dofs)
    if (d < owned)
      s.on_interface[d] = 1;
  return s;
}

/// Sum over ranks of the owned entries of `f` per component, and of
/// X_j f_j (component c of the moment: sum X_c f).
std::array<double, 6> totals(const Function& f)
{
  const FunctionSpace& V = *f.function_space();
  const std::int32_t owned = V.dofmap()->index_map->size_local();
  const std::vector<double> x = V.tabulate_dof_coordinates(false);
  std::span<const double> a = f.x()->array();
  std::array<double, 6> local{0, 0, 0, 0, 0, 0};
  for (std::int32_t d = 0; d < owned; ++d)
    for (int c = 0; c < 3; ++c)
    {
      local[c] += a[3 * d + c];
      local[3 + c] += x[3 * d + c] * a[3 * d + c];
    }
  std::array<double, 6> global;
  MPI_Allreduce(local.data(), global.data(), 6, MPI_DOUBLE, MPI_SUM,
                MPI_COMM_WORLD);
  return global;
}
} // namespace

TEST(InterfaceLoad, TotalForceIsConserved)
{
  ShellInterface s = make_shell_interface();
  Function f(s.V1), load(s.V2);
  // Arbitrary nodal forces at the interface vertices (from their
  // coordinates, so the same on any partition), zero elsewhere.
  const std::vector<double> x = s.V1->tabulate_dof_coordinates(false);
  std::span<double> a = f.x()->mutable_array();
  for (std::size_t d = 0; d < s.on_interface.size(); ++d)
    for (int c = 0; c < 3; ++c)
      a[3 * d + c] =
          s.on_interface[d]
              ? std::sin(1e4 * x[3 * d] + 2e3 * x[3 * d + 1] + c) + 0.3 * c
              : 0.0;
  s.transfer->apply(f, load);
  const std::array<double, 6> before = totals(f), after = totals(load);
  for (int c = 0; c < 3; ++c)
  {
    const double scale =
        std::abs(before[0]) + std::abs(before[1]) + std::abs(before[2]);
    const double error = std::abs(after[c] - before[c]) / scale;
    std::cout << "component " << c << ": sum of vertex forces " << before[c]
              << " N, of the P2 load " << after[c] << " N, rel. difference "
              << error << "\n";
    EXPECT_LT(error, 1e-12);
  }
}

TEST(InterfaceLoad, UniformTractionKeepsItsFirstMoment)
{
  // Nodal forces of a uniform traction t0 are f_i = m_i t0, so the
  // recovered traction is t0 exactly and the P2 load is \int t0 psi_j dA,
  // whose first moment is \int X dA t0 = sum_i X_i m_i t0 (P1 and P2 both
  // reproduce X): exact to round-off.
  ShellInterface s = make_shell_interface();
  const std::array<double, 3> t0{1200.0, -300.0, 700.0}; // Pa
  Function f(s.V1), load(s.V2);
  // The lumped areas m_i, assembled as the transfer does.
  auto area_form = dolfinx::fem::create_form<double>(
      *form_wall_interface_load_lumped_area, {s.V1},
      std::map<std::string, std::shared_ptr<const Function>>{},
      std::map<std::string,
               std::shared_ptr<const dolfinx::fem::Constant<double>>>{},
      {{dolfinx::fem::IntegralType::exterior_facet, s.mesh.facet_tags.get()}});
  dolfinx::la::Vector<double> m(s.V1->dofmap()->index_map, 3);
  dolfinx::fem::assemble_vector<double>(m.mutable_array(), area_form);
  m.scatter_rev(std::plus<double>());
  std::span<const double> mi = m.array();
  std::span<double> a = f.x()->mutable_array();
  for (std::size_t d = 0; d < s.on_interface.size(); ++d)
    for (int c = 0; c < 3; ++c)
      a[3 * d + c] = mi[3 * d + c] * t0[c];
  s.transfer->apply(f, load);
  const std::array<double, 6> before = totals(f), after = totals(load);
  for (int c = 0; c < 6; ++c)
  {
    const double error =
        std::abs(after[c] - before[c]) / std::max(std::abs(before[c]), 1e-30);
    std::cout << (c < 3 ? "force" : "moment") << " component " << c % 3
              << ": vertex " << before[c] << ", P2 " << after[c]
              << ", rel. difference " << error << "\n";
    EXPECT_LT(error, 1e-12);
  }
}
