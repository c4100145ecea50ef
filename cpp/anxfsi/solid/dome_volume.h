// The geometric sac volume: the volume enclosed by the dome's lumen surface
// (the Γ_FSI facets of the aneurysm wall) closed across the neck by a cone.
// Table 2's sac volume column beside the fluid's cell-tag sac
// (docs/results/sac_volume).
#pragma once

#include "anxfsi/core/tagged_mesh.h"
#include "anxfsi/core/tags.h"
#include <array>
#include <dolfinx/fem/Function.h>
#include <dolfinx/fem/FunctionSpace.h>
#include <memory>
#include <vector>

namespace anxfsi::solid
{
/// The patch: the Γ_FSI facets (tags::fsi) whose wall cell has the tag
/// `patch_tag` (the aneurysm wall), moved by a displacement given at the
/// mesh vertices (a P1 field: the wall's vertex displacement at either
/// degree, a P2 wall's facets taken straight through their vertices). Its
/// boundary loop (the edges of one patch facet: on the benchmark family
/// the curve of the conforming weak region on the neck fillet, on a
/// centroid-rule dome a jagged line) is closed by the cone from the loop's
/// length-weighted centroid c, in the current positions, so
///   V = sum over patch triangles (a, b, d), oriented out of the lumen,
///       of the signed volume of the tetrahedron (c, a, b, d);
/// the cone's triangles (c, e0, e1) contain c and contribute nothing. The
/// length weighting makes c a property of the curve, not of how its
/// vertices are spaced. V is invariant under rigid motions of the patch,
/// scales with s^3 under a scaling by s, and is exact for a faceted closed
/// surface. A patch with several loops (islands of a centroid-rule tag) is
/// closed by cones from the common centroid; a patch without a loop (a
/// closed surface) from the origin. Owned facets only, so the result does
/// not depend on the partition.
class DomeVolume
{
public:
  /// @param[in] mesh the solid mesh (cell tags, Γ_FSI facet tags)
  /// @param[in] vertex_space the P1 vector space of the displacements
  /// passed to volume()
  /// @param[in] patch_tag the cell tag of the dome's wall
  /// Collective. A mesh without such facets has an empty patch (volume 0).
  DomeVolume(const TaggedMesh& mesh,
             std::shared_ptr<const dolfinx::fem::FunctionSpace> vertex_space,
             std::int32_t patch_tag = tags::aneurysm);

  /// The enclosed volume [m^3] with the patch moved by `u` (a Function on
  /// vertex_space with up-to-date ghost values). Collective.
  double volume(const dolfinx::fem::Function<double>& u) const;
  /// The volume of the unmoved patch [m^3].
  double reference_volume() const { return _reference_volume; }
  /// The first-order volume change [m^3]: the flux of u through the
  /// reference patch, sum over its triangles of the mean vertex u times
  /// the outward area vector (exact for P1 u on flat triangles); divided
  /// by reference_area(), the patch's mean normal displacement. Collective.
  double linearised_change(const dolfinx::fem::Function<double>& u) const;
  /// Area of the unmoved patch [m^2].
  double reference_area() const { return _reference_area; }

  /// Global counts: patch facets and loop edges (0: a closed patch).
  std::int64_t num_facets() const { return _num_facets; }
  std::int64_t num_loop_edges() const { return _num_loop_edges; }
  bool empty() const { return _num_facets == 0; }
  /// The reference positions of both ends of this rank's loop edges [m].
  std::vector<std::array<double, 3>> loop_points() const;

private:
  using Point = std::array<double, 3>;
  /// Current position of geometry node `node`.
  Point position(std::int32_t node, std::span<const double> u) const;

  std::shared_ptr<const dolfinx::fem::FunctionSpace> _space;
  std::shared_ptr<const dolfinx::mesh::Mesh> _mesh;
  std::vector<std::int32_t> _node_dof;   ///< geometry node -> vertex dof
  std::vector<std::int32_t> _triangles;  ///< 3 nodes per owned facet,
                                         ///< oriented out of the lumen
  std::vector<std::int32_t> _loop_edges; ///< 2 nodes per loop edge
  std::int64_t _num_facets = 0, _num_loop_edges = 0;
  double _reference_volume = 0, _reference_area = 0;
};
} // namespace anxfsi::solid
