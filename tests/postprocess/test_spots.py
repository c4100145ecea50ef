#!/usr/bin/python3
"""postprocess/spots.py, the Table 2 spots, on the real wall of the stored
R2_rigid run (tests/data/runs: the benchmark geometry with its 0.5 mm neck
fillet, a 1 mm mesh) with synthetic fields:
  - the dome: the fillet's far edge found here from the rolling ball in the
    planes z = 0 and x = 0 (a 2-D solve of our own) lies on mesh nodes, which
    are dome; nodes on the fillet (on neither the torus nor the sphere) and on
    the torus never are; sphere nodes beyond the edge's largest centreline
    distance always are. An STL dome's rule is d > 2.0 mm (r_t + 1.2
    neck_fillet);
  - wall interpolation: a linear field is reproduced exactly at points on the
    wall triangles, and at the mirrored nodes to |grad f| times their gap;
  - impingement: a jet footprint (a Gaussian bump) on the dome is picked at
    the dome node nearest its centre, also beside a larger, narrow maximum on
    the neck fillet that the old bulge rule picks; off the symmetry plane the
    pick is the bump on the z >= 0 side with the other as its mirror; a
    dome maximum on the dome's edge (a jet on the neck lip) is said;
  - fundus: a z-symmetric TAWSS with its minimum at a mirror pair gives the
    z >= 0 point of the pair and the other as its mirror, the same node under
    a small asymmetric perturbation of either sign, one that makes the plain
    minimum jump across the dome; on an STL dome (no symmetry) the plain
    field;
  - fundus with two competing valleys (as on R2_rigid: a broad one on the
    dome's side, a narrow one on its proximal side, of similar depth): the
    lowest patch mean stays on the broad valley while a change of the
    narrow one's depth by +-5 % and nodal noise make the point minimum jump
    between them; the description names both valleys; on the bleb dome (no
    symmetry) the same without the mirror; two valleys of equal patch mean
    are said;
  - a segmented vessel's mesh (family "surface"): the dome is the case's
    aneurysm ball, distances are from its centre (no centreline), no
    mirror; a surface case without a ball is refused;
  - a found aneurysm (aneurysm = "auto"): the dome is the run's `aneurysm`
    wall field (added here to a copy of the stored wall files: 1 at the
    wall nodes within 2.5 mm of the sphere's centre), the spots lie in it,
    distances are from its area-weighted centroid, through which the
    views' slice goes (scene.py); the field wins over a
    ball the case also gives; a folder without the field is refused by
    name.

Usage: test_spots.py [WORK_DIR]   (ctest passes a folder in the build tree)
"""
import math
import os
import shutil
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(SOURCE, "postprocess"))
import scene  # noqa: E402
import spots  # noqa: E402
from run_folder import RunFolder, WallField  # noqa: E402

RIGID = os.path.join(SOURCE, "tests", "data", "runs", "R2_rigid")
WORK = sys.argv.pop(1) if len(sys.argv) > 1 else tempfile.mkdtemp()
MM = 1e-3
# Benchmark geometry R (mm): torus, lumen, sphere centre height and radius, fillet.
R_T, R_L, H, R_S, RHO = 4.3, 1.4, 7.0, 2.2, 0.5


def centreline(x):
    """Distance from the torus centreline circle (mm, x in mm)."""
    return np.hypot(np.hypot(x[:, 0], x[:, 1]) - R_T, x[:, 2])


def fillet_edge_points():
    """Where the fillet meets the sphere in the planes z = 0 and x = 0 (mm):
    the ball of radius RHO touching both lies at R_L + RHO from the
    centreline and R_S + RHO from the sphere centre; its contact with the
    sphere is R_S / (R_S + RHO) of the way from the centre to it."""
    # z = 0: |b| = R_T + R_L + RHO, |b - (0, H)| = R_S + RHO
    a, c = R_T + R_L + RHO, R_S + RHO
    y = (a * a - c * c + H * H) / (2 * H)
    b = np.array([math.sqrt(a * a - y * y), y, 0.0])
    # x = 0: (y - R_T)^2 + z^2 = (R_L + RHO)^2, (y - H)^2 + z^2 = c^2
    a = R_L + RHO
    y2 = (a * a - c * c + H * H - R_T * R_T) / (2 * (H - R_T))
    b2 = np.array([0.0, y2, math.sqrt(a * a - (y2 - R_T) ** 2)])
    centre = np.array([0.0, H, 0.0])
    touch = lambda b: centre + (b - centre) * R_S / c
    p, q = touch(b), touch(b2)
    return [p, p * [-1, 1, 1], q, q * [1, 1, -1]]


