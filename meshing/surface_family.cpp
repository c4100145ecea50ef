// The vessel-surface pipeline: read, clean, open, size, remesh, extrude, tag.
#include "meshing/surface_family.h"
#include "anxfsi/core/tags.h"
#include "anxfsi/core/tet_geometry.h"
#include "meshing/gmsh_model.h"
#include "meshing/surface_aneurysm.h"
#include "meshing/surface_io.h"
#include "meshing/triangle_tree.h"
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <gmsh.h>
#include <iomanip>
#include <map>
#include <ostream>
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

/// Wall time of the pipeline's steps, into the report.
class StepClock
{
public:
  explicit StepClock(VesselSurfaceReport& r) : _report(r) {}
  void done(const std::string& step)
  {
    const auto now = std::chrono::steady_clock::now();
    _report.step_times.emplace_back(
        step, std::chrono::duration<double>(now - _last).count());
    _last = now;
  }

private:
  VesselSurfaceReport& _report;
  std::chrono::steady_clock::time_point _last =
      std::chrono::steady_clock::now();
};

/// The local vessel radius at each wall node: half the distance to the
/// opposite side of the capped lumen along the inward normal, smoothed
/// over neighbours and kept within [r_min/2, r_inlet] of the openings'
/// radii (rays through the crotch or along a branch are not radii; the
/// dome gets the parent's size at most, so it is not coarser than the
/// vessel feeding it).
std::vector<double> local_radius(const LumenSurface& wall,
                                 const std::vector<Opening>& openings)
{
  const LumenSurface closed = capped_surface(wall, openings);
  const TriangleTree tree(closed);
  const std::vector<Point> normal = vertex_normals(wall);
  double r_min = openings[0].radius;
  for (const Opening& o : openings)
    r_min = std::min(r_min, o.radius);
  const double r_max = openings[0].radius;
  const std::size_t n = wall.x.size() / 3;
  std::vector<double> r(n);
  for (std::size_t v = 0; v < n; ++v)
  {
    const Point o = node(wall.x, v);
    const Point d{-normal[v][0], -normal[v][1], -normal[v][2]};
    const double t =
        tree.first_hit(o, d, static_cast<std::int64_t>(v), 1e-9 * r_max);
    r[v] = t > 0 ? std::clamp(0.5 * t, 0.5 * r_min, r_max) : r_max;
  }
  // Smooth: a few Jacobi passes over the edge neighbours.
  std::vector<std::vector<std::int64_t>> nb(n);
  for (std::size_t t = 0; t < wall.triangles.size() / 3; ++t)
    for (int k = 0; k < 3; ++k)
      nb[wall.triangles[3 * t + k]].push_back(
          wall.triangles[3 * t + (k + 1) % 3]);
  for (int pass = 0; pass < 5; ++pass)
  {
    std::vector<double> s = r;
    for (std::size_t v = 0; v < n; ++v)
    {
      double sum = r[v];
      for (auto u : nb[v])
        sum += r[u];
      s[v] = sum / (1 + nb[v].size());
    }
    r.swap(s);
  }
  return r;
}

/// The value at the nearest of a set of points, found on a bucket grid.
class NearestValue
{
public:
  NearestValue(const std::vector<double>& x, std::vector<double> values,
               double cell)
      : _x(x), _values(std::move(values)), _cell(cell)
  {
    for (std::size_t i = 0; i < _values.size(); ++i)
      _grid[key(node(x, i))].push_back(i);
  }

  double operator()(const Point& p) const
  {
    const auto c = key(p);
    double best = 1e300, value = _values[0];
    // Grow the search cube until a point is found; one more ring after
    // that covers every point nearer than the found one. Far from every
    // point (gmsh asks there too), search them all.
    for (std::int64_t ring = 0, found_at = -1;; ++ring)
    {
      if (ring > 3 && found_at < 0)
      {
        for (std::size_t v = 0; v < _values.size(); ++v)
          if (double d = norm(sub(p, node(_x, v))); d < best)
          {
            best = d;
            value = _values[v];
          }
        break;
      }
      for (std::int64_t i = -ring; i <= ring; ++i)
        for (std::int64_t j = -ring; j <= ring; ++j)
          for (std::int64_t k = -ring; k <= ring; ++k)
          {
            if (std::max({std::abs(i), std::abs(j), std::abs(k)}) != ring)
              continue;
            auto it = _grid.find({c[0] + i, c[1] + j, c[2] + k});
            if (it == _grid.end())
              continue;
            for (auto v : it->second)
              if (double d = norm(sub(p, node(_x, v))); d < best)
              {
                best = d;
                value = _values[v];
              }
          }
      if (best < 1e300 && found_at < 0)
        found_at = ring;
      if (found_at >= 0 && ring >= found_at + 1)
        break;
    }
    return value;
  }

private:
  std::array<std::int64_t, 3> key(const Point& p) const
  {
    return {static_cast<std::int64_t>(std::floor(p[0] / _cell)),
            static_cast<std::int64_t>(std::floor(p[1] / _cell)),
            static_cast<std::int64_t>(std::floor(p[2] / _cell))};
  }
  std::vector<double> _x;
  std::vector<double> _values;
  double _cell;
  std::map<std::array<std::int64_t, 3>, std::vector<std::size_t>> _grid;
};

