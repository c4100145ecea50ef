// Poiseuille-profile Dirichlet data on a circular, planar facet group whose
// centre, radius and normal are measured from the mesh.
#pragma once

#include <array>
#include <cstdint>
#include <dolfinx/fem/Function.h>
#include <dolfinx/mesh/MeshTags.h>
#include <memory>
#include <petscsystypes.h>
#include <vector>

namespace anxfsi::fluid
{
/// Geometry of a planar facet group (an inlet or outlet disc).
struct FacetDisc
{
  std::array<double, 3> centre{}; ///< area-weighted centroid [m]
  std::array<double, 3> normal{}; ///< unit outward normal of the domain
  double area = 0;                ///< sum of facet areas [m^2]
  double radius = 0;              ///< largest vertex distance from centre [m]
};

/// Measure the facets tagged `tag` (collective over the mesh communicator).
/// @throws std::runtime_error if no facet carries the tag
FacetDisc
measure_facet_disc(const dolfinx::mesh::MeshTags<std::int32_t>& facets,
                   std::int32_t tag);

/// v = V(t) (1 - (d/r)^2) n_in, V = 2 Q / (pi r^2), on a measured disc: d is
/// the in-plane distance from the centre, r the disc radius (rim nodes get
/// zero, matching the no-slip wall), n_in = -outward normal.
class ParabolicInlet
{
public:
  /// @param[in] V P1 vector space the Dirichlet data lives in
  /// @param[in] facets facet tags of V's mesh
  /// @param[in] tag the inlet's facet tag
  ParabolicInlet(const dolfinx::fem::FunctionSpace& V,
                 const dolfinx::mesh::MeshTags<std::int32_t>& facets,
                 std::int32_t tag);

  /// Write the profile carrying flow rate `flow_rate` [m^3/s] into g.
  void fill(double flow_rate, dolfinx::fem::Function<PetscScalar>& g) const;

  const FacetDisc& disc() const { return _disc; }

private:
  FacetDisc _disc;
  std::vector<PetscScalar> _unit; // dof values for Q = 1 m^3/s
};
} // namespace anxfsi::fluid
