// Cleaning a segmented vessel surface before its openings are found: one
// node per point, no degenerate or repeated faces, one connected piece,
// consistently oriented triangles.
#pragma once

#include "meshing/layered_mesh.h"
#include "meshing/surface_io.h"
#include <cstdint>
#include <string>

namespace anxfsi::meshing
{
/// What clean_surface changed.
struct CleaningReport
{
  std::int64_t input_nodes = 0, input_triangles = 0;
  std::int64_t polygons_split = 0;     ///< faces with > 3 corners
  std::int64_t merged_nodes = 0;       ///< nodes removed by merging
  std::int64_t degenerate = 0;         ///< faces with a repeated node
  std::int64_t duplicates = 0;         ///< faces given twice
  std::int64_t dropped_components = 0; ///< pieces apart from the largest
  std::int64_t dropped_triangles = 0;  ///< their faces
};

/// Merge points closer than 1e-7 of the bounding-box diagonal (snapped to
/// a grid of that spacing), drop faces with a repeated node and repeated
/// faces, keep the largest connected piece and orient it coherently
/// (the outward sign is set later, with the openings). Each triangle's
/// patch is the solid/piece of the file it came from.
/// @throws std::runtime_error naming `where`: "non-manifold edge at (x, y,
/// z)" (shared by more than two faces), "not orientable", "no faces left"
LumenSurface clean_surface(const SurfaceFile& raw, const std::string& where,
                           CleaningReport& report);

/// The triangles t of `s` with keep[t] (and their patches), with only the
/// nodes they use, renumbered in order of first use.
LumenSurface keep_triangles(const LumenSurface& s,
                            const std::vector<char>& keep);
} // namespace anxfsi::meshing
