"""Table 2's spots on a rigid run's wall: the dome region, the impingement
spot and the fundus. One definition, used by report.py (the WSS columns)
and render_views.py (the spots marked on the wall views).

Dome (the sac wall the spots are picked on), lengths in mm:
  geometry R (the sphere, meshing/benchmark_family.h): the wall nodes on
  the sphere (centre (0, sphere_height, 0), radius r_s) beyond the neck
  fillet (radius rho). The fillet is a ball of radius rho rolled between
  the torus tube (centreline circle R_t, lumen radius r_t) and the sphere:
  where it touches the sphere at p its centre is c + (r_s + rho) (p - c) /
  r_s, and it touches the sphere, not the torus, while that centre is at
  least r_t + rho from the centreline circle. So a node p is dome if
    | |p - c| - r_s | <= tol  and  d(c + (r_s + rho) (p - c) / |p - c|) >= r_t + rho - tol
  (d: distance from the centreline circle). The fillet's far edge is the
  curve of equality: 1.968 mm from the centreline in the plane z = 0
  (points (+-1.939, 5.961, 0)), 1.786 mm in the plane x = 0 ((0, 5.345,
  +-1.449)); the fillet band spans 1.4 ... 1.97 mm, so no single
  centreline distance separates it from the dome (the fillet's edge is a
  curve of the mesh: nodes lie on it). tol = 0.02 rho (10 um): the nodes
  on the fillet's edge miss the exact tangent curve by up to 4.25 um
  (OpenCASCADE's fillet is an approximation; measured on the R2 meshes
  of tests/data/runs and of the coarse and medium levels: 12, 26 and 46
  edge nodes, all within 4.25 um, and within 3.3 um of the sphere), the
  nearest node inside the fillet fails the ball test by 0.15 mm. rho = 0
  (a sharp neck) leaves the sphere outside the torus lumen.
  STL domes (mesh.dome, meshing/domes.cpp): no fillet; the neck is rounded
  on the surface mesh by moving the nodes within rho (neck_fillet, 0.5) of
  the sharp neck edge (meshing/layered_mesh.cpp round_sharp_edges). The
  neck edge lies on the torus (r_t from the centreline), so the band
  starts within r_t + rho of it, and the smoothing moves some of its nodes
  a little outwards: measured on the bleb, ellipsoid and tilted domes at
  coarse and the bleb at medium, nodes off both the STL and the torus
  (by 4-52 um) reach 1.924 mm, and beyond 2.0 mm every node is on the STL.
  Dome = d > r_t + 1.2 rho (2.0 mm), y > 0.
  Surface meshes (mesh.family "surface", a segmented vessel): the mesh's
  `aneurysm` wall, as the run wrote it into wall.xdmf (the field
  `aneurysm`, 1 at the nodes of the aneurysm wall's lumen facets; since
  2026-12-25): the wall nodes where it is 1, so found regions ([mesh.surface]
  aneurysm = "auto") and balls alike. Run folders without the field fall
  back to the case's aneurysm ball ([mesh.surface] aneurysm_centre,
  aneurysm_radius): the wall nodes inside it (the mesh takes the lumen
  triangles whose centroid is inside, so the two differ on the ball's rim
  only, and there edge_of marks the nodes); an "auto" case without the
  field is refused. No centreline and no mirror symmetry: distances are
  from the region's centroid (area-weighted, of the marked wall
  triangles) or the ball's centre, the fields are not mirror-averaged
  (run_folder.AneurysmRegion).
Impingement: the jet footprint's centre. The footprint is the dome around
  its largest systolic WSS (mirror-averaged where symmetric, below) where
  WSS is at least FOOTPRINT_LEVEL (1/2) of it, connected through wall
  edges; the spot is its node (z >= 0 where symmetric) nearest to its
  centroid weighted by WSS times nodal area. Why not the largest value:
  on R2_rigid it sits on the dome's edge, the fillet's far edge, at every
  level (coarse (1.87, 5.92, -0.42) mm, medium (1.92, 5.95, 0.24) mm,
  1.96-1.97 mm from the centreline): the jet's WSS falls monotonically
  from the neck lip over the fillet into the dome, so the largest dome
  value marks where the dome region is cut, not the jet, and it moves
  along the edge between meshes. A largest interior local maximum does
  not exist on the distal dome (coarse: only a 3 Pa one on the proximal
  side; medium: none). The footprint centre is stable: coarse centroid
  (2.02, 6.52, -0.03) mm -> node (2.10, 6.35, 0.00) mm, medium (1.99,
  6.45, 0.01) mm -> node (2.11, 6.38, 0.01) mm, 2.39 / 2.42 mm from the
  centreline, 0.04 mm apart (levels 0.3-0.7 of the maximum move it by at
  most 0.26 mm). The report says where the dome's largest value is and
  whether it is on the edge.
Fundus: the centre of the dome's low-TAWSS region: the dome node (z >= 0
  where symmetric) of the lowest patch mean of TAWSS, the area-weighted
  mean over the dome within FUNDUS_PATCH_RADIUS (1.5 mm, straight-line) of
  the node; its value is the point value there (the paper's "point
  featuring the lowest TAWSS"), the patch mean beside it. Where the geometry
  is symmetric in z (R; the ellipsoid and tilted domes, built symmetric in
  meshing/domes.cpp) TAWSS is first mirror-averaged, f_sym(x) = (f(x) +
  f(Mx)) / 2 with M: z -> -z, f(Mx) linear on the wall triangle nearest to
  Mx (a mesh has no node at Mx in general), and the pick is the point with
  z >= 0 of its mirror pair, Mx reported beside it. Without the symmetry
  (the bleb dome, other STL domes) the same rule on the plain TAWSS. The
  description lists the two lowest valleys (local minima at least
  VALLEY_SEPARATION apart) by point value and by patch mean, and warns
  when the two lowest patch means are within 10 %.
  Why a patch: the paper's fundus is the low-TAWSS region the flow hardly
  reaches ("as flow penetrates farther into the aneurysm dome, WSS at the
  fundus increases"; "renders the fundus more accessible"), located "as the
  point featuring the lowest TAWSS" on the rigid run. On R2_rigid the dome
  has two valleys of similar depth: a narrow one on the dome's sides (z =
  +-2.2 mm, where the sac vortex's axis meets the wall) and a broad one
  on its proximal side (x = -2.1 mm, where the returning flow leaves the
  dome). The lowest point value is the narrow one at L1 and L2 (0.32 /
  0.58 Pa, against 0.53 / 0.67 Pa), the broad one at L3: the narrow
  valley's value rises fastest with the mesh (it is the least resolved
  feature), so the point rule jumps 3.0 mm between the levels. The patch
  compares regions: a valley narrower than it cannot outweigh a broad one
  of about the same depth. Its radius is the low-TAWSS region's size: the
  1.5 mm disc holds 14-15 % of the R dome's 50 mm2 (the dome's lowest 10 %
  by area lies below 0.58 / 0.82 Pa at L1 / L2). Smaller radii do not
  decide (the projection runs: 1-1.25 mm pick the side valley at L1 and
  the proximal one at L2, 2.7-3.0 mm apart; 0.5 mm the side valley at
  both; 1.5 and 1.75 mm move 0.35 mm), larger ones average over a fifth of the dome and more and move
  again (2 mm: 0.73 mm). L1 still warns (the two patch means 0.647 / 0.666
  Pa). Also tried: the dome apex (farthest from the neck plane; stable by
  construction but TAWSS 1.0-1.2 Pa there, not low, so not the paper's
  fundus), the lowest point on the dome's distal half (jumps 2.9 mm
  between L1 and L2), the centroid of the dome's lowest 5 / 10 / 20 % by
  area (1.5 / 1.1 / 0.7 mm between L1 and L2), and the former rule, the
  plain mirror-averaged minimum (3.0 mm between L2 and L3).
Runs with Debian's /usr/bin/python3 and with pvpython (numpy only).
"""
import numpy as np

