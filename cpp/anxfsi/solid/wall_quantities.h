// Scalar quantities of the deformed wall (forms/solid_functionals.py): the
// numbers tests, benchmarks and the solid-only runs report.
#pragma once

#include "anxfsi/solid/hyperelasticity.h"
#include <array>
#include <dolfinx/fem/Form.h>
#include <functional>
#include <memory>

namespace anxfsi::solid
{
/// Integrals over the current state of a Hyperelasticity solver. Each call
/// assembles over the mesh and is collective.
class WallQuantities
{
public:
  /// @param[in] wall the solver, which must outlive this object
  explicit WallQuantities(const Hyperelasticity& wall);

  /// Reference area of Γ_FSI [m^2].
  double fsi_area() const;
  /// Mean over Γ_FSI of u . X/|X| [m]: the radial displacement of a lumen
  /// centred at the origin.
  double mean_radial_displacement() const;
  /// Volume enclosed by the deformed Γ_FSI [m^3], closed by planes through
  /// the origin (symmetry planes) where Γ_FSI is open.
  double lumen_volume() const;
  /// Stored energy \int Psi dX [J].
  double strain_energy() const;
  /// Kinetic energy \int rho_s |v|^2 / 2 dX [J].
  double kinetic_energy() const;
  /// Volume [m^3] swept by the Γ_FSI facets whose reference centroid
  /// satisfies `in_region` (all if empty) as each node moves straight from
  /// X to X + u: positive when the lumen grows. Exact for straight paths
  /// (Simpson in the path parameter, the swept area vector being quadratic
  /// in it). For an open patch (the sac wall) it is the volume change of
  /// the lumen region it bounds, up to the motion of the closing surface
  /// (the neck), which it does not see.
  double fsi_swept_volume(
      const std::function<bool(const std::array<double, 3>&)>& in_region =
          nullptr) const;
  /// Largest |u| over the displacement nodes [m] (for P2 the vertices and
  /// the edge midpoints).
  double max_displacement() const;

private:
  double assemble(const dolfinx::fem::Form<PetscScalar>& form) const;

  const Hyperelasticity& _wall;
  std::shared_ptr<dolfinx::fem::Constant<PetscScalar>> _rho;
  std::shared_ptr<dolfinx::fem::Form<PetscScalar>> _fsi_area, _radial,
      _lumen_volume, _kinetic_energy;
};
} // namespace anxfsi::solid