bool inside(const std::optional<Ball>& ball, const Point& p)
{
  return ball && norm(sub(p, ball->centre)) < ball->radius;
}

/// Patch 1 for the aneurysm's lumen triangles: found (spec.aneurysm_auto)
/// or those whose centroid is in the aneurysm ball.
double mark_aneurysm(LumenSurface& lumen, const VesselSurfaceSpec& spec,
                     const std::vector<Opening>& openings,
                     VesselSurfaceReport& report, const std::string& where)
{
  lumen.patch.assign(lumen.triangles.size() / 3, 0);
  if (spec.aneurysm_auto)
  {
    report.aneurysm = find_aneurysm(lumen, openings, spec.aneurysm_ratio,
                                    spec.aneurysm_grow_ratio, where);
    lumen.patch = report.aneurysm->patch;
    return report.aneurysm->area;
  }
  const std::optional<Ball>& ball = spec.aneurysm;
  if (!ball)
    return 0;
  double area = 0;
  for (std::size_t t = 0; t < lumen.patch.size(); ++t)
  {
    const Point a = node(lumen.x, lumen.triangles[3 * t]),
                b = node(lumen.x, lumen.triangles[3 * t + 1]),
                c = node(lumen.x, lumen.triangles[3 * t + 2]);
    const Point g{(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3,
                  (a[2] + b[2] + c[2]) / 3};
    if (inside(ball, g))
    {
      lumen.patch[t] = 1;
      area += geometry::triangle_area(a, b, c);
    }
  }
  if (area == 0)
  {
    std::ostringstream s;
    s << where << ": the aneurysm ball (centre (" << ball->centre[0] << ", "
      << ball->centre[1] << ", " << ball->centre[2] << "), radius "
      << ball->radius << ") contains no wall";
    throw std::runtime_error(s.str());
  }
  return area;
}

/// Refuse a wall whose outer surface comes closer to the lumen than half
/// its thickness (it folds into the vessel at a crotch or a narrow neck,
/// or overlaps itself): every exterior node is its column's thickness
/// from its own lumen node, so a smaller distance to some lumen triangle
/// means the extrusion crossed another part of the wall. A wall of
/// varying thickness is held to its thinnest (`thickness`; `thickest`
/// bounds the search).
void check_wall_clearance(const TetMesh& mesh, double thickness,
                          double thickest, double cell_size,
                          const std::string& where)
{
  std::vector<std::array<Point, 3>> lumen;
  std::vector<std::int64_t> outer;
  for (std::int64_t f = 0; f < mesh.num_facets(); ++f)
  {
    const std::int64_t* v = &mesh.facets[3 * f];
    if (mesh.facet_tags[f] == tags::fsi)
      lumen.push_back(
          {node(mesh.x, v[0]), node(mesh.x, v[1]), node(mesh.x, v[2])});
    else if (mesh.facet_tags[f] == tags::exterior)
      outer.insert(outer.end(), v, v + 3);
  }
  std::sort(outer.begin(), outer.end());
  outer.erase(std::unique(outer.begin(), outer.end()), outer.end());
  const double reach = thickest + 2 * cell_size;
  // The lumen triangles by the cell (of edge `reach`) of their first
  // corner: those within reach of a point are in its cell's 27.
  auto cell_of = [reach](const Point& p)
  {
    return std::array<std::int64_t, 3>{
        static_cast<std::int64_t>(std::floor(p[0] / reach)),
        static_cast<std::int64_t>(std::floor(p[1] / reach)),
        static_cast<std::int64_t>(std::floor(p[2] / reach))};
  };
  std::map<std::array<std::int64_t, 3>, std::vector<std::size_t>> grid;
  for (std::size_t i = 0; i < lumen.size(); ++i)
    grid[cell_of(lumen[i][0])].push_back(i);
  std::vector<std::size_t> near;
  for (auto v : outer)
  {
    const Point p = node(mesh.x, v);
    const auto c = cell_of(p);
    near.clear();
    for (std::int64_t i = -1; i <= 1; ++i)
      for (std::int64_t j = -1; j <= 1; ++j)
        for (std::int64_t k = -1; k <= 1; ++k)
          if (auto it = grid.find({c[0] + i, c[1] + j, c[2] + k});
              it != grid.end())
            near.insert(near.end(), it->second.begin(), it->second.end());
    std::sort(near.begin(), near.end()); // the order of the full loop
    for (std::size_t i : near)
    {
      const auto& t = lumen[i];
      if (norm(sub(p, t[0])) > reach)
        continue;
      const double d = point_triangle_distance(p, t[0], t[1], t[2]);
      if (d < 0.5 * thickness)
      {
        std::ostringstream s;
        s << where << ": the wall of thickness " << thickness;
        if (thickest > thickness)
          s << " ... " << thickest << " (held to its thinnest)";
        s << " cannot be extruded: its outer surface at (" << p[0] << ", "
          << p[1] << ", " << p[2] << ") is " << d
          << " from the lumen (self-intersection; give a thinner wall)";
        throw std::runtime_error(s.str());
      }
    }
  }
}

/// The wall's thickness at each lumen node over spec.wall_thickness (empty
/// for a constant wall): each triangle asks the aneurysm's thickness
/// (patch 1) or a fraction of the local radius at the node, and a node
/// takes the mean of its triangles' (a one-element step at the neck).
std::vector<double> wall_scale(const LumenSurface& lumen,
                               const VesselSurfaceSpec& spec,
                               const NearestValue& size, double factor)
{
  const bool on_aneurysm = spec.wall_thickness_aneurysm > 0;
  const bool by_radius = spec.wall_thickness_radius_fraction > 0;
  if (!on_aneurysm && !by_radius)
    return {};
  const std::size_t n = lumen.x.size() / 3;
  std::vector<double> sum(n, 0), count(n, 0);
  for (std::size_t t = 0; t < lumen.triangles.size() / 3; ++t)
    for (int j = 0; j < 3; ++j)
    {
      const std::int64_t v = lumen.triangles[3 * t + j];
      double h = spec.wall_thickness;
      if (on_aneurysm && !lumen.patch.empty() && lumen.patch[t] == 1)
        h = spec.wall_thickness_aneurysm;
      else if (by_radius)
        h = spec.wall_thickness_radius_fraction * size(node(lumen.x, v)) /
            factor;
      sum[v] += h;
      count[v] += 1;
    }
  for (std::size_t v = 0; v < n; ++v)
    sum[v] /= count[v] * spec.wall_thickness;
  return sum;
}

/// The remeshed lumen's openings take the names of the input's nearest.
std::vector<Opening> match_openings(LumenSurface& lumen,
                                    const std::vector<Opening>& named,
                                    const std::string& where)
{
  std::vector<Opening> found = find_openings(lumen, where);
  if (found.size() != named.size())
    throw std::runtime_error(where + ": remeshing changed the number of "
                                     "openings");
  for (Opening& o : found)
  {
    auto nearest = std::min_element(named.begin(), named.end(),
                                    [&](const Opening& a, const Opening& b) {
                                      return norm(sub(a.centre, o.centre)) <
                                             norm(sub(b.centre, o.centre));
                                    });
    o.name = nearest->name;
  }
  return found;
}
} // namespace

