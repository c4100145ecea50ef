// Geometry of one tetrahedron or triangle from its vertex coordinates: the
// single place where volumes, areas and shape measures are computed.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

namespace anxfsi::geometry
{
using Point = std::array<double, 3>;

inline Point sub(const Point& a, const Point& b)
{
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
inline Point cross(const Point& a, const Point& b)
{
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
          a[0] * b[1] - a[1] * b[0]};
}
inline double dot(const Point& a, const Point& b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline double norm(const Point& a) { return std::sqrt(dot(a, a)); }

/// Node i of a flat coordinate array (3 per node).
inline Point node(const std::vector<double>& x, std::int64_t i)
{
  return {x[3 * i], x[3 * i + 1], x[3 * i + 2]};
}

/// Signed volume (positive if p1, p2, p3 turn counter-clockwise seen from
/// the side opposite p0).
inline double signed_volume(const std::array<Point, 4>& p)
{
  return dot(sub(p[1], p[0]), cross(sub(p[2], p[0]), sub(p[3], p[0]))) / 6.0;
}

inline double triangle_area(const Point& a, const Point& b, const Point& c)
{
  return 0.5 * norm(cross(sub(b, a), sub(c, a)));
}

/// Shape of one tetrahedron.
struct TetShape
{
  double volume;           ///< signed
  double min_dihedral_deg; ///< smallest dihedral angle
  double max_dihedral_deg; ///< largest dihedral angle
  /// Mean ratio 12 (3|V|)^(2/3) / sum of squared edge lengths: 1 for the
  /// regular tetrahedron, 0 for a flat one.
  double mean_ratio;
};

inline TetShape tet_shape(const std::array<Point, 4>& p)
{
  TetShape s{signed_volume(p), 180, 0, 0};
  // The edge (i, j) is shared by the faces opposite k and l; the dihedral
  // angle there is the angle between the two faces' planes along the edge.
  constexpr std::array<std::array<int, 4>, 6> edges{{{0, 1, 2, 3},
                                                     {0, 2, 1, 3},
                                                     {0, 3, 1, 2},
                                                     {1, 2, 0, 3},
                                                     {1, 3, 0, 2},
                                                     {2, 3, 0, 1}}};
  double edges2 = 0;
  for (auto [i, j, k, l] : edges)
  {
    const Point e = sub(p[j], p[i]);
    edges2 += dot(e, e);
    const Point nk = cross(e, sub(p[k], p[i])), nl = cross(e, sub(p[l], p[i]));
    const double cosine = dot(nk, nl) / (norm(nk) * norm(nl));
    const double angle =
        std::acos(std::clamp(cosine, -1.0, 1.0)) * 180 / std::numbers::pi;
    s.min_dihedral_deg = std::min(s.min_dihedral_deg, angle);
    s.max_dihedral_deg = std::max(s.max_dihedral_deg, angle);
  }
  s.mean_ratio = 12 * std::cbrt(std::pow(3 * std::abs(s.volume), 2)) / edges2;
  return s;
}
} // namespace anxfsi::geometry
