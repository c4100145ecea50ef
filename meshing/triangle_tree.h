// A bounding-box tree over the triangles of a surface: the first hit of a
// ray in about log N box tests instead of a test of every triangle.
#pragma once

#include "meshing/layered_mesh.h"
#include <cstdint>
#include <vector>

namespace anxfsi::meshing
{
/// Distance along the ray from `o` in direction `d` to triangle (a, b, c),
/// in units of |d|, or a negative number (Moeller-Trumbore).
double ray_hit(const Point& o, const Point& d, const Point& a, const Point& b,
               const Point& c);

/// The triangles of a surface in a tree of axis-aligned boxes, split at
/// the median centroid along the longest side (built in O(N log N)).
class TriangleTree
{
public:
  /// Over the triangles of `surface`, which must outlive the tree.
  explicit TriangleTree(const LumenSurface& surface);

  /// The smallest ray_hit above `t_min` from `o` along `d` over the
  /// triangles that do not have node `skip` (-1: none), or a negative
  /// number if there is none: the same value as the loop over all
  /// triangles.
  double first_hit(const Point& o, const Point& d, std::int64_t skip,
                   double t_min) const;

private:
  struct Box
  {
    Point lo, hi;
    std::int32_t left = -1, right = -1; ///< children (-1: a leaf)
    std::int32_t begin = 0, end = 0;    ///< a leaf's range of _order
  };
  std::int32_t build(std::int32_t begin, std::int32_t end);
  Point corner(std::int32_t t, int k) const;

  const LumenSurface& _surface;
  std::vector<std::int32_t> _order; ///< triangles, grouped by leaf
  std::vector<Point> _centroid;
  std::vector<Box> _boxes;
};
} // namespace anxfsi::meshing
