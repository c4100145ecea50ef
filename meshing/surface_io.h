// Reading segmented vessel surfaces: STL (ASCII with one or more solids, or
// binary) and VTK PolyData XML (.vtp), each optionally gzip-compressed.
#pragma once

#include "meshing/layered_mesh.h"
#include <filesystem>
#include <string>
#include <vector>

namespace anxfsi::meshing
{
/// A surface as read: a triangle soup (no nodes merged yet), each
/// triangle with the index of the STL solid (or VTP piece) it came from.
struct SurfaceFile
{
  std::vector<double> x;                ///< 3 coordinates per node
  std::vector<std::int64_t> triangles;  ///< 3 node indices per triangle
  std::vector<std::int32_t> solid;      ///< per triangle: its solid/piece
  std::vector<std::string> solid_names; ///< per solid ("" when unnamed)
  /// Polygons with more than 3 corners that were fan-triangulated.
  std::int64_t polygons_split = 0;
};

/// Read `file` by its extension: .stl, .vtp, optionally followed by .gz.
/// VTP: ASCII or base64 "binary" DataArrays (not the appended or
/// zlib-compressed encodings); Polys only (Strips are refused).
/// @throws std::runtime_error naming the file and the cause
SurfaceFile read_surface_file(const std::filesystem::path& file);

/// The extension that decides the format: ".stl" or ".vtp" (a trailing
/// ".gz" is skipped), lower case.
std::string surface_format(const std::filesystem::path& file);
} // namespace anxfsi::meshing
