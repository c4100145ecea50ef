// Free functions on distributed interface vectors: reductions, predictors
// and the accelerator factory.
#pragma once

#include "anxfsi/coupling/coupling_parameters.h"
#include "anxfsi/coupling/interface_accelerator.h"
#include <cstdint>
#include <memory>
#include <mpi.h>
#include <span>
#include <vector>

namespace dolfinx::fem
{
class FunctionSpace;
}

namespace anxfsi::coupling
{
class InterfaceMap;

/// Largest distance between paired Γ_FSI nodes of the two meshes (in the
/// meshes' unit): ~1e-18 m for matching meshes, a mesh size or more if the
/// interface numbering is wrong. A cheap start-up check for a run.
/// Collective.
/// @param[in] map built on `fluid_space` and `solid_space`
double interface_node_mismatch(const InterfaceMap& map,
                               const dolfinx::fem::FunctionSpace& fluid_space,
                               const dolfinx::fem::FunctionSpace& solid_space);

/// Global dot product of two interface vectors (local parts). Collective.
double interface_dot(MPI_Comm comm, std::span<const double> a,
                     std::span<const double> b);

/// The convergence measure |r| / sqrt(N), N the global number of interface
/// nodes (not of components). For a vector field this is the RMS over nodes
/// of the nodal vector length: our reading of the paper's "euclidean norm
/// scaled with the number of nodes". Collective; a NaN or Inf anywhere
/// gives a non-finite result on every rank.
double interface_rms_norm(MPI_Comm comm, std::span<const double> r,
                          std::int64_t num_interface_nodes);

/// First guess of a step's interface displacement from the converged ones
/// of the two previous steps: Predictor::linear gives 2 d^n - d^(n-1),
/// Predictor::constant (or an empty d^(n-1), at the first step) gives d^n.
/// @throws std::runtime_error for unequal sizes
std::vector<double> predict_displacement(Predictor predictor,
                                         std::span<const double> d_n,
                                         std::span<const double> d_nm1);

/// The accelerator named by `p.method`, set up from `p`.
/// @throws std::runtime_error if `p` is invalid
std::unique_ptr<InterfaceAccelerator>
create_accelerator(MPI_Comm comm, const CouplingParameters& p);
} // namespace anxfsi::coupling
