// Boundary-layer extrusion of a lumen wall with gmsh, and the conversion of
// the result into a tagged TetMesh.
#include "meshing/layered_mesh.h"
#include "anxfsi/core/tags.h"
#include "anxfsi/core/tet_geometry.h"
#include "meshing/core_fill.h"
#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <deque>
#include <gmsh.h>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace anxfsi::meshing
{
namespace
{
using geometry::cross;
using geometry::dot;
using geometry::node;
using geometry::sub;
double signed_volume(const std::vector<double>& x, const std::int64_t* c)
{
  const Point a = node(x, c[0]);
  return dot(sub(node(x, c[1]), a),
             cross(sub(node(x, c[2]), a), sub(node(x, c[3]), a))) /
         6.0;
}

// A tetrahedron face as its sorted nodes, with the cell it bounds.
struct Face
{
  std::array<std::int32_t, 3> nodes;
  std::int32_t cell;
};
} // namespace

std::vector<double> equal_layers(double total, int n)
{
  std::vector<double> heights;
  for (int i = 1; i <= n; ++i)
    heights.push_back(total * i / n);
  return heights;
}

std::vector<double> geometric_layers(double first, double total, double growth)
{
  if (!(first > 0) || !(total >= first) || !(growth >= 1))
  {
    throw std::runtime_error("boundary layer: need 0 < first layer <= total"
                             " and growth >= 1");
  }
  // Growth ratio g with first (1 + g + ... + g^(n-1)) = total.
  auto ratio = [&](int n)
  {
    double lo = 1e-3, hi = 10;
    for (int it = 0; it < 200; ++it)
    {
      const double g = 0.5 * (lo + hi);
      double sum = 0, term = 1;
      for (int i = 0; i < n; ++i, term *= g)
        sum += term;
      (sum * first < total ? lo : hi) = g;
    }
    return 0.5 * (lo + hi);
  };
  int best_n = 1;
  double best_g = ratio(1);
  for (int n = 2; n <= 60; ++n)
  {
    const double g = ratio(n);
    if (std::abs(g - growth) < std::abs(best_g - growth))
    {
      best_n = n;
      best_g = g;
    }
  }
  std::vector<double> heights;
  double h = first, sum = 0;
  for (int i = 0; i < best_n; ++i, h *= best_g)
    heights.push_back(sum += h);
  heights.back() = total; // remove the bisection's last rounding
  return heights;
}

LumenSurface lumen_surface_from_model(const std::vector<int>& surface_tags,
                                      const std::vector<int>& patches)
{
  if (!patches.empty() && patches.size() != surface_tags.size())
    throw std::runtime_error("lumen_surface_from_model: one patch per surface");
  LumenSurface wall;
  std::unordered_map<std::size_t, std::int64_t> index;
  for (std::size_t i_surface = 0; i_surface < surface_tags.size(); ++i_surface)
  {
    const int s = surface_tags[i_surface];
    std::vector<std::size_t> node_tags;
    std::vector<double> coords, parametric;
    gmsh::model::mesh::getNodes(node_tags, coords, parametric, 2, s, true,
                                false);
    for (std::size_t i = 0; i < node_tags.size(); ++i)
    {
      if (index.emplace(node_tags[i], wall.x.size() / 3).second)
        wall.x.insert(wall.x.end(), coords.begin() + 3 * i,
                      coords.begin() + 3 * i + 3);
    }
    std::vector<std::size_t> element_tags, element_nodes;
    gmsh::model::mesh::getElementsByType(2, element_tags, element_nodes, s);
    for (std::size_t t : element_nodes)
      wall.triangles.push_back(index.at(t));
    if (!patches.empty())
      wall.patch.insert(wall.patch.end(), element_nodes.size() / 3,
                        patches[i_surface]);
  }
  return wall;
}

void canonical_order(LumenSurface& surface)
{
  const std::size_t num_nodes = surface.x.size() / 3;
  for (double& c : surface.x)
    c += 0.0; // -0 -> +0, so that equal coordinates compare and hash equal
  std::vector<std::int64_t> by_position(num_nodes);
  for (std::size_t i = 0; i < num_nodes; ++i)
    by_position[i] = i;
  std::sort(by_position.begin(), by_position.end(),
            [&](std::int64_t a, std::int64_t b)
            { return node(surface.x, a) < node(surface.x, b); });
  for (std::size_t i = 1; i < num_nodes; ++i)
    if (node(surface.x, by_position[i]) == node(surface.x, by_position[i - 1]))
      throw std::runtime_error("surface has two nodes at one point");
  std::vector<std::int64_t> rank(num_nodes);
  for (std::size_t i = 0; i < num_nodes; ++i)
    rank[by_position[i]] = i;

  // The open boundaries come first, each loop in sequence along its
  // triangles from its first node by position, the loops in the order of
  // those nodes; then the other nodes by position. gmsh's boundary-layer
  // extrusion copies a rim's nodes in their numbering order and joins them
  // in that order, so a rim numbered out of sequence folds (its inner copy
  // crosses itself: "Unable to recover the edge" on a section).
  std::set<std::pair<std::int64_t, std::int64_t>> edges;
  for (std::size_t t = 0; t < surface.triangles.size() / 3; ++t)
    for (int k = 0; k < 3; ++k)
      edges.insert({rank[surface.triangles[3 * t + k]],
                    rank[surface.triangles[3 * t + (k + 1) % 3]]});
  std::map<std::int64_t, std::int64_t> next; // along the open boundaries
  for (auto [a, b] : edges)
    if (!edges.count({b, a}) && !next.emplace(a, b).second)
      throw std::runtime_error("surface boundary is not a set of simple "
                               "loops (two open edges leave one node)");
  std::vector<std::int64_t> order; // ranks, in their new numbering order
  std::vector<char> placed(num_nodes, 0);
  for (auto [start, unused] : next) // by rank: each loop from its first node
  {
    for (std::int64_t v = start; !placed[v]; v = next.at(v))
    {
      placed[v] = 1;
      order.push_back(v);
    }
  }
  for (std::size_t r = 0; r < num_nodes; ++r)
    if (!placed[r])
      order.push_back(r);

  std::vector<std::int64_t> new_index(num_nodes);
  std::vector<double> x(surface.x.size());
  for (std::size_t i = 0; i < num_nodes; ++i)
  {
    const std::int64_t old = by_position[order[i]];
    new_index[old] = i;
    std::copy_n(surface.x.begin() + 3 * old, 3, x.begin() + 3 * i);
  }
  // Each triangle with its patch as a fourth entry (0 without patches).
  std::vector<std::array<std::int64_t, 4>> triangles(surface.triangles.size() /
                                                     3);
  for (std::size_t t = 0; t < triangles.size(); ++t)
  {
    auto& tri = triangles[t];
    for (int k = 0; k < 3; ++k)
      tri[k] = new_index[surface.triangles[3 * t + k]];
    std::rotate(tri.begin(), std::min_element(tri.begin(), tri.begin() + 3),
                tri.begin() + 3);
    tri[3] = surface.patch.empty() ? 0 : surface.patch[t];
  }
  std::sort(triangles.begin(), triangles.end());
  surface.x = std::move(x);
  surface.triangles.clear();
  for (std::size_t t = 0; t < triangles.size(); ++t)
  {
    surface.triangles.insert(surface.triangles.end(), triangles[t].begin(),
                             triangles[t].begin() + 3);
    if (!surface.patch.empty())
      surface.patch[t] = static_cast<std::int32_t>(triangles[t][3]);
  }
}

Components orient_coherently(std::vector<std::int64_t>& tri)
{
  const std::size_t num_triangles = tri.size() / 3;
  // Edge -> the triangles that use it.
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<std::size_t>>
      edges;
  for (std::size_t t = 0; t < num_triangles; ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      auto a = tri[3 * t + k], b = tri[3 * t + (k + 1) % 3];
      edges[{std::min(a, b), std::max(a, b)}].push_back(t);
    }
  }
  auto has_directed_edge = [&](std::size_t t, std::int64_t a, std::int64_t b)
  {
    for (int k = 0; k < 3; ++k)
      if (tri[3 * t + k] == a && tri[3 * t + (k + 1) % 3] == b)
        return true;
    return false;
  };
  std::vector<int> state(num_triangles, 0); // 0 unseen, 1 seen
  Components components;
  components.of_triangle.resize(num_triangles);
  for (std::size_t seed = 0; seed < num_triangles; ++seed)
  {
    if (state[seed])
      continue;
    std::deque<std::size_t> queue{seed};
    state[seed] = 1;
    components.of_triangle[seed] = components.count;
    while (!queue.empty())
    {
      const std::size_t t = queue.front();
      queue.pop_front();
      for (int k = 0; k < 3; ++k)
      {
        auto a = tri[3 * t + k], b = tri[3 * t + (k + 1) % 3];
        auto& users = edges[{std::min(a, b), std::max(a, b)}];
        if (users.size() > 2)
          throw std::runtime_error("lumen surface: non-manifold edge");
        for (std::size_t u : users)
        {
          if (u == t)
            continue;
          const bool same_direction = has_directed_edge(u, a, b);
          if (state[u])
          {
            if (same_direction)
              throw std::runtime_error("lumen surface is not orientable");
            continue;
          }
          if (same_direction)
            std::swap(tri[3 * u + 1], tri[3 * u + 2]);
          state[u] = 1;
          components.of_triangle[u] = components.count;
          queue.push_back(u);
        }
      }
    }
    ++components.count;
  }
  return components;
}

