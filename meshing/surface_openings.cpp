// Boundary loops, disc fits, names and caps of a vessel surface's openings.
#include "meshing/surface_openings.h"
#include "anxfsi/core/tet_geometry.h"
#include "meshing/surface_clean.h"
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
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

/// Centre, normal and area of the fan cap of `rim` (wall edge direction:
/// the cap runs the other way, so its normal points out of the lumen when
/// the wall's does).
void fit_disc(const LumenSurface& wall, Opening& o)
{
  Point c0{0, 0, 0};
  for (auto v : o.rim)
    for (int k = 0; k < 3; ++k)
      c0[k] += node(wall.x, v)[k] / o.rim.size();
  std::vector<Point> area_vector, centroid;
  Point total{0, 0, 0};
  for (std::size_t i = 0; i < o.rim.size(); ++i)
  {
    const Point a = node(wall.x, o.rim[i]),
                b = node(wall.x, o.rim[(i + 1) % o.rim.size()]);
    Point n = cross(sub(b, c0), sub(a, c0));
    for (int k = 0; k < 3; ++k)
      n[k] *= 0.5;
    area_vector.push_back(n);
    centroid.push_back({(c0[0] + a[0] + b[0]) / 3, (c0[1] + a[1] + b[1]) / 3,
                        (c0[2] + a[2] + b[2]) / 3});
    for (int k = 0; k < 3; ++k)
      total[k] += n[k];
  }
  const double length = norm(total);
  for (int k = 0; k < 3; ++k)
    o.normal[k] = total[k] / length;
  o.area = 0;
  o.centre = {0, 0, 0};
  for (std::size_t i = 0; i < area_vector.size(); ++i)
  {
    const double a = dot(area_vector[i], o.normal);
    o.area += a;
    for (int k = 0; k < 3; ++k)
      o.centre[k] += a * centroid[i][k];
  }
  for (int k = 0; k < 3; ++k)
    o.centre[k] /= o.area;
  o.radius = std::sqrt(o.area / M_PI);
  o.off_plane = 0;
  for (auto v : o.rim)
    o.off_plane = std::max(
        o.off_plane, std::abs(dot(sub(node(wall.x, v), o.centre), o.normal)));
}

/// Inlet first, then the outlets by decreasing radius (ties by centre).
void name_openings(std::vector<Opening>& openings,
                   const std::optional<Point>& inlet_near)
{
  auto distance = [](const Point& a, const Point& b)
  { return norm(sub(a, b)); };
  auto named_inlet = [](const Opening& o)
  { return o.solid_name.rfind("inlet", 0) == 0; };
  auto better = [&](const Opening& o, const Opening& best)
  {
    if (inlet_near)
      return distance(o.centre, *inlet_near) <
             distance(best.centre, *inlet_near);
    if (named_inlet(o) != named_inlet(best))
      return named_inlet(o);
    return o.radius > best.radius;
  };
  std::size_t inlet = 0;
  for (std::size_t i = 1; i < openings.size(); ++i)
    if (better(openings[i], openings[inlet]))
      inlet = i;
  std::swap(openings[0], openings[inlet]);
  std::sort(openings.begin() + 1, openings.end(),
            [](const Opening& a, const Opening& b)
            {
              if (std::abs(a.radius - b.radius) >
                  1e-9 * std::max(a.radius, b.radius))
                return a.radius > b.radius;
              return a.centre < b.centre;
            });
  openings[0].name = "inlet";
  for (std::size_t i = 1; i < openings.size(); ++i)
    openings[i].name = "outlet_" + std::to_string(i);
}
} // namespace

std::string point_text(const Point& p, int precision)
{
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << "(" << p[0] << ", " << p[1]
    << ", " << p[2] << ")";
  return s.str();
}

