// The layered-wall meshing method shared by every benchmark geometry: from a
// triangulated lumen wall to one tetrahedral mesh of lumen and wall whose
// fluid and solid cells share the lumen-wall nodes.
#pragma once

#include "anxfsi/core/tet_mesh.h"
#include "meshing/core_fill.h"
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace anxfsi::meshing
{
using Point = std::array<double, 3>;

/// A triangulated lumen wall (the future Γ_FSI), open where the vessel is
/// cut by its inlet and outlet planes.
struct LumenSurface
{
  std::vector<double> x;               ///< 3 coordinates per node
  std::vector<std::int64_t> triangles; ///< 3 node indices per triangle
  /// Optional patch number (0, 1, ...) of each triangle, e.g. artery and
  /// aneurysm; patches meet along mesh edges. Empty: one patch. The wall
  /// cells extruded from a triangle inherit its patch (CellTagger).
  std::vector<std::int32_t> patch;
};

/// A plane section of the vessel: a disc of the lumen (tagged `fluid_tag`)
/// surrounded by an annulus of the wall (tagged `solid_tag`).
struct CutPlane
{
  Point centre;  ///< centre of the section, on the plane
  Point normal;  ///< unit normal pointing out of the domain
  double radius; ///< every face of the section lies within this of `centre`
  std::int32_t fluid_tag;
  std::int32_t solid_tag;
};

/// The layers extruded from the lumen wall and the size of the core mesh.
struct LayerSpec
{
  /// Cumulative heights of the solid layers, outwards (empty: no wall).
  std::vector<double> wall_heights;
  /// Optional factor on wall_heights at each lumen node (a wall whose
  /// thickness varies); empty: 1 everywhere.
  std::vector<double> wall_scale;
  /// Cumulative heights of the fluid boundary layers, inwards (empty: none).
  std::vector<double> boundary_layer_heights;
  /// Optional factor on boundary_layer_heights at each lumen node (a layer
  /// thinned locally, thin_boundary_layer); empty: 1 everywhere.
  std::vector<double> boundary_layer_scale;
  /// Target edge length of the isotropic fluid core and of the section discs.
  double core_size = 0;
  /// Optional graded edge length of the fluid core (values <= core_size);
  /// empty: core_size everywhere.
  SizeField core_size_field;
};

/// The directions gmsh extrudes the layers along: at each lumen node the
/// normalised mean of the unit normals of its triangles (out of the lumen
/// for an outward surface).
std::vector<Point> extrusion_normals(const LumenSurface& wall);

/// A fluid boundary layer thinned where it would fold: a factor per lumen
/// node on the layer's heights.
struct BoundaryLayerThinning
{
  std::vector<double> scale; ///< per lumen node, in (0, 1]
  std::int64_t thinned = 0;  ///< nodes with a factor below 1
  double thinnest = 1;       ///< the smallest factor
  Point where{};             ///< its node
  bool folds = false;        ///< still folds at a tenth of the thickness
};

/// Thin the boundary layer of total height `total` (extruded inwards along
/// extrusion_normals) until no triangle of any of its layers (`heights`,
/// cumulative, the last = total) turns over or collapses to a fifth of its
/// area across the normal, and its inner surface crosses nowhere: the
/// nodes of offending triangles lose 30 % per round, and no node's factor
/// exceeds its neighbours' by more than 1 / 0.7 (a graded thinning). At a
/// crease sharper than the layer, or where the lumen is narrower than twice
/// the layer, the columns would cross.
BoundaryLayerThinning thin_boundary_layer(const LumenSurface& wall,
                                          const std::vector<double>& heights);

/// Tag of a cell from its centroid, whether it is a wall (solid) cell and,
/// for a wall cell of a surface with patches, the patch of the lumen
/// triangle it was extruded from (-1 otherwise).
using CellTagger = std::function<std::int32_t(const Point& centroid, bool solid,
                                              std::int32_t patch)>;

/// Cumulative heights of `n` equal layers of total thickness `total`.
std::vector<double> equal_layers(double total, int n);

/// Cumulative heights of a geometric boundary layer whose first layer is
/// `first` thick and whose total is `total`. The number of layers is the one
/// whose exact growth ratio is closest to `growth`; that ratio is then used,
/// so both the first layer and the total are met exactly.
std::vector<double> geometric_layers(double first, double total, double growth);

/// Collect the triangles of surfaces `surface_tags` of the current gmsh
/// model (already meshed in 2D), with shared nodes merged. If `patches` is
/// not empty, it gives the patch of each surface (same length as
/// `surface_tags`) and the result carries it per triangle.
LumenSurface lumen_surface_from_model(const std::vector<int>& surface_tags,
                                      const std::vector<int>& patches = {});

/// Renumber the nodes of `surface` in lexicographic order of their
/// coordinates and its triangles in order of their nodes (each rotated to
/// start at its smallest node, so orientations are kept); -0 becomes +0.
/// The result depends only on the set of triangles, not on their order:
/// OpenCASCADE numbers the faces of a boolean result in an order that can
/// change from run to run, and with them gmsh's surface nodes. Patches
/// follow their triangles.
/// @throws std::runtime_error if two nodes have the same coordinates
void canonical_order(LumenSurface& surface);

/// Remesh a triangulated surface with triangles of size `h`, keeping its
/// open boundaries and its feature edges (dihedral angle above
/// `feature_angle_deg`) as curves. Used for faceted input (STL domes) whose
/// facet edges would otherwise constrain the mesh. Needs an initialised
/// gmsh; leaves no model behind. With a `size_field` (values <= h) the
/// triangles follow it instead of the constant h.
LumenSurface remesh_surface(const LumenSurface& surface, double h,
                            double feature_angle_deg,
                            const SizeField& size_field = {});

/// Round the sharp edges of a triangulated surface (dihedral angle above
/// `feature_angle_deg`): nodes closer than `radius` to a sharp edge are
/// moved by Laplacian smoothing, which rounds the edge over about that
/// width. Open boundaries stay fixed. Used as the neck "fillet" of STL
/// domes, where OpenCASCADE cannot fillet.
/// @return the number of sharp-edge nodes found
std::int64_t round_sharp_edges(LumenSurface& surface, double feature_angle_deg,
                               double radius);

/// Triangles by their connected components (through shared edges).
struct Components
{
  std::vector<std::size_t> of_triangle; ///< component of each triangle
  std::size_t count = 0;
};

/// Make each connected component's triangles traverse every shared edge in
/// opposite directions, flipping triangles of `tri` (3 nodes each) where
/// needed; the first triangle of each component keeps its orientation.
/// @throws std::runtime_error if an edge is shared by more than two
/// triangles or a component is not orientable (a Moebius strip)
Components orient_coherently(std::vector<std::int64_t>& tri);

/// Orient all triangles consistently with normals pointing out of the
/// lumen. `cut_axis` is the normal direction (up to sign) shared by all cut
/// planes; it makes the enclosed-volume test independent of the open ends.
/// @throws std::runtime_error if the surface is not orientable or an edge
/// is shared by more than two triangles.
void orient_outward(LumenSurface& wall, const Point& cut_axis);

/// Mesh lumen and wall: extrude `layers.wall_heights` outwards (solid),
/// `layers.boundary_layer_heights` inwards (fluid boundary layer, prisms
/// split into tetrahedra), close the sections with plane surfaces and fill
/// the core with isotropic tetrahedra. Nodes on the section planes are then
/// projected onto them exactly (vertex normals at the rims are not exactly
/// in-plane). Triangles are tagged: sections by `planes`, lumen wall fsi
/// (fluid/solid interface, or fluid boundary without a wall), outer wall
/// exterior. If `wall` has patches, each wall cell gets the patch of the
/// lumen triangle whose prism column holds it (found from the extrusion's
/// node columns, not from the cell's position), so the patch boundary is
/// the ruled surface through the wall along the extrusion. Needs an
/// initialised gmsh; meshes the layers in a model "anxfsi_layered" of its
/// own and removes it before filling the core.
/// @throws std::runtime_error if gmsh creates non-tetrahedral cells, the
/// projection onto the planes inverts a cell, or a wall cell lies in no
/// prism column of the lumen.
TetMesh layered_mesh(const LumenSurface& wall, const LayerSpec& layers,
                     const std::vector<CutPlane>& planes,
                     const CellTagger& tag_cell);
} // namespace anxfsi::meshing
