// WallShearStressStatistics: nodal TAWSS/OSI accumulation.
#include "anxfsi/fluid/wall_shear_stress_statistics.h"
#include "anxfsi/checkpoint/checkpoint.h"
#include <algorithm>
#include <cmath>

namespace anxfsi::fluid
{
WallShearStressStatistics::WallShearStressStatistics(
    std::shared_ptr<const dolfinx::fem::FunctionSpace> V,
    std::shared_ptr<const dolfinx::fem::FunctionSpace> Q, double t_begin,
    double t_end)
    : _V(std::move(V)), _Q(std::move(Q)), _t_begin(t_begin), _t_end(t_end)
{
  const std::size_t num_nodes = _V->dofmap()->index_map->size_local() +
                                _V->dofmap()->index_map->num_ghosts();
  _magnitude.assign(num_nodes, 0.0);
  _vector.assign(3 * num_nodes, 0.0);
  // Both spaces are P1 on one mesh but number their dofs independently:
  // match them cell by cell.
  const std::size_t num_scalar = _Q->dofmap()->index_map->size_local() +
                                 _Q->dofmap()->index_map->num_ghosts();
  _scalar_to_node.assign(num_scalar, -1);
  const int tdim = _V->mesh()->topology().dim();
  const std::int32_t num_cells =
      _V->mesh()->topology().index_map(tdim)->size_local() +
      _V->mesh()->topology().index_map(tdim)->num_ghosts();
  for (std::int32_t c = 0; c < num_cells; ++c)
  {
    auto v = _V->dofmap()->cell_dofs(c);
    auto q = _Q->dofmap()->cell_dofs(c);
    for (std::size_t i = 0; i < q.size(); ++i)
      _scalar_to_node[q[i]] = v[i];
  }
}

void WallShearStressStatistics::accumulate(
    const dolfinx::fem::Function<PetscScalar>& wss, double t, double dt)
{
  const double weight =
      std::max(0.0, std::min(t, _t_end) - std::max(t - dt, _t_begin));
  if (weight <= 0)
    return;
  _time += weight;
  std::span<const PetscScalar> w = wss.x()->array();
  for (std::size_t i = 0; i < _magnitude.size(); ++i)
  {
    _magnitude[i] +=
        weight * std::sqrt(w[3 * i] * w[3 * i] + w[3 * i + 1] * w[3 * i + 1] +
                           w[3 * i + 2] * w[3 * i + 2]);
    for (int c = 0; c < 3; ++c)
      _vector[3 * i + c] += weight * w[3 * i + c];
  }
}

template <typename F>
std::shared_ptr<dolfinx::fem::Function<PetscScalar>>
WallShearStressStatistics::nodal_field(const std::string& name, F&& value) const
{
  auto f = std::make_shared<dolfinx::fem::Function<PetscScalar>>(_Q);
  f->name = name;
  std::span<PetscScalar> a = f->x()->mutable_array();
  for (std::size_t q = 0; q < a.size(); ++q)
  {
    const std::int32_t i = _scalar_to_node[q];
    const double v = std::sqrt(_vector[3 * i] * _vector[3 * i] +
                               _vector[3 * i + 1] * _vector[3 * i + 1] +
                               _vector[3 * i + 2] * _vector[3 * i + 2]);
    a[q] = value(_magnitude[i], v);
  }
  return f;
}

std::shared_ptr<dolfinx::fem::Function<PetscScalar>>
WallShearStressStatistics::tawss() const
{
  return nodal_field("TAWSS", [this](double m, double)
                     { return _time > 0 ? m / _time : 0.0; });
}

std::shared_ptr<dolfinx::fem::Function<PetscScalar>>
WallShearStressStatistics::osi() const
{
  return nodal_field("OSI", [](double m, double v)
                     { return m > 0 ? 0.5 * (1 - v / m) : 0.0; });
}

std::shared_ptr<dolfinx::fem::Function<PetscScalar>>
WallShearStressStatistics::rrt() const
{
  // 1 / ((1 - 2 OSI) TAWSS) without the cancellation of 1 - 2 OSI; a mean
  // vector at round-off of the mean magnitude is a zero one.
  return nodal_field("RRT", [this](double m, double v)
                     { return v > 1e-12 * m ? _time / v : 0.0; });
}

void WallShearStressStatistics::write_checkpoint(
    checkpoint::Writer& out, const std::string& prefix) const
{
  // Through Functions, which the checkpoint stores partition-independently.
  dolfinx::fem::Function<PetscScalar> sum(_V), magnitude(_Q);
  std::copy(_vector.begin(), _vector.end(), sum.x()->mutable_array().begin());
  std::span<PetscScalar> m = magnitude.x()->mutable_array();
  for (std::size_t q = 0; q < m.size(); ++q)
    m[q] = _magnitude[_scalar_to_node[q]];
  out.add(prefix + "wss_integral", sum);
  out.add(prefix + "wss_magnitude_integral", magnitude);
  out.add_scalar(prefix + "time", _time);
}

void WallShearStressStatistics::read_checkpoint(const checkpoint::Reader& in,
                                                const std::string& prefix)
{
  dolfinx::fem::Function<PetscScalar> sum(_V), magnitude(_Q);
  in.restore(prefix + "wss_integral", sum);
  in.restore(prefix + "wss_magnitude_integral", magnitude);
  std::span<const PetscScalar> v = sum.x()->array(), m = magnitude.x()->array();
  std::copy(v.begin(), v.end(), _vector.begin());
  for (std::size_t q = 0; q < m.size(); ++q)
    _magnitude[_scalar_to_node[q]] = m[q];
  _time = in.scalar(prefix + "time");
}
} // namespace anxfsi::fluid