from run_folder import LUMEN_RADIUS_MM, TORUS_RADIUS_MM

SYMMETRIC_DOMES = ("", "ellipsoid", "tilted")  # mirror-symmetric in z by construction
STL_BAND = 1.2  # an STL dome's neck band: out to r_t + STL_BAND neck_fillet


class Geometry:
    """What the rules need of a run's mesh geometry, in m."""

    def __init__(self, run):
        g = run.geometry_m
        self.torus_radius = g("torus_radius", TORUS_RADIUS_MM)
        self.lumen_radius = g("lumen_radius", LUMEN_RADIUS_MM)
        self.sphere_centre = np.array([0.0, g("sphere_height", 7.0), 0.0])
        self.sphere_radius = g("sphere_radius", 2.2)
        self.fillet = g("neck_fillet", 0.5)
        mesh = run.case.get("mesh", {})
        self.dome = mesh.get("dome", "")
        self.region = run.aneurysm_region()
        self.symmetric = self.region is None and self.dome in SYMMETRIC_DOMES

    def centreline_distance(self, x):
        """Distance from the torus centreline (NaN on a surface mesh: it has
        none; see reference_distance)."""
        if self.region is not None:
            return np.full(len(x), np.nan)
        return np.hypot(np.hypot(x[:, 0], x[:, 1]) - self.torus_radius, x[:, 2])

    def reference_distance(self, x):
        """(distance [m] of each point from the geometry's reference, its
        name): the torus centreline, or a surface mesh's aneurysm region's
        centroid (its ball's centre without the region field)."""
        if self.region is not None:
            return np.linalg.norm(x - self.region.centre, axis=1), self.region.centre_name
        return self.centreline_distance(x), "the centreline"

    def describe(self):
        mm = lambda v: f"{1e3 * v:g}"
        if self.region is not None:
            return self.region.describe()
        if not self.dome:
            return (f"sphere dome (centre (0, {mm(self.sphere_centre[1])}, 0) mm, radius "
                    f"{mm(self.sphere_radius)} mm) beyond the {mm(self.fillet)} mm neck "
                    "fillet")
        return (f"STL dome '{self.dome}': wall nodes farther than "
                f"{mm(self.lumen_radius + STL_BAND * self.fillet)} mm (lumen radius + "
                "the neck smoothing's band) from the torus centreline")


