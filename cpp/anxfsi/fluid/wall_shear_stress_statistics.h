// Time statistics of the wall shear stress: TAWSS, OSI and RRT over a
// window.
#pragma once

#include <dolfinx/fem/Function.h>
#include <memory>
#include <petscsystypes.h>
#include <string>

namespace anxfsi::checkpoint
{
class Writer;
class Reader;
} // namespace anxfsi::checkpoint

namespace anxfsi::fluid
{
/// Accumulates int |tau| dt and int tau dt per wall node over [t_begin,
/// t_end] (rectangle rule on each step's overlap with the window), giving
/// TAWSS = int |tau| dt / T, OSI = (1 - |int tau dt| / int |tau| dt) / 2 and
/// the relative residence time RRT = 1 / ((1 - 2 OSI) TAWSS) = T / |int tau
/// dt| (Himburg et al. 2004).
class WallShearStressStatistics
{
public:
  /// @param[in] V the P1 vector space of the WSS field
  /// @param[in] Q a P1 scalar space on the same mesh (for TAWSS/OSI)
  WallShearStressStatistics(
      std::shared_ptr<const dolfinx::fem::FunctionSpace> V,
      std::shared_ptr<const dolfinx::fem::FunctionSpace> Q, double t_begin,
      double t_end);

  /// Add the WSS [Pa] of the step (t - dt, t].
  void accumulate(const dolfinx::fem::Function<PetscScalar>& wss, double t,
                  double dt);

  /// TAWSS [Pa] and OSI [-] of what was accumulated (zero off the wall).
  std::shared_ptr<dolfinx::fem::Function<PetscScalar>> tawss() const;
  std::shared_ptr<dolfinx::fem::Function<PetscScalar>> osi() const;
  /// RRT [1/Pa]; zero off the wall and where the mean WSS vector vanishes
  /// to round-off (OSI = 1/2, where RRT is unbounded).
  std::shared_ptr<dolfinx::fem::Function<PetscScalar>> rrt() const;
  /// The sums and the accumulated time under `prefix` (collective).
  void write_checkpoint(checkpoint::Writer& out,
                        const std::string& prefix) const;
  void read_checkpoint(const checkpoint::Reader& in, const std::string& prefix);

  /// Window time accumulated so far [s].
  double accumulated_time() const { return _time; }

private:
  /// A P1 scalar field of value(int |tau| dt, |int tau dt|) per wall node.
  template <typename F>
  std::shared_ptr<dolfinx::fem::Function<PetscScalar>>
  nodal_field(const std::string& name, F&& value) const;

  std::shared_ptr<const dolfinx::fem::FunctionSpace> _V, _Q;
  double _t_begin, _t_end, _time = 0;
  std::vector<double> _magnitude, _vector;   // per node, per node x 3
  std::vector<std::int32_t> _scalar_to_node; // Q dof -> V node
};
} // namespace anxfsi::fluid