class Wall:
    """The stored rigid run's wall: x [m], triangles, a field maker."""
    run = RunFolder(RIGID)
    base = run.wall().fields["TAWSS"]
    x, triangles = base.x, base.triangles
    geometry = spots.Geometry(run)

    @classmethod
    def field(cls, name, values, run=None):
        return WallField(name, cls.x, np.asarray(values, float), "fluid", 0.0,
                         cls.triangles, run or cls.run)


def gaussian(x, centre_mm, sigma_mm):
    return np.exp(-np.sum((x / MM - np.asarray(centre_mm)) ** 2, axis=1) / (2 * sigma_mm ** 2))


def bleb_geometry():
    """The stored run's geometry read as the (not z-symmetric) bleb dome's:
    the STL dome rule on the R wall."""
    folder = os.path.join(WORK, "S_bleb_rigid")
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    with open(os.path.join(RIGID, "effective_case.toml")) as f:
        text = f.read()
    assert "dome = ''" in text
    with open(os.path.join(folder, "effective_case.toml"), "w") as f:
        f.write(text.replace("dome = ''", "dome = 'bleb'"))
    return spots.Geometry(RunFolder(folder))


def surface_run(ball=True):
    """The stored run read as a segmented vessel's (mesh.family "surface"),
    with an aneurysm ball about the sphere's centre (mm) or without one."""
    folder = os.path.join(WORK, "surface_rigid" if ball else "surface_no_ball")
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    with open(os.path.join(RIGID, "effective_case.toml")) as f:
        text = f.read()
    assert "family = 'aneurysm'" in text
    text = text.replace("family = 'aneurysm'", "family = 'surface'")
    if ball:
        text = text.replace("    [mesh.geometry]", f"    [mesh.surface]\n    aneurysm_centre = "
                            f"[0.0, {H}, 0.0]\n    aneurysm_radius = 2.5\n\n    [mesh.geometry]")
    with open(os.path.join(folder, "effective_case.toml"), "w") as f:
        f.write(text)
    return RunFolder(folder)


def add_marker(folder, marked):
    """Write the field `aneurysm` (1 at the mesh nodes where marked, a
    function of x [m]) into the copied wall files, as the run does: one
    level at t = 0 on the file's mesh."""
    import h5py

    with h5py.File(os.path.join(folder, "wall.h5"), "a") as h5:
        x = np.asarray(h5["Mesh/fluid/geometry"])
        h5["Function/aneurysm/0"] = marked(x).astype(float)[:, None]
    grid = (f'<Grid Name="aneurysm" GridType="Collection" CollectionType="Temporal">'
            '<Grid Name="aneurysm" GridType="Uniform"><xi:include xpointer="xpointer('
            "/Xdmf/Domain/Grid[@GridType='Uniform'][1]/*[self::Topology or self::Geometry])\" />"
            '<Time Value="0" /><Attribute Name="aneurysm" AttributeType="Scalar" '
            f'Center="Node"><DataItem Dimensions="{len(x)} 1" Format="HDF">'
            'wall.h5:/Function/aneurysm/0</DataItem></Attribute></Grid></Grid>')
    path = os.path.join(folder, "wall.xdmf")
    with open(path) as f:
        text = f.read()
    with open(path, "w") as f:
        f.write(text.replace("  </Domain>", grid + "\n  </Domain>"))


def auto_run(with_field=True, ball=False):
    """The stored run read as a segmented vessel's whose aneurysm was found
    (aneurysm = "auto"; ball: a case ball of radius 1 mm about the sphere's
    centre besides), its wall files with the `aneurysm` field on the wall
    nodes within 2.5 mm of the sphere's centre, or without it."""
    folder = os.path.join(WORK, f"surface_auto_{int(with_field)}{int(ball)}")
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    with open(os.path.join(RIGID, "effective_case.toml")) as f:
        text = f.read()
    text = text.replace("family = 'aneurysm'", "family = 'surface'")
    extra = f"aneurysm_centre = [0.0, {H}, 0.0]\n    aneurysm_radius = 1.0\n" if ball \
        else "aneurysm = 'auto'\n"
    text = text.replace("    [mesh.geometry]", f"    [mesh.surface]\n    {extra}\n"
                        "    [mesh.geometry]")
    with open(os.path.join(folder, "effective_case.toml"), "w") as f:
        f.write(text)
    for name in ("wall.xdmf", "wall.h5"):
        shutil.copy(os.path.join(RIGID, name), folder)
    if with_field:
        wall = Wall.x / MM
        on_wall = lambda x: np.array([np.linalg.norm(wall - p, axis=1).min() < 1e-9
                                      for p in x / MM])
        add_marker(folder, lambda x: on_wall(x)
                   & (np.linalg.norm(x / MM - [0, H, 0], axis=1) < 2.5))
    return RunFolder(folder)


