// The aneurysm of a vessel surface found without a ball from the case:
// the connected part of the lumen whose inscribed spheres are clearly
// larger than the vessel feeding it.
#pragma once

#include "meshing/surface_openings.h"
#include <functional>
#include <string>
#include <vector>

namespace anxfsi::meshing
{
/// Unit area-weighted node normals of a triangulated surface.
std::vector<Point> vertex_normals(const LumenSurface& s);

/// The largest sphere inside a closed-enough surface that touches it at
/// each node, centred on the node's inward normal (the shrinking-ball
/// construction of the medial axis, Ma, Bae, Choi and Lee 2012), found
/// against the surface's nodes; at most `r_max`.
struct InscribedSpheres
{
  std::vector<double> radius; ///< by node
  std::vector<Point> centre;  ///< by node
};

/// @pre `surface` is oriented with its normals out of the lumen
InscribedSpheres inscribed_spheres(const LumenSurface& surface, double r_max);

/// One boundary loop of the aneurysm patch on the lumen.
struct Neck
{
  double length = 0;
  Point centre{};    ///< of the loop's edges, by length
  double radius = 0; ///< sqrt(|fan area vector| / pi)
};

/// The region found: patch 1 for aneurysm triangles, with what describes it.
struct AneurysmRegion
{
  std::vector<std::int32_t> patch; ///< by lumen triangle
  double area = 0;
  Point centroid{};           ///< of the patch, by area
  Point ball_centre{};        ///< the largest inscribed sphere touching it
  double ball_radius = 0;     ///< (the equivalent ball)
  double vessel_radius = 0;   ///< the reference: the largest opening's
  double outside_largest = 0; ///< largest sphere touching the rest
  Point outside_at{};         ///< where it touches
  std::vector<Neck> necks;
};

/// The aneurysm: lumen triangles whose nodes' inscribed spheres average
/// more than `ratio` x the largest opening's radius seed it; the largest
/// connected seed (by area) grows through neighbours above `grow_ratio` x
/// that radius, then takes in the holes it encloses and is smoothed (a
/// triangle with two of three neighbours on the other side changes side).
/// @throws std::runtime_error naming `where` and the largest sphere found
/// if no triangle exceeds the threshold (no dilation)
AneurysmRegion find_aneurysm(const LumenSurface& lumen,
                             const std::vector<Opening>& openings, double ratio,
                             double grow_ratio, const std::string& where);

/// Whether a point is nearer to (a triangle centroid of) patch 1 of
/// `lumen` than to the rest: the sac cells of a found aneurysm.
std::function<bool(const Point&)> nearer_to_patch(const LumenSurface& lumen);

/// The region as text (area, centroid, equivalent ball, necks, the
/// reference radius and the largest sphere outside), lengths in `unit`.
std::string describe(const AneurysmRegion& region, const std::string& unit);
} // namespace anxfsi::meshing
