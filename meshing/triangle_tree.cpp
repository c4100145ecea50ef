// A bounding-box tree over the triangles of a surface (ray queries).
#include "meshing/triangle_tree.h"
#include "anxfsi/core/tet_geometry.h"
#include <algorithm>
#include <cmath>
#include <limits>

namespace anxfsi::meshing
{
namespace
{
using geometry::cross;
using geometry::dot;
using geometry::node;
using geometry::sub;

constexpr std::int32_t leaf_size = 4;

/// Whether the ray meets box [lo, hi] between t_min and t_max (slab test).
bool meets(const Point& o, const Point& d, const Point& lo, const Point& hi,
           double t_min, double t_max)
{
  double t0 = t_min, t1 = t_max;
  for (int k = 0; k < 3; ++k)
  {
    if (d[k] == 0)
    {
      if (o[k] < lo[k] || o[k] > hi[k])
        return false;
      continue;
    }
    double a = (lo[k] - o[k]) / d[k], b = (hi[k] - o[k]) / d[k];
    if (a > b)
      std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  return t0 <= t1;
}
} // namespace

double ray_hit(const Point& o, const Point& d, const Point& a, const Point& b,
               const Point& c)
{
  const Point e1 = sub(b, a), e2 = sub(c, a), p = cross(d, e2);
  const double det = dot(e1, p);
  if (std::abs(det) < 1e-300)
    return -1;
  const Point s = sub(o, a);
  const double u = dot(s, p) / det;
  if (u < 0 || u > 1)
    return -1;
  const Point q = cross(s, e1);
  const double v = dot(d, q) / det;
  if (v < 0 || u + v > 1)
    return -1;
  return dot(e2, q) / det;
}

TriangleTree::TriangleTree(const LumenSurface& surface) : _surface(surface)
{
  const auto n = static_cast<std::int32_t>(surface.triangles.size() / 3);
  _order.resize(n);
  _centroid.resize(n);
  for (std::int32_t t = 0; t < n; ++t)
  {
    _order[t] = t;
    for (int j = 0; j < 3; ++j)
      _centroid[t][j] =
          (corner(t, 0)[j] + corner(t, 1)[j] + corner(t, 2)[j]) / 3;
  }
  _boxes.reserve(2 * (n / leaf_size + 1));
  if (n > 0)
    build(0, n);
}

Point TriangleTree::corner(std::int32_t t, int k) const
{
  return node(_surface.x, _surface.triangles[3 * t + k]);
}

std::int32_t TriangleTree::build(std::int32_t begin, std::int32_t end)
{
  const auto index = static_cast<std::int32_t>(_boxes.size());
  _boxes.emplace_back();
  Box box;
  box.lo = box.hi = corner(_order[begin], 0);
  for (std::int32_t i = begin; i < end; ++i)
    for (int k = 0; k < 3; ++k)
    {
      const Point p = corner(_order[i], k);
      for (int j = 0; j < 3; ++j)
      {
        box.lo[j] = std::min(box.lo[j], p[j]);
        box.hi[j] = std::max(box.hi[j], p[j]);
      }
    }
  // Padded against rounding in the slab test: a hit on a box's face is
  // still found.
  double size = 0;
  for (int j = 0; j < 3; ++j)
    size = std::max(size, box.hi[j] - box.lo[j]);
  for (int j = 0; j < 3; ++j)
  {
    box.lo[j] -= 1e-9 * size;
    box.hi[j] += 1e-9 * size;
  }
  if (end - begin <= leaf_size)
  {
    box.begin = begin;
    box.end = end;
    _boxes[index] = box;
    return index;
  }
  int axis = 0;
  for (int j = 1; j < 3; ++j)
    if (box.hi[j] - box.lo[j] > box.hi[axis] - box.lo[axis])
      axis = j;
  const std::int32_t middle = begin + (end - begin) / 2;
  std::nth_element(_order.begin() + begin, _order.begin() + middle,
                   _order.begin() + end,
                   [&](std::int32_t a, std::int32_t b)
                   { return _centroid[a][axis] < _centroid[b][axis]; });
  box.left = build(begin, middle);
  box.right = build(middle, end);
  _boxes[index] = box;
  return index;
}

double TriangleTree::first_hit(const Point& o, const Point& d,
                               std::int64_t skip, double t_min) const
{
  double best = std::numeric_limits<double>::infinity();
  if (_boxes.empty())
    return -1;
  std::vector<std::int32_t> stack{0};
  while (!stack.empty())
  {
    const Box& box = _boxes[stack.back()];
    stack.pop_back();
    if (!meets(o, d, box.lo, box.hi, t_min, best))
      continue;
    if (box.left < 0)
    {
      for (std::int32_t i = box.begin; i < box.end; ++i)
      {
        const std::int32_t t = _order[i];
        const std::int64_t* c = &_surface.triangles[3 * t];
        if (c[0] == skip || c[1] == skip || c[2] == skip)
          continue;
        const double h =
            ray_hit(o, d, corner(t, 0), corner(t, 1), corner(t, 2));
        if (h > t_min)
          best = std::min(best, h);
      }
      continue;
    }
    stack.push_back(box.left);
    stack.push_back(box.right);
  }
  return best < std::numeric_limits<double>::infinity() ? best : -1;
}
} // namespace anxfsi::meshing
