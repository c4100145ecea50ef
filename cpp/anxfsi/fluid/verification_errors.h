// Error norms of the fluid verification cases (tests and benchmark).
#pragma once

#include <array>
#include <dolfinx/fem/Function.h>
#include <dolfinx/mesh/MeshTags.h>
#include <functional>
#include <petscsystypes.h>

namespace anxfsi::fluid
{
/// An exact velocity field: x -> u(x) [m/s].
using VelocityField =
    std::function<std::array<double, 3>(double, double, double)>;

/// Relative L2 error |u_h - u| / |u| over the mesh (u interpolated in P2).
double relative_velocity_error(const dolfinx::fem::Function<PetscScalar>& u_h,
                               const VelocityField& exact);

/// Relative L2 error |tau_h - tau| / |tau| on the facets tagged tags::fsi,
/// for a constant exact WSS vector tau [Pa].
double relative_wss_error(const dolfinx::fem::Function<PetscScalar>& wss_h,
                          const dolfinx::mesh::MeshTags<std::int32_t>& facets,
                          const std::array<double, 3>& exact);
} // namespace anxfsi::fluid
