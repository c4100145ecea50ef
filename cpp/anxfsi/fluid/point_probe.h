// Point evaluation of fields on a distributed mesh (line probes, centreline
// velocity), with the values available on every rank.
#pragma once

#include <array>
#include <dolfinx/fem/Function.h>
#include <dolfinx/mesh/Mesh.h>
#include <memory>
#include <petscsystypes.h>
#include <vector>

namespace anxfsi::fluid
{
/// Fixed points located once in a mesh (BoundingBoxTree +
/// compute_colliding_cells), then evaluated for any field on that mesh.
class PointProbe
{
public:
  /// @param[in] mesh the mesh (collective)
  /// @param[in] points the same list on every rank [m]
  PointProbe(std::shared_ptr<const dolfinx::mesh::Mesh> mesh,
             std::vector<std::array<double, 3>> points);

  /// Values of `f` at the points, `value_size` per point, identical on all
  /// ranks; NaN for points outside the mesh.
  std::vector<double>
  evaluate(const dolfinx::fem::Function<PetscScalar>& f) const;

  const std::vector<std::array<double, 3>>& points() const { return _points; }

private:
  std::shared_ptr<const dolfinx::mesh::Mesh> _mesh;
  std::vector<std::array<double, 3>> _points;
  std::vector<std::int32_t> _cells; // local cell per point or -1
  std::vector<int> _owner_count;    // ranks that found each point
};
} // namespace anxfsi::fluid
