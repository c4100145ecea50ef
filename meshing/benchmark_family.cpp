// Geometry (OpenCASCADE through gmsh) and levels of the benchmark family.
#include "meshing/benchmark_family.h"
#include "anxfsi/core/tags.h"
#include "meshing/domes.h"
#include "meshing/layered_mesh.h"
#include <algorithm>
#include <cmath>
#include <gmsh.h>
#include <map>
#include <set>
#include <stdexcept>

namespace anxfsi::meshing
{
namespace
{
LayerSpec layer_spec(const MeshSizes& sizes, double wall)
{
  if (!(sizes.core_size > 0))
    throw std::runtime_error("mesh sizes \"" + sizes.level +
                             "\": core size must be positive");
  LayerSpec spec;
  spec.core_size = sizes.core_size;
  if (wall > 0)
  {
    if (sizes.solid_layers < 1)
      throw std::runtime_error("mesh sizes \"" + sizes.level +
                               "\": need at least one wall layer");
    spec.wall_heights = equal_layers(wall, sizes.solid_layers);
  }
  if (sizes.bl_first_layer > 0 && sizes.bl_total > 0)
  {
    spec.boundary_layer_heights =
        geometric_layers(sizes.bl_first_layer, sizes.bl_total, sizes.bl_growth);
  }
  return spec;
}

void set_surface_size(double h)
{
  gmsh::option::setNumber("Mesh.MeshSizeMin", h);
  gmsh::option::setNumber("Mesh.MeshSizeMax", h);
  gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
  gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 1);
}

// gmsh's surface mesh sizes from a size field for as long as it lives:
// between the field's smallest value `h_min` and `h_max`, not extended
// from the curves (the field already holds there).
class SurfaceSizeField
{
public:
  SurfaceSizeField(const SizeField& field, double h_min, double h_max)
  {
    gmsh::option::setNumber("Mesh.MeshSizeMin", h_min);
    gmsh::option::setNumber("Mesh.MeshSizeMax", h_max);
    gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
    gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 0);
    gmsh::model::mesh::setSizeCallback(
        [field](int, int, double x, double y, double z)
        {
          const double p[3] = {x, y, z};
          return field(p);
        });
  }
  ~SurfaceSizeField()
  {
    gmsh::model::mesh::removeSizeCallback();
    gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 1);
  }
  SurfaceSizeField(const SurfaceSizeField&) = delete;
  SurfaceSizeField& operator=(const SurfaceSizeField&) = delete;
};

// True if surface `s` lies in the plane x[axis] = value.
bool in_plane(int s, int axis, double value, double tol)
{
  double lo[3], hi[3];
  gmsh::model::getBoundingBox(2, s, lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
  return std::abs(lo[axis] - value) < tol && std::abs(hi[axis] - value) < tol;
}

// The surfaces of the current model off the cut planes x[axis] = value:
// the lumen wall.
std::vector<int> wall_surfaces(int axis, const std::vector<double>& cuts)
{
  gmsh::vectorpair surfaces;
  gmsh::model::getEntities(surfaces, 2);
  std::vector<int> wall;
  for (auto [d, s] : surfaces)
  {
    bool cut = false;
    for (double value : cuts)
      cut = cut || in_plane(s, axis, value, 1e-6);
    if (!cut)
      wall.push_back(s);
  }
  return wall;
}
} // namespace

MeshSizes aneurysm_sizes(std::string_view level)
{
  // {core, first BL layer, BL total, growth, wall layers}
  static const std::map<std::string_view, MeshSizes> levels{
      {"coarse", {"coarse", 0.45, 0.060, 0.25, 1.3, 2}},
      {"medium", {"medium", 0.25, 0.030, 0.30, 1.2, 3}},
      {"fine", {"fine", 0.17, 0.015, 0.30, 1.2, 4}},
      {"paper", {"paper", 0.12, 0.010, 0.30, 1.2, 6}},
  };
  if (auto it = levels.find(level); it != levels.end())
    return it->second;
  // The graded family: L1's lengths, divided by ratio^(k-1) at Lk.
  if (level.size() == 2 && level[0] == 'L' && level[1] >= '1' &&
      level[1] <= '4')
  {
    const double s = std::pow(graded_level_ratio, -(level[1] - '1'));
    MeshSizes m;
    m.level = std::string(level);
    m.core_size = 0.72 * s;
    m.sac_size = 0.48 * s;
    m.neck_size = 0.24 * s;
    m.size_grading = 0.40 * s;
    m.bl_first_layer = 0.048 * s;
    m.bl_growth = 1 + 0.40 * s;
    m.bl_total = 0.30;
    m.solid_layers = static_cast<int>(std::lround(2 / s));
    return m;
  }
  throw std::runtime_error("unknown aneurysm mesh level \"" +
                           std::string(level) +
                           "\" (coarse, medium, fine, paper, L1, L2, L3, L4)");
}

