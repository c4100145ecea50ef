// A user's vessel: from a segmented surface (STL or VTP, open at its inlet
// and outlets) to the tagged lumen-and-wall mesh of the layered method
// (meshing/layered_mesh.h), with sizes adapted to the local vessel radius.
#pragma once

#include "anxfsi/core/tet_mesh.h"
#include "meshing/surface_aneurysm.h"
#include "meshing/surface_clean.h"
#include "meshing/surface_openings.h"
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace anxfsi::meshing
{
/// A ball given by the case: the aneurysm region.
struct Ball
{
  Point centre{};
  double radius = 0;
};

/// How to mesh a vessel surface. Lengths in the surface file's unit.
struct VesselSurfaceSpec
{
  std::filesystem::path file;
  /// "coarse", "medium", "fine": the edge length is size_factor(level)
  /// times the local vessel radius.
  std::string level = "coarse";
  std::optional<Point> inlet_near; ///< the opening nearest this is the inlet
  bool boundary_layer = true;      ///< fluid boundary layer (see docs)
  /// Straight extension of every opening, in opening radii (> 0: the
  /// layered mesh needs the wall normal to the sections at their rims).
  double flow_extension = 1.0;
  double wall_thickness = 0; ///< 0: fluid only (rigid runs)
  /// > 0: the wall's thickness on the aneurysm instead (constant).
  double wall_thickness_aneurysm = 0;
  /// > 0: the artery's wall is this times the local vessel radius (the
  /// size field's) instead of wall_thickness.
  double wall_thickness_radius_fraction = 0;
  int wall_layers = 2;
  std::optional<Ball> aneurysm; ///< sac cells and aneurysm wall inside
  /// Find the aneurysm instead of a ball (find_aneurysm): seed where the
  /// inscribed spheres exceed aneurysm_ratio x the largest opening's
  /// radius, grown through aneurysm_grow_ratio x that radius.
  bool aneurysm_auto = false;
  double aneurysm_ratio = 1.5;
  double aneurysm_grow_ratio = 1.2;
  /// Largest rim distance from its fitted plane, relative to the radius.
  double planarity_tolerance = 0.15;
};

/// Distance from p to the triangle (a, b, c).
double point_triangle_distance(const Point& p, const Point& a, const Point& b,
                               const Point& c);

/// Edge length / local radius of a level.
/// @throws std::runtime_error for an unknown level
double surface_size_factor(const std::string& level);
std::vector<std::string> surface_levels();

/// What the pipeline found and did, for the user.
struct VesselSurfaceReport
{
  CleaningReport cleaning;
  std::vector<Opening> openings;           ///< as found on the input, named
  double input_volume = 0;                 ///< capped input surface
  double input_wall_area = 0;              ///< input wall
  double radius_min = 0, radius_max = 0;   ///< of the size field
  std::int64_t lumen_triangles = 0;        ///< remeshed wall
  double aneurysm_wall_area = 0;           ///< lumen inside the ball
  double wall_min = 0, wall_max = 0;       ///< thickness extruded
  std::vector<double> boundary_layer;      ///< cumulative heights (none: empty)
  std::int64_t boundary_layer_thinned = 0; ///< lumen nodes where thinner
  double boundary_layer_thinnest = 1;      ///< its smallest factor
  Point boundary_layer_thinnest_at{};      ///< and where
  std::optional<AneurysmRegion> aneurysm;  ///< the region found (auto)
  LumenSurface lumen; ///< remeshed, patch 1 on the aneurysm
  /// Step name and wall time [s].
  std::vector<std::pair<std::string, double>> step_times;
};

/// Read, clean and find the openings of a surface file (the first steps of
/// mesh_vessel_surface, also what `anxfsi mesh --surface` prints).
/// @throws std::runtime_error naming the file and the cause
LumenSurface prepare_vessel_surface(const VesselSurfaceSpec& spec,
                                    VesselSurfaceReport& report);

/// The whole pipeline: fluid cells (`sac` inside the aneurysm ball),
/// facets inlet, outlet_1 ... outlet_n and fsi; with a wall, its cells
/// (`aneurysm` where extruded from lumen triangles inside the ball),
/// exterior and the clamp rings clamp_inlet / clamp_outlet at the
/// openings.
/// Opens a gmsh session of its own: call it without one.
/// @throws std::runtime_error naming the cause (exit 2 at the command line)
TetMesh mesh_vessel_surface(const VesselSurfaceSpec& spec,
                            VesselSurfaceReport& report);

/// The report as text: the cleaning counts, the openings table, the
/// measures and the step times.
void print_report(std::ostream& out, const VesselSurfaceReport& report,
                  const std::string& unit);
} // namespace anxfsi::meshing