def edge_length_mm():
    e = spots.WallSurface(Wall.x, Wall.triangles).edges
    return np.linalg.norm(Wall.x[e[:, 0]] - Wall.x[e[:, 1]], axis=1).max() / MM


class Dome(unittest.TestCase):
    def test_fillet_edge_points_are_dome_nodes(self):
        dome = spots.dome_mask(Wall.x, Wall.geometry)
        x = Wall.x / MM
        for p in fillet_edge_points():
            d = np.linalg.norm(x - p, axis=1)
            i = int(np.argmin(d))
            print(f"fillet edge at ({', '.join(f'{c:.4f}' for c in p)}) mm, "
                  f"{centreline(p[None])[0]:.4f} mm from the centreline: node "
                  f"{d[i]:.1e} mm from it")
            self.assertLess(d[i], 1e-6)  # the edge is a curve of the mesh
            self.assertTrue(dome[i], p)
        d = [centreline(p[None])[0] for p in fillet_edge_points()]
        self.assertAlmostEqual(d[0], 1.968, delta=1e-3)
        self.assertAlmostEqual(d[2], 1.786, delta=1e-3)

    def test_fillet_and_torus_nodes_are_not_dome(self):
        dome = spots.dome_mask(Wall.x, Wall.geometry)
        x = Wall.x / MM
        on_sphere = np.abs(np.linalg.norm(x - [0, H, 0], axis=1) - R_S) < 1e-9
        on_torus = np.abs(centreline(x) - R_L) < 1e-9
        fillet = ~on_sphere & ~on_torus & (x[:, 1] > 1e-9)
        print(f"wall nodes {len(x)}: sphere {on_sphere.sum()}, torus {on_torus.sum()}, "
              f"neither (fillet and its edges) {fillet.sum()}; dome {dome.sum()}")
        self.assertGreater(fillet.sum(), 10)
        self.assertFalse(np.any(dome & on_torus))
        # fillet nodes off the sphere by more than the CAD edge's 3.4 um
        off = fillet & (np.abs(np.linalg.norm(x - [0, H, 0], axis=1) - R_S) > 1e-3)
        self.assertFalse(np.any(dome & off))
        beyond = on_sphere & (centreline(x) > max(centreline(np.array(fillet_edge_points()))))
        self.assertTrue(np.all(dome[beyond]))
        # every dome node is on the sphere (to the CAD edge's deviation)
        self.assertLess(np.abs(np.linalg.norm(x[dome] - [0, H, 0], axis=1) - R_S).max(), 1e-5)

    def test_stl_dome_rule(self):
        g = bleb_geometry()
        self.assertFalse(g.symmetric)
        # beyond the neck band: r_t + 1.2 neck_fillet = 2.0 mm
        expected = (centreline(Wall.x / MM) > 2.0) & (Wall.x[:, 1] > 0)
        np.testing.assert_array_equal(spots.dome_mask(Wall.x, g), expected)
        # no symmetry: the plain field; a linear one's lowest patch mean is
        # at its lowest end
        values = 1 + Wall.x[:, 0] / MM
        fundus = spots.fundus(Wall.field("TAWSS", values), g)
        i = np.flatnonzero(expected)[np.argmin(values[expected])]
        self.assertLess(np.linalg.norm(Wall.x[fundus.index] - Wall.x[i]) / MM,
                        edge_length_mm())
        self.assertIsNone(fundus.mirror)
        self.assertIn("not symmetric", fundus.rule)


    def test_surface_mesh_dome_is_the_aneurysm_ball(self):
        run = surface_run()
        g = spots.Geometry(run)
        self.assertFalse(g.symmetric)
        inside = np.linalg.norm(Wall.x / MM - [0, H, 0], axis=1) < 2.5
        print(f"surface mesh: ball r 2.5 mm about (0, {H}, 0) mm holds {inside.sum()} "
              f"of {len(inside)} wall nodes")
        self.assertGreater(inside.sum(), 20)
        np.testing.assert_array_equal(spots.dome_mask(Wall.x, g), inside)
        np.testing.assert_array_equal(Wall.field("TAWSS", Wall.x[:, 0], run).bulge, inside)
        # no centreline: distances from the ball's centre, no mirror
        values = 1 + Wall.x[:, 0] / MM
        fundus = spots.fundus(Wall.field("TAWSS", values), g)
        self.assertTrue(inside[fundus.index])
        self.assertIsNone(fundus.mirror)
        self.assertTrue(math.isnan(fundus.centreline_distance))
        self.assertAlmostEqual(fundus.reference_distance / MM,
                               np.linalg.norm(fundus.x / MM - [0, H, 0]), places=9)
        self.assertIn("aneurysm ball's centre", fundus.where())
        jet = spots.impingement(Wall.field("WSS_systole", 1 + 9 * gaussian(
            Wall.x, [0, H + R_S, 0], 0.4)), g)
        self.assertLess(np.linalg.norm(jet.x / MM - [0, H + R_S, 0]), edge_length_mm())

    def test_surface_mesh_without_a_ball_is_refused(self):
        with self.assertRaisesRegex(ValueError, "aneurysm_centre and aneurysm_radius"):
            spots.Geometry(surface_run(ball=False))


    def test_found_aneurysm_dome_is_the_region_field(self):
        run = auto_run()
        g = spots.Geometry(run)
        self.assertFalse(g.symmetric)
        inside = np.linalg.norm(Wall.x / MM - [0, H, 0], axis=1) < 2.5
        np.testing.assert_array_equal(spots.dome_mask(Wall.x, g), inside)
        np.testing.assert_array_equal(run.wall().fields["TAWSS"].bulge, inside)
        self.assertIn("the `aneurysm` field of wall.xdmf", g.describe())
        # the centre: the marked wall triangles' area-weighted centroid
        t = Wall.triangles[inside[Wall.triangles].all(axis=1)]
        a, b, c = (Wall.x[t[:, i]] for i in range(3))
        w = np.linalg.norm(np.cross(b - a, c - a), axis=1)
        centroid = ((a + b + c) / 3 * w[:, None]).sum(axis=0) / w.sum()
        np.testing.assert_allclose(g.region.centre, centroid, rtol=0, atol=1e-12)
        print(f"found aneurysm: {inside.sum()} dome nodes, centroid "
              f"{np.round(centroid / MM, 3)} mm")
        found = spots.pick(run)
        self.assertEqual(sorted(s.kind for s in found), ["fundus", "impingement"])
        for spot in found:  # the stored run's own fields, in the region
            self.assertTrue(inside[spot.index], spot.where())
            self.assertAlmostEqual(spot.reference_distance,
                                   np.linalg.norm(spot.x - centroid), places=12)
            self.assertIn("the aneurysm region's centroid", spot.where())
            print(f"  {spot.kind}: {spot.where()}")
        # the views' slice goes through the same centre (scene.py)
        view = scene.scene_of(run)
        np.testing.assert_allclose(view.slice_origin, centroid, rtol=0, atol=1e-12)
        self.assertIn("the aneurysm region's centroid", view.plane)

    def test_region_field_wins_over_the_case_ball(self):
        g = spots.Geometry(auto_run(ball=True))  # ball r 1 mm, field 2.5 mm
        inside = np.linalg.norm(Wall.x / MM - [0, H, 0], axis=1) < 2.5
        np.testing.assert_array_equal(spots.dome_mask(Wall.x, g), inside)

    def test_found_aneurysm_without_the_field_is_refused(self):
        run = auto_run(with_field=False)
        with self.assertRaisesRegex(ValueError, f"{run.name}: .*aneurysm = \"auto\".*no "
                                    "`aneurysm` field"):
            spots.Geometry(run)