namespace
{
/// The volume each component encloses, by the divergence theorem with
/// F = (x - (x.a) a) / 2, which has div F = 1 and no flux through planes
/// normal to a (the cut axis): positive when the normals point out of the
/// lumen.
std::vector<double> enclosed_volumes(const LumenSurface& wall,
                                     const Components& components,
                                     const Point& cut_axis)
{
  const auto& tri = wall.triangles;
  std::vector<double> volume(components.count, 0.0);
  for (std::size_t t = 0; t < tri.size() / 3; ++t)
  {
    const Point p0 = node(wall.x, tri[3 * t]),
                p1 = node(wall.x, tri[3 * t + 1]),
                p2 = node(wall.x, tri[3 * t + 2]);
    Point c;
    for (int k = 0; k < 3; ++k)
      c[k] = (p0[k] + p1[k] + p2[k]) / 3;
    const double ca = dot(c, cut_axis);
    Point f;
    for (int k = 0; k < 3; ++k)
      f[k] = 0.5 * (c[k] - ca * cut_axis[k]);
    volume[components.of_triangle[t]] +=
        0.5 * dot(f, cross(sub(p1, p0), sub(p2, p0)));
  }
  return volume;
}
} // namespace

void orient_outward(LumenSurface& wall, const Point& cut_axis)
{
  const Components components = orient_coherently(wall.triangles);
  const std::vector<double> volume =
      enclosed_volumes(wall, components, cut_axis);
  auto& tri = wall.triangles;
  for (std::size_t t = 0; t < tri.size() / 3; ++t)
    if (volume[components.of_triangle[t]] < 0)
      std::swap(tri[3 * t + 1], tri[3 * t + 2]);
}