std::vector<std::vector<std::int64_t>> boundary_loops(const LumenSurface& wall,
                                                      const std::string& where)
{
  std::map<std::pair<std::int64_t, std::int64_t>, int> uses;
  const auto& tri = wall.triangles;
  for (std::size_t t = 0; t < tri.size() / 3; ++t)
    for (int k = 0; k < 3; ++k)
    {
      auto a = tri[3 * t + k], b = tri[3 * t + (k + 1) % 3];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  std::map<std::int64_t, std::int64_t> next;
  for (std::size_t t = 0; t < tri.size() / 3; ++t)
    for (int k = 0; k < 3; ++k)
    {
      auto a = tri[3 * t + k], b = tri[3 * t + (k + 1) % 3];
      if (uses[{std::min(a, b), std::max(a, b)}] != 1)
        continue;
      if (!next.emplace(a, b).second)
        throw std::runtime_error(
            where + ": non-manifold surface: two openings touch at " +
            point_text(node(wall.x, a), 3));
    }
  std::vector<std::vector<std::int64_t>> loops;
  while (!next.empty())
  {
    std::vector<std::int64_t> loop{next.begin()->first};
    for (;;)
    {
      auto it = next.find(loop.back());
      if (it == next.end())
        throw std::runtime_error(where +
                                 ": an open boundary that is not a "
                                 "closed loop near " +
                                 point_text(node(wall.x, loop.back()), 3));
      const std::int64_t b = it->second;
      next.erase(it);
      if (b == loop.front())
        break;
      loop.push_back(b);
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

std::vector<CapSolid>
remove_cap_solids(LumenSurface& wall,
                  const std::vector<std::string>& solid_names)
{
  std::map<std::int32_t, std::int64_t> faces;
  for (auto p : wall.patch)
    ++faces[p];
  if (faces.size() < 2)
    return {};
  std::int32_t wall_patch = faces.begin()->first;
  for (auto [p, n] : faces)
    if (n > faces[wall_patch])
      wall_patch = p;
  for (auto [p, n] : faces)
    if (static_cast<std::size_t>(p) < solid_names.size() &&
        solid_names[p] == "wall")
      wall_patch = p;
  std::vector<CapSolid> caps;
  std::vector<char> keep(wall.patch.size());
  for (auto [p, n] : faces)
  {
    if (p == wall_patch)
      continue;
    CapSolid cap{
        static_cast<std::size_t>(p) < solid_names.size() ? solid_names[p] : "",
        {0, 0, 0}};
    for (std::size_t t = 0; t < keep.size(); ++t)
      if (wall.patch[t] == p)
        for (int j = 0; j < 3; ++j)
          for (int k = 0; k < 3; ++k)
            cap.centre[k] += node(wall.x, wall.triangles[3 * t + j])[k] /
                             (3.0 * static_cast<double>(n));
    caps.push_back(cap);
  }
  for (std::size_t t = 0; t < keep.size(); ++t)
    keep[t] = wall.patch[t] == wall_patch;
  wall = keep_triangles(wall, keep);
  std::fill(wall.patch.begin(), wall.patch.end(), 0);
  return caps;
}

std::vector<Opening> find_openings(LumenSurface& wall, const std::string& where,
                                   const std::optional<Point>& inlet_near,
                                   const std::vector<CapSolid>& caps)
{
  const auto loops = boundary_loops(wall, where);
  if (loops.empty())
    throw std::runtime_error(
        where + ": no openings: the surface is closed (give the open wall, "
                "or an STL whose caps are solids of their own)");
  if (loops.size() == 1)
    throw std::runtime_error(where + ": only one opening: a vessel needs an "
                                     "inlet and at least one outlet");
  std::vector<Opening> openings(loops.size());
  for (std::size_t i = 0; i < loops.size(); ++i)
  {
    openings[i].rim = loops[i];
    fit_disc(wall, openings[i]);
  }
  if (enclosed_volume(capped_surface(wall, openings)) < 0)
  {
    auto& tri = wall.triangles;
    for (std::size_t t = 0; t < tri.size() / 3; ++t)
      std::swap(tri[3 * t + 1], tri[3 * t + 2]);
    for (Opening& o : openings)
    {
      std::reverse(o.rim.begin(), o.rim.end());
      fit_disc(wall, o);
    }
  }
  for (const CapSolid& cap : caps)
  {
    auto nearest = std::min_element(openings.begin(), openings.end(),
                                    [&](const Opening& a, const Opening& b) {
                                      return norm(sub(a.centre, cap.centre)) <
                                             norm(sub(b.centre, cap.centre));
                                    });
    nearest->solid_name = cap.name;
  }
  name_openings(openings, inlet_near);
  return openings;
}

void flatten_openings(LumenSurface& wall, std::vector<Opening>& openings,
                      double tolerance, const std::string& where)
{
  for (Opening& o : openings)
  {
    if (o.off_plane > tolerance * o.radius)
    {
      std::ostringstream s;
      s << where << ": opening " << o.name << " at " << point_text(o.centre)
        << " is not planar: its rim lies up to " << std::setprecision(3)
        << o.off_plane << " from its fitted plane, "
        << 100 * o.off_plane / o.radius << " % of its radius (at most "
        << 100 * tolerance << " %)";
      throw std::runtime_error(s.str());
    }
    for (auto v : o.rim)
    {
      const double d = dot(sub(node(wall.x, v), o.centre), o.normal);
      for (int k = 0; k < 3; ++k)
        wall.x[3 * v + k] -= d * o.normal[k];
    }
    o.off_plane = 0;
  }
}

void add_flow_extensions(LumenSurface& wall, std::vector<Opening>& openings,
                         double length)
{
  if (!(length > 0))
    return;
  for (Opening& o : openings)
  {
    const std::size_t n = o.rim.size();
    double perimeter = 0;
    for (std::size_t i = 0; i < n; ++i)
      perimeter +=
          norm(sub(node(wall.x, o.rim[(i + 1) % n]), node(wall.x, o.rim[i])));
    const double l = length * o.radius;
    const int rings =
        std::max(1, static_cast<int>(std::lround(l / (perimeter / n))));
    std::vector<std::int64_t> ring = o.rim;
    for (int k = 1; k <= rings; ++k)
    {
      std::vector<std::int64_t> next(n);
      for (std::size_t i = 0; i < n; ++i)
      {
        next[i] = static_cast<std::int64_t>(wall.x.size() / 3);
        const Point p = node(wall.x, o.rim[i]);
        for (int c = 0; c < 3; ++c)
          wall.x.push_back(p[c] + l * k / rings * o.normal[c]);
      }
      // The wall's boundary edge a -> b is met by b -> a.
      for (std::size_t i = 0; i < n; ++i)
      {
        const std::int64_t a = ring[i], b = ring[(i + 1) % n], a1 = next[i],
                           b1 = next[(i + 1) % n];
        wall.triangles.insert(wall.triangles.end(), {b, a, a1, b, a1, b1});
        if (!wall.patch.empty())
          wall.patch.insert(wall.patch.end(), {0, 0});
      }
      ring = next;
    }
    o.rim = ring;
    fit_disc(wall, o);
  }
}

LumenSurface capped_surface(const LumenSurface& wall,
                            const std::vector<Opening>& openings)
{
  LumenSurface closed = wall;
  closed.patch.assign(wall.triangles.size() / 3, 0);
  for (std::size_t k = 0; k < openings.size(); ++k)
  {
    const Opening& o = openings[k];
    const auto c = static_cast<std::int64_t>(closed.x.size() / 3);
    closed.x.insert(closed.x.end(), o.centre.begin(), o.centre.end());
    for (std::size_t i = 0; i < o.rim.size(); ++i)
    {
      closed.triangles.insert(closed.triangles.end(),
                              {c, o.rim[(i + 1) % o.rim.size()], o.rim[i]});
      closed.patch.push_back(static_cast<std::int32_t>(k + 1));
    }
  }
  return closed;
}

double enclosed_volume(const LumenSurface& closed)
{
  double volume = 0;
  for (std::size_t t = 0; t < closed.triangles.size() / 3; ++t)
  {
    const Point a = node(closed.x, closed.triangles[3 * t]),
                b = node(closed.x, closed.triangles[3 * t + 1]),
                c = node(closed.x, closed.triangles[3 * t + 2]);
    volume += dot(a, cross(b, c)) / 6;
  }
  return volume;
}

double surface_area(const LumenSurface& surface, int patch)
{
  double area = 0;
  for (std::size_t t = 0; t < surface.triangles.size() / 3; ++t)
    if (patch < 0 || surface.patch.at(t) == patch)
      area += geometry::triangle_area(
          node(surface.x, surface.triangles[3 * t]),
          node(surface.x, surface.triangles[3 * t + 1]),
          node(surface.x, surface.triangles[3 * t + 2]));
  return area;
}

std::string openings_table(const std::vector<Opening>& openings,
                           const std::string& unit)
{
  std::ostringstream s;
  s << "| opening | centre [" << unit << "] | normal (out) | radius [" << unit
    << "] | area [" << unit << "^2] | rim off-plane [" << unit
    << "] | rim nodes |\n|---|---|---|---|---|---|---|\n";
  for (const Opening& o : openings)
    s << "| " << o.name
      << (o.solid_name.empty() ? "" : " (solid " + o.solid_name + ")") << " | "
      << point_text(o.centre) << " | " << point_text(o.normal, 3) << " | "
      << std::fixed << std::setprecision(3) << o.radius << " | " << o.area
      << " | " << o.off_plane << " | " << o.rim.size() << " |\n";
  return s.str();
}
} // namespace anxfsi::meshing