def dome_mask(x, geometry):
    """The dome nodes of wall nodes x (N, 3) [m] (module docstring)."""
    g = geometry
    if g.region is not None:
        return g.region.contains(x)
    if g.dome:
        d = g.centreline_distance(x)
        return (d > g.lumen_radius + STL_BAND * g.fillet) & (x[:, 1] > 0)
    tol = 0.02 * g.fillet if g.fillet > 0 else 1e-4 * g.lumen_radius
    r = np.linalg.norm(x - g.sphere_centre, axis=1)
    ball = g.sphere_centre + (x - g.sphere_centre) * ((g.sphere_radius + g.fillet)
                                                       / np.maximum(r, 1e-300))[:, None]
    return (np.abs(r - g.sphere_radius) <= tol) \
        & (g.centreline_distance(ball) >= g.lumen_radius + g.fillet - tol)


class WallSurface:
    """The wall triangles over the nodes x (N, 3): node neighbours and
    linear interpolation at points near the surface."""

    def __init__(self, x, triangles):
        if triangles is None or len(triangles) == 0:
            raise ValueError("the wall file has no wall triangles (no mesh topology)")
        self.x, self.triangles = x, np.asarray(triangles, dtype=np.int64)
        t = self.triangles
        e = np.sort(np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [0, 2]]]), axis=1)
        self.edges = np.unique(e, axis=0)
        # node -> its triangles, padded with -1
        owner = np.repeat(np.arange(len(t)), 3)
        node = t.ravel()
        order = np.argsort(node, kind="stable")
        node, owner = node[order], owner[order]
        count = np.bincount(node, minlength=len(x))
        start = np.concatenate([[0], np.cumsum(count)[:-1]])
        self.node_triangles = np.full((len(x), max(count.max(), 1)), -1, dtype=np.int64)
        self.node_triangles[node, np.arange(len(node)) - start[node]] = owner

    def neighbour_max(self, values):
        """Per node, the largest value of its edge neighbours."""
        out = np.full(len(self.x), -np.inf)
        a, b = self.edges[:, 0], self.edges[:, 1]
        np.maximum.at(out, a, values[b])
        np.maximum.at(out, b, values[a])
        return out

    def closest(self, points, k=8, block=4096):
        """The wall point nearest to each of points (Q, 3): (its triangle
        (Q,), barycentric coordinates (Q, 3), distance (Q,)). Searched among
        the triangles of the k wall nodes nearest to the point, `block`
        points at a time."""
        if len(points) > block:
            parts = [self.closest(points[s:s + block], k, block)
                     for s in range(0, len(points), block)]
            return tuple(np.concatenate(p) for p in zip(*parts))
        knn = nearest_nodes(points, self.x, min(k, len(self.x)))
        cand = self.node_triangles[knn].reshape(len(points), -1)  # (Q, C), -1 padded
        valid = cand >= 0
        tri = self.triangles[np.maximum(cand, 0)]  # (Q, C, 3)
        a, b, c = (self.x[tri[..., i]] for i in range(3))
        p = points[:, None, :]
        best = np.full(cand.shape, np.inf)
        bary = np.zeros(cand.shape + (3,))
        # inside: the projection onto the triangle's plane
        ab, ac, ap = b - a, c - a, p - a
        d00, d01, d11 = (ab * ab).sum(-1), (ab * ac).sum(-1), (ac * ac).sum(-1)
        d20, d21 = (ap * ab).sum(-1), (ap * ac).sum(-1)
        den = np.where(d00 * d11 - d01 ** 2 > 0, d00 * d11 - d01 ** 2, np.inf)
        v, w = (d11 * d20 - d01 * d21) / den, (d00 * d21 - d01 * d20) / den
        u = 1 - v - w
        inside = (u >= 0) & (v >= 0) & (w >= 0)
        q = a + v[..., None] * ab + w[..., None] * ac
        dist = np.where(inside, np.linalg.norm(p - q, axis=-1), np.inf)
        take = dist < best
        best = np.where(take, dist, best)
        bary = np.where(take[..., None], np.stack([u, v, w], -1), bary)
        # else the nearest point of an edge
        for i, j in ((0, 1), (1, 2), (2, 0)):
            s, e = (a, b, c)[i], (a, b, c)[j]
            se = e - s
            t = np.clip(((p - s) * se).sum(-1) / np.maximum((se * se).sum(-1), 1e-300), 0, 1)
            dist = np.linalg.norm(p - (s + t[..., None] * se), axis=-1)
            take = dist < best
            best = np.where(take, dist, best)
            lam = np.zeros(cand.shape + (3,))
            lam[..., i], lam[..., j] = 1 - t, t
            bary = np.where(take[..., None], lam, bary)
        best = np.where(valid, best, np.inf)
        pick = np.argmin(best, axis=1)
        rows = np.arange(len(points))
        return cand[rows, pick], bary[rows, pick], best[rows, pick]

    def interpolate(self, values, points):
        """values (N,) on the nodes, linear on the nearest triangle at each
        point; and the points' distances from the wall."""
        t, lam, dist = self.closest(points)
        return (values[self.triangles[t]] * lam).sum(axis=1), dist