// Ericson, Real-Time Collision Detection, 5.1.5.
double point_triangle_distance(const Point& p, const Point& a, const Point& b,
                               const Point& c)
{
  const Point ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  auto at = [&](double v, double w)
  {
    return norm(
        sub(p, {a[0] + v * ab[0] + w * ac[0], a[1] + v * ab[1] + w * ac[1],
                a[2] + v * ab[2] + w * ac[2]}));
  };
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0)
    return norm(ap);
  const Point bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3)
    return norm(bp);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0)
    return at(d1 / (d1 - d3), 0);
  const Point cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6)
    return norm(cp);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0)
    return at(0, d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
  {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return at(1 - w, w);
  }
  const double denom = 1 / (va + vb + vc);
  return at(vb * denom, vc * denom);
}

std::vector<std::string> surface_levels()
{
  return {"coarse", "medium", "fine"};
}

double surface_size_factor(const std::string& level)
{
  // Edge / radius: coarse gives about 16 edges around a vessel's
  // circumference (2 pi / 0.4; the faceted section then has 2.5 % less
  // area than the circle), each level sqrt(2) finer.
  if (level == "coarse")
    return 0.4;
  if (level == "medium")
    return 0.4 / std::sqrt(2.0);
  if (level == "fine")
    return 0.2;
  throw std::runtime_error("unknown surface mesh level \"" + level +
                           "\" (coarse, medium, fine)");
}

