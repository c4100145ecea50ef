// Reductions, predictors and the accelerator factory.
#include "anxfsi/coupling/utils.h"
#include "anxfsi/coupling/aitken_relaxation.h"
#include "anxfsi/coupling/constant_relaxation.h"
#include "anxfsi/coupling/interface_map.h"
#include "anxfsi/coupling/iqn_ils.h"
#include <algorithm>
#include <cmath>
#include <dolfinx/fem/FunctionSpace.h>
#include <numeric>
#include <stdexcept>

namespace anxfsi::coupling
{
double interface_node_mismatch(const InterfaceMap& map,
                               const dolfinx::fem::FunctionSpace& fluid_space,
                               const dolfinx::fem::FunctionSpace& solid_space)
{
  // One coordinate triple per block, whatever the spaces' block size.
  const std::vector<double> xf = fluid_space.tabulate_dof_coordinates(false);
  const std::vector<double> xs = solid_space.tabulate_dof_coordinates(false);
  std::vector<double> from_fluid(map.interface_size(3)),
      from_solid(map.interface_size(3));
  map.fluid_to_interface(xf, from_fluid, 3);
  map.solid_to_interface(xs, from_solid, 3);
  double local = 0;
  for (std::size_t j = 0; j < from_fluid.size(); j += 3)
    local = std::max(local, std::hypot(from_fluid[j] - from_solid[j],
                                       from_fluid[j + 1] - from_solid[j + 1],
                                       from_fluid[j + 2] - from_solid[j + 2]));
  double global = 0;
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_MAX, map.comm());
  return global;
}

double interface_dot(MPI_Comm comm, std::span<const double> a,
                     std::span<const double> b)
{
  if (a.size() != b.size())
    throw std::runtime_error("interface_dot: local sizes differ");
  const double local = std::inner_product(a.begin(), a.end(), b.begin(), 0.0);
  double global = 0;
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_SUM, comm);
  return global;
}

double interface_rms_norm(MPI_Comm comm, std::span<const double> r,
                          std::int64_t num_interface_nodes)
{
  if (num_interface_nodes <= 0)
    throw std::runtime_error("interface_rms_norm: no interface nodes");
  return std::sqrt(interface_dot(comm, r, r) /
                   static_cast<double>(num_interface_nodes));
}

std::vector<double> predict_displacement(Predictor predictor,
                                         std::span<const double> d_n,
                                         std::span<const double> d_nm1)
{
  std::vector<double> guess(d_n.begin(), d_n.end());
  if (predictor == Predictor::constant || d_nm1.empty())
    return guess;
  if (d_nm1.size() != d_n.size())
    throw std::runtime_error("predict_displacement: local sizes differ");
  for (std::size_t j = 0; j < guess.size(); ++j)
    guess[j] = 2 * d_n[j] - d_nm1[j];
  return guess;
}

std::unique_ptr<InterfaceAccelerator>
create_accelerator(MPI_Comm comm, const CouplingParameters& p)
{
  p.validate();
  switch (p.method)
  {
  case CouplingMethod::constant:
    return std::make_unique<ConstantRelaxation>(p.omega);
  case CouplingMethod::aitken:
    return std::make_unique<AitkenRelaxation>(comm, p.omega, p.aitken_bound);
  case CouplingMethod::iqn_ils:
    break;
  }
  return std::make_unique<IqnIls>(comm, p.omega, p.iqn_reuse, p.iqn_filter,
                                  p.iqn_max_columns);
}
} // namespace anxfsi::coupling