def nearest_nodes(points, x, k):
    """The k nodes of x nearest to each point (Q, k), nearest first."""
    try:
        from scipy.spatial import cKDTree

        _, j = cKDTree(x).query(points, k=k)
        return j.reshape(len(points), k)
    except ImportError:  # brute force in blocks of ~4 M distances
        out = np.empty((len(points), k), dtype=np.int64)
        step = max(1, (1 << 22) // max(len(x), 1))
        for s in range(0, len(points), step):
            d = np.linalg.norm(points[s:s + step, None, :] - x[None, :, :], axis=2)
            j = np.argpartition(d, k - 1, axis=1)[:, :k] if k < len(x) \
                else np.tile(np.arange(len(x)), (len(d), 1))
            order = np.argsort(np.take_along_axis(d, j, axis=1), axis=1)
            out[s:s + step] = np.take_along_axis(j, order, axis=1)
        return out


MIRROR = np.array([1.0, 1.0, -1.0])


class Spot:
    """A picked spot: x (3,) [m], the wall node it is (index into the
    field's nodes), the value the pick compared (value), the rule that
    picked it, mirror (the other point of a mirror pair, or None), on_edge
    (a dome node next to a non-dome one), notes (what a reader should
    know), warnings (what makes the pick doubtful); patch: the patch mean the
    rule compared, over patch_radius [m] (None if the rule compares points)."""

    def __init__(self, kind, field, index, value, rule, geometry, mirror=None,
                 on_edge=False, notes=(), warnings=()):
        self.kind, self.field, self.index, self.value = kind, field.name, int(index), value
        self.x = field.x[index].copy()
        self.rule, self.mirror, self.on_edge, self.notes = rule, mirror, on_edge, list(notes)
        self.warnings = list(warnings)
        self.patch, self.patch_radius = None, None
        self.centreline_distance = float(geometry.centreline_distance(self.x[None])[0])
        d, self.reference = geometry.reference_distance(self.x[None])
        self.reference_distance = float(d[0])

    def where(self):
        """'(x, y, z) mm, d mm from the centreline' (or from a surface mesh's
        aneurysm ball centre; and the mirror point)."""
        p = lambda v: "(" + ", ".join(f"{1e3 * c:.2f}" for c in v) + ") mm"
        text = f"{p(self.x)}, {1e3 * self.reference_distance:.2f} mm from {self.reference}"
        if self.mirror is not None:
            text += f", mirror point {p(self.mirror)}"
        return text

    def as_dict(self):
        return {"kind": self.kind, "field": self.field, "x": self.x.tolist(),
                "value": float(self.value), "rule": self.rule,
                "mirror": None if self.mirror is None else self.mirror.tolist(),
                "on_edge": bool(self.on_edge),
                "centreline_distance": self.centreline_distance,
                "reference_distance": self.reference_distance, "reference": self.reference,
                "notes": self.notes,
                "warnings": self.warnings, "patch": self.patch,
                "patch_radius": self.patch_radius}


def mirror_mean(field, surface, points):
    """(f(x) + f(Mx)) / 2 at wall points, f linear on the wall triangles."""
    f, _ = surface.interpolate(field.values, points)
    g, _ = surface.interpolate(field.values, points * MIRROR)
    return (f + g) / 2


FUNDUS_PATCH_RADIUS = 1.5e-3  # m, the patch the fundus rule compares (docstring)
VALLEY_SEPARATION = 1.0e-3  # m, local minima closer than this are one valley


def ball_means(x, values, weights, pool, radius, block=1 << 22):
    """Per pool node, the weighted mean of values over the pool nodes within
    radius (straight-line distance) of it; NaN elsewhere. Brute force in
    blocks of about `block` distances (scipy is optional)."""
    idx = np.flatnonzero(pool)
    p, v, w = x[idx], values[idx], weights[idx]
    out = np.full(len(x), np.nan)
    step = max(1, block // max(len(idx), 1))
    norm = (p * p).sum(axis=1)
    for s in range(0, len(idx), step):
        q = p[s:s + step]
        d2 = norm[s:s + step, None] + norm[None, :] - 2 * q @ p.T
        near = (d2 <= radius * radius) * w[None, :]
        out[idx[s:s + step]] = (near @ v) / near.sum(axis=1)
    return out


def valleys(values, pool, surface, separation=VALLEY_SEPARATION):
    """The local minima of values over the pool nodes (no pool neighbour
    lower), lowest first, each farther than separation from every lower
    one kept: one node per valley."""
    a, b = surface.edges[:, 0], surface.edges[:, 1]
    inside = pool[a] & pool[b]
    a, b = a[inside], b[inside]
    low = pool.copy()
    low[a[values[b] < values[a]]] = False
    low[b[values[a] < values[b]]] = False
    kept = []
    for i in np.flatnonzero(low)[np.argsort(values[low], kind="stable")]:
        if all(np.linalg.norm(surface.x[i] - surface.x[j]) > separation for j in kept):
            kept.append(int(i))
    return kept


def fundus(field, geometry, usable=None, radius=FUNDUS_PATCH_RADIUS):
    """The fundus Spot of a TAWSS WallField (module docstring); usable: the
    nodes that may be picked (default: all dome nodes). Its value is the
    point value (mirror-averaged where symmetric), its patch the mean the
    rule compared."""
    dome = dome_mask(field.x, geometry)
    pool = dome if usable is None else dome & usable
    if not pool.any():
        raise ValueError(f"no {field.name} node on the dome ({geometry.describe()})")
    surface = WallSurface(field.x, field.triangles)
    x, f = field.x, np.full(len(field.x), np.nan)
    notes, what = [], field.name
    if geometry.symmetric:
        half = pool & (x[:, 2] >= -1e-9 * geometry.sphere_radius)
        f[pool] = mirror_mean(field, surface, x[pool])
        _, gap = surface.interpolate(field.values, x[half] * MIRROR)
        notes.append(f"the mirrored dome nodes are up to {1e6 * gap.max():.3g} um off the wall")
        what = f"mirror-averaged {field.name}"
    else:
        half = pool
        f[pool] = field.values[pool]
    patch = ball_means(x, f, nodal_areas(surface), pool, radius)
    i = int(np.flatnonzero(half)[np.nanargmin(patch[half])])
    mm = lambda v: "(" + ", ".join(f"{1e3 * c:.2f}" for c in v) + ") mm"
    for name, v in (("point", f), (f"{1e3 * radius:g} mm patch", patch)):
        found = valleys(v, half, surface)
        notes.append(f"{what} valleys by {name} value: " + "; ".join(
            f"{mm(x[j])} point {f[j]:.4g} Pa, patch {patch[j]:.4g} Pa" for j in found[:3]))
    warnings = []
    found = valleys(patch, half, surface)
    if len(found) > 1 and patch[found[1]] < 1.1 * patch[found[0]]:
        warnings.append(f"two valleys of the patch mean within 10 %: {mm(x[found[0]])} "
                        f"{patch[found[0]]:.4g} Pa and {mm(x[found[1]])} "
                        f"{patch[found[1]]:.4g} Pa: the pick may change with the mesh")
    spot = Spot("fundus", field, i, f[i], f"lowest {1e3 * radius:g} mm patch mean of the "
                f"{what} on the dome" + (", of the mirror pair the point with z >= 0"
                                         if geometry.symmetric else
                                         " (a segmented vessel: no symmetry)"
                                         if geometry.region is not None else
                                         f" (the dome is not symmetric in z: "
                                         f"'{geometry.dome}')"),
                geometry, mirror=x[i] * MIRROR if geometry.symmetric else None,
                notes=notes, warnings=warnings)
    spot.patch, spot.patch_radius = float(patch[i]), radius
    return spot


def coordinate_rank(x):
    """Each node's rank in the lexicographic order of its coordinates: an
    order that does not depend on how a file numbers the nodes."""
    rank = np.empty(len(x), dtype=np.int64)
    rank[np.lexsort(x.T[::-1])] = np.arange(len(x))
    return rank


def nodal_areas(surface):
    """A third of the area of each node's wall triangles (m^2), the same
    bits however the file orders nodes and triangles (each triangle's
    vertices and each node's shares are taken in coordinate order), so that
    a restarted run's wall, written in another order, weighs alike."""
    x, t = surface.x, surface.triangles
    rank = coordinate_rank(x)
    t = np.take_along_axis(t, np.argsort(rank[t], axis=1), axis=1)
    area = np.linalg.norm(np.cross(x[t[:, 1]] - x[t[:, 0]], x[t[:, 2]] - x[t[:, 0]]), axis=1) / 2
    node, share = t.ravel(), np.repeat(area / 3, 3)
    order = np.lexsort((share, rank[node]))
    out = np.zeros(len(x))
    np.add.at(out, node[order], share[order])  # in that order, unbuffered
    return out


def edge_of(region, surface):
    """The nodes of a region with a wall neighbour outside it."""
    a, b = surface.edges[:, 0], surface.edges[:, 1]
    out = np.zeros(len(region), dtype=bool)
    np.logical_or.at(out, a, ~region[b])
    np.logical_or.at(out, b, ~region[a])
    return region & out


def connected(seed, region, surface):
    """The nodes of region connected to node seed through wall edges
    between region nodes."""
    a, b = surface.edges[:, 0], surface.edges[:, 1]
    inside = region[a] & region[b]
    a, b = a[inside], b[inside]
    reached = np.zeros(len(region), dtype=bool)
    reached[seed] = True
    while True:
        grown = reached.copy()
        grown[b[reached[a]]] = True
        grown[a[reached[b]]] = True
        if (grown == reached).all():
            return reached
        reached = grown


FOOTPRINT_LEVEL = 0.5  # of the dome's largest systolic WSS


def impingement(field, geometry, usable=None):
    """The impingement Spot of a WSS_systole WallField (module docstring);
    usable: the nodes that may be picked (default: all dome nodes)."""
    dome = dome_mask(field.x, geometry)
    pool = dome if usable is None else dome & usable
    if not pool.any():
        raise ValueError(f"no {field.name} node on the dome ({geometry.describe()})")
    surface = WallSurface(field.x, field.triangles)
    values, what = field.values, f"{field.name}"
    if geometry.symmetric:  # on the dome only (the rest is not compared)
        values = np.full(len(field.x), -np.inf)
        values[dome] = mirror_mean(field, surface, field.x[dome])
        what = f"mirror-averaged {field.name}"
    edge = edge_of(dome, surface)
    # of a mirror pair the z >= 0 point, as for the fundus
    half = pool & (field.x[:, 2] >= -1e-9 * geometry.sphere_radius) \
        if geometry.symmetric else pool
    top = int(np.argmax(np.where(half, values, -np.inf)))
    notes = []
    # The footprint: the dome around the largest value where WSS is at
    # least FOOTPRINT_LEVEL of it; the spot is its node nearest to its
    # WSS-weighted centroid.
    footprint = connected(top, pool & (values >= FOOTPRINT_LEVEL * values[top]), surface)
    w = np.where(footprint, values * nodal_areas(surface), 0.0)
    centre = (field.x * w[:, None]).sum(axis=0) / w.sum()
    idx = np.flatnonzero(footprint & half)
    i = int(idx[np.argmin(np.linalg.norm(field.x[idx] - centre, axis=1))])
    mm = lambda v: "(" + ", ".join(f"{1e3 * c:.2f}" for c in v) + ") mm"
    d_top, reference = geometry.reference_distance(field.x[top][None])
    largest = (f"the dome's largest {what}, {values[top]:.4g} Pa, is at {mm(field.x[top])}, "
               f"{1e3 * d_top[0]:.2f} mm from {reference}")
    notes.append(f"footprint (>= {FOOTPRINT_LEVEL:g} of the largest): {footprint.sum()} "
                 f"nodes, {1e6 * nodal_areas(surface)[footprint].sum():.3g} mm2, "
                 f"WSS-weighted centroid {mm(centre)}")
    warnings = []
    if edge[top]:  # the largest value marks the dome's cut, not the jet
        warnings.append(largest + ", on the dome's edge (where the dome region is cut): "
                        "its footprint's centre is the spot instead")
    else:
        notes.insert(0, largest)
    if edge[i]:
        warnings.append("the footprint's centre is itself on the dome's edge: the "
                        "footprint lies mostly off the dome")
    return Spot("impingement", field, i, values[i],
                f"node nearest the centroid of the {what} footprint on the dome",
                geometry, mirror=field.x[i] * MIRROR if geometry.symmetric else None,
                on_edge=bool(edge[i]), notes=notes, warnings=warnings)


def pick(run, usable=None):
    """The impingement and fundus Spots of a run's own wall fields (the
    Table 2 spots when the run is a rigid twin); a kind whose field the run
    lacks, or whose dome is empty, is left out. usable: {field: mask}."""
    wall = run.wall()
    if wall is None:
        return []
    geometry, found = Geometry(run), []
    for name, rule in (("WSS_systole", impingement), ("TAWSS", fundus)):
        field = wall.fields.get(name)
        if field is not None:
            try:
                found.append(rule(field, geometry, (usable or {}).get(name)))
            except ValueError:
                pass
    return found