LumenSurface prepare_vessel_surface(const VesselSurfaceSpec& spec,
                                    VesselSurfaceReport& report)
{
  StepClock clock(report);
  const std::string where = spec.file.string();
  const SurfaceFile raw = read_surface_file(spec.file);
  clock.done("read");
  LumenSurface wall = clean_surface(raw, where, report.cleaning);
  const std::vector<CapSolid> caps = remove_cap_solids(wall, raw.solid_names);
  if (!caps.empty())
    orient_coherently(wall.triangles);
  clock.done("clean");
  report.openings = find_openings(wall, where, spec.inlet_near, caps);
  report.input_volume = enclosed_volume(capped_surface(wall, report.openings));
  report.input_wall_area = surface_area(wall);
  clock.done("openings");
  return wall;
}

TetMesh mesh_vessel_surface(const VesselSurfaceSpec& spec,
                            VesselSurfaceReport& report)
{
  const std::string where = spec.file.string();
  const double factor = surface_size_factor(spec.level);
  LumenSurface wall = prepare_vessel_surface(spec, report);
  GmshSession session;
  StepClock clock(report);
  std::vector<Opening> ends = report.openings;
  flatten_openings(wall, ends, spec.planarity_tolerance, where);
  add_flow_extensions(wall, ends, spec.flow_extension);
  const std::vector<double> r = local_radius(wall, ends);
  report.radius_min = *std::min_element(r.begin(), r.end());
  report.radius_max = *std::max_element(r.begin(), r.end());
  const double h_max = factor * report.radius_max;
  const NearestValue size(
      wall.x,
      [&]
      {
        std::vector<double> h(r);
        for (double& v : h)
          v *= factor;
        return h;
      }(),
      factor * report.radius_min);
  const SizeField field = [&size](const double* p) {
    return size({p[0], p[1], p[2]});
  };
  clock.done("size field");

  // The sizes are the field's, not those gmsh gives the points of the
  // input's facets (its edge lengths).
  gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 0);
  LumenSurface lumen = remesh_surface(wall, h_max, 60, field);
  gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 1);
  canonical_order(lumen);
  lumen.patch.clear();
  const std::vector<Opening> openings =
      match_openings(lumen, ends, where + " (remeshed)");
  report.lumen_triangles =
      static_cast<std::int64_t>(lumen.triangles.size() / 3);
  clock.done("remesh lumen");
  report.aneurysm_wall_area =
      mark_aneurysm(lumen, spec, openings, report, where);
  // Sac cells: inside the ball, or nearer to the aneurysm's lumen than to
  // the rest of it.
  const std::function<bool(const Point&)> in_sac =
      spec.aneurysm_auto ? nearer_to_patch(lumen)
                         : std::function<bool(const Point&)>(
                               [ball = spec.aneurysm](const Point& p)
                               { return inside(ball, p); });
  report.lumen = lumen;
  clock.done("aneurysm");

  LayerSpec layers;
  layers.core_size = h_max;
  layers.core_size_field = field;
  if (spec.boundary_layer)
  {
    // The graded benchmark levels' rule in the smallest opening's radius r
    // (docs/meshing.md): 0.15 r thick at every level, the first layer
    // 0.06 f r and the growth 1 + f with the level's size factor f, so the
    // layer refines with the lumen by the levels' ratio.
    double r_min = report.openings[0].radius;
    for (const Opening& o : report.openings)
      r_min = std::min(r_min, o.radius);
    layers.boundary_layer_heights =
        geometric_layers(0.06 * factor * r_min, 0.15 * r_min, 1 + factor);
    report.boundary_layer = layers.boundary_layer_heights;
    // Thinner where its columns would cross (sharp creases of a segmented
    // surface); refused where even a tenth of it folds.
    const BoundaryLayerThinning thinning =
        thin_boundary_layer(lumen, layers.boundary_layer_heights);
    if (thinning.folds)
      throw std::runtime_error(
          where + ": the fluid boundary layer folds at " +
          point_text(thinning.where) +
          " even at a tenth of its thickness (a crease of the lumen, or a "
          "passage narrower than the layer); boundary_layer = false meshes "
          "without it");
    if (thinning.thinned > 0)
      layers.boundary_layer_scale = thinning.scale;
    report.boundary_layer_thinned = thinning.thinned;
    report.boundary_layer_thinnest = thinning.thinnest;
    report.boundary_layer_thinnest_at = thinning.where;
    clock.done("layer thinning");
  }
  if (spec.wall_thickness > 0)
  {
    layers.wall_heights = equal_layers(spec.wall_thickness, spec.wall_layers);
    layers.wall_scale = wall_scale(lumen, spec, size, factor);
    report.wall_min = report.wall_max = spec.wall_thickness;
    if (!layers.wall_scale.empty())
    {
      const auto [lo, hi] = std::minmax_element(layers.wall_scale.begin(),
                                                layers.wall_scale.end());
      report.wall_min = *lo * spec.wall_thickness;
      report.wall_max = *hi * spec.wall_thickness;
    }
  }
  std::vector<CutPlane> planes;
  for (const Opening& o : openings)
  {
    const bool is_inlet = o.name == "inlet";
    planes.push_back({o.centre, o.normal, 1.5 * o.radius + 2 * report.wall_max,
                      is_inlet ? tags::inlet : *tags::facet_tag(o.name),
                      is_inlet ? tags::clamp_inlet : tags::clamp_outlet});
  }
  TetMesh mesh;
  try
  {
    // The sections' sizes come from their rims and core_size, not from
    // the points' own sizes (which gmsh gives the tiny values of a
    // discrete model).
    gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 0);
    mesh = layered_mesh(
        lumen, layers, planes,
        [&in_sac](const Point& centroid, bool solid, std::int32_t patch)
        {
          if (solid)
            return patch == 1 ? std::int32_t(tags::aneurysm)
                              : std::int32_t(tags::artery);
          return in_sac(centroid) ? std::int32_t(tags::sac)
                                  : std::int32_t(tags::fluid);
        });
  }
  catch (const std::string& gmsh_error) // how gmsh 4.8 reports errors
  {
    throw std::runtime_error(
        where + ": the layers cannot be extruded: gmsh failed to extrude " +
        (spec.boundary_layer ? "the boundary layer" : "the wall") +
        " or to close a section (" + gmsh_error + "; see docs/meshing.md)");
  }
  catch (const std::runtime_error& e)
  {
    throw std::runtime_error(where +
                             ": the layers cannot be extruded: " + e.what());
  }
  gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 1);
  clock.done("layers and core");
  if (spec.wall_thickness > 0)
  {
    check_wall_clearance(mesh, report.wall_min, report.wall_max, h_max, where);
    clock.done("wall check");
  }
  return mesh;
}

