// Poiseuille-shaped Dirichlet data on an inlet section of any form: the
// shape solves a Poisson problem on the inlet facets themselves
// (forms/inlet_section.py), so a non-circular section gets a profile that
// vanishes on its whole rim.
#pragma once

#include "anxfsi/fluid/parabolic_inlet.h"
#include <cstdint>
#include <dolfinx/fem/Function.h>
#include <dolfinx/mesh/MeshTags.h>
#include <petscsystypes.h>
#include <vector>

namespace anxfsi::fluid
{
/// v = c φ n_in on the facets tagged `tag`, where -Δ_Γ φ = 1 on those
/// facets and φ = 0 on their rim (the section's nodes on any other exterior
/// facet), solved in the Lagrange space of V's degree; n_in is the inward
/// normal of the measured FacetDisc and c makes the flux ∫ φ = Q. On a
/// circular section φ = (r^2 - d^2)/4, today's parabola (ParabolicInlet) up
/// to the discretisation error of the Poisson problem.
///
/// Collective: the section may be split over the ranks (the Poisson problem
/// is assembled on the distributed fluid mesh, with every node off the
/// section's interior fixed to zero).
class SectionPoissonInlet
{
public:
  /// @param[in] V vector Lagrange space (block size 3) of degree 1 or 2
  /// @param[in] facets facet tags of V's mesh
  /// @param[in] tag the inlet's facet tag
  /// @param[in] degree V's polynomial degree
  /// @throws std::runtime_error if no facet carries the tag or the solve
  /// fails
  SectionPoissonInlet(const dolfinx::fem::FunctionSpace& V,
                      const dolfinx::mesh::MeshTags<std::int32_t>& facets,
                      std::int32_t tag, int degree);

  /// Write the profile carrying flow rate `flow_rate` [m^3/s] into g.
  void fill(double flow_rate, dolfinx::fem::Function<PetscScalar>& g) const;

  const FacetDisc& disc() const { return _disc; }
  /// Krylov iterations of the Poisson solve.
  int iterations() const { return _iterations; }

private:
  FacetDisc _disc;
  std::vector<PetscScalar> _unit; // dof values for Q = 1 m^3/s
  int _iterations = 0;
};
} // namespace anxfsi::fluid