namespace
{
// Make `surface` discrete surface 1 of the current model (node tags 1..n).
void add_discrete_surface(const LumenSurface& surface)
{
  gmsh::model::addDiscreteEntity(2, 1);
  const std::size_t n = surface.x.size() / 3;
  std::vector<std::size_t> tags(n);
  for (std::size_t i = 0; i < n; ++i)
    tags[i] = i + 1;
  gmsh::model::mesh::addNodes(2, 1, tags, surface.x);
  std::vector<std::size_t> nodes(surface.triangles.begin(),
                                 surface.triangles.end());
  for (auto& v : nodes)
    ++v;
  gmsh::model::mesh::addElementsByType(1, 2, {}, nodes);
}

/// The lumen node whose prism column holds a wall node. gmsh's
/// boundary-layer extrusion puts the layer-k node above lumen node v at
/// x_v + h_k n_v with a unit normal n_v, so the column of a wall node is
/// the lumen node at a layer height from it to rounding, along a
/// direction close to the surface normal there (which rules out
/// coincidences).
class LumenColumns
{
public:
  LumenColumns(const LumenSurface& wall, const std::vector<double>& heights,
               const std::vector<double>& scale)
      : _wall(wall), _heights(heights), _scale(scale),
        _thickness(heights.back() *
                   (scale.empty()
                        ? 1.0
                        : *std::max_element(scale.begin(), scale.end()))),
        _normal(vertex_normals(wall)),
        // A loose tolerance against rounding (gmsh works in double
        // precision on coordinates of order 10 mm), far below any real
        // height difference.
        _tolerance(1e-9 * (1 + _thickness))
  {
    for (std::size_t i = 0; i < wall.x.size() / 3; ++i)
      _grid[cell_of(node(wall.x, i))].push_back(i);
  }

  /// The lumen node below point y (wall node m, for the message).
  std::int64_t below(const Point& y, std::int64_t m) const
  {
    const auto c = cell_of(y);
    std::int64_t best = -1;
    double best_residual = _tolerance;
    for (std::int64_t i = -1; i <= 1; ++i)
      for (std::int64_t j = -1; j <= 1; ++j)
        for (std::int64_t k = -1; k <= 1; ++k)
        {
          auto it = _grid.find({c[0] + i, c[1] + j, c[2] + k});
          if (it == _grid.end())
            continue;
          for (std::int64_t v : it->second)
          {
            const Point d = sub(y, node(_wall.x, v));
            const double r = std::sqrt(dot(d, d));
            if (std::abs(dot(d, _normal[v])) < 0.5 * r)
              continue;
            const double f = _scale.empty() ? 1.0 : _scale[v];
            for (double h : _heights)
              if (std::abs(r - f * h) < best_residual)
              {
                best_residual = std::abs(r - f * h);
                best = v;
              }
          }
        }
    if (best < 0)
      throw std::runtime_error("layered_mesh: wall node " + std::to_string(m) +
                               " is above no lumen node");
    return best;
  }

private:
  /// Unit (area-weighted) vertex normals of the lumen, up to sign.
  static std::vector<Point> vertex_normals(const LumenSurface& wall)
  {
    std::vector<Point> normal(wall.x.size() / 3, Point{0, 0, 0});
    for (std::size_t t = 0; t < wall.triangles.size() / 3; ++t)
    {
      const std::int64_t* v = &wall.triangles[3 * t];
      const Point p0 = node(wall.x, v[0]);
      const Point n =
          cross(sub(node(wall.x, v[1]), p0), sub(node(wall.x, v[2]), p0));
      for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j)
          normal[v[k]][j] += n[j];
    }
    for (Point& n : normal)
    {
      const double l = std::sqrt(dot(n, n));
      for (double& c : n)
        c /= l;
    }
    return normal;
  }

  /// Lumen nodes are bucketed on a grid of the wall thickness.
  std::array<std::int64_t, 3> cell_of(const Point& p) const
  {
    std::array<std::int64_t, 3> c;
    for (int k = 0; k < 3; ++k)
      c[k] = static_cast<std::int64_t>(std::floor(p[k] / _thickness));
    return c;
  }

  const LumenSurface& _wall;
  const std::vector<double>& _heights;
  const std::vector<double>& _scale;
  double _thickness;
  std::vector<Point> _normal;
  double _tolerance;
  std::map<std::array<std::int64_t, 3>, std::vector<std::int64_t>> _grid;
};

// The patch of each wall cell of `mesh` (-1 for the others): that of the
// lumen triangle whose prism column (LumenColumns) holds it; every cell of
// a split prism has nodes in all three columns of its triangle. Checked: a
// wall cell whose columns are not a lumen triangle throws.
// `lumen_node[i]` is the mesh node of wall node i.
std::vector<std::int32_t>
wall_cell_patches(const LumenSurface& wall, const LayerSpec& layers,
                  const TetMesh& mesh, const std::vector<char>& solid,
                  const std::vector<std::int64_t>& lumen_node)
{
  std::map<std::array<std::int64_t, 3>, std::int32_t> triangle_patch;
  for (std::size_t t = 0; t < wall.triangles.size() / 3; ++t)
  {
    const std::int64_t* v = &wall.triangles[3 * t];
    std::array<std::int64_t, 3> key{v[0], v[1], v[2]};
    std::sort(key.begin(), key.end());
    triangle_patch[key] = wall.patch[t];
  }
  const LumenColumns columns(wall, layers.wall_heights, layers.wall_scale);
  std::vector<std::int64_t> column(mesh.num_nodes(), -1);
  for (std::size_t i = 0; i < wall.x.size() / 3; ++i)
    column[lumen_node[i]] = i;

  std::vector<std::int32_t> patch(mesh.num_cells(), -1);
  for (std::int64_t c = 0; c < mesh.num_cells(); ++c)
  {
    if (!solid[c])
      continue;
    std::array<std::int64_t, 4> cols;
    for (int j = 0; j < 4; ++j)
    {
      const std::int64_t m = mesh.cells[4 * c + j];
      if (column[m] < 0)
        column[m] = columns.below(node(mesh.x, m), m);
      cols[j] = column[m];
    }
    std::sort(cols.begin(), cols.end());
    auto last = std::unique(cols.begin(), cols.end());
    auto it = last - cols.begin() == 3
                  ? triangle_patch.find({cols[0], cols[1], cols[2]})
                  : triangle_patch.end();
    if (it == triangle_patch.end())
      throw std::runtime_error("layered_mesh: wall cell " + std::to_string(c) +
                               " is in no prism column of the lumen");
    patch[c] = it->second;
  }
  return patch;
}
} // namespace

