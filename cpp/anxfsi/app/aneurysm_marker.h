// The aneurysm region as a field of the run's output files: what the mesh
// tagged `aneurysm`, shown in ParaView and read by the postprocess.
#pragma once

#include "anxfsi/core/mesh_io.h"
#include <dolfinx/fem/Function.h>
#include <memory>
#include <ostream>

namespace anxfsi::app
{
/// The P1 field `aneurysm` on the fluid mesh: 1 at the Γ_FSI nodes of the
/// aneurysm wall (Domain::aneurysm_wall_nodes: the nodes of the lumen
/// facets of the solid cells tagged `aneurysm`), 0 elsewhere; null if the
/// domain has no fluid or no aneurysm wall. Prints the region's size to
/// `out` on rank 0. Collective.
std::shared_ptr<const dolfinx::fem::Function<double>>
aneurysm_marker(const Domain& domain, std::ostream& out);
} // namespace anxfsi::app
