// PointProbe: locate once, evaluate locally, sum over ranks.
#include "anxfsi/fluid/point_probe.h"
#include <cmath>
#include <dolfinx/geometry/BoundingBoxTree.h>
#include <dolfinx/geometry/utils.h>
#include <limits>
#include <numeric>

namespace anxfsi::fluid
{
PointProbe::PointProbe(std::shared_ptr<const dolfinx::mesh::Mesh> mesh,
                       std::vector<std::array<double, 3>> points)
    : _mesh(std::move(mesh)), _points(std::move(points)),
      _cells(_points.size(), -1), _owner_count(_points.size(), 0)
{
  const int tdim = _mesh->topology().dim();
  // Only owned cells, so that a point is counted by the ranks that own it.
  const std::int32_t num_owned =
      _mesh->topology().index_map(tdim)->size_local();
  std::vector<std::int32_t> owned(num_owned);
  std::iota(owned.begin(), owned.end(), 0);
  dolfinx::geometry::BoundingBoxTree tree(*_mesh, tdim, owned);
  std::vector<double> flat;
  for (auto& p : _points)
    flat.insert(flat.end(), p.begin(), p.end());
  auto candidates = dolfinx::geometry::compute_collisions(tree, flat);
  auto colliding =
      dolfinx::geometry::compute_colliding_cells(*_mesh, candidates, flat);
  std::vector<int> found(_points.size(), 0);
  for (std::size_t i = 0; i < _points.size(); ++i)
    if (!colliding.links(i).empty())
    {
      _cells[i] = colliding.links(i)[0];
      found[i] = 1;
    }
  MPI_Allreduce(found.data(), _owner_count.data(), found.size(), MPI_INT,
                MPI_SUM, _mesh->comm());
}

std::vector<double>
PointProbe::evaluate(const dolfinx::fem::Function<PetscScalar>& f) const
{
  const int value_size = f.function_space()->element()->value_size();
  std::vector<double> x;
  std::vector<std::int32_t> cells;
  std::vector<std::size_t> index;
  for (std::size_t i = 0; i < _points.size(); ++i)
    if (_cells[i] >= 0)
    {
      x.insert(x.end(), _points[i].begin(), _points[i].end());
      cells.push_back(_cells[i]);
      index.push_back(i);
    }
  std::vector<PetscScalar> local_values(cells.size() * value_size);
  if (!cells.empty())
    f.eval(x, {cells.size(), 3}, cells, local_values,
           {cells.size(), static_cast<std::size_t>(value_size)});
  std::vector<double> sum(_points.size() * value_size, 0.0);
  for (std::size_t k = 0; k < index.size(); ++k)
    for (int c = 0; c < value_size; ++c)
      sum[index[k] * value_size + c] = local_values[k * value_size + c];
  std::vector<double> values(sum.size());
  MPI_Allreduce(sum.data(), values.data(), sum.size(), MPI_DOUBLE, MPI_SUM,
                _mesh->comm());
  // A point on a partition boundary is found by several ranks: average.
  for (std::size_t i = 0; i < _points.size(); ++i)
    for (int c = 0; c < value_size; ++c)
      values[i * value_size + c] =
          _owner_count[i] > 0 ? values[i * value_size + c] / _owner_count[i]
                              : std::numeric_limits<double>::quiet_NaN();
  return values;
}
} // namespace anxfsi::fluid