class Interpolation(unittest.TestCase):
    def test_linear_fields_are_exact_on_the_wall(self):
        s = spots.WallSurface(Wall.x, Wall.triangles)
        f = 3.0 + Wall.x @ np.array([200.0, -50.0, 120.0])
        t = Wall.triangles
        rng = np.random.default_rng(1)
        lam = rng.dirichlet([1, 1, 1], len(t))
        points = np.einsum("tk,tkd->td", lam, Wall.x[t])
        exact = 3.0 + points @ np.array([200.0, -50.0, 120.0])
        got, gap = s.interpolate(f, points)
        print(f"linear field at {len(points)} points on the wall: largest error "
              f"{np.abs(got - exact).max():.2e}, largest distance {gap.max():.2e} m")
        self.assertLess(gap.max(), 1e-12)
        np.testing.assert_allclose(got, exact, rtol=0, atol=1e-12 * np.abs(exact).max())
        # in blocks of points: the same
        for a, b in zip(s.closest(points, block=7), s.closest(points)):
            np.testing.assert_array_equal(a, b)

    def test_nearest_nodes_without_scipy(self):
        # scipy is optional: the brute-force search finds the same nodes
        points = Wall.x[::3] * spots.MIRROR + 1e-5
        d = np.linalg.norm(points[:, None, :] - Wall.x[None, :, :], axis=2)
        expected = np.argsort(d, axis=1, kind="stable")[:, :8]
        saved = sys.modules.get("scipy.spatial")
        sys.modules["scipy.spatial"] = None  # import fails
        try:
            got = spots.nearest_nodes(points, Wall.x, 8)
        finally:
            if saved is None:
                del sys.modules["scipy.spatial"]
            else:
                sys.modules["scipy.spatial"] = saved
        np.testing.assert_array_equal(got, expected)

    def test_mirrored_nodes_to_their_gap(self):
        s = spots.WallSurface(Wall.x, Wall.triangles)
        grad = np.array([200.0, -50.0, 0.0])  # independent of z: symmetric
        f = 3.0 + Wall.x @ grad
        got, gap = s.interpolate(f, Wall.x * spots.MIRROR)
        print(f"mirrored nodes: largest gap {1e6 * gap.max():.1f} um, largest error "
              f"{np.abs(got - f).max():.2e} (|grad f| gap {np.linalg.norm(grad) * gap.max():.2e})")
        self.assertTrue(np.all(np.abs(got - f) <= np.linalg.norm(grad) * gap * (1 + 1e-9)
                               + 1e-12))