LumenSurface remesh_surface(const LumenSurface& surface, double h,
                            double feature_angle_deg,
                            const SizeField& size_field)
{
  gmsh::model::add("anxfsi_remesh");
  add_discrete_surface(surface);
  gmsh::model::mesh::classifySurfaces(feature_angle_deg * M_PI / 180, true,
                                      true, M_PI, true);
  gmsh::model::mesh::createGeometry();
  gmsh::option::setNumber("Mesh.MeshSizeMin", size_field ? 0.0 : h);
  gmsh::option::setNumber("Mesh.MeshSizeMax", h);
  if (size_field)
  {
    gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
    gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 0);
    gmsh::model::mesh::setSizeCallback(
        [size_field](int, int, double x, double y, double z)
        {
          const double p[3] = {x, y, z};
          return size_field(p);
        });
  }
  gmsh::model::mesh::generate(2);
  if (size_field)
  {
    gmsh::model::mesh::removeSizeCallback();
    gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 1);
  }
  gmsh::vectorpair surfaces;
  gmsh::model::getEntities(surfaces, 2);
  std::vector<int> tags;
  for (auto [d, s] : surfaces)
    tags.push_back(s);
  LumenSurface remeshed = lumen_surface_from_model(tags);
  gmsh::model::remove();
  return remeshed;
}

std::int64_t round_sharp_edges(LumenSurface& surface, double feature_angle_deg,
                               double radius)
{
  auto& x = surface.x;
  const auto& tri = surface.triangles;
  const std::size_t num_nodes = x.size() / 3, num_triangles = tri.size() / 3;
  std::vector<Point> normal(num_triangles);
  for (std::size_t t = 0; t < num_triangles; ++t)
  {
    const Point p0 = node(x, tri[3 * t]);
    Point n = cross(sub(node(x, tri[3 * t + 1]), p0),
                    sub(node(x, tri[3 * t + 2]), p0));
    const double l = std::sqrt(dot(n, n));
    normal[t] = {n[0] / l, n[1] / l, n[2] / l};
  }
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<std::size_t>>
      edges;
  for (std::size_t t = 0; t < num_triangles; ++t)
    for (int k = 0; k < 3; ++k)
    {
      auto a = tri[3 * t + k], b = tri[3 * t + (k + 1) % 3];
      edges[{std::min(a, b), std::max(a, b)}].push_back(t);
    }
  // Sharp edges by the angle between the normals of their two triangles
  // (orientation-free: the surface need not be oriented yet).
  const double cos_feature = std::cos(feature_angle_deg * M_PI / 180);
  std::vector<char> fixed(num_nodes, 0), sharp(num_nodes, 0);
  std::vector<std::vector<std::int64_t>> neighbours(num_nodes);
  double edge_length = 0;
  for (auto& [e, users] : edges)
  {
    neighbours[e.first].push_back(e.second);
    neighbours[e.second].push_back(e.first);
    const Point d = sub(node(x, e.first), node(x, e.second));
    edge_length += std::sqrt(dot(d, d)) / edges.size();
    if (users.size() != 2)
      fixed[e.first] = fixed[e.second] = 1;
    else if (std::abs(dot(normal[users[0]], normal[users[1]])) < cos_feature)
      sharp[e.first] = sharp[e.second] = 1;
  }
  std::vector<std::int64_t> sharp_nodes, band;
  for (std::size_t v = 0; v < num_nodes; ++v)
    if (sharp[v])
      sharp_nodes.push_back(v);
  for (std::size_t v = 0; v < num_nodes && !sharp_nodes.empty(); ++v)
  {
    if (fixed[v])
      continue;
    const Point p = node(x, v);
    for (auto w : sharp_nodes)
    {
      const Point d = sub(p, node(x, w));
      if (dot(d, d) < radius * radius)
      {
        band.push_back(v);
        break;
      }
    }
  }
  // Diffusion over the band needs about (width / edge)^2 sweeps.
  const int sweeps =
      std::max(10, static_cast<int>(std::pow(radius / edge_length, 2) * 4));
  std::vector<double> next(x);
  for (int sweep = 0; sweep < sweeps; ++sweep)
  {
    for (auto v : band)
    {
      Point mean{0, 0, 0};
      for (auto w : neighbours[v])
        for (int k = 0; k < 3; ++k)
          mean[k] += x[3 * w + k] / neighbours[v].size();
      for (int k = 0; k < 3; ++k)
        next[3 * v + k] = 0.5 * (x[3 * v + k] + mean[k]);
    }
    for (auto v : band)
      for (int k = 0; k < 3; ++k)
        x[3 * v + k] = next[3 * v + k];
  }
  return sharp_nodes.size();
}

std::vector<Point> extrusion_normals(const LumenSurface& wall)
{
  std::vector<Point> normal(wall.x.size() / 3, Point{0, 0, 0});
  for (std::size_t t = 0; t < wall.triangles.size() / 3; ++t)
  {
    const std::int64_t* v = &wall.triangles[3 * t];
    const Point p0 = node(wall.x, v[0]);
    Point n = cross(sub(node(wall.x, v[1]), p0), sub(node(wall.x, v[2]), p0));
    const double l = std::sqrt(dot(n, n));
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j)
        normal[v[k]][j] += n[j] / l;
  }
  for (Point& n : normal)
  {
    const double l = std::sqrt(dot(n, n));
    for (double& c : n)
      c /= l;
  }
  return normal;
}