void print_report(std::ostream& out, const VesselSurfaceReport& r,
                  const std::string& unit)
{
  std::ios format(nullptr);
  format.copyfmt(out);
  const CleaningReport& c = r.cleaning;
  out << "surface: " << c.input_triangles << " faces, " << c.input_nodes
      << " points read; " << c.merged_nodes << " points merged, "
      << c.polygons_split << " polygons split, " << c.degenerate
      << " degenerate and " << c.duplicates << " repeated faces dropped, "
      << c.dropped_components << " detached pieces (" << c.dropped_triangles
      << " faces) dropped\n";
  out << openings_table(r.openings, unit);
  out << std::setprecision(5) << "capped input: volume " << r.input_volume
      << " " << unit << "^3, wall area " << r.input_wall_area << " " << unit
      << "^2\n";
  if (r.lumen_triangles > 0)
  {
    out << "local radius " << r.radius_min << " ... " << r.radius_max << " "
        << unit << "; remeshed lumen " << r.lumen_triangles << " triangles\n";
    if (const auto& bl = r.boundary_layer; !bl.empty())
      out << "fluid boundary layer " << bl.back() << " " << unit << " in "
          << bl.size() << " layers, the first " << bl.front() << " " << unit
          << ", growth " << (bl.size() > 1 ? (bl[1] - bl[0]) / bl[0] : 1.0)
          << "\n";
    if (r.boundary_layer_thinned > 0)
      out << "fluid boundary layer thinned at " << r.boundary_layer_thinned
          << " lumen nodes (its columns would cross), to "
          << r.boundary_layer_thinnest << " of its thickness at "
          << point_text(r.boundary_layer_thinnest_at) << "\n";
    if (r.wall_max > r.wall_min)
      out << "wall thickness " << r.wall_min << " ... " << r.wall_max << " "
          << unit << "\n";
    if (r.aneurysm)
      out << describe(*r.aneurysm, unit);
    else if (r.aneurysm_wall_area > 0)
      out << "aneurysm ball: lumen wall inside " << r.aneurysm_wall_area << " "
          << unit << "^2\n";
  }
  out << "steps [s]:";
  for (auto& [step, t] : r.step_times)
    out << " " << step << " " << std::fixed << std::setprecision(2) << t;
  out << "\n";
  out.copyfmt(format);
}
} // namespace anxfsi::meshing