class Impingement(unittest.TestCase):
    def dome_node_nearest(self, p_mm):
        dome = spots.dome_mask(Wall.x, Wall.geometry)
        idx = np.flatnonzero(dome)
        return idx[np.argmin(np.linalg.norm(Wall.x[idx] / MM - p_mm, axis=1))]

    def test_a_jet_footprint_is_picked_at_its_centre(self):
        # on the distal dome, on the symmetry plane, inside the dome
        centre = Wall.x[self.dome_node_nearest([2.0, 7.3, 0.0])] / MM
        wss = 0.5 + 20 * gaussian(Wall.x, centre, 0.6)
        spot = spots.impingement(Wall.field("WSS_systole", wss), Wall.geometry)
        print(f"bump at {np.round(centre, 3)} mm: picked {spot.where()}")
        self.assertLess(np.linalg.norm(spot.x / MM - centre), 1e-9)
        self.assertFalse(spot.on_edge)
        self.assertEqual(spot.warnings, [])

    def test_a_maximum_at_the_dome_edge_is_said(self):
        # a jet on the neck lip whose WSS falls into the dome, as in the runs
        x = Wall.x / MM
        wss = 40 * gaussian(Wall.x, [2.05, 5.35, 0.0], 1.0)
        dome = spots.dome_mask(Wall.x, Wall.geometry)
        spot = spots.impingement(Wall.field("WSS_systole", wss), Wall.geometry)
        top = np.flatnonzero(dome)[np.argmax(wss[dome])]
        print(f"jet on the lip: dome maximum at {np.round(x[top], 2)} mm "
              f"({centreline(x[top][None])[0]:.3f} mm from the centreline); picked "
              f"{spot.where()}; {spot.warnings[0]}")
        self.assertIn("on the dome's edge", spot.warnings[0])
        self.assertLess(np.hypot(centreline(x[top][None])[0] - 1.968, x[top, 2]), 1.0)

    def test_a_larger_maximum_on_the_fillet_is_not_picked(self):
        centre = Wall.x[self.dome_node_nearest([2.0, 7.3, 0.0])] / MM
        x = Wall.x / MM
        on_sphere = np.abs(np.linalg.norm(x - [0, H, 0], axis=1) - R_S) < 1e-9
        on_torus = np.abs(centreline(x) - R_L) < 1e-9
        fillet = np.flatnonzero(~on_sphere & ~on_torus & (x[:, 1] > 1e-9) & (x[:, 0] > 0))
        lip = x[fillet[np.argmin(np.linalg.norm(x[fillet] - [2.05, 5.35, 0], axis=1))]]
        wss = 0.5 + 20 * gaussian(Wall.x, centre, 0.6) + 40 * gaussian(Wall.x, lip, 0.3)
        old = np.argmax(np.where(Wall.base.bulge, wss, -np.inf))  # the former rule
        self.assertLess(np.linalg.norm(x[old] - lip), 1e-9)
        spot = spots.impingement(Wall.field("WSS_systole", wss), Wall.geometry)
        print(f"fillet maximum {wss.max():.1f} at {np.round(lip, 3)} mm, dome bump at "
              f"{np.round(centre, 3)} mm: picked {spot.where()}")
        self.assertLess(np.linalg.norm(spot.x / MM - centre), 1e-9)

    def test_off_the_symmetry_plane_the_z_positive_bump(self):
        centre = Wall.x[self.dome_node_nearest([1.2, 7.6, 1.6])] / MM
        mirror = centre * [1, 1, -1]
        for sign in (1, -1):  # the bump on either side: a mirror-symmetric field
            c = centre * [1, 1, sign]
            wss = 0.5 + 20 * gaussian(Wall.x, c, 0.6) \
                + 19.99 * gaussian(Wall.x, c * [1, 1, -1], 0.6)
            spot = spots.impingement(Wall.field("WSS_systole", wss), Wall.geometry)
            print(f"bumps at {np.round(c, 3)} (20) and its mirror (19.99): picked {spot.where()}")
            self.assertGreaterEqual(spot.x[2], 0)
            self.assertLess(np.linalg.norm(spot.x / MM - centre), edge_length_mm())
            self.assertLess(np.linalg.norm(spot.mirror / MM - mirror), edge_length_mm())


