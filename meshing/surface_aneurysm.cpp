// The aneurysm region found from the lumen's inscribed spheres.
#include "meshing/surface_aneurysm.h"
#include "anxfsi/core/tet_geometry.h"
#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace anxfsi::meshing
{
namespace
{
using geometry::cross;
using geometry::dot;
using geometry::node;
using geometry::norm;
using geometry::sub;

/// The nearest of a set of points: a dense bucket grid searched in growing
/// shells until no nearer point can remain.
class NearestPoint
{
public:
  NearestPoint(const std::vector<double>& x, double cell)
      : _x(x), _n(x.size() / 3), _cell(cell)
  {
    _lo = {1e300, 1e300, 1e300};
    Point hi{-1e300, -1e300, -1e300};
    for (std::size_t i = 0; i < _n; ++i)
      for (int k = 0; k < 3; ++k)
      {
        _lo[k] = std::min(_lo[k], x[3 * i + k]);
        hi[k] = std::max(hi[k], x[3 * i + k]);
      }
    for (int k = 0; k < 3; ++k)
      _dims[k] = 1 + static_cast<std::int64_t>((hi[k] - _lo[k]) / _cell);
    std::vector<std::int64_t> count(_dims[0] * _dims[1] * _dims[2] + 1, 0);
    for (std::size_t i = 0; i < _n; ++i)
      ++count[index(cell_of(node(x, i))) + 1];
    for (std::size_t c = 1; c < count.size(); ++c)
      count[c] += count[c - 1];
    _start = count;
    _items.resize(_n);
    for (std::size_t i = 0; i < _n; ++i)
      _items[count[index(cell_of(node(x, i)))]++] = i;
  }

  /// Index of the nearest point to p and its distance.
  std::pair<std::size_t, double> operator()(const Point& p) const
  {
    std::array<std::int64_t, 3> c = cell_of(p);
    std::size_t best = 0;
    double d_best = 1e300;
    // Enough shells to cover the grid from p, also from outside it.
    std::int64_t rings = std::max({_dims[0], _dims[1], _dims[2]}) + 1;
    for (int k = 0; k < 3; ++k)
      rings += std::max<std::int64_t>({0, -c[k], c[k] - _dims[k] + 1});
    for (std::int64_t ring = 0; ring <= rings; ++ring)
    {
      for (std::int64_t i = c[0] - ring; i <= c[0] + ring; ++i)
        for (std::int64_t j = c[1] - ring; j <= c[1] + ring; ++j)
        {
          const bool side =
              std::abs(i - c[0]) == ring || std::abs(j - c[1]) == ring;
          for (std::int64_t k = c[2] - ring; k <= c[2] + ring;
               k += side ? 1 : std::max<std::int64_t>(2 * ring, 1))
          {
            if (i < 0 || j < 0 || k < 0 || i >= _dims[0] || j >= _dims[1] ||
                k >= _dims[2])
              continue;
            const std::int64_t b = index({i, j, k});
            for (std::int64_t s = _start[b]; s < _start[b + 1]; ++s)
              if (double d = norm(sub(p, node(_x, _items[s]))); d < d_best)
              {
                d_best = d;
                best = _items[s];
              }
          }
        }
      // Points beyond this shell are at least ring x cell away.
      if (d_best <= ring * _cell)
        break;
    }
    return {best, d_best};
  }

private:
  std::array<std::int64_t, 3> cell_of(const Point& p) const
  {
    std::array<std::int64_t, 3> c;
    for (int k = 0; k < 3; ++k)
      c[k] = static_cast<std::int64_t>(std::floor((p[k] - _lo[k]) / _cell));
    return c;
  }
  std::int64_t index(const std::array<std::int64_t, 3>& c) const
  {
    auto clamp = [&](int k)
    { return std::clamp<std::int64_t>(c[k], 0, _dims[k] - 1); };
    return (clamp(0) * _dims[1] + clamp(1)) * _dims[2] + clamp(2);
  }
  const std::vector<double>& _x;
  std::size_t _n;
  double _cell;
  Point _lo{};
  std::array<std::int64_t, 3> _dims{};
  std::vector<std::int64_t> _start;
  std::vector<std::size_t> _items;
};

/// Edge neighbours of each triangle (-1 across an open edge).
std::vector<std::array<std::int64_t, 3>>
triangle_neighbours(const LumenSurface& s)
{
  const std::size_t n = s.triangles.size() / 3;
  std::map<std::pair<std::int64_t, std::int64_t>, std::int64_t> edge;
  std::vector<std::array<std::int64_t, 3>> nb(n, {-1, -1, -1});
  for (std::size_t t = 0; t < n; ++t)
    for (int k = 0; k < 3; ++k)
    {
      std::int64_t a = s.triangles[3 * t + k],
                   b = s.triangles[3 * t + (k + 1) % 3];
      auto [it, fresh] = edge.try_emplace({std::min(a, b), std::max(a, b)},
                                          static_cast<std::int64_t>(t));
      if (fresh)
        continue;
      const std::int64_t u = it->second;
      nb[t][k] = u;
      for (int j = 0; j < 3; ++j)
      {
        std::int64_t c = s.triangles[3 * u + j],
                     d = s.triangles[3 * u + (j + 1) % 3];
        if (std::min(c, d) == std::min(a, b) &&
            std::max(c, d) == std::max(a, b))
          nb[u][j] = static_cast<std::int64_t>(t);
      }
    }
  return nb;
}

/// Connected components of the triangles where `in` is true (label -1
/// elsewhere); returns the labels and their count.
std::pair<std::vector<std::int64_t>, std::int64_t>
components(const std::vector<std::array<std::int64_t, 3>>& nb,
           const std::vector<bool>& in)
{
  std::vector<std::int64_t> label(nb.size(), -1);
  std::int64_t count = 0;
  for (std::size_t seed = 0; seed < nb.size(); ++seed)
  {
    if (!in[seed] || label[seed] >= 0)
      continue;
    std::vector<std::size_t> stack{seed};
    label[seed] = count;
    while (!stack.empty())
    {
      const std::size_t t = stack.back();
      stack.pop_back();
      for (auto u : nb[t])
        if (u >= 0 && in[u] && label[u] < 0)
        {
          label[u] = count;
          stack.push_back(static_cast<std::size_t>(u));
        }
    }
    ++count;
  }
  return {label, count};
}

double area_of(const LumenSurface& s, std::size_t t)
{
  return geometry::triangle_area(node(s.x, s.triangles[3 * t]),
                                 node(s.x, s.triangles[3 * t + 1]),
                                 node(s.x, s.triangles[3 * t + 2]));
}

/// Node values averaged over their edge neighbours (3 Jacobi passes: the
/// spheres of a faceted surface scatter from node to node), then over
/// each triangle's nodes.
std::vector<double> smoothed_by_triangle(const LumenSurface& s,
                                         std::vector<double> value)
{
  std::vector<std::vector<std::int64_t>> nb(value.size());
  for (std::size_t t = 0; t < s.triangles.size() / 3; ++t)
    for (int k = 0; k < 3; ++k)
      nb[s.triangles[3 * t + k]].push_back(s.triangles[3 * t + (k + 1) % 3]);
  for (int pass = 0; pass < 3; ++pass)
  {
    std::vector<double> next(value.size());
    for (std::size_t v = 0; v < value.size(); ++v)
    {
      double sum = value[v];
      for (auto u : nb[v])
        sum += value[u];
      next[v] = sum / double(1 + nb[v].size());
    }
    value.swap(next);
  }
  std::vector<double> by_triangle(s.triangles.size() / 3);
  for (std::size_t t = 0; t < by_triangle.size(); ++t)
    by_triangle[t] =
        (value[s.triangles[3 * t]] + value[s.triangles[3 * t + 1]] +
         value[s.triangles[3 * t + 2]]) /
        3;
  return by_triangle;
}

/// Keep the largest component of `in` by area; the others are dropped.
void keep_largest(const LumenSurface& s,
                  const std::vector<std::array<std::int64_t, 3>>& nb,
                  std::vector<bool>& in)
{
  auto [label, count] = components(nb, in);
  std::vector<double> area(count, 0);
  for (std::size_t t = 0; t < in.size(); ++t)
    if (label[t] >= 0)
      area[label[t]] += area_of(s, t);
  const auto largest =
      std::max_element(area.begin(), area.end()) - area.begin();
  for (std::size_t t = 0; t < in.size(); ++t)
    in[t] = label[t] == largest;
}

/// The boundary loops of the patch (edges between in and out), measured.
std::vector<Neck> necks_of(const LumenSurface& s,
                           const std::vector<std::array<std::int64_t, 3>>& nb,
                           const std::vector<bool>& in)
{
  // Directed edges of patch triangles whose neighbour is outside: they
  // chain head to tail around each loop.
  std::map<std::int64_t, std::int64_t> next;
  for (std::size_t t = 0; t < in.size(); ++t)
    for (int k = 0; in[t] && k < 3; ++k)
      if (nb[t][k] < 0 || !in[nb[t][k]])
        next[s.triangles[3 * t + k]] = s.triangles[3 * t + (k + 1) % 3];
  std::vector<Neck> necks;
  while (!next.empty())
  {
    std::vector<std::int64_t> loop{next.begin()->first};
    for (auto it = next.find(loop.back()); it != next.end();
         it = next.find(loop.back()))
    {
      const std::int64_t to = it->second;
      next.erase(it);
      loop.push_back(to);
    }
    Neck neck;
    Point mean{0, 0, 0};
    for (std::size_t i = 0; i + 1 < loop.size(); ++i)
    {
      const Point a = node(s.x, loop[i]), b = node(s.x, loop[i + 1]);
      const double l = norm(sub(b, a));
      neck.length += l;
      for (int k = 0; k < 3; ++k)
      {
        neck.centre[k] += 0.5 * l * (a[k] + b[k]);
        mean[k] += a[k] / double(loop.size() - 1);
      }
    }
    Point area{0, 0, 0};
    for (std::size_t i = 0; i + 1 < loop.size(); ++i)
    {
      const Point c = cross(sub(node(s.x, loop[i]), mean),
                            sub(node(s.x, loop[i + 1]), mean));
      for (int k = 0; k < 3; ++k)
        area[k] += 0.5 * c[k];
    }
    for (double& c : neck.centre)
      c /= neck.length > 0 ? neck.length : 1;
    neck.radius = std::sqrt(norm(area) / M_PI);
    necks.push_back(neck);
  }
  return necks;
}

/// Take in the holes of the patch (the parts of the rest not connected to
/// its largest piece, the vessel), then flip triangles with two of their
/// three neighbours on the other side until none is left.
void close_patch(const LumenSurface& s,
                 const std::vector<std::array<std::int64_t, 3>>& nb,
                 std::vector<bool>& in)
{
  for (int pass = 0; pass < 10; ++pass)
  {
    std::vector<bool> out(in.size());
    for (std::size_t t = 0; t < in.size(); ++t)
      out[t] = !in[t];
    keep_largest(s, nb, out);
    bool changed = false;
    std::vector<bool> flipped(in.size());
    for (std::size_t t = 0; t < in.size(); ++t)
    {
      int other = 0;
      for (auto u : nb[t])
        other += u >= 0 && out[u] != out[t] ? 1 : 0;
      flipped[t] = other >= 2 ? out[t] : !out[t];
      changed |= other >= 2;
    }
    in.swap(flipped);
    keep_largest(s, nb, in);
    if (!changed)
      break;
  }
}
} // namespace

std::vector<Point> vertex_normals(const LumenSurface& s)
{
  std::vector<Point> n(s.x.size() / 3, Point{0, 0, 0});
  for (std::size_t t = 0; t < s.triangles.size() / 3; ++t)
  {
    const std::int64_t* v = &s.triangles[3 * t];
    const Point p0 = node(s.x, v[0]);
    const Point a = cross(sub(node(s.x, v[1]), p0), sub(node(s.x, v[2]), p0));
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        n[v[j]][k] += a[k];
  }
  for (Point& p : n)
  {
    const double l = norm(p);
    for (double& c : p)
      c /= l > 0 ? l : 1;
  }
  return n;
}

InscribedSpheres inscribed_spheres(const LumenSurface& surface, double r_max)
{
  const std::size_t n = surface.x.size() / 3;
  double edge = 0;
  for (std::size_t t = 0; t < surface.triangles.size() / 3; ++t)
    edge += norm(sub(node(surface.x, surface.triangles[3 * t]),
                     node(surface.x, surface.triangles[3 * t + 1])));
  edge /= std::max<std::size_t>(1, surface.triangles.size() / 3);
  const NearestPoint nearest(surface.x, std::max(2 * edge, 1e-3 * r_max));
  const std::vector<Point> normal = vertex_normals(surface);
  InscribedSpheres out{std::vector<double>(n), std::vector<Point>(n)};
  for (std::size_t v = 0; v < n; ++v)
  {
    const Point p = node(surface.x, v);
    const Point d{-normal[v][0], -normal[v][1], -normal[v][2]};
    double r = r_max;
    Point c{};
    for (int it = 0; it < 100; ++it)
    {
      c = {p[0] + r * d[0], p[1] + r * d[1], p[2] + r * d[2]};
      const auto [q, dist] = nearest(c);
      if (q == v || dist >= r * (1 - 1e-9))
        break;
      // The sphere through p, tangent there, and through the point q found
      // inside it: smaller, and q is on the inward side of p's tangent plane.
      const Point pq = sub(node(surface.x, q), p);
      r = dot(pq, pq) / (2 * dot(d, pq));
    }
    out.radius[v] = r;
    out.centre[v] = c;
  }
  return out;
}

namespace
{
/// Refuse a lumen without a dilation, naming its largest sphere.
[[noreturn]] void refuse_no_dilation(const LumenSurface& lumen,
                                     const InscribedSpheres& spheres,
                                     double ratio, double r_ref,
                                     const std::string& where)
{
  const std::size_t v =
      std::max_element(spheres.radius.begin(), spheres.radius.end()) -
      spheres.radius.begin();
  const Point p = node(lumen.x, v);
  std::ostringstream s;
  s << std::setprecision(4) << where
    << ": no aneurysm found (no dilation): the largest sphere inside the "
       "lumen, of radius "
    << spheres.radius[v] << " touching it at (" << p[0] << ", " << p[1] << ", "
    << p[2] << "), is not above " << ratio << " x the largest opening's radius "
    << r_ref << " (give the aneurysm ball instead)";
  throw std::runtime_error(s.str());
}

/// Add to `in` the triangles reached through neighbours whose value is
/// above `threshold`.
void grow(const std::vector<std::array<std::int64_t, 3>>& nb,
          const std::vector<double>& rho, double threshold,
          std::vector<bool>& in)
{
  std::vector<std::size_t> front;
  for (std::size_t t = 0; t < in.size(); ++t)
    if (in[t])
      front.push_back(t);
  while (!front.empty())
  {
    std::vector<std::size_t> next;
    for (auto t : front)
      for (auto u : nb[t])
        if (u >= 0 && !in[u] && rho[u] > threshold)
        {
          in[u] = true;
          next.push_back(static_cast<std::size_t>(u));
        }
    front.swap(next);
  }
}

/// The patch's measures: area, centroid, equivalent ball, largest sphere
/// outside, necks.
void measure(const LumenSurface& lumen, const InscribedSpheres& spheres,
             const std::vector<std::array<std::int64_t, 3>>& nb,
             const std::vector<bool>& in, AneurysmRegion& region)
{
  const std::size_t n = in.size();
  region.patch.assign(n, 0);
  std::vector<bool> on_patch(spheres.radius.size(), false);
  for (std::size_t t = 0; t < n; ++t)
    for (int j = 0; in[t] && j < 3; ++j)
      on_patch[lumen.triangles[3 * t + j]] = true;
  for (std::size_t v = 0; v < on_patch.size(); ++v)
    if (!on_patch[v] && spheres.radius[v] > region.outside_largest)
    {
      region.outside_largest = spheres.radius[v];
      region.outside_at = node(lumen.x, v);
    }
  for (std::size_t t = 0; t < n; ++t)
  {
    const std::int64_t* v = &lumen.triangles[3 * t];
    if (!in[t])
      continue;
    region.patch[t] = 1;
    const double a = area_of(lumen, t);
    region.area += a;
    for (int j = 0; j < 3; ++j)
    {
      for (int k = 0; k < 3; ++k)
        region.centroid[k] += a * lumen.x[3 * v[j] + k] / 3;
      if (spheres.radius[v[j]] > region.ball_radius)
      {
        region.ball_radius = spheres.radius[v[j]];
        region.ball_centre = spheres.centre[v[j]];
      }
    }
  }
  for (double& c : region.centroid)
    c /= region.area;
  region.necks = necks_of(lumen, nb, in);
}
} // namespace

AneurysmRegion find_aneurysm(const LumenSurface& lumen,
                             const std::vector<Opening>& openings, double ratio,
                             double grow_ratio, const std::string& where)
{
  AneurysmRegion region;
  for (const Opening& o : openings)
    region.vessel_radius = std::max(region.vessel_radius, o.radius);
  const double r_ref = region.vessel_radius;
  // Spheres are capped at 4 vessel radii: larger is as clearly a dilation.
  const InscribedSpheres spheres = inscribed_spheres(lumen, 4 * r_ref);
  const std::vector<double> rho = smoothed_by_triangle(lumen, spheres.radius);
  const auto nb = triangle_neighbours(lumen);
  std::vector<bool> in(rho.size());
  for (std::size_t t = 0; t < rho.size(); ++t)
    in[t] = rho[t] > ratio * r_ref;
  if (std::none_of(in.begin(), in.end(), [](bool b) { return b; }))
    refuse_no_dilation(lumen, spheres, ratio, r_ref, where);
  keep_largest(lumen, nb, in);
  grow(nb, rho, grow_ratio * r_ref, in); // down the dome to the neck
  close_patch(lumen, nb, in);
  measure(lumen, spheres, nb, in, region);
  return region;
}

std::function<bool(const Point&)> nearer_to_patch(const LumenSurface& lumen)
{
  struct Centroids
  {
    std::vector<double> x;
    std::vector<std::int32_t> patch;
    std::unique_ptr<NearestPoint> nearest;
  };
  auto c = std::make_shared<Centroids>();
  const std::size_t n = lumen.triangles.size() / 3;
  c->x.resize(3 * n);
  double edge = 0;
  for (std::size_t t = 0; t < n; ++t)
  {
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        c->x[3 * t + k] += lumen.x[3 * lumen.triangles[3 * t + j] + k] / 3;
    edge += std::sqrt(area_of(lumen, t));
  }
  c->patch = lumen.patch;
  c->nearest = std::make_unique<NearestPoint>(c->x, 2 * edge / n);
  return [c](const Point& p) { return c->patch[(*c->nearest)(p).first] == 1; };
}

std::string describe(const AneurysmRegion& r, const std::string& unit)
{
  std::ostringstream s;
  s << std::fixed << std::setprecision(3);
  auto point = [&](const Point& p)
  { s << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")"; };
  s << "aneurysm found: lumen area " << r.area << " " << unit
    << "^2, centroid ";
  point(r.centroid);
  s << "; equivalent ball centre ";
  point(r.ball_centre);
  s << " radius " << r.ball_radius << " (vessel radius " << r.vessel_radius
    << "); largest sphere outside " << r.outside_largest << " at ";
  point(r.outside_at);
  s << "\n";
  for (const Neck& neck : r.necks)
  {
    s << "  neck: length " << neck.length << " " << unit << ", centre ";
    point(neck.centre);
    s << ", equivalent radius " << neck.radius << "\n";
  }
  return s.str();
}
} // namespace anxfsi::meshing
