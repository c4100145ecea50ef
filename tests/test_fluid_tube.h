// Shared by the fluid tests: straight fluid-only tubes from the meshing
// component (gmsh on rank 0, distributed over MPI_COMM_WORLD).
#pragma once

#include "anxfsi/core/tagged_mesh.h"
#include "anxfsi/fluid/navier_stokes.h"
#include "meshing/benchmark_family.h"
#include <cmath>
#include <functional>
#include <mpi.h>

namespace anxfsi::fluid
{
/// True on rank 0 of MPI_COMM_WORLD (which prints the tables).
inline bool root()
{
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank == 0;
}

/// Tube along z of radius and length [m] with isotropic size h [m], no
/// boundary layer; tags inlet (z = 0), outlet (z = length), fsi (wall).
inline TaggedMesh fluid_tube(double radius, double length, double h)
{
  TetMesh on_root;
  if (root())
    on_root = meshing::mesh_tube({radius * 1e3, length * 1e3, 0.0},
                                 meshing::fluid_tube_sizes(h * 1e3));
  return distribute(MPI_COMM_WORLD, on_root, 1e-3);
}

/// First layer and total thickness of fluid_tube_with_layer's boundary
/// layer, in units of h: fixed ratios, so halving h halves every length of
/// the mesh (same layer count and growth at every level).
constexpr double layer_first = 0.2, layer_total = 1.0;

/// fluid_tube with a geometric boundary layer on the wall: first layer
/// layer_first h, total layer_total h, growth ~1.2 (4 layers).
inline TaggedMesh fluid_tube_with_layer(double radius, double length, double h)
{
  TetMesh on_root;
  if (root())
  {
    meshing::MeshSizes sizes = meshing::fluid_tube_sizes(h * 1e3);
    sizes.bl_first_layer = layer_first * h * 1e3;
    sizes.bl_total = layer_total * h * 1e3;
    on_root = meshing::mesh_tube({radius * 1e3, length * 1e3, 0.0}, sizes);
  }
  return distribute(MPI_COMM_WORLD, on_root, 1e-3);
}

/// An axial inflow u(r) [m/s] on the inlet of a tube along z, r the
/// distance from the axis [m].
inline void set_axial_inflow(NavierStokes& solver,
                             const std::function<double(double)>& u)
{
  solver.set_inlet_velocity(
      [u](double, NavierStokes::Function& g)
      {
        g.interpolate(
            [&](auto&& x) -> xt::xarray<PetscScalar>
            {
              xt::xarray<PetscScalar> v = xt::zeros_like(x);
              for (std::size_t i = 0; i < x.shape(1); ++i)
                v(2, i) = u(std::hypot(x(0, i), x(1, i)));
              return v;
            });
      });
}
} // namespace anxfsi::fluid