class Fundus(unittest.TestCase):
    def test_a_mirror_pair_gives_its_z_positive_point(self):
        dome = spots.dome_mask(Wall.x, Wall.geometry)
        idx = np.flatnonzero(dome)
        # q: a dome node whose mirror is a node too, so that the sampled
        # field is exactly symmetric there and a tiny asymmetry decides
        # which of the two is the plain minimum
        twin = np.array([np.linalg.norm(Wall.x[idx] - Wall.x[i] * [1, 1, -1], axis=1).min()
                         for i in idx]) < 1e-12
        pairs = idx[twin & (Wall.x[idx, 2] > 0.5 * MM)]
        self.assertGreater(len(pairs), 1)
        q = Wall.x[pairs[np.argmin(np.linalg.norm(Wall.x[pairs] / MM - [0.5, 7.5, 1.9],
                                                  axis=1))]] / MM
        low = 1.0 - 0.8 * (gaussian(Wall.x, q, 0.7) + gaussian(Wall.x, q * [1, 1, -1], 0.7))
        picks, plain = [], []
        for eps in (0.0, 1e-3, -1e-3):  # a tiny asymmetry of either sign
            tawss = low * (1 + eps * Wall.x[:, 2] / MM)
            spot = spots.fundus(Wall.field("TAWSS", tawss), Wall.geometry)
            picks.append(spot.index)
            plain.append(idx[np.argmin(tawss[idx])])
            print(f"eps {eps:+g}: fundus {spot.where()}; plain minimum at "
                  f"{np.round(Wall.x[plain[-1]] / MM, 2)} mm")
            self.assertGreaterEqual(spot.x[2], 0)
            self.assertLess(np.linalg.norm(spot.x / MM - q), edge_length_mm())
            self.assertLess(np.linalg.norm(spot.mirror / MM - q * [1, 1, -1]), edge_length_mm())
            self.assertIn("mirror-averaged", spot.rule)
        self.assertEqual(len(set(picks)), 1, "the pick moved under a tiny asymmetry")
        # the plain minimum jumps between the mirror points 2 z apart
        jump = np.linalg.norm(Wall.x[plain[1]] - Wall.x[plain[2]]) / MM
        self.assertGreater(jump, 2 * q[2] - edge_length_mm())