BoundaryLayerThinning thin_boundary_layer(const LumenSurface& wall,
                                          const std::vector<double>& heights)
{
  constexpr double loss = 0.7;      // a round's factor on offending nodes
  constexpr double least = 0.1;     // thinner than this is no layer
  constexpr double collapsed = 0.2; // of a triangle's area, across its normal
  const std::size_t num_nodes = wall.x.size() / 3;
  const std::size_t num_triangles = wall.triangles.size() / 3;
  const std::vector<Point> normal = extrusion_normals(wall);
  std::vector<std::vector<std::int64_t>> neighbours(num_nodes);
  for (std::size_t t = 0; t < num_triangles; ++t)
    for (int k = 0; k < 3; ++k)
    {
      const std::int64_t a = wall.triangles[3 * t + k],
                         b = wall.triangles[3 * t + (k + 1) % 3];
      neighbours[a].push_back(b);
      neighbours[b].push_back(a);
    }
  BoundaryLayerThinning out;
  std::vector<double>& scale = out.scale;
  scale.assign(num_nodes, 1.0);
  auto layer = [&](double h)
  {
    std::vector<double> y = wall.x;
    for (std::size_t v = 0; v < num_nodes; ++v)
      for (int k = 0; k < 3; ++k)
        y[3 * v + k] -= h * scale[v] * normal[v][k];
    return y;
  };
  auto area_vector = [&](const std::vector<double>& x, std::size_t t)
  {
    const std::int64_t* v = &wall.triangles[3 * t];
    const Point p0 = node(x, v[0]);
    return cross(sub(node(x, v[1]), p0), sub(node(x, v[2]), p0));
  };
  while (true)
  {
    std::vector<char> offending(num_nodes, 0);
    bool any = false;
    auto offend = [&](std::size_t t)
    {
      for (int k = 0; k < 3; ++k)
        offending[wall.triangles[3 * t + k]] = 1;
      any = true;
    };
    for (double h : heights)
    {
      const std::vector<double> y = layer(h);
      for (std::size_t t = 0; t < num_triangles; ++t)
      {
        const Point base = area_vector(wall.x, t);
        if (dot(area_vector(y, t), base) < collapsed * dot(base, base))
          offend(t);
      }
    }
    for (const Crossing& c :
         surface_crossings(layer(heights.back()), wall.triangles))
    {
      offend(c.first);
      offend(c.second);
    }
    if (!any)
      break;
    if (*std::min_element(scale.begin(), scale.end()) < least)
    {
      out.folds = true;
      break;
    }
    for (std::size_t v = 0; v < num_nodes; ++v)
      if (offending[v])
        scale[v] *= loss;
    // Graded: no factor above a neighbour's / loss (to a fixed point).
    for (bool changed = true; changed;)
    {
      changed = false;
      for (std::size_t v = 0; v < num_nodes; ++v)
        for (std::int64_t w : neighbours[v])
          if (scale[v] > scale[w] / loss * (1 + 1e-12))
          {
            scale[v] = scale[w] / loss;
            changed = true;
          }
    }
  }
  const auto thinnest = std::min_element(scale.begin(), scale.end());
  out.thinnest = *thinnest;
  out.where = node(wall.x, thinnest - scale.begin());
  out.thinned =
      std::count_if(scale.begin(), scale.end(), [](double f) { return f < 1; });
  return out;
}

namespace
{
/// The extruded layers (their gmsh entities; the volumes are those of
/// dimension 3) and the closed boundary of the core they leave.
struct Layers
{
  gmsh::vectorpair solid, fluid;
  std::vector<int> core_surfaces; ///< the core's lumen side and sections
  std::vector<int> views;         ///< gmsh views of extrusion vectors
};

/// A vector gmsh view of each lumen node's extrusion vector, its normal
/// times its factor (none: 1), on the lumen triangles: its tag.
int extrusion_view(const LumenSurface& wall, const std::vector<Point>& normal,
                   const std::vector<double>& factor, const char* name)
{
  if (!factor.empty() && factor.size() != wall.x.size() / 3)
    throw std::runtime_error("layered_mesh: a layer's scale needs one value "
                             "per lumen node");
  // List data "VT": per triangle x1 x2 x3 y1 y2 y3 z1 z2 z3, then the
  // three components of each node's vector.
  std::vector<double> data;
  data.reserve(6 * wall.triangles.size());
  for (std::size_t t = 0; t < wall.triangles.size() / 3; ++t)
  {
    const std::int64_t* v = &wall.triangles[3 * t];
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j)
        data.push_back(wall.x[3 * v[j] + k]);
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        data.push_back(normal[v[j]][k] * (factor.empty() ? 1.0 : factor[v[j]]));
  }
  const int view = gmsh::view::add(name);
  gmsh::view::addListData(view, "VT",
                          static_cast<int>(wall.triangles.size() / 3), data);
  return view;
}

