// Generating, caching and loading the domain of a case.
#include "anxfsi/app/domain_source.h"
#include "anxfsi/core/mesh_measures.h"
#include "anxfsi/core/mpi.h"
#include "anxfsi/core/tags.h"
#include "meshing/benchmark_family.h"
#include "meshing/domes.h"
#include "meshing/gmsh_model.h"
#include "meshing/surface_family.h"
#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>

namespace anxfsi::app
{
namespace fs = std::filesystem;
namespace
{
/// Bumped whenever the generators change their output for equal input, so
/// stale cache entries are not reused.
constexpr const char* generator_version = "anxfsi-meshing-3";

/// FNV-1a: a hash that is the same in every build (std::hash is not).
std::uint64_t fnv1a(const std::string& s)
{
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s)
  {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string cache_key(const config::MeshSection& m)
{
  std::ostringstream s;
  s << std::setprecision(17) << generator_version << "|" << m.family << "|"
    << m.level << "|" << m.dome << "|";
  if (m.family == "aneurysm")
    s << "weak_region=" << m.weak_region << "|";
  for (auto& [k, v] : m.geometry)
    s << k << "=" << v << ";";
  s << "|";
  for (auto& [k, v] : m.sizes)
    s << k << "=" << v << ";";
  if (m.family == "file" || m.family == "surface")
    s << fs::absolute(m.file).string() << "|"
      << fs::last_write_time(m.file).time_since_epoch().count();
  if (m.family == "surface")
  {
    const auto& o = m.surface;
    auto point = [&](const std::optional<std::array<double, 3>>& p)
    {
      if (p)
        s << (*p)[0] << "," << (*p)[1] << "," << (*p)[2];
      s << "|";
    };
    s << "|surface|" << o.boundary_layer << "|" << o.flow_extension << "|"
      << o.wall_thickness << "|" << o.wall_layers << "|" << o.aneurysm_radius
      << "|";
    point(o.inlet_near);
    point(o.aneurysm_centre);
    // New keys only when set: the cache keys of existing cases stay.
    if (o.wall_thickness_aneurysm > 0 || o.wall_thickness_radius_fraction > 0)
      s << "walls|" << o.wall_thickness_aneurysm << "|"
        << o.wall_thickness_radius_fraction << "|";
    if (o.aneurysm_auto)
      s << "auto|" << o.aneurysm_ratio << "|" << o.aneurysm_grow_ratio << "|";
  }
  if (!m.dome.empty() && fs::exists(m.dome))
    s << "|" << fs::last_write_time(m.dome).time_since_epoch().count();
  return s.str();
}

meshing::MeshSizes sizes_for(const config::MeshSection& m)
{
  meshing::MeshSizes s = m.family == "tube" ? meshing::tube_sizes(m.level)
                                            : meshing::aneurysm_sizes(m.level);
  auto set = [&](const char* key, auto& field)
  {
    if (auto it = m.sizes.find(key); it != m.sizes.end())
      field = static_cast<std::remove_reference_t<decltype(field)>>(it->second);
  };
  set("core_size", s.core_size);
  set("bl_first_layer", s.bl_first_layer);
  set("bl_total", s.bl_total);
  set("bl_growth", s.bl_growth);
  set("solid_layers", s.solid_layers);
  set("sac_size", s.sac_size);
  set("neck_size", s.neck_size);
  set("size_grading", s.size_grading);
  return s;
}

/// The case's values of the given geometry keys into their fields (a
/// key not given keeps the field's default).
void set_geometry(const config::MeshSection& m,
                  std::initializer_list<std::pair<const char*, double*>> fields)
{
  for (auto [key, field] : fields)
    if (auto it = m.geometry.find(key); it != m.geometry.end())
      *field = it->second;
}

TetMesh mesh_tube_family(const config::MeshSection& m,
                         const meshing::MeshSizes& sizes)
{
  meshing::TubeGeometry g;
  set_geometry(m, {{"radius", &g.radius},
                   {"length", &g.length},
                   {"wall_thickness", &g.wall}});
  return meshing::mesh_tube(g, sizes);
}

/// The STL file of the dome `dome`: a synthetic dome's name is written to
/// a temporary file first; anything else is the file itself.
std::string dome_surface_file(const std::string& dome)
{
  for (auto shape : {meshing::DomeShape::ellipsoid, meshing::DomeShape::tilted,
                     meshing::DomeShape::bleb})
    if (dome == meshing::dome_name(shape))
    {
      fs::path dir = fs::temp_directory_path() / "anxfsi-domes";
      fs::create_directories(dir);
      std::string file = (dir / (dome + ".stl")).string();
      meshing::write_stl(meshing::synthetic_dome(shape), file, dome);
      return file;
    }
  return dome;
}

TetMesh mesh_aneurysm_family(const config::MeshSection& m,
                             const meshing::MeshSizes& sizes)
{
  meshing::AneurysmGeometry g;
  set_geometry(m, {{"torus_radius", &g.torus_radius},
                   {"lumen_radius", &g.lumen_radius},
                   {"wall_thickness", &g.wall},
                   {"sphere_radius", &g.sphere_radius},
                   {"sphere_height", &g.sphere_height},
                   {"neck_fillet", &g.neck_fillet},
                   {"aneurysm_wall_distance", &g.aneurysm_wall_distance},
                   {"sac_distance", &g.sac_distance},
                   {"weak_region_distance", &g.weak_region_distance}});
  g.weak_region = m.weak_region == "centroid"
                      ? meshing::WeakRegionRule::centroid
                      : meshing::WeakRegionRule::conforming;
  if (!m.dome.empty())
    g.dome_stl = dome_surface_file(m.dome);
  return meshing::mesh_aneurysm(g, sizes);
}

/// A segmented vessel surface, meshed by the surface pipeline; its report
/// goes to the terminal (this runs on one rank).
TetMesh mesh_surface_family(const config::MeshSection& m,
                            std::map<std::string, std::string>& meta)
{
  meshing::VesselSurfaceSpec spec;
  spec.file = m.file;
  spec.level = m.level;
  const auto& o = m.surface;
  spec.inlet_near = o.inlet_near;
  spec.boundary_layer = o.boundary_layer;
  spec.flow_extension = o.flow_extension;
  spec.wall_thickness = o.wall_thickness;
  spec.wall_layers = o.wall_layers;
  spec.wall_thickness_aneurysm = o.wall_thickness_aneurysm;
  spec.wall_thickness_radius_fraction = o.wall_thickness_radius_fraction;
  if (o.aneurysm_centre)
    spec.aneurysm = meshing::Ball{*o.aneurysm_centre, o.aneurysm_radius};
  spec.aneurysm_auto = o.aneurysm_auto;
  spec.aneurysm_ratio = o.aneurysm_ratio;
  spec.aneurysm_grow_ratio = o.aneurysm_grow_ratio;
  meshing::VesselSurfaceReport report;
  TetMesh mesh = meshing::mesh_vessel_surface(spec, report);
  meshing::print_report(std::cout, report, m.length_unit);
  meta["family"] = "surface";
  meta["level"] = m.level;
  meta["source"] = m.file.string();
  meta["size_factor"] = std::to_string(meshing::surface_size_factor(m.level));
  if (report.aneurysm)
  {
    const auto& a = *report.aneurysm;
    meta["aneurysm_found"] = "area " + std::to_string(a.area) +
                             ", ball centre " +
                             std::to_string(a.ball_centre[0]) + " " +
                             std::to_string(a.ball_centre[1]) + " " +
                             std::to_string(a.ball_centre[2]) + ", radius " +
                             std::to_string(a.ball_radius);
  }
  for (const auto& op : report.openings)
    meta["opening_" + op.name] = "centre " + std::to_string(op.centre[0]) +
                                 " " + std::to_string(op.centre[1]) + " " +
                                 std::to_string(op.centre[2]) + ", radius " +
                                 std::to_string(op.radius);
  return mesh;
}

/// What a generated mesh was made from, for its metadata.
std::map<std::string, std::string>
generator_inputs(const config::MeshSection& m, const meshing::MeshSizes& sizes)
{
  std::map<std::string, std::string> meta;
  meta["family"] = m.family;
  meta["level"] = m.level;
  meta["core_size_mm"] = std::to_string(sizes.core_size);
  meta["bl_first_layer_mm"] = std::to_string(sizes.bl_first_layer);
  meta["bl_total_mm"] = std::to_string(sizes.bl_total);
  meta["bl_growth"] = std::to_string(sizes.bl_growth);
  meta["solid_layers"] = std::to_string(sizes.solid_layers);
  if (sizes.graded())
  {
    meta["sac_size_mm"] = std::to_string(sizes.sac_size);
    meta["neck_size_mm"] = std::to_string(sizes.neck_size);
    meta["size_grading"] = std::to_string(sizes.size_grading);
  }
  if (!m.dome.empty())
    meta["dome"] = m.dome;
  if (m.family == "aneurysm")
    meta["weak_region"] = m.weak_region;
  return meta;
}
} // namespace

fs::path default_mesh_cache()
{
  if (const char* env = std::getenv("ANXFSI_MESH_CACHE"); env && *env)
    return env;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return fs::path(xdg) / "anxfsi" / "meshes";
  if (const char* home = std::getenv("HOME"); home && *home)
    return fs::path(home) / ".cache" / "anxfsi" / "meshes";
  return fs::temp_directory_path() / "anxfsi-meshes";
}

solid::WallGeometry wall_geometry(const config::MeshSection& m)
{
  solid::WallGeometry g;
  g.family = m.family;
  g.shape = solid::wall_shape(m.family, m.dome);
  if (g.shape == solid::WallGeometry::Shape::torus_and_sphere)
  {
    meshing::AneurysmGeometry a;
    set_geometry(m, {{"torus_radius", &a.torus_radius},
                     {"sphere_height", &a.sphere_height}});
    g.torus_radius = a.torus_radius * m.length_scale;
    g.dome_centre = {0, a.sphere_height * m.length_scale, 0};
  }
  return g;
}

DomainMeshes generate_domain(const config::MeshSection& m)
{
  TetMesh whole;
  std::map<std::string, std::string> meta;
  if (m.family == "file")
  {
    whole = meshing::read_gmsh(m.file);
    meta["source"] = m.file.string();
  }
  else if (m.family == "surface")
    whole = mesh_surface_family(m, meta);
  else
  {
    const meshing::MeshSizes sizes = sizes_for(m);
    whole = m.family == "tube" ? mesh_tube_family(m, sizes)
                               : mesh_aneurysm_family(m, sizes);
    meta = generator_inputs(m, sizes);
  }
  DomainMeshes domain = split_fluid_solid(whole);
  meta["length_unit"] = m.length_unit;
  meta["generator"] = generator_version;
  domain.metadata = meta;
  return domain;
}

fs::path provide_domain_file(MPI_Comm comm, const config::MeshSection& m)
{
  if (m.family == "file" && m.file.extension() == ".xdmf")
    return m.file.parent_path() / m.file.stem();

  const fs::path dir = m.cache_dir.empty() ? default_mesh_cache() : m.cache_dir;
  std::ostringstream name;
  name << (m.family == "file" ? m.file.stem().string()
           : m.family == "surface"
               ? fs::path(m.file.stem()).stem().string() + "-" + m.level
               : m.family + "-" + m.level)
       << "-" << std::hex << std::setw(16) << std::setfill('0')
       << fnv1a(cache_key(m));
  fs::path stem = dir / name.str();

  const std::string error =
      failure_on_root(comm,
                      [&]
                      {
                        if (!fs::exists(fs::path(stem.string() + ".mesh.toml")))
                          write_domain(stem, generate_domain(m));
                      });
  if (!error.empty())
    throw InputError("cannot provide the mesh: " + error);
  return stem;
}

Domain load_domain(MPI_Comm comm, const config::Case& c)
{
  const fs::path stem = provide_domain_file(comm, c.mesh);
  Domain d = read_domain(comm, stem, {c.physics.fluid, c.physics.solid},
                         c.mesh.length_scale);

  // The tags present anywhere (over all ranks), for the case's checks.
  auto present =
      [&](const std::shared_ptr<dolfinx::mesh::MeshTags<std::int32_t>>& t)
  {
    // Tags up to the outlets' (tags::outlet_tag).
    constexpr int n = tags::first_extra_outlet + tags::max_outlets;
    std::vector<std::int32_t> local(n, 0), global(n, 0);
    for (std::int32_t v : t->values())
      if (v >= 0 && v < n)
        local[v] = 1;
    MPI_Allreduce(local.data(), global.data(), n, MPI_INT32_T, MPI_MAX, comm);
    std::vector<std::int32_t> out;
    for (int v = 0; v < n; ++v)
      if (global[v])
        out.push_back(v);
    return out;
  };
  std::vector<std::int32_t> cells, fluid_facets, solid_facets;
  if (d.fluid)
  {
    cells = present(d.fluid->cell_tags);
    fluid_facets = present(d.fluid->facet_tags);
  }
  if (d.solid)
  {
    for (std::int32_t t : present(d.solid->cell_tags))
      cells.push_back(t);
    solid_facets = present(d.solid->facet_tags);
  }
  config::check_tags(c, cells, fluid_facets, solid_facets);

  // Degenerate cells make every solver fail obscurely: refuse them here.
  for (auto [part, name] :
       {std::pair{&d.fluid, "fluid"}, std::pair{&d.solid, "solid"}})
  {
    if (!*part)
      continue;
    const ElementQuality q = element_quality(*(*part)->mesh);
    const double scale = std::pow(c.mesh.length_scale, 3);
    if (q.min_volume <= 1e-15 * scale || q.min_shape < 1e-6)
      throw InputError(
          std::string("the ") + name + " mesh of " + stem.string() +
          ".xdmf has degenerate cells (min volume " +
          std::to_string(q.min_volume / scale) + " " + c.mesh.length_unit +
          "^3, min mean-ratio " + std::to_string(q.min_shape) + ")");
  }
  return d;
}
} // namespace anxfsi::app