# Two valleys of a dome TAWSS (mm): a broad one on the dome's side (and its
# mirror) and a narrow one on the proximal side, near the symmetry plane;
# each centred on the dome node with z >= 0 nearest to these points.
BROAD, NARROW = [0.0, 7.0, 2.2], [-2.2, 7.0, 0.0]


def dome_node(p_mm, geometry):
    dome = spots.dome_mask(Wall.x, geometry) & (Wall.x[:, 2] >= 0)
    idx = np.flatnonzero(dome)
    return Wall.x[idx[np.argmin(np.linalg.norm(Wall.x[idx] / MM - p_mm, axis=1))]] / MM


def two_valleys(geometry, narrow_depth, narrow_width=0.35, noise=0.0, seed=0):
    """1 - 0.6 (broad valley) - narrow_depth (narrow valley) + nodal noise,
    each valley (with its mirror where the geometry is symmetric) of unit
    depth at its centre node in the field the rule compares (mirror-averaged
    where symmetric: the narrow valley's mirror point is not a node)."""
    surface = spots.WallSurface(Wall.x, Wall.triangles)

    def valley(centre, width):
        g = gaussian(Wall.x, centre, width)
        if not geometry.symmetric:
            return g
        g = g + gaussian(Wall.x, centre * [1, 1, -1], width)
        return g / spots.mirror_mean(Wall.field("valley", g), surface, (centre * MM)[None])[0]

    f = 1.0 - 0.6 * valley(dome_node(BROAD, geometry), 0.9) \
        - narrow_depth * valley(dome_node(NARROW, geometry), narrow_width)
    return f + noise * np.random.default_rng(seed).uniform(-1, 1, len(f))


def mm_text(p):
    return "(" + ", ".join(f"{c:.2f}" for c in p) + ") mm"


class CompetingValleys(unittest.TestCase):
    def check(self, geometry):
        dome = spots.dome_mask(Wall.x, geometry)
        idx = np.flatnonzero(dome)
        surface = spots.WallSurface(Wall.x, Wall.triangles)
        broad, narrow = dome_node(BROAD, geometry), dome_node(NARROW, geometry)
        picks, point_minima = set(), set()
        for depth in (0.57, 0.6, 0.63):  # the narrow valley's point value 0.43 ... 0.37
            for noise, seed in ((0.0, 0), (0.01, 1), (0.01, 2)):
                field = Wall.field("TAWSS", two_valleys(geometry, depth, noise=noise,
                                                        seed=seed))
                spot = spots.fundus(field, geometry)
                f = spots.mirror_mean(field, surface, Wall.x) if geometry.symmetric \
                    else field.values
                low = Wall.x[idx[np.argmin(f[idx])]] / MM
                point_minima.add(tuple(np.round(low, 6)))
                picks.add(spot.index)
                print(f"narrow depth {depth}, noise {noise} ({seed}): fundus {spot.where()}, "
                      f"point {spot.value:.3f}, patch {spot.patch:.3f}; point minimum at "
                      f"{np.round(low, 2)} mm")
                self.assertLess(np.linalg.norm(spot.x / MM - broad), 1e-9)
                self.assertEqual(spot.mirror is None, not geometry.symmetric)
                text = " ".join(spot.notes)
                for p in (broad, narrow):  # both valleys in the description
                    self.assertIn(mm_text(p), text)
                self.assertGreater(spot.patch, spot.value)
        self.assertEqual(len(picks), 1)
        # the point minimum jumps between the valleys, 3 mm apart (or to
        # the broad one's mirror point without the symmetry)
        jumps = [np.linalg.norm(np.subtract(a, b)) for a in point_minima for b in point_minima]
        self.assertGreater(max(jumps), 2.5)

    def test_mirror_symmetric_dome(self):
        self.check(Wall.geometry)

    def test_dome_without_symmetry(self):
        self.check(bleb_geometry())

    def test_equal_patch_means_are_said(self):
        # the narrow valley about as broad as the other: patch means within 10 %
        field = Wall.field("TAWSS", two_valleys(Wall.geometry, 0.6, narrow_width=0.7))
        spot = spots.fundus(field, Wall.geometry)
        print(f"equal valleys: {spot.warnings}")
        self.assertEqual(len(spot.warnings), 1)
        self.assertIn("two valleys of the patch mean within 10 %", spot.warnings[0])

if __name__ == "__main__":
    unittest.main()