/// Extrude the wall outwards (solid) and the boundary layer inwards (fluid)
/// from the lumen surface, close the sections of the core with plane
/// surfaces, and mesh the layers and the core's boundary in the gmsh model
/// "anxfsi_layered".
Layers mesh_layers(const LumenSurface& wall, const LayerSpec& layers)
{
  gmsh::model::add("anxfsi_layered");
  // The wall as a discrete surface; classifySurfaces exports it to the
  // built-in kernel, which is where extrudeBoundaryLayer works.
  add_discrete_surface(wall);
  gmsh::model::mesh::classifySurfaces(M_PI, true, false, M_PI, true);
  gmsh::option::setNumber("Geometry.ExtrudeReturnLateralEntities", 0);
  gmsh::vectorpair source;
  gmsh::model::getEntities(source, 2);

  // gmsh's own directions are extrusion_normals. A layer whose thickness
  // varies gets vectors of its own; then so must the other one: gmsh
  // normalises its directions only if no extrusion of the model has a
  // vector view, and would apply a scalar view to both extrusions.
  Layers out;
  std::vector<Point> normal;
  if (!layers.wall_scale.empty() || !layers.boundary_layer_scale.empty())
    normal = extrusion_normals(wall);
  auto view_index = [&](const std::vector<double>& factor, const char* name)
  {
    if (normal.empty())
      return -1;
    out.views.push_back(extrusion_view(wall, normal, factor, name));
    return gmsh::view::getIndex(out.views.back());
  };
  if (!layers.wall_heights.empty())
  {
    std::vector<int> ones(layers.wall_heights.size(), 1);
    gmsh::model::geo::extrudeBoundaryLayer(
        source, out.solid, ones, layers.wall_heights, false, false,
        view_index(layers.wall_scale, "anxfsi_wall_vectors"));
  }
  gmsh::vectorpair core_boundary = source;
  if (!layers.boundary_layer_heights.empty())
  {
    std::vector<int> ones(layers.boundary_layer_heights.size(), 1);
    std::vector<double> inwards;
    for (double h : layers.boundary_layer_heights)
      inwards.push_back(-h);
    gmsh::model::geo::extrudeBoundaryLayer(
        source, out.fluid, ones, inwards, false, !layers.wall_heights.empty(),
        view_index(layers.boundary_layer_scale, "anxfsi_layer_vectors"));
    core_boundary.clear();
    for (auto dt : out.fluid)
      if (dt.first == 2)
        core_boundary.push_back(dt);
  }
  gmsh::model::geo::synchronize();
  // Close the sections of the core with plane surfaces.
  gmsh::vectorpair rims;
  gmsh::model::getBoundary(core_boundary, rims, true, false, false);
  std::vector<int> rim_curves;
  for (auto [d, c] : rims)
    rim_curves.push_back(c);
  std::vector<int> loops;
  gmsh::model::geo::addCurveLoops(rim_curves, loops);
  for (auto [d, s] : core_boundary)
    out.core_surfaces.push_back(s);
  for (int loop : loops)
    out.core_surfaces.push_back(gmsh::model::geo::addPlaneSurface({loop}));
  gmsh::model::geo::synchronize();

  // gmsh meshes the layers (extrusion) and the core's boundary; the core
  // itself is filled by fill_closed_surface, whose result, unlike that of
  // gmsh's 3D mesher, does not depend on heap addresses.
  gmsh::option::setNumber("Mesh.MeshSizeMax", layers.core_size);
  gmsh::option::setNumber("Mesh.MeshSizeMin", 0.0);
  gmsh::model::mesh::generate(3);
  return out;
}

/// The nodes of the current gmsh model: coordinates by node tag.
struct GmshNodes
{
  std::vector<double> coords;
  std::vector<std::int64_t> position; ///< of a tag in coords / 3
  std::size_t max_tag = 0;

  double x(std::size_t tag, int k) const
  {
    return coords[3 * position[tag] + k];
  }
};

GmshNodes read_gmsh_nodes()
{
  GmshNodes nodes;
  std::vector<std::size_t> node_tags;
  std::vector<double> parametric;
  gmsh::model::mesh::getNodes(node_tags, nodes.coords, parametric, -1, -1,
                              false, false);
  nodes.max_tag = *std::max_element(node_tags.begin(), node_tags.end());
  nodes.position.assign(nodes.max_tag + 1, -1);
  for (std::size_t i = 0; i < node_tags.size(); ++i)
    nodes.position[node_tags[i]] = i;
  return nodes;
}

/// The mesh being assembled from gmsh's and TetGen's cells: nodes numbered
/// in order of first use, and whether each cell is a wall (solid) cell.
struct MeshAssembly
{
  const GmshNodes& gmsh_nodes;
  TetMesh mesh;
  std::vector<std::int64_t> index; ///< of each gmsh node in mesh (-1: none)
  std::vector<char> solid;

  explicit MeshAssembly(const GmshNodes& nodes)
      : gmsh_nodes(nodes), index(nodes.max_tag + 1, -1)
  {
  }

  std::int64_t node(std::size_t tag)
  {
    if (index[tag] < 0)
    {
      index[tag] = mesh.num_nodes();
      for (int k = 0; k < 3; ++k)
        mesh.x.push_back(gmsh_nodes.x(tag, k));
    }
    return index[tag];
  }

  void add_volume(int volume, bool is_solid)
  {
    std::vector<int> types;
    std::vector<std::vector<std::size_t>> element_tags, element_nodes;
    gmsh::model::mesh::getElements(types, element_tags, element_nodes, 3,
                                   volume);
    for (std::size_t i = 0; i < types.size(); ++i)
    {
      if (types[i] != 4)
      {
        throw std::runtime_error("layered_mesh: gmsh produced cells of type " +
                                 std::to_string(types[i]) + " in volume " +
                                 std::to_string(volume));
      }
      for (std::size_t t : element_nodes[i])
        mesh.cells.push_back(node(t));
      solid.insert(solid.end(), element_nodes[i].size() / 4, is_solid);
    }
  }

  /// The cells of the extruded layers; solid cells first.
  void add_layers(const Layers& layers)
  {
    for (auto [d, v] : layers.solid)
      if (d == 3)
        add_volume(v, true);
    for (auto [d, v] : layers.fluid)
      if (d == 3)
        add_volume(v, false);
  }
};