MeshSizes tube_sizes(std::string_view level)
{
  // The paper gives no boundary layer for the tube: ours is one core size
  // thick with a first layer of 0.1 h (6 layers at growth 1.2), which puts
  // the fluid cell counts near the paper's.
  static const std::map<std::string_view, MeshSizes> levels{
      {"tiny", {"tiny", 2.50, 0.50, 2.5, 1.5, 2}},
      {"C", {"C", 0.70, 0.070, 0.70, 1.2, 4}},
      {"M", {"M", 0.48, 0.048, 0.48, 1.2, 6}},
      {"F", {"F", 0.35, 0.035, 0.35, 1.2, 8}},
  };
  auto it = levels.find(level);
  if (it == levels.end())
    throw std::runtime_error("unknown tube mesh level \"" + std::string(level) +
                             "\" (tiny, C, M, F)");
  return it->second;
}

MeshSizes fluid_tube_sizes(double h)
{
  return {"h=" + std::to_string(h), h, 0, 0, 1.2, 0};
}

std::vector<std::string> aneurysm_levels()
{
  return {"coarse", "medium", "fine", "paper", "L1", "L2", "L3", "L4"};
}

std::vector<std::string> tube_levels() { return {"tiny", "C", "M", "F"}; }

double centreline_distance(const AneurysmGeometry& g, const double* p)
{
  const double in_plane = std::hypot(p[0], p[1]) - g.torus_radius;
  return std::hypot(in_plane, p[2]);
}

double aneurysm_size_at(const AneurysmGeometry& g, const MeshSizes& sizes,
                        const double* p)
{
  if (!sizes.graded())
    return sizes.core_size;
  const double to_centre =
      std::hypot(p[0], p[1] - g.sphere_height, p[2]) - g.sphere_radius;
  const double to_torus = centreline_distance(g, p) - g.lumen_radius;
  const double to_neck = std::max(std::abs(to_centre), std::abs(to_torus));
  const double sac =
      sizes.sac_size + sizes.size_grading * std::max(0.0, to_centre);
  const double neck =
      sizes.neck_size +
      sizes.size_grading * std::max(0.0, to_neck - 0.5 * g.neck_fillet);
  return std::min({sizes.core_size, sac, neck});
}

