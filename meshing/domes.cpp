// STL dome input/output and the synthetic dome family.
#include "meshing/domes.h"
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <gmsh.h>
#include <map>
#include <sstream>
#include <stdexcept>

namespace anxfsi::meshing
{
namespace
{
// Triangles as 9 coordinates each -> shared vertices.
LumenSurface merge_vertices(const std::vector<double>& soup, double tol)
{
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (std::size_t i = 0; i < soup.size(); ++i)
  {
    lo[i % 3] = std::min(lo[i % 3], soup[i]);
    hi[i % 3] = std::max(hi[i % 3], soup[i]);
  }
  const double diag = std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  const double cell = std::max(tol * diag, 1e-300);
  LumenSurface s;
  std::map<std::array<long long, 3>, std::int64_t> index;
  for (std::size_t v = 0; v < soup.size() / 3; ++v)
  {
    std::array<long long, 3> key;
    for (int k = 0; k < 3; ++k)
      key[k] = std::llround(soup[3 * v + k] / cell);
    auto [it, inserted] = index.emplace(key, s.x.size() / 3);
    if (inserted)
      s.x.insert(s.x.end(), soup.begin() + 3 * v, soup.begin() + 3 * v + 3);
    s.triangles.push_back(it->second);
  }
  return s;
}

// A unit sphere: the icosahedron, each face split into 4 `levels` times.
LumenSurface icosphere(int levels)
{
  const double t = (1 + std::sqrt(5.0)) / 2;
  LumenSurface s;
  s.x = {-1, t,  0,  1, t, 0,  -1, -t, 0,  1, -t, 0, 0,  -1, t,  0,  1, t,
         0,  -1, -t, 0, 1, -t, t,  0,  -1, t, 0,  1, -t, 0,  -1, -t, 0, 1};
  s.triangles = {0, 11, 5, 0, 5,  1,  0,  1,  7,  0,  7, 10, 0, 10, 11,
                 1, 5,  9, 5, 11, 4,  11, 10, 2,  10, 7, 6,  7, 1,  8,
                 3, 9,  4, 3, 4,  2,  3,  2,  6,  3,  6, 8,  3, 8,  9,
                 4, 9,  5, 2, 4,  11, 6,  2,  10, 8,  6, 7,  9, 8,  1};
  auto normalise = [&](std::int64_t v)
  {
    const double n = std::hypot(s.x[3 * v], s.x[3 * v + 1], s.x[3 * v + 2]);
    for (int k = 0; k < 3; ++k)
      s.x[3 * v + k] /= n;
  };
  for (std::int64_t v = 0; v < 12; ++v)
    normalise(v);
  for (int level = 0; level < levels; ++level)
  {
    std::map<std::pair<std::int64_t, std::int64_t>, std::int64_t> midpoint;
    auto mid = [&](std::int64_t a, std::int64_t b)
    {
      auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = midpoint.find(key);
      if (it != midpoint.end())
        return it->second;
      const std::int64_t m = s.x.size() / 3;
      for (int k = 0; k < 3; ++k)
        s.x.push_back(0.5 * (s.x[3 * a + k] + s.x[3 * b + k]));
      normalise(m);
      midpoint.emplace(key, m);
      return m;
    };
    std::vector<std::int64_t> refined;
    for (std::size_t f = 0; f < s.triangles.size() / 3; ++f)
    {
      const auto a = s.triangles[3 * f], b = s.triangles[3 * f + 1],
                 c = s.triangles[3 * f + 2];
      const auto ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      refined.insert(refined.end(),
                     {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
    }
    s.triangles = std::move(refined);
  }
  return s;
}
} // namespace

LumenSurface read_stl(const std::filesystem::path& file, double merge_tolerance)
{
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw std::runtime_error(file.string() + ": cannot open STL file");
  std::string bytes((std::istreambuf_iterator<char>(in)),
                    std::istreambuf_iterator<char>());
  std::vector<double> soup;
  std::uint32_t count = 0;
  if (bytes.size() >= 84)
    std::memcpy(&count, bytes.data() + 80, 4);
  if (bytes.size() >= 84 && bytes.size() == 84 + 50 * std::size_t(count))
  {
    for (std::size_t f = 0; f < count; ++f)
    {
      const char* p = bytes.data() + 84 + 50 * f + 12; // skip the normal
      for (int k = 0; k < 9; ++k)
      {
        float value;
        std::memcpy(&value, p + 4 * k, 4);
        soup.push_back(value);
      }
    }
  }
  else
  {
    std::istringstream text(bytes);
    std::string word;
    while (text >> word)
    {
      if (word != "vertex")
        continue;
      double v[3];
      if (!(text >> v[0] >> v[1] >> v[2]))
        throw std::runtime_error(file.string() + ": malformed STL vertex");
      soup.insert(soup.end(), v, v + 3);
    }
    if (soup.size() % 9 != 0)
      throw std::runtime_error(file.string() +
                               ": STL facets must have 3 vertices");
  }
  if (soup.empty())
    throw std::runtime_error(file.string() + ": STL file has no triangles");
  return merge_vertices(soup, merge_tolerance);
}

void write_stl(const LumenSurface& surface, const std::filesystem::path& file,
               const std::string& name)
{
  std::ofstream out(file);
  if (!out)
    throw std::runtime_error(file.string() + ": cannot write STL file");
  out.precision(9);
  out << "solid " << name << "\n";
  for (std::size_t f = 0; f < surface.triangles.size() / 3; ++f)
  {
    Point p[3];
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        p[j][k] = surface.x[3 * surface.triangles[3 * f + j] + k];
    Point n{(p[1][1] - p[0][1]) * (p[2][2] - p[0][2]) -
                (p[1][2] - p[0][2]) * (p[2][1] - p[0][1]),
            (p[1][2] - p[0][2]) * (p[2][0] - p[0][0]) -
                (p[1][0] - p[0][0]) * (p[2][2] - p[0][2]),
            (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) -
                (p[1][1] - p[0][1]) * (p[2][0] - p[0][0])};
    const double len = std::hypot(n[0], n[1], n[2]);
    out << " facet normal " << n[0] / len << " " << n[1] / len << " "
        << n[2] / len << "\n  outer loop\n";
    for (auto& q : p)
      out << "   vertex " << q[0] << " " << q[1] << " " << q[2] << "\n";
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid " << name << "\n";
}

int add_occ_solid_from_stl(const std::filesystem::path& file)
{
  const LumenSurface s = read_stl(file);
  const std::size_t num_triangles = s.triangles.size() / 3;
  std::map<std::pair<std::int64_t, std::int64_t>, int> edge_uses;
  for (std::size_t f = 0; f < num_triangles; ++f)
    for (int k = 0; k < 3; ++k)
    {
      auto a = s.triangles[3 * f + k], b = s.triangles[3 * f + (k + 1) % 3];
      if (a == b)
        throw std::runtime_error(file.string() + ": degenerate STL triangle");
      ++edge_uses[{std::min(a, b), std::max(a, b)}];
    }
  for (auto& [edge, uses] : edge_uses)
    if (uses != 2)
      throw std::runtime_error(file.string() +
                               ": STL surface is not closed (an edge is"
                               " used by " +
                               std::to_string(uses) + " triangles)");

  std::vector<int> points;
  for (std::size_t v = 0; v < s.x.size() / 3; ++v)
    points.push_back(
        gmsh::model::occ::addPoint(s.x[3 * v], s.x[3 * v + 1], s.x[3 * v + 2]));
  std::map<std::pair<std::int64_t, std::int64_t>, int> lines;
  for (auto& [edge, uses] : edge_uses)
    lines[edge] =
        gmsh::model::occ::addLine(points[edge.first], points[edge.second]);
  std::vector<int> faces;
  for (std::size_t f = 0; f < num_triangles; ++f)
  {
    std::vector<int> loop;
    for (int k = 0; k < 3; ++k)
    {
      auto a = s.triangles[3 * f + k], b = s.triangles[3 * f + (k + 1) % 3];
      const int line = lines.at({std::min(a, b), std::max(a, b)});
      loop.push_back(a < b ? line : -line);
    }
    faces.push_back(gmsh::model::occ::addPlaneSurface(
        {gmsh::model::occ::addCurveLoop(loop)}));
  }
  return gmsh::model::occ::addVolume({gmsh::model::occ::addSurfaceLoop(faces)});
}

std::string dome_name(DomeShape shape)
{
  switch (shape)
  {
  case DomeShape::ellipsoid:
    return "ellipsoid";
  case DomeShape::tilted:
    return "tilted";
  case DomeShape::bleb:
    return "bleb";
  }
  return "?";
}

LumenSurface synthetic_dome(DomeShape shape, int subdivisions)
{
  LumenSurface s = icosphere(subdivisions);
  // Every dome's lowest point is near (0, 4.7, 0), 0.4 above the torus
  // centreline and 1.0 below the lumen's top: like the benchmark sphere
  // (lowest point 4.8) it cuts the tube's upper wall in one closed neck.
  for (std::size_t v = 0; v < s.x.size() / 3; ++v)
  {
    double* p = &s.x[3 * v];
    const Point u{p[0], p[1], p[2]};
    switch (shape)
    {
    case DomeShape::ellipsoid:
    {
      // Semi-axes 1.9 x 2.6 x 1.9: taller and narrower than the sphere.
      p[0] = 1.9 * u[0];
      p[1] = 7.3 + 2.6 * u[1];
      p[2] = 1.9 * u[2];
      break;
    }
    case DomeShape::tilted:
    {
      // The same kind of ellipsoid, axis rotated 30 degrees about z
      // towards -x around its lowest point.
      const double a = M_PI / 6, c = std::cos(a), sn = std::sin(a);
      const double lx = 1.8 * u[0], ly = 2.6 * u[1], lz = 1.8 * u[2];
      p[0] = c * lx - sn * ly - 2.6 * sn;
      p[1] = sn * lx + c * ly + 4.7 + 2.6 * c;
      p[2] = lz;
      break;
    }
    case DomeShape::bleb:
    {
      // Radius 2.2 plus a Gaussian bump (height 0.8, angular width 0.35
      // rad) towards a direction up and sideways: a daughter bleb.
      const Point b{0.45, 0.85, 0.27};
      const double bn = std::hypot(b[0], b[1], b[2]);
      const double cosine = (u[0] * b[0] + u[1] * b[1] + u[2] * b[2]) / bn;
      const double angle = std::acos(std::clamp(cosine, -1.0, 1.0));
      const double r = 2.2 + 0.8 * std::exp(-std::pow(angle / 0.35, 2));
      p[0] = r * u[0];
      p[1] = 7.0 + r * u[1];
      p[2] = r * u[2];
      break;
    }
    }
  }
  return s;
}

std::vector<std::filesystem::path>
write_synthetic_domes(const std::filesystem::path& directory, int subdivisions)
{
  std::filesystem::create_directories(directory);
  std::vector<std::filesystem::path> files;
  for (auto shape : {DomeShape::ellipsoid, DomeShape::tilted, DomeShape::bleb})
  {
    files.push_back(directory / (dome_name(shape) + ".stl"));
    write_stl(synthetic_dome(shape, subdivisions), files.back(),
              dome_name(shape));
  }
  return files;
}
} // namespace anxfsi::meshing