/// The patch of each wall cell (-1 for fluid cells; empty if the wall has
/// no patches or no layers), from the unprojected nodes. gmsh renumbers the
/// lumen nodes but keeps their coordinates bit for bit.
std::vector<std::int32_t> patches_of_cells(const LumenSurface& wall,
                                           const LayerSpec& layers,
                                           const MeshAssembly& m)
{
  if (wall.patch.empty() || layers.wall_heights.empty())
    return {};
  std::map<Point, std::int64_t> lumen_index;
  for (std::size_t i = 0; i < wall.x.size() / 3; ++i)
    lumen_index[node(wall.x, i)] = i;
  std::vector<std::int64_t> lumen_node(wall.x.size() / 3, -1);
  for (std::int64_t v = 0; v < m.mesh.num_nodes(); ++v)
    if (auto it = lumen_index.find(node(m.mesh.x, v)); it != lumen_index.end())
      lumen_node[it->second] = v;
  if (std::find(lumen_node.begin(), lumen_node.end(), -1) != lumen_node.end())
    throw std::runtime_error("layered_mesh: gmsh moved lumen nodes");
  return wall_cell_patches(wall, layers, m.mesh, m.solid, lumen_node);
}

/// The core's boundary triangles, with their nodes (gmsh tags) numbered in
/// order of first use.
struct CoreBoundary
{
  std::vector<std::size_t> tags;
  std::vector<std::int64_t> triangles;
};

CoreBoundary read_core_boundary(const std::vector<int>& core_surfaces,
                                std::size_t max_tag)
{
  CoreBoundary core;
  std::vector<std::int64_t> local(max_tag + 1, -1);
  for (int s : core_surfaces)
  {
    std::vector<std::size_t> element_tags, element_nodes;
    gmsh::model::mesh::getElementsByType(2, element_tags, element_nodes, s);
    for (std::size_t t : element_nodes)
    {
      if (local[t] < 0)
      {
        local[t] = core.tags.size();
        core.tags.push_back(t);
      }
      core.triangles.push_back(local[t]);
    }
  }
  return core;
}

/// TetGen's fill of the core (fluid cells), its boundary nodes shared with
/// the layers.
void fill_core(const CoreBoundary& core, const LayerSpec& layers,
               MeshAssembly& m)
{
  std::vector<double> core_x;
  for (std::size_t t : core.tags)
    for (int k = 0; k < 3; ++k)
      core_x.push_back(m.gmsh_nodes.x(t, k));
  CoreFill fill;
  try
  {
    fill = fill_closed_surface(core_x, core.triangles, layers.core_size,
                               layers.core_size_field);
  }
  catch (const SelfIntersection& e)
  {
    if (layers.boundary_layer_heights.empty())
      throw;
    char where[96];
    std::snprintf(where, sizeof where, "(%.3f, %.3f, %.3f)", e.where[0],
                  e.where[1], e.where[2]);
    throw std::runtime_error(
        std::string("the fluid boundary layer folds at ") + where +
        " (its inner surface crosses itself: a crease of the lumen sharper "
        "than the layer is thick); a coarser level or boundary_layer = "
        "false meshes it");
  }
  for (std::size_t t : core.tags)
    m.node(t);
  TetMesh& mesh = m.mesh;
  const std::int64_t first_interior = mesh.num_nodes();
  mesh.x.insert(mesh.x.end(), fill.interior_x.begin(), fill.interior_x.end());
  const auto num_core_nodes = static_cast<std::int64_t>(core.tags.size());
  for (std::int64_t v : fill.cells)
    mesh.cells.push_back(v < num_core_nodes
                             ? m.node(core.tags[v])
                             : first_interior + v - num_core_nodes);
  m.solid.insert(m.solid.end(), fill.cells.size() / 4, false);
}

std::vector<double> signed_volumes(const TetMesh& mesh)
{
  std::vector<double> volume(mesh.num_cells());
  for (std::int64_t c = 0; c < mesh.num_cells(); ++c)
    volume[c] = signed_volume(mesh.x, &mesh.cells[4 * c]);
  return volume;
}

/// Boundary faces (one cell) and fluid-solid faces (two cells of both
/// kinds).
struct MeshFaces
{
  std::vector<Face> boundary, interface;
};

/// From all cell faces sorted by their nodes.
MeshFaces find_faces(const TetMesh& mesh, const std::vector<char>& solid)
{
  const std::int64_t num_cells = mesh.num_cells();
  if (mesh.num_nodes() >= std::numeric_limits<std::int32_t>::max() ||
      4 * num_cells >= std::numeric_limits<std::int32_t>::max())
  {
    throw std::runtime_error("layered_mesh: mesh too large for 32-bit faces");
  }
  std::vector<Face> faces;
  faces.reserve(4 * num_cells);
  for (std::int64_t c = 0; c < num_cells; ++c)
  {
    for (int skip = 0; skip < 4; ++skip)
    {
      Face f{{}, static_cast<std::int32_t>(c)};
      int k = 0;
      for (int j = 0; j < 4; ++j)
        if (j != skip)
          f.nodes[k++] = static_cast<std::int32_t>(mesh.cells[4 * c + j]);
      std::sort(f.nodes.begin(), f.nodes.end());
      faces.push_back(f);
    }
  }
  std::sort(faces.begin(), faces.end(),
            [](const Face& a, const Face& b) { return a.nodes < b.nodes; });
  MeshFaces out;
  for (std::size_t i = 0; i < faces.size();)
  {
    std::size_t j = i + 1;
    while (j < faces.size() && faces[j].nodes == faces[i].nodes)
      ++j;
    if (j - i == 1)
      out.boundary.push_back(faces[i]);
    else if (j - i == 2)
    {
      if (solid[faces[i].cell] != solid[faces[i + 1].cell])
        out.interface.push_back(faces[i]);
    }
    else
      throw std::runtime_error("layered_mesh: a face bounds more than two"
                               " cells (non-conforming mesh)");
    i = j;
  }
  return out;
}