namespace
{
TetMesh tube(const TubeGeometry& geometry, const MeshSizes& sizes,
             const GmshOptions& options)
{
  if (!(geometry.radius > 0) || !(geometry.length > 0) || geometry.wall < 0)
    throw std::runtime_error("tube: need radius > 0, length > 0, wall >= 0");
  const LayerSpec spec = layer_spec(sizes, geometry.wall);
  GmshSession session(options);
  gmsh::model::add("tube_lumen");
  gmsh::model::occ::addCylinder(0, 0, 0, 0, 0, geometry.length,
                                geometry.radius);
  gmsh::model::occ::synchronize();
  set_surface_size(sizes.core_size);
  gmsh::model::mesh::generate(2);
  LumenSurface wall =
      lumen_surface_from_model(wall_surfaces(2, {0, geometry.length}));
  gmsh::model::remove();
  orient_outward(wall, {0, 0, 1});

  const double section = 1.5 * (geometry.radius + geometry.wall);
  const std::vector<CutPlane> planes{
      {{0, 0, 0}, {0, 0, -1}, section, tags::inlet, tags::clamp_inlet},
      {{0, 0, geometry.length},
       {0, 0, 1},
       section,
       tags::outlet,
       tags::clamp_outlet}};
  return layered_mesh(wall, spec, planes,
                      [](const Point&, bool solid, std::int32_t)
                      { return solid ? tags::artery : tags::fluid; });
}

// The aneurysm lumen as an OpenCASCADE volume of a new model "aneurysm_lumen";
// returns its tag.
int build_lumen(const AneurysmGeometry& g)
{
  const bool stl_dome = !g.dome_stl.empty();
  gmsh::model::add("aneurysm_lumen");
  const int torus =
      gmsh::model::occ::addTorus(0, 0, 0, g.torus_radius, g.lumen_radius);
  const double big = 2 * (g.torus_radius + g.lumen_radius);
  const int half_space =
      gmsh::model::occ::addBox(-big, 0, -big, 2 * big, 2 * big, 2 * big);
  gmsh::vectorpair half_torus;
  std::vector<gmsh::vectorpair> map;
  gmsh::model::occ::intersect({{3, torus}}, {{3, half_space}}, half_torus, map);

  gmsh::vectorpair dome;
  if (stl_dome)
    dome = {{3, add_occ_solid_from_stl(g.dome_stl)}};
  else
    dome = {{3, gmsh::model::occ::addSphere(0, g.sphere_height, 0,
                                            g.sphere_radius)}};
  gmsh::vectorpair lumen;
  gmsh::model::occ::fuse(half_torus, dome, lumen, map);
  if (lumen.size() != 1 || lumen[0].first != 3)
    throw std::runtime_error("aneurysm: the dome and the torus do not fuse"
                             " into one lumen volume");
  gmsh::model::occ::synchronize();
  int volume = lumen[0].second;

  // OpenCASCADE cannot fillet the neck of a faceted dome (a polyline of
  // many short edges between plane facets and the torus): STL domes get
  // their neck rounded on the surface mesh instead (round_sharp_edges).
  if (g.neck_fillet > 0 && !stl_dome)
  {
    // The neck: curves shared by a torus face and a dome face (the torus
    // seams and the cut rims are between torus faces or on the plane).
    gmsh::vectorpair curves;
    gmsh::model::getEntities(curves, 1);
    std::vector<int> neck;
    for (auto [d, c] : curves)
    {
      if (d != 1)
        continue;
      std::vector<int> up, down;
      gmsh::model::getAdjacencies(1, c, up, down);
      bool torus_face = false, other_face = false;
      for (int s : up)
      {
        std::string type;
        gmsh::model::getType(2, s, type);
        if (type == "Torus")
          torus_face = true;
        else if (!in_plane(s, 1, 0, 1e-6))
          other_face = true;
      }
      if (torus_face && other_face)
        neck.push_back(c);
    }
    if (neck.empty())
      throw std::runtime_error("aneurysm: found no neck curve to fillet");
    gmsh::vectorpair filleted;
    try
    {
      gmsh::model::occ::fillet({lumen[0].second}, neck, {g.neck_fillet},
                               filleted, true);
    }
    catch (const std::string& error)
    {
      throw std::runtime_error("aneurysm: OpenCASCADE cannot fillet the"
                               " neck with radius " +
                               std::to_string(g.neck_fillet) + ": " + error);
    }
    gmsh::model::occ::synchronize();
    if (filleted.empty() || filleted[0].first != 3)
      throw std::runtime_error("aneurysm: the neck fillet lost the volume");
    volume = filleted[0].second;
  }
  return volume;
}

// Split the lumen `volume` of the current model along its intersection with
// the torus of tube radius `distance` about the centreline circle (see
// WeakRegionRule::conforming). The lumen becomes two or more volumes that
// share the torus faces inside it; the curves where these meet the lumen
// wall are edges of the wall faces on both sides, so the surface mesh
// follows them. Returns the lumen wall faces (not on the cut plane y = 0,
// not between two lumen volumes), and in `aneurysm` whether each lies
// outside the torus.
std::vector<int> split_lumen(const AneurysmGeometry& g, int volume,
                             double distance, std::vector<int>& aneurysm)
{
  if (!(distance > g.lumen_radius))
    throw std::runtime_error("aneurysm: the weak region distance (" +
                             std::to_string(distance) +
                             " mm) must exceed the lumen radius");
  const int torus =
      gmsh::model::occ::addTorus(0, 0, 0, g.torus_radius, distance);
  gmsh::vectorpair pieces;
  std::vector<gmsh::vectorpair> map;
  gmsh::model::occ::fragment({{3, volume}}, {{3, torus}}, pieces, map);
  gmsh::model::occ::synchronize();
  // map[0]: the pieces of the lumen, map[1]: those of the torus.
  std::set<int> lumen, inside;
  for (auto [d, v] : map[0])
    lumen.insert(v);
  for (auto [d, v] : map[1])
    inside.insert(v);
  gmsh::vectorpair outside_lumen;
  for (int v : inside)
    if (!lumen.count(v))
      outside_lumen.push_back({3, v});
  gmsh::model::occ::remove(outside_lumen, true);
  gmsh::model::occ::synchronize();
  // Each face of a lumen volume, with the lumen volumes it bounds.
  std::map<int, std::vector<int>> volumes_of_face;
  for (int v : lumen)
  {
    std::vector<int> up, down;
    gmsh::model::getAdjacencies(3, v, up, down);
    for (int f : down)
      volumes_of_face[f].push_back(v);
  }
  std::vector<int> wall;
  aneurysm.clear();
  for (auto& [f, volumes] : volumes_of_face)
  {
    if (volumes.size() != 1 || in_plane(f, 1, 0, 1e-6))
      continue;
    wall.push_back(f);
    aneurysm.push_back(inside.count(volumes[0]) ? 0 : 1);
  }
  if (std::find(aneurysm.begin(), aneurysm.end(), 1) == aneurysm.end() ||
      std::find(aneurysm.begin(), aneurysm.end(), 0) == aneurysm.end())
    throw std::runtime_error("aneurysm: the torus of tube radius " +
                             std::to_string(distance) +
                             " mm does not split the lumen wall");
  return wall;
}

// Refuse graded sizes that are not a refinement of the core size.
void check_graded(const AneurysmGeometry& g, const MeshSizes& sizes)
{
  if (!sizes.graded())
    return;
  const std::string level = "mesh sizes \"" + sizes.level + "\": ";
  if (!g.dome_stl.empty())
    throw std::runtime_error(level + "graded sizes need the sphere dome (the"
                                     " sac field is the sphere's ball)");
  if (!(sizes.neck_size > 0) || !(sizes.neck_size <= sizes.sac_size) ||
      !(sizes.sac_size <= sizes.core_size) || !(sizes.size_grading > 0))
    throw std::runtime_error(level + "need 0 < neck_size <= sac_size <="
                                     " core_size and size_grading > 0");
}

/// The lumen wall of the aneurysm, meshed and oriented out of the lumen;
/// in a conforming weak region its triangles' patch is 1 on the dome.
/// Needs a gmsh session.
LumenSurface aneurysm_lumen_wall(const AneurysmGeometry& g,
                                 const MeshSizes& sizes,
                                 const SizeField& size_field)
{
  const bool stl_dome = !g.dome_stl.empty();
  const int lumen = build_lumen(g);
  std::vector<int> wall_faces, face_patch;
  if (g.weak_region == WeakRegionRule::conforming)
    wall_faces = split_lumen(g, lumen, g.weak_region_distance, face_patch);
  else
    wall_faces = wall_surfaces(1, {0});
  if (sizes.graded())
  {
    const SurfaceSizeField field(size_field, sizes.neck_size, sizes.core_size);
    gmsh::model::mesh::generate(2);
  }
  else
  {
    set_surface_size(sizes.core_size);
    gmsh::model::mesh::generate(2);
  }
  LumenSurface wall = lumen_surface_from_model(wall_faces, face_patch);
  gmsh::model::remove();
  // OpenCASCADE numbers the faces of a fused faceted dome differently from
  // run to run (not those of the sphere). The extrusion below depends on
  // the node order (reordering the tube's surface makes its section rims
  // fail), so only this case is reordered.
  if (stl_dome)
    canonical_order(wall);
  // The facet edges of an STL dome constrain the OCC surface mesh (slivers
  // along the neck polyline): remesh, keeping only the sharp neck (the
  // facets of a reasonable STL meet at far less than 30 degrees).
  if (stl_dome)
  {
    wall = remesh_surface(wall, sizes.core_size, 30);
    // gmsh returns the remeshed nodes in an order that can change from run
    // to run.
    canonical_order(wall);
    if (g.neck_fillet > 0)
      round_sharp_edges(wall, 30, g.neck_fillet);
  }
  orient_outward(wall, {0, 1, 0});
  return wall;
}

/// The inlet and outlet sections: planes normal to y through the torus's
/// ends.
std::vector<CutPlane> aneurysm_sections(const AneurysmGeometry& g)
{
  const double section = 1.5 * (g.lumen_radius + g.wall);
  return {{{-g.torus_radius, 0, 0},
           {0, -1, 0},
           section,
           tags::inlet,
           tags::clamp_inlet},
          {{g.torus_radius, 0, 0},
           {0, -1, 0},
           section,
           tags::outlet,
           tags::clamp_outlet}};
}

/// Cell tags: the wall's aneurysm region (the dome patch of a conforming
/// weak region, else beyond aneurysm_wall_distance of the centreline) and
/// the fluid's sac (beyond sac_distance).
CellTagger aneurysm_cell_tags(const AneurysmGeometry& g)
{
  const bool conforming = g.weak_region == WeakRegionRule::conforming;
  const double wall_distance = g.aneurysm_wall_distance >= 0
                                   ? g.aneurysm_wall_distance
                                   : g.lumen_radius + g.wall;
  const double sac_distance =
      g.sac_distance >= 0 ? g.sac_distance : g.lumen_radius;
  return [g, conforming, wall_distance,
          sac_distance](const Point& c, bool solid, std::int32_t patch)
  {
    const double d = centreline_distance(g, c.data());
    if (solid && conforming)
      return patch == 1 ? tags::aneurysm : tags::artery;
    if (solid)
      return d > wall_distance ? tags::aneurysm : tags::artery;
    return d > sac_distance ? tags::sac : tags::fluid;
  };
}

TetMesh aneurysm(const AneurysmGeometry& g, const MeshSizes& sizes,
                 const GmshOptions& options)
{
  check_graded(g, sizes);
  LayerSpec spec = layer_spec(sizes, g.wall);
  const SizeField size_field = [g, sizes](const double* p)
  { return aneurysm_size_at(g, sizes, p); };
  if (sizes.graded())
    spec.core_size_field = size_field;
  GmshSession session(options);
  if (!g.dome_stl.empty() && g.weak_region == WeakRegionRule::conforming)
    throw std::runtime_error(
        "aneurysm: the conforming weak region needs the sphere dome (STL"
        " domes are remeshed triangulations): use the centroid rule");
  const LumenSurface wall = aneurysm_lumen_wall(g, sizes, size_field);
  return layered_mesh(wall, spec, aneurysm_sections(g), aneurysm_cell_tags(g));
}
} // namespace

