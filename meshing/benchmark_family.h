// The benchmark's geometries and mesh levels: the idealised aneurysm "R"
// (and its dome substitutes S), and the pressure-wave tube.
#pragma once

#include "anxfsi/core/tet_mesh.h"
#include "meshing/gmsh_model.h"
#include <string>
#include <string_view>
#include <vector>

namespace anxfsi::meshing
{
/// Mesh sizes of one level, in mm. The wall is extruded from the lumen
/// surface in `solid_layers` equal layers; the fluid gets a geometric
/// boundary layer (see geometric_layers) and an isotropic core.
struct MeshSizes
{
  std::string level;         ///< name, for reports
  double core_size = 0;      ///< isotropic edge length (core and Γ_FSI)
  double bl_first_layer = 0; ///< first fluid layer thickness (0: no BL)
  double bl_total = 0;       ///< total fluid boundary layer thickness
  double bl_growth = 1.2;    ///< target growth ratio between layers
  int solid_layers = 2;      ///< equal layers across the wall
  /// Aneurysm only (0: the mesh is uniform at core_size): edge length on
  /// and inside the sac, and at the neck; see aneurysm_size_at.
  double sac_size = 0;
  double neck_size = 0;
  /// Growth of the edge length per unit distance away from the sac and
  /// the neck (mm per mm) until it reaches core_size.
  double size_grading = 0;
  bool graded() const { return sac_size > 0; }
};

/// Levels of the aneurysm family.
///
/// "coarse", "medium", "fine", "paper": uniform core size; "paper" is the
/// paper's mesh (core 0.12, first layer 0.010, growth 1.2, BL 0.3, 6 wall
/// layers); the others scale it, keeping a boundary layer and at least 2
/// wall layers (ratios between them not constant).
///
/// "L1" ... "L4": the graded family for convergence studies. Level Lk is
/// L1 with every length divided by graded_level_ratio^(k-1): core, sac and
/// neck sizes, the size grading, the first boundary layer (and growth - 1,
/// so the layer thickness as a function of wall distance, first + (growth
/// - 1) d, scales too; the layer count grows); the total boundary layer
/// (0.3 mm) is geometry and stays. Wall layers: 2 ratio^(k-1), rounded.
/// @throws std::runtime_error for an unknown level
MeshSizes aneurysm_sizes(std::string_view level);

/// Length ratio between consecutive graded levels Lk and Lk+1.
constexpr double graded_level_ratio = 1.4142135623730951; // sqrt(2)

/// Levels of the pressure-wave tube: "C", "M", "F" (paper Table 1: 4/6/8
/// wall layers, core 0.70/0.48/0.35) and "tiny" for tests.
/// @throws std::runtime_error for an unknown level
MeshSizes tube_sizes(std::string_view level);

/// Sizes for fluid-only tubes in convergence studies: core size `h`, no
/// boundary layer, so that halving `h` refines the whole mesh uniformly.
MeshSizes fluid_tube_sizes(double h);

/// All level names accepted by aneurysm_sizes and tube_sizes.
std::vector<std::string> aneurysm_levels();
std::vector<std::string> tube_levels();

/// How the wall is divided into artery and aneurysm (the weak region).
enum class WeakRegionRule
{
  /// The lumen surface is split along the curve where it crosses the torus
  /// of tube radius `weak_region_distance` about the centreline circle;
  /// gmsh meshes that curve as mesh edges, and each wall cell takes the
  /// side of the lumen triangle it is extruded from. The boundary is the
  /// same surface at every mesh level.
  conforming,
  /// Per cell by its centroid's distance from the centreline circle
  /// (`aneurysm_wall_distance`): the benchmark's default rule, jagged and
  /// moving with the mesh.
  centroid,
};

/// The idealised aneurysm (benchmark geometry R), lengths in mm. The lumen
/// is half a torus (y >= 0, centreline circle of radius `torus_radius` in
/// the x-y plane) fused with a sphere (the dome) centred at (0,
/// `sphere_height`, 0); the wall is `wall` thick around the whole lumen.
struct AneurysmGeometry
{
  double torus_radius = 4.3;
  double lumen_radius = 1.4;
  double wall = 0.2;
  double sphere_radius = 2.2;
  double sphere_height = 7.0;
  /// Radius of the fillet rounding the neck (0: sharp neck). The paper
  /// gives none. 0.5 mm is our default: the wall is extruded outwards from
  /// the lumen, and on the neck's concave side the outer wall surface has
  /// radius fillet - wall, so the fillet must clearly exceed the wall
  /// (0.2) for well-shaped wall cells; 0.5 keeps the outer radius at 0.3,
  /// i.e. more than one wall thickness, while changing the lumen volume by
  /// well under 1 %.
  double neck_fillet = 0.5;
  /// A closed STL surface replacing the sphere (empty: the sphere). It is
  /// fused with the half torus as it is; it must overlap the torus lumen
  /// so that the union has a single neck. The fillet is attempted and
  /// skipped if OpenCASCADE refuses it on the faceted neck.
  std::string dome_stl;
  /// The weak-region rule. STL domes support only the centroid rule (their
  /// lumen is a remeshed and smoothed triangulation, not an OCC surface).
  WeakRegionRule weak_region = WeakRegionRule::conforming;
  /// Conforming rule: the lumen is split where its distance from the
  /// centreline circle is this (mm; the curve lies on the neck fillet).
  /// The default 1.515 mm reproduces the centroid rule's region: it gives
  /// the same aneurysm wall volume as the centroid rule at the medium and
  /// fine levels (to 0.1 %). A purely geometric estimate agrees: the lumen
  /// points whose mid-wall point (half a wall out along the normal) lies
  /// at lumen_radius + wall = 1.6 mm from the circle are 1.527-1.532 mm
  /// from it all along the neck.
  double weak_region_distance = 1.515;
  /// Centroid rule: solid cells whose centroid is farther than this from
  /// the torus centreline circle are tagged aneurysm (< 0: lumen_radius +
  /// wall).
  double aneurysm_wall_distance = -1;
  /// Fluid cells whose centroid is farther than this from the centreline
  /// circle are tagged sac (< 0: lumen_radius).
  double sac_distance = -1;
};

/// The pressure-wave tube: axis z from 0 to `length`, inlet at z = 0.
/// `wall` = 0 gives a fluid-only tube whose lumen surface is tagged fsi.
struct TubeGeometry
{
  double radius = 5.0;
  double length = 50.0;
  double wall = 1.0;
};

/// Distance from `p` to the aneurysm's torus centreline circle.
double centreline_distance(const AneurysmGeometry& g, const double* p);

/// Target edge length at `p` for graded sizes (core_size if not graded):
/// the smallest of core_size, sac_size + grading * (distance outside the
/// dome sphere), and neck_size + grading * (distance beyond a band of one
/// fillet radius about the neck), where the distance from the neck is the
/// larger of the distances from the torus and from the sphere surface
/// (zero on the curve where they meet, which the fillet rounds). The
/// sphere's ball holds the whole sac and the neck orifice, where the jet
/// enters. Used for the lumen surface (gmsh) and the fluid core (TetGen).
double aneurysm_size_at(const AneurysmGeometry& g, const MeshSizes& sizes,
                        const double* p);

/// Exact measures of the aneurysm lumen's CAD model (with its fillet).
struct CadMeasures
{
  double lumen_volume = 0; ///< mm^3
  double wall_area = 0;    ///< lumen wall (Γ_FSI) area, mm^2
  /// Conforming weak region: area of the lumen wall's aneurysm patch
  /// (farther than weak_region_distance from the centreline), mm^2; 0 for
  /// the centroid rule.
  double aneurysm_wall_area = 0;
};

/// Measure the lumen of `geometry` as OpenCASCADE builds it (no mesh).
CadMeasures aneurysm_cad_measures(const AneurysmGeometry& geometry,
                                  const GmshOptions& options = {});

/// Mesh the aneurysm geometry (fluid: fluid/sac cells; solid:
/// artery/aneurysm cells; facets inlet, outlet, fsi, exterior, clamp_inlet,
/// clamp_outlet). The inlet is the disc y = 0 around (-torus_radius, 0, 0).
/// @throws std::runtime_error if gmsh fails or the dome STL is unusable
TetMesh mesh_aneurysm(const AneurysmGeometry& geometry, const MeshSizes& sizes,
                      const GmshOptions& options = {});

/// Mesh the tube (cells fluid/artery; facets inlet z = 0, outlet z =
/// length, fsi, and with a wall exterior, clamp_inlet, clamp_outlet).
TetMesh mesh_tube(const TubeGeometry& geometry, const MeshSizes& sizes,
                  const GmshOptions& options = {});
} // namespace anxfsi::meshing
