// Merging, deduplicating and orienting a triangle soup.
#include "meshing/surface_clean.h"
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace anxfsi::meshing
{
namespace
{
/// Merge nodes on a grid of spacing `tol`: new node of each old one.
std::vector<std::int64_t> merge_nodes(const std::vector<double>& x, double tol,
                                      std::vector<double>& merged)
{
  std::map<std::array<std::int64_t, 3>, std::int64_t> index;
  std::vector<std::int64_t> of(x.size() / 3);
  for (std::size_t i = 0; i < of.size(); ++i)
  {
    std::array<std::int64_t, 3> key;
    for (int k = 0; k < 3; ++k)
      key[k] = std::llround(x[3 * i + k] / tol);
    auto [it, added] =
        index.emplace(key, static_cast<std::int64_t>(merged.size() / 3));
    if (added)
      merged.insert(merged.end(), &x[3 * i], &x[3 * i] + 3);
    of[i] = it->second;
  }
  return of;
}

std::string at(const std::vector<double>& x, std::int64_t a, std::int64_t b)
{
  std::ostringstream s;
  s.precision(5);
  s << "(" << 0.5 * (x[3 * a] + x[3 * b]) << ", "
    << 0.5 * (x[3 * a + 1] + x[3 * b + 1]) << ", "
    << 0.5 * (x[3 * a + 2] + x[3 * b + 2]) << ")";
  return s.str();
}

/// Refuse edges of more than two faces, naming where the first one is.
void check_manifold_edges(const LumenSurface& s, const std::string& where)
{
  std::map<std::pair<std::int64_t, std::int64_t>, int> uses;
  for (std::size_t t = 0; t < s.triangles.size() / 3; ++t)
    for (int k = 0; k < 3; ++k)
    {
      auto a = s.triangles[3 * t + k], b = s.triangles[3 * t + (k + 1) % 3];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  for (auto& [e, n] : uses)
    if (n > 2)
      throw std::runtime_error(where + ": non-manifold surface: the edge at " +
                               at(s.x, e.first, e.second) + " is shared by " +
                               std::to_string(n) + " faces");
}

} // namespace

LumenSurface keep_triangles(const LumenSurface& s,
                            const std::vector<char>& keep)
{
  LumenSurface out;
  std::vector<std::int64_t> index(s.x.size() / 3, -1);
  for (std::size_t t = 0; t < keep.size(); ++t)
  {
    if (!keep[t])
      continue;
    for (int k = 0; k < 3; ++k)
    {
      auto& i = index[s.triangles[3 * t + k]];
      if (i < 0)
      {
        i = static_cast<std::int64_t>(out.x.size() / 3);
        out.x.insert(out.x.end(), &s.x[3 * s.triangles[3 * t + k]],
                     &s.x[3 * s.triangles[3 * t + k]] + 3);
      }
      out.triangles.push_back(i);
    }
    out.patch.push_back(s.patch[t]);
  }
  return out;
}

LumenSurface clean_surface(const SurfaceFile& raw, const std::string& where,
                           CleaningReport& report)
{
  report.input_nodes = static_cast<std::int64_t>(raw.x.size() / 3);
  report.input_triangles = static_cast<std::int64_t>(raw.triangles.size() / 3);
  report.polygons_split = raw.polygons_split;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (std::size_t i = 0; i < raw.x.size(); ++i)
  {
    lo[i % 3] = std::min(lo[i % 3], raw.x[i]);
    hi[i % 3] = std::max(hi[i % 3], raw.x[i]);
  }
  const double diagonal =
      std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  if (!(diagonal > 0) || !std::isfinite(diagonal))
    throw std::runtime_error(where + ": the surface has no extent");

  LumenSurface s;
  const std::vector<std::int64_t> of = merge_nodes(raw.x, 1e-7 * diagonal, s.x);
  report.merged_nodes = report.input_nodes - s.x.size() / 3;
  std::set<std::array<std::int64_t, 3>> seen;
  for (std::size_t t = 0; t < raw.triangles.size() / 3; ++t)
  {
    std::array<std::int64_t, 3> v{of[raw.triangles[3 * t]],
                                  of[raw.triangles[3 * t + 1]],
                                  of[raw.triangles[3 * t + 2]]};
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2])
    {
      ++report.degenerate;
      continue;
    }
    auto key = v;
    std::sort(key.begin(), key.end());
    if (!seen.insert(key).second)
    {
      ++report.duplicates;
      continue;
    }
    s.triangles.insert(s.triangles.end(), v.begin(), v.end());
    s.patch.push_back(raw.solid[t]);
  }
  if (s.triangles.empty())
    throw std::runtime_error(where + ": no faces left after cleaning");
  check_manifold_edges(s, where);
  Components components;
  try
  {
    components = orient_coherently(s.triangles);
  }
  catch (const std::runtime_error&)
  {
    throw std::runtime_error(where + ": the surface is not orientable");
  }
  // The largest piece is the vessel; others are segmentation debris.
  std::vector<std::int64_t> size(components.count, 0);
  for (auto c : components.of_triangle)
    ++size[c];
  const auto largest = static_cast<std::size_t>(
      std::max_element(size.begin(), size.end()) - size.begin());
  std::vector<char> keep(size_t(s.triangles.size() / 3));
  for (std::size_t t = 0; t < keep.size(); ++t)
    keep[t] = components.of_triangle[t] == largest;
  report.dropped_components = static_cast<std::int64_t>(components.count) - 1;
  report.dropped_triangles =
      static_cast<std::int64_t>(keep.size()) - size[largest];
  return keep_triangles(s, keep); // also drops nodes no face uses
}
} // namespace anxfsi::meshing