CadMeasures aneurysm_cad_measures(const AneurysmGeometry& geometry,
                                  const GmshOptions& options)
{
  GmshSession session(options);
  try
  {
    const int lumen = build_lumen(geometry);
    CadMeasures m;
    gmsh::model::occ::getMass(3, lumen, m.lumen_volume);
    for (int s : wall_surfaces(1, {0}))
    {
      double area = 0;
      gmsh::model::occ::getMass(2, s, area);
      m.wall_area += area;
    }
    if (geometry.weak_region == WeakRegionRule::conforming &&
        geometry.dome_stl.empty())
    {
      std::vector<int> patch;
      const std::vector<int> faces =
          split_lumen(geometry, lumen, geometry.weak_region_distance, patch);
      for (std::size_t i = 0; i < faces.size(); ++i)
      {
        double area = 0;
        gmsh::model::occ::getMass(2, faces[i], area);
        if (patch[i] == 1)
          m.aneurysm_wall_area += area;
      }
    }
    return m;
  }
  catch (const std::string& error)
  {
    throw std::runtime_error("aneurysm CAD: gmsh: " + error);
  }
}

TetMesh mesh_tube(const TubeGeometry& geometry, const MeshSizes& sizes,
                  const GmshOptions& options)
{
  try
  {
    return tube(geometry, sizes, options);
  }
  catch (const std::string& error) // how gmsh 4.8 reports its errors
  {
    throw std::runtime_error("tube, level " + sizes.level + ": gmsh: " + error);
  }
}

TetMesh mesh_aneurysm(const AneurysmGeometry& geometry, const MeshSizes& sizes,
                      const GmshOptions& options)
{
  try
  {
    return aneurysm(geometry, sizes, options);
  }
  catch (const std::string& error)
  {
    throw std::runtime_error("aneurysm, level " + sizes.level +
                             (geometry.dome_stl.empty()
                                  ? std::string()
                                  : ", dome " + geometry.dome_stl) +
                             ": gmsh: " + error);
  }
}
} // namespace anxfsi::meshing