/// Project the nodes of the boundary faces on a section plane onto it
/// exactly. @return the plane of each boundary face (-1: none)
std::vector<int> flatten_sections(TetMesh& mesh,
                                  const std::vector<Face>& boundary,
                                  const std::vector<CutPlane>& planes,
                                  double core_size)
{
  // Faces on a section plane: all nodes close to it, normal along it, inside
  // its radius. The rims deviate from the plane by far less than the
  // distance of the first interior node row (about the core size).
  const double plane_tolerance = 0.25 * core_size;
  std::vector<int> face_plane(boundary.size(), -1);
  std::vector<int> node_plane(mesh.num_nodes(), -1);
  for (std::size_t f = 0; f < boundary.size(); ++f)
  {
    const auto& n = boundary[f].nodes;
    const Point p0 = node(mesh.x, n[0]), p1 = node(mesh.x, n[1]),
                p2 = node(mesh.x, n[2]);
    Point normal = cross(sub(p1, p0), sub(p2, p0));
    const double area2 = std::sqrt(dot(normal, normal));
    for (std::size_t p = 0; p < planes.size(); ++p)
    {
      const auto& plane = planes[p];
      bool on_plane = std::abs(dot(normal, plane.normal)) > 0.9 * area2;
      for (const Point* q : {&p0, &p1, &p2})
      {
        const Point d = sub(*q, plane.centre);
        on_plane = on_plane &&
                   std::abs(dot(d, plane.normal)) < plane_tolerance &&
                   dot(d, d) < plane.radius * plane.radius;
      }
      if (on_plane)
      {
        face_plane[f] = p;
        for (auto v : n)
          node_plane[v] = p;
        break;
      }
    }
  }
  for (std::int64_t v = 0; v < mesh.num_nodes(); ++v)
  {
    if (node_plane[v] < 0)
      continue;
    const auto& plane = planes[node_plane[v]];
    const double d = dot(sub(node(mesh.x, v), plane.centre), plane.normal);
    for (int k = 0; k < 3; ++k)
      mesh.x[3 * v + k] -= d * plane.normal[k];
  }
  return face_plane;
}

/// Positive orientation for every cell (gmsh's extruded cells may differ),
/// after checking that flattening the sections inverted none of the cells
/// of signed volume `volume_before`.
void orient_cells(TetMesh& mesh, const std::vector<double>& volume_before)
{
  for (std::int64_t c = 0; c < mesh.num_cells(); ++c)
  {
    const double after = signed_volume(mesh.x, &mesh.cells[4 * c]);
    if (after * volume_before[c] <= 0)
    {
      throw std::runtime_error("layered_mesh: projecting the section nodes"
                               " onto their planes inverts cell " +
                               std::to_string(c));
    }
    if (after < 0)
      std::swap(mesh.cells[4 * c + 2], mesh.cells[4 * c + 3]);
  }
}

void tag_cells(TetMesh& mesh, const std::vector<char>& solid,
               const std::vector<std::int32_t>& cell_patch,
               const CellTagger& tag_cell)
{
  mesh.cell_tags.resize(mesh.num_cells());
  for (std::int64_t c = 0; c < mesh.num_cells(); ++c)
  {
    Point centroid{0, 0, 0};
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 3; ++k)
        centroid[k] += 0.25 * mesh.x[3 * mesh.cells[4 * c + j] + k];
    mesh.cell_tags[c] =
        tag_cell(centroid, solid[c], cell_patch.empty() ? -1 : cell_patch[c]);
  }
}

/// The fluid-solid faces fsi; boundary faces by their section plane, else
/// exterior (solid) or fsi (fluid without a wall).
void tag_facets(TetMesh& mesh, const MeshFaces& faces,
                const std::vector<int>& face_plane,
                const std::vector<char>& solid,
                const std::vector<CutPlane>& planes)
{
  auto add_facet = [&](const Face& f, std::int32_t tag)
  {
    mesh.facets.insert(mesh.facets.end(), f.nodes.begin(), f.nodes.end());
    mesh.facet_tags.push_back(tag);
  };
  for (const Face& f : faces.interface)
    add_facet(f, tags::fsi);
  for (std::size_t f = 0; f < faces.boundary.size(); ++f)
  {
    const bool s = solid[faces.boundary[f].cell];
    if (face_plane[f] >= 0)
    {
      const auto& plane = planes[face_plane[f]];
      add_facet(faces.boundary[f], s ? plane.solid_tag : plane.fluid_tag);
    }
    else
      add_facet(faces.boundary[f], s ? tags::exterior : tags::fsi);
  }
}
} // namespace

TetMesh layered_mesh(const LumenSurface& wall, const LayerSpec& layers,
                     const std::vector<CutPlane>& planes,
                     const CellTagger& tag_cell)
{
  if (!(layers.core_size > 0))
    throw std::runtime_error("layered_mesh: core size must be positive");
  const Layers extruded = mesh_layers(wall, layers);
  const GmshNodes nodes = read_gmsh_nodes();
  MeshAssembly assembly(nodes);
  assembly.add_layers(extruded);
  const std::vector<std::int32_t> cell_patch =
      patches_of_cells(wall, layers, assembly);
  const CoreBoundary core =
      read_core_boundary(extruded.core_surfaces, nodes.max_tag);
  gmsh::model::remove();
  fill_core(core, layers, assembly);
  for (int view : extruded.views)
    gmsh::view::remove(view);

  TetMesh& mesh = assembly.mesh;
  const std::vector<char>& solid = assembly.solid;
  const MeshFaces faces = find_faces(mesh, solid);
  const std::vector<double> volume_before = signed_volumes(mesh);
  const std::vector<int> face_plane =
      flatten_sections(mesh, faces.boundary, planes, layers.core_size);
  orient_cells(mesh, volume_before);
  tag_cells(mesh, solid, cell_patch, tag_cell);
  tag_facets(mesh, faces, face_plane, solid, planes);
  return std::move(mesh);
}
} // namespace anxfsi::meshing
