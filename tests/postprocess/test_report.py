#!/usr/bin/python3
"""postprocess/report.py on the stored run folders of tests/data/runs: the
Table 2 numbers equal those recomputed here from the raw files (with code of
its own: csv rows, h5py arrays, wall nodes matched through a dictionary of
rounded coordinates, the dome by the fillet ball's own formula, values at
the spots' mirror points interpolated on wall triangles found here from
the tetrahedra); the spots are spots.py's picks (test_spots.py tests the
rules), dome nodes with z >= 0 whose mirror values are averaged in, listed
in table2.md and passed to the views as the rigid twin's; the patch means
around the spots too (area-weighted; the impingement's at 0.5 mm, 1.5 mm
and 0, where it is the point value; the fundus's over its rule's 1.5 mm), the paper's values stand beside ours, every figure is
a non-empty PNG, and missing parts skip with a message instead of failing.
--keep: a report of new runs keeps an earlier report's rows of the other
levels column for column (from a whole-row levels CSV, or from an older
six-column one and its table2.csv); a kept value that is not a number is
refused, naming the file, line and column.
The pressure-wave speed on a synthetic tube run (a pulse delayed by z/c)
is c, and c_MK is the one of its case. Restarted runs (wall.h5 holding the
mesh twice, nodes in two orders, the .xdmf saying which level is on which):
a restart fabricated from the stored runs gives exactly their Table 2
columns, the real restarted rigid run of data/runs/restarted those of the
uninterrupted one, and rigid_summary.py the same summary. The middle
cross-section (mid_section.py) of synthetic tube runs (structured box
meshes, linear fields): values exact at the cut points, the area and
boundary of the box's y = 0 cut, with and without nodes on the plane; a
uniform mesh displacement moves the section with it; a time the run lacks
exits 2 writing nothing, and report.py skips it with a message.

Usage: test_report.py [WORK_DIR]   (ctest passes a folder in the build tree)
"""
import csv
import math
import os
import shutil
import subprocess
import sys
import tempfile
import tomllib
import unittest

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
RUNS = os.path.join(SOURCE, "tests", "data", "runs")
REPORT = os.path.join(SOURCE, "postprocess", "report.py")
SUMMARY = os.path.join(SOURCE, "postprocess", "rigid_summary.py")
RESTARTED = os.path.join(RUNS, "restarted", "R2_rigid_2to1")
sys.path.insert(0, os.path.join(SOURCE, "postprocess"))
import report  # noqa: E402
import spots  # noqa: E402
from run_folder import RunFolder, find_runs  # noqa: E402
WORK = sys.argv.pop(1) if len(sys.argv) > 1 else tempfile.mkdtemp()
FIGURES = ("inflow_outlet_pressure.png", "pressure_wave_A.png", "velocity_profiles.png",
           "sac_volume.png", "coupling_iterations.png", "tawss_difference_R2.png",
           "osi_difference_R2.png")


def run_report(out, *folders):
    # --views off: the ParaView views have their own test (test_views.py)
    r = subprocess.run([sys.executable, REPORT, *folders, "-o", out, "--views", "off"],
                       capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


def scale_column(path, column, factor):
    """Multiply one column of a CSV file in place."""
    with open(path) as f:
        rows = list(csv.DictReader(f))
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow({**r, column: repr(factor * float(r[column]))})


def table(out):
    with open(os.path.join(out, "table2.csv")) as f:
        return {row["case"]: row for row in csv.DictReader(f)}


def window(folder):
    with open(os.path.join(folder, "effective_case.toml"), "rb") as f:
        return tuple(tomllib.load(f)["qoi"]["window"])


def wall_nodes(path):
    """{rounded (x, y, z): (|WSS_systole|, TAWSS, OSI)} of the nodes with
    a non-zero systolic WSS, straight from the HDF5 datasets."""
    with h5py.File(path, "r") as h5:
        mesh = list(h5["Mesh"].values())[0]
        x = mesh["geometry"][()]
        group = lambda name: h5["Function"][name]
        # dataset names are times with "_" for "."
        last = lambda name: group(name)[max(group(name),
                                            key=lambda k: float(k.replace("_", ".")))][()]
        wss = np.sqrt((last("WSS_systole") ** 2).sum(axis=1))
        tawss, osi = last("TAWSS").ravel(), last("OSI").ravel()
    nodes = {}
    for i in range(len(x)):
        if wss[i] > 1e-9 * wss.max():
            nodes[tuple(np.round(x[i], 9))] = (wss[i], tawss[i], osi[i])
    return nodes


def wall_triangles(path):
    """(node coordinates, the wall triangles, |WSS_systole|, TAWSS) of a
    wall.h5: the wall triangles are the tetrahedron faces on one cell only
    with all nodes on the wall (non-zero systolic WSS)."""
    with h5py.File(path, "r") as h5:
        mesh = list(h5["Mesh"].values())[0]
        x, cells = mesh["geometry"][()], mesh["topology"][()]
        last = lambda g: g[max(g, key=lambda k: float(k.replace("_", ".")))][()]
        wss = np.sqrt((last(h5["Function/WSS_systole"]) ** 2).sum(axis=1))
        tawss = last(h5["Function/TAWSS"]).ravel()
    count = {}
    for c in cells:
        for face in ((c[1], c[2], c[3]), (c[0], c[2], c[3]), (c[0], c[1], c[3]),
                     (c[0], c[1], c[2])):
            key = tuple(sorted(face))
            count[key] = count.get(key, 0) + 1
    wall = wss > 1e-9 * wss.max()
    faces = [f for f, n in count.items() if n == 1 and all(wall[list(f)])]
    return x, faces, wss, tawss


def wall_areas(path):
    """{rounded (x, y, z): a third of the area of the node's wall
    triangles} (m^2)."""
    x, faces, _, _ = wall_triangles(path)
    areas = {}
    for face in faces:
        a, b, c = x[list(face)]
        third = np.linalg.norm(np.cross(b - a, c - a)) / 6
        for node in face:
            key = tuple(np.round(x[node], 9))
            areas[key] = areas.get(key, 0.0) + third
    return areas


def on_dome(k):
    """A node (m) on the benchmark's dome: on the sphere (centre (0, 7, 0) mm,
    radius 2.2) where the 0.5 mm fillet ball touching it there, centred
    2.7 mm from the sphere centre, clears the torus tube (1.4 mm about the
    4.3 mm centreline circle) by its radius; 10 um for the CAD's edge."""
    p = np.array(k) * 1e3 - [0, 7, 0]
    r = np.linalg.norm(p)
    b = p * 2.7 / r + [0, 7, 0]
    clear = math.hypot(math.hypot(b[0], b[1]) - 4.3, b[2]) - 1.9
    return abs(r - 2.2) < 1e-2 and clear >= -1e-2


def r2_wall_nodes():
    """wall_nodes() of the stored R2_rigid and R2 runs, and the rigid
    run's dome nodes."""
    rigid = wall_nodes(os.path.join(RUNS, "R2_rigid", "wall.h5"))
    fsi = wall_nodes(os.path.join(RUNS, "R2", "wall.h5"))
    return rigid, fsi, [k for k in rigid if on_dome(k)]


def at_point(path, point):
    """(|WSS_systole|, TAWSS) linear on the wall triangle of a wall.h5 that
    the point (m) projects into, nearest first."""
    x, faces, wss, tawss = wall_triangles(path)
    best = None
    for face in faces:
        a, b, c = x[list(face)]
        m = np.column_stack([b - a, c - a])
        (v, w), *_ = np.linalg.lstsq(m, point - a, rcond=None)
        if min(v, w, 1 - v - w) >= -1e-12:
            gap = np.linalg.norm(a + m @ [v, w] - point)
            if best is None or gap < best[0]:
                best = (gap, face, np.array([1 - v - w, v, w]))
    assert best is not None and best[0] < 2e-4, (point, best)
    _, face, lam = best
    return lam @ wss[list(face)], lam @ tawss[list(face)]


def spot_values(row, kind, field, rigid, fsi):
    """(the spot node, its mirror point, both runs' mirror-averaged values
    there) of a table row's spot; field 0: |WSS_systole|, 1: TAWSS."""
    spot = tuple(float(row[f"{kind}_{a}"]) for a in "xyz")
    mirror = np.array([float(row[f"{kind}_mirror_{a}"]) for a in "xyz"])
    key = min(rigid, key=lambda k: math.dist(k, spot))
    assert math.dist(key, spot) < 1e-9, spot
    values = []
    for nodes, run in ((rigid, "R2_rigid"), (fsi, "R2")):
        far = at_point(os.path.join(RUNS, run, "wall.h5"), mirror)[field]
        values.append((nodes[key][field] + far) / 2)
    return key, mirror, values


class Report(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.out = os.path.join(WORK, "report")
        shutil.rmtree(cls.out, ignore_errors=True)
        cls.code, cls.log = run_report(cls.out, RUNS)  # the folder of runs

    def test_runs_and_writes_every_figure(self):
        self.assertEqual(self.code, 0, self.log)
        for name in FIGURES + ("table2.md", "table2.csv", "report.md", "pressure_wave_speed.md",
                               "pressure_wave_speed.csv", "pressure_wave_A_pressure_wave_C.csv"):
            path = os.path.join(self.out, name)
            self.assertTrue(os.path.isfile(path), f"{name} missing:\n{self.log}")
            self.assertGreater(os.path.getsize(path), 0, name)
        for name in FIGURES:
            with open(os.path.join(self.out, name), "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n", name)

    def test_volume_and_displacement_from_the_time_series(self):
        fsi = os.path.join(RUNS, "R2")
        t0, t1 = window(fsi)
        with open(os.path.join(fsi, "time_series.csv")) as f:
            rows = [r for r in csv.DictReader(f) if t0 - 1e-12 <= float(r["t"]) <= t1 + 1e-12]
        self.assertGreaterEqual(len(rows), 2)
        volume = max(abs(float(r["sac_volume_change"])) for r in rows) * 100
        displacement = max(float(r["max_displacement"]) for r in rows) * 1e3
        row = table(self.out)["R2"]
        # Both nonzero, so that the relative deltas below are not exactness
        # tests of zeros.
        self.assertGreater(displacement, 0)
        self.assertGreater(volume, 0)
        self.assertAlmostEqual(float(row["sac_volume_variation_pct"]), volume, delta=1e-12 * volume)
        self.assertAlmostEqual(float(row["max_displacement_mm"]), displacement,
                               delta=1e-12 * displacement)

    def test_wss_and_tawss_at_the_rigid_spots(self):
        rigid, fsi, dome = r2_wall_nodes()
        self.assertGreater(len(dome), 20)
        row = table(self.out)["R2"]
        self.assertEqual(row["rigid_twin"], "R2_rigid")
        # The picks are spots.py's (tests/postprocess/test_spots.py tests its
        # rules); here: dome nodes with z >= 0, their mirrors, the values.
        wall = RunFolder(os.path.join(RUNS, "R2_rigid")).wall().fields
        geometry = spots.Geometry(RunFolder(os.path.join(RUNS, "R2_rigid")))
        for kind, field, name, rule in (("impingement", 0, "WSS_systole", spots.impingement),
                                        ("fundus", 1, "TAWSS", spots.fundus)):
            key, mirror, (r, f) = spot_values(row, kind, field, rigid, fsi)
            self.assertIn(key, dome)
            self.assertGreaterEqual(key[2], 0)
            x = np.array([float(row[f"{kind}_{a}"]) for a in "xyz"])
            np.testing.assert_allclose(mirror, x * [1, 1, -1], rtol=0, atol=1e-18)
            np.testing.assert_allclose(rule(wall[name], geometry).x, x, rtol=0, atol=1e-18)
            d = math.hypot(math.hypot(x[0], x[1]) - 4.3e-3, x[2])
            self.assertAlmostEqual(float(row[f"{kind}_centreline_distance"]), d, delta=1e-15)
            self.assertIn("mirror-averaged", row[f"{kind}_rule"])
            change = 100 * ((r - f) if field == 0 else (f - r)) / f
            column = ("wss_drop_pct", "tawss_increase_pct")[field]
            self.assertAlmostEqual(float(row[column]), change, delta=1e-9 * abs(change))
            print(f"{kind}: ({', '.join(f'{1e3 * c:.3f}' for c in key)}) mm, {1e3 * d:.3f} mm "
                  f"from the centreline, rigid {r:.5g}, FSI {f:.5g}: {change:+.3f} %")
        with open(os.path.join(self.out, "table2.md")) as f:
            text = f.read()
        self.assertIn("| R2 | coarse | (" + ", ".join(
            f"{1e3 * float(row['impingement_' + a]):.2f}" for a in "xyz") + ")", text)

    def test_the_views_get_the_twins_spots(self):
        # report.py passes render_views.py the Table 2 spots (one place):
        # the FSI run's are its rigid twin's, the same as table2.csv's.
        runs = find_runs([RUNS])
        by_name = {r.name: r for r in runs}
        fsi, rigid = by_name["R2"], by_name["R2_rigid"]
        row = report.table_row(fsi, rigid, [])
        marks = report.view_spots(runs, [row], {fsi.path: rigid})
        stored = table(self.out)["R2"]
        for folder in (fsi.path, rigid.path):
            got = {m["kind"]: m for m in marks[folder]["spots"]}
            self.assertEqual(set(got), {"impingement", "fundus"})
            for kind, m in got.items():
                self.assertEqual(m["picked_on"], "R2_rigid")
                np.testing.assert_allclose(m["x"], [float(stored[f"{kind}_{a}"]) for a in "xyz"],
                                           rtol=0, atol=1e-15)

    def test_patch_means_around_the_spots(self):
        rigid, fsi, dome = r2_wall_nodes()
        areas = wall_areas(os.path.join(RUNS, "R2_rigid", "wall.h5"))

        def check(row, radius_mm):
            # The impingement patch is --spot-radius, the fundus one the
            # fundus rule's (1.5 mm); both weighted by the nodes' wall areas.
            self.assertEqual(float(row["spot_radius_mm"]), radius_mm)
            sizes = []
            for column, kind, field, nodes, r_mm in (
                    ("wss_drop_patch_pct", "impingement", 0, "impingement_patch_nodes",
                     radius_mm),
                    ("tawss_increase_patch_pct", "fundus", 1, "fundus_patch_nodes", 1.5)):
                self.assertEqual(float(row[f"{kind}_patch_radius_mm"]), r_mm)
                spot, mirror, _ = spot_values(row, kind, field, rigid, fsi)
                means, count = [], 0
                for centre in (spot, mirror):
                    near = [k for k in dome if math.dist(k, centre) <= 1e-3 * r_mm]
                    if centre is spot and spot not in near:
                        near.append(spot)
                    count += len(near)
                    if near:
                        w = [areas[k] for k in near]
                        means.append([np.average([n[k][field] for k in near], weights=w)
                                      for n in (rigid, fsi)])
                    else:  # no node that near the mirror point: its interpolated value
                        means.append([at_point(os.path.join(RUNS, run, "wall.h5"), mirror)[field]
                                      for run in ("R2_rigid", "R2")])
                r, f = np.mean(means, axis=0)
                change = 100 * ((r - f) if field == 0 else (f - r)) / f
                self.assertEqual(int(row[nodes]), count, column)
                self.assertAlmostEqual(float(row[column]), change, delta=1e-9 * abs(change))
                sizes.append(count)
            return sizes

        check(table(self.out)["R2"], 0.5)  # the default
        # The stored tube mesh is coarse (1 mm): 1.5 mm makes patches of it.
        runs = {}
        for radius in ("1.5", "0", "-1"):
            out = os.path.join(WORK, "report_radius" + radius)
            shutil.rmtree(out, ignore_errors=True)
            runs[radius] = subprocess.run(
                [sys.executable, REPORT, RUNS, "-o", out, "--views", "off", "--spot-radius",
                 radius], capture_output=True, text=True)
            if radius != "-1":
                self.assertEqual(runs[radius].returncode, 0, runs[radius].stdout)
                runs[radius] = table(out)["R2"]
        self.assertTrue(all(n > 2 for n in check(runs["1.5"], 1.5)))
        # A radius of 0 leaves the impingement spot (and its mirror point)
        # alone: its patch column is the point's; the fundus patch stays.
        zero = check(runs["0"], 0)
        self.assertEqual(zero[0], 1)
        self.assertGreater(zero[1], 2)
        self.assertEqual(runs["0"]["wss_drop_patch_pct"], runs["0"]["wss_drop_pct"])
        self.assertEqual(runs["0"]["tawss_increase_patch_pct"],
                         runs["1.5"]["tawss_increase_patch_pct"])
        self.assertEqual(runs["-1"].returncode, 2)
        self.assertIn("--spot-radius -1.0: must be >= 0", runs["-1"].stderr)

    def test_twin_files_order_their_nodes_differently(self):
        # The matching by coordinates is what the numbers above rely on.
        with h5py.File(os.path.join(RUNS, "R2_rigid", "wall.h5")) as a, \
                h5py.File(os.path.join(RUNS, "R2", "wall.h5")) as b:
            xa = list(a["Mesh"].values())[0]["geometry"][()]
            xb = list(b["Mesh"].values())[0]["geometry"][()]
        self.assertEqual(xa.shape, xb.shape)
        self.assertFalse(np.array_equal(xa, xb))

    def test_dome_volume_column(self):
        # The stored runs predate dome_volume_change: '—' with a message. A
        # copy of R2 with the column (0.8 of the cell-tag sac's change) gets
        # its maximum over the window, beside the sac one, in both tables.
        self.assertEqual(table(self.out)["R2"]["dome_volume_variation_pct"], "nan")
        with open(os.path.join(self.out, "report.md")) as f:
            self.assertIn("R2: no dome_volume_change in time_series.csv", f.read())
        folder = os.path.join(WORK, "dome", "R2")
        shutil.rmtree(os.path.dirname(folder), ignore_errors=True)
        shutil.copytree(os.path.join(RUNS, "R2"), folder)
        path = os.path.join(folder, "time_series.csv")
        with open(path) as f:
            rows = list(csv.DictReader(f))
        with open(path, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=[*rows[0], "dome_volume_change"])
            w.writeheader()
            for r in rows:
                w.writerow({**r, "dome_volume_change":
                            repr(0.8 * float(r["sac_volume_change"]))})
        out = os.path.join(WORK, "dome_report")
        code, log = run_report(out, folder, os.path.join(RUNS, "R2_rigid"))
        self.assertEqual(code, 0, log)
        row = table(out)["R2"]
        sac = float(row["sac_volume_variation_pct"])
        self.assertAlmostEqual(float(row["dome_volume_variation_pct"]), 0.8 * sac,
                               delta=1e-12 * sac)
        with open(os.path.join(out, "table2.csv")) as f:
            header = next(csv.reader(f))
        self.assertEqual(header[1:4], ["sac_volume_variation_pct",
                                       "paper_sac_volume_variation_pct",
                                       "dome_volume_variation_pct"])
        with open(os.path.join(out, "table2_levels.csv")) as f:
            level = next(csv.DictReader(f))
        self.assertAlmostEqual(float(level["dome_volume_pct"]), 0.8 * sac, delta=1e-12 * sac)
        with open(os.path.join(out, "table2.md")) as f:
            text = f.read()
        self.assertIn("max dome volume variation [%]", text)
        self.assertIn(f"| {sac:.2f} | 11.5 | {0.8 * sac:.2f} |", text)

    def test_paper_values_beside_ours(self):
        rows = table(self.out)
        paper = {"R1": (6.8, 0.20, 4.1, 8.9), "R2": (11.5, 0.26, 9.8, 15.7),
                 "R3": (20.9, 0.33, 22.7, 22.7), "S1": (12.4, 0.23, 2.5, 22.8),
                 "S2": (16.7, 0.45, 16.3, 79.0), "S3": (12.4, 0.21, -0.8, 47.6)}
        columns = ("sac_volume_variation_pct", "max_displacement_mm", "wss_drop_pct",
                   "tawss_increase_pct")
        for case, values in paper.items():
            for c, v in zip(columns, values):
                self.assertEqual(float(rows[case]["paper_" + c]), v)
        self.assertEqual(rows["R1"]["wss_drop_pct"], "")  # no R1 run stored
        with open(os.path.join(self.out, "table2.md")) as f:
            text = f.read()
        self.assertIn("| R2 | ", text)
        self.assertIn("| 11.5 |", text)

    def test_a_rigid_run_on_the_same_mesh_is_the_twin(self):
        # R1-R3 share one rigid run: R1 (here R2's data renamed) pairs with
        # R2_rigid through their identical [mesh] sections.
        folder = os.path.join(WORK, "renamed", "R1")
        shutil.rmtree(folder, ignore_errors=True)
        self.copy_run("R2", folder, "name = 'R2'", "name = 'R1'")
        out = os.path.join(WORK, "renamed_report")
        code, log = run_report(out, folder, os.path.join(RUNS, "R2_rigid"))
        self.assertEqual(code, 0, log)
        r1, r2 = table(out)["R1"], table(self.out)["R2"]
        self.assertEqual(r1["rigid_twin"], "R2_rigid")
        self.assertEqual(r1["wss_drop_pct"], r2["wss_drop_pct"])
        self.assertEqual(r1["paper_wss_drop_pct"], "4.1")

    def copy_run(self, name, folder, old, new):
        """The stored run `name` copied to folder, with the line `old` of
        its effective case replaced by `new`."""
        shutil.copytree(os.path.join(RUNS, name), folder)
        path = os.path.join(folder, "effective_case.toml")
        with open(path) as f:
            text = f.read()
        self.assertIn(old, text)
        with open(path, "w") as f:
            f.write(text.replace(old, new))

    def copy_as_medium(self, name, folder):
        self.copy_run(name, folder, "level = 'coarse'", "level = 'medium'")

    def test_an_earlier_reports_rows_are_kept(self):
        # The stored runs' report (self.out: R2 at coarse) is the earlier
        # one; a report of R2 and R2_rigid relabelled medium, with the
        # displacement doubled, keeps its coarse row: table2_levels holds
        # both levels, the coarse row equal to the earlier one column by
        # column, table2 the medium one, and report.md says what was kept.
        root = os.path.join(WORK, "keep")
        shutil.rmtree(root, ignore_errors=True)
        for name in ("R2", "R2_rigid"):
            self.copy_as_medium(name, os.path.join(root, name))
        scale_column(os.path.join(root, "R2", "time_series.csv"), "max_displacement", 2)
        out = os.path.join(WORK, "keep_report")
        r = subprocess.run([sys.executable, REPORT, root, "-o", out, "--views", "off",
                            "--keep", self.out], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)

        def levels(folder):
            with open(os.path.join(folder, "table2_levels.csv")) as f:
                return {row["level"]: row for row in csv.DictReader(f)}

        earlier, merged = levels(self.out)["coarse"], levels(out)
        self.assertEqual(sorted(merged), ["coarse", "medium"])
        self.assertEqual(merged["coarse"], earlier)
        self.assertNotEqual(earlier["impingement_x"], "")  # whole rows are kept
        self.assertAlmostEqual(float(merged["medium"]["max_displacement_mm"]),
                               2 * float(earlier["max_displacement_mm"]), delta=1e-12)
        self.assertEqual(table(out)["R2"]["level"], "medium")
        with open(os.path.join(out, "report.md")) as f:
            self.assertIn("(not run in this report): R2 coarse\n", f.read())
        with open(os.path.join(out, "table2_levels.md")) as f:
            self.assertIn("(+100.0 %)", f.read())

        # A levels CSV of before this option (the six Table 2 columns only):
        # the rest of the row comes from its table2.csv.
        old = os.path.join(WORK, "keep_old_format")
        shutil.rmtree(old, ignore_errors=True)
        shutil.copytree(self.out, old)
        short = ["case", "level", "sac_volume_pct", "max_displacement_mm", "wss_drop_pct",
                 "tawss_increase_pct"]
        with open(os.path.join(old, "table2_levels.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=short, extrasaction="ignore")
            w.writeheader()
            w.writerow(earlier)
        out_old = os.path.join(WORK, "keep_old_report")
        r = subprocess.run([sys.executable, REPORT, root, "-o", out_old, "--views", "off",
                            "--keep", old], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertEqual(levels(out_old)["coarse"], earlier)

        # A value that is not a number: refused, naming the file and line.
        with open(os.path.join(old, "table2_levels.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=short, extrasaction="ignore")
            w.writeheader()
            w.writerow({**earlier, "max_displacement_mm": "0.2mm"})
        r = subprocess.run([sys.executable, REPORT, root, "-o", out_old, "--views", "off",
                            "--keep", old], capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("table2_levels.csv: line 2, max_displacement_mm is '0.2mm'", r.stderr)

    def test_levels_pair_with_their_own_rigid_twin(self):
        # A study of two levels: R2 and R2_rigid at "coarse" (the stored runs)
        # and copies relabelled "medium", with the medium FSI displacement
        # doubled and the medium rigid systolic WSS scaled by 1.5. Each
        # level pairs with the twin of its own mesh; table2.csv shows the
        # finest level, table2_levels.csv both.
        root = os.path.join(WORK, "levels")
        shutil.rmtree(root, ignore_errors=True)
        for name in ("R2", "R2_rigid"):
            shutil.copytree(os.path.join(RUNS, name), os.path.join(root, name + "_coarse"))
            self.copy_as_medium(name, os.path.join(root, name + "_medium"))
        scale_column(os.path.join(root, "R2_medium", "time_series.csv"),
                     "max_displacement", 2)
        with h5py.File(os.path.join(root, "R2_rigid_medium", "wall.h5"), "r+") as h:
            for d in h["Function/WSS_systole"].values():
                d[...] = 1.5 * d[()]
        out = os.path.join(WORK, "levels_report")
        code, log = run_report(out, root)
        self.assertEqual(code, 0, log)
        with open(os.path.join(out, "table2_levels.csv")) as f:
            levels = {r["level"]: r for r in csv.DictReader(f)}
        self.assertEqual(sorted(levels), ["coarse", "medium"])
        coarse, medium = levels["coarse"], levels["medium"]
        stored = table(self.out)["R2"]
        self.assertEqual(coarse["case"], "R2")
        for c in ("wss_drop_pct", "tawss_increase_pct", "max_displacement_mm"):
            self.assertAlmostEqual(float(coarse[c]), float(stored[c]), delta=1e-12)
        self.assertAlmostEqual(float(coarse["sac_volume_pct"]),
                               float(stored["sac_volume_variation_pct"]), delta=1e-12)
        self.assertAlmostEqual(float(medium["max_displacement_mm"]),
                               2 * float(coarse["max_displacement_mm"]), delta=1e-12)
        # drop = (r - f) / f: with r -> 1.5 r at the same spot,
        # 1 + drop -> 1.5 (1 + drop).
        self.assertAlmostEqual(1 + float(medium["wss_drop_pct"]) / 100,
                               1.5 * (1 + float(coarse["wss_drop_pct"]) / 100), delta=1e-9)
        self.assertEqual(medium["tawss_increase_pct"], coarse["tawss_increase_pct"])
        finest = table(out)["R2"]
        self.assertEqual(finest["level"], "medium")
        self.assertEqual(finest["max_displacement_mm"], medium["max_displacement_mm"])
        # The WSS columns change in percentage points, not relative to a
        # ratio that may be near zero.
        points = float(medium["wss_drop_pct"]) - float(coarse["wss_drop_pct"])
        with open(os.path.join(out, "table2_levels.md")) as f:
            text = f.read()
        self.assertIn("(+100.0 %)", text)
        self.assertIn(f"({points:+.1f} pp)", text)
        self.assertIn("(+0.0 pp)", text)  # the TAWSS increase, unchanged
        for level in ("coarse", "medium"):  # one map per level, none overwritten
            self.assertTrue(os.path.isfile(os.path.join(out, f"tawss_difference_R2_{level}.png")))

    def test_graded_levels_compare_among_themselves(self):
        # The graded family (L1, L2, ...) follows the uniform one and its
        # first level has no change in brackets: it is not a refinement of
        # medium.
        def row(level, volume):
            return {"case": "R2", "level": level, "spot_radius_mm": 0.5,
                    **{c: math.nan for c in report.COLUMNS + report.PATCH_COLUMNS
                       + (report.DOME_COLUMN,)}, report.COLUMNS[0]: volume}

        out = os.path.join(WORK, "graded_levels")
        os.makedirs(out, exist_ok=True)
        text = report.write_levels([row("L2", 12.0), row("medium", 11.0), row("L1", 10.0),
                                    row("coarse", 10.0)], out)
        lines = [line for line in text.splitlines() if line.startswith("| R2 |")]
        self.assertEqual([line.split(" | ")[1] for line in lines],
                         ["coarse", "medium", "L1", "L2"])
        self.assertIn("11.00 (+10.0 %)", lines[1])
        self.assertNotIn("(", lines[2].split(" | ")[2])
        self.assertIn("12.00 (+20.0 %)", lines[3])

    def test_missing_parts_skip_with_a_message(self):
        partial = os.path.join(WORK, "partial")
        shutil.rmtree(partial, ignore_errors=True)
        shutil.copytree(os.path.join(RUNS, "R2"), os.path.join(partial, "R2"),
                        ignore=shutil.ignore_patterns("wall.*"))
        code, log = run_report(os.path.join(WORK, "partial_report"),
                               os.path.join(partial, "R2"), os.path.join(RUNS, "R2_rigid"))
        self.assertEqual(code, 0, log)
        self.assertIn("wall.h5 missing in R2", log)
        self.assertIn("pressure wave: no tube run", log)
        row = table(os.path.join(WORK, "partial_report"))["R2"]
        self.assertTrue(math.isnan(float(row["wss_drop_pct"])))
        self.assertFalse(math.isnan(float(row["max_displacement_mm"])))
        code, log = run_report(os.path.join(WORK, "empty_report"), partial + "/nothing")
        self.assertEqual(code, 2, log)

    def test_the_stored_tube_run_is_too_short_for_a_wave_speed(self):
        # 2 steps of 0.05 ms: the pulse is still rising at the first stations.
        self.assertIn("wave speed of pressure_wave_C: fewer than 2 stations", self.log)
        row = wave_speeds(self.out)["pressure_wave_C"]
        self.assertTrue(math.isnan(float(row["speed_m_s"])))
        self.assertAlmostEqual(float(row["c_mk_m_s"]), math.sqrt(0.3e6 * 1e-3 / (2 * 1e3 * 5e-3)),
                               delta=1e-12)
        with open(os.path.join(RUNS, "pressure_wave_tiny", "time_series.csv")) as f:
            rows = list(csv.DictReader(f))
        with open(os.path.join(self.out, "pressure_wave_A_pressure_wave_C.csv")) as f:
            curve = list(csv.DictReader(f))
        self.assertEqual(len(curve), len(rows))
        for c, r in zip(curve, rows):
            for ours, theirs, scale in (("t_ms", "t", 1e3), ("A_ux_mm", "A_ux", 1e3),
                                        ("A_uz_mm", "A_uz", 1e3)):
                self.assertAlmostEqual(float(c[ours]), scale * float(r[theirs]),
                                       delta=1e-12 * abs(scale * float(r[theirs])))


XI = "http://www.w3.org/2001/XInclude"


def fake_restart(folder, after, seed, positional):
    """Turn a stored run folder into the one a restart after time `after` on
    another number of ranks would have written: wall.h5 gets a second mesh
    fluid_restart1 (the nodes in a random order without a fixed point, the
    cells renumbered to it), every level written after `after` is stored in
    that order, and its wall.xdmf entry includes the new mesh (through
    [@Name='fluid_restart1'], or by position [2] if `positional`)."""
    import xml.etree.ElementTree as ET

    ET.register_namespace("xi", XI)
    xdmf = os.path.join(folder, "wall.xdmf")
    tree = ET.parse(xdmf)
    domain = tree.getroot().find("Domain")
    mesh = domain.find("Grid[@Name='fluid']")
    cycle = np.random.default_rng(seed).permutation(len(h5py.File(
        os.path.join(folder, "wall.h5"), "r")["Mesh/fluid/geometry"]))
    order = np.empty_like(cycle)  # new node k is old node order[k]
    order[cycle] = np.roll(cycle, -1)
    new_index = np.argsort(order)
    with h5py.File(os.path.join(folder, "wall.h5"), "r+") as h5:
        h5["Mesh/fluid_restart1/geometry"] = h5["Mesh/fluid/geometry"][()][order]
        h5["Mesh/fluid_restart1/topology"] = new_index[h5["Mesh/fluid/topology"][()]]
        moved = []
        for grid in domain.iter("Grid"):
            time, item = grid.find("Time"), grid.find("Attribute/DataItem")
            if time is None or item is None or float(time.get("Value")) <= after:
                continue
            path = item.text.strip().split(":", 1)[1]
            values = h5[path][()]
            del h5[path]
            h5[path] = values[order]
            include = grid.find(f"{{{XI}}}include")
            target = "[2]" if positional else "[@Name='fluid_restart1']"
            include.set("xpointer", include.get("xpointer").replace(
                "[1]" if "[1]" in include.get("xpointer") else "[@Name='fluid']", target))
            moved.append(path)
    copy = ET.fromstring(ET.tostring(mesh))
    copy.set("Name", "fluid_restart1")
    for item in copy.iter("DataItem"):
        item.text = item.text.replace("/Mesh/fluid/", "/Mesh/fluid_restart1/")
    domain.append(copy)
    tree.write(xdmf, xml_declaration=True, encoding="unicode")
    return order, moved


class Restarted(unittest.TestCase):
    """Table 2 of runs restarted from a checkpoint on another number of
    ranks: the levels after the restart, and TAWSS/OSI, are on a copy of the
    mesh whose nodes are in another order (reading them with the first
    mesh's coordinates gave R1 a 1272 % WSS drop and a -4e14 % TAWSS rise)."""
    COLUMNS = ("wss_drop_pct", "tawss_increase_pct", "wss_rigid", "wss_fsi",
               "tawss_rigid", "tawss_fsi", "impingement_x", "impingement_y",
               "impingement_z", "fundus_x", "fundus_y", "fundus_z")

    @classmethod
    def setUpClass(cls):
        base = os.path.join(WORK, "restart")
        shutil.rmtree(base, ignore_errors=True)
        cls.plain_out = os.path.join(base, "plain_report")
        cls.plain = run_report(cls.plain_out, os.path.join(RUNS, "R2"),
                               os.path.join(RUNS, "R2_rigid"))
        # FSI: restarted after the systolic snapshot (WSS_systole on the first
        # mesh, WSS/TAWSS/OSI on the second, as R1); rigid: before it (every
        # field on the second mesh, none on the first).
        cls.fake = {}
        for name, after, seed, positional in (("R2", 0.01, 1, True),
                                              ("R2_rigid", 0.005, 2, False)):
            folder = os.path.join(base, "fake", name)
            shutil.copytree(os.path.join(RUNS, name), folder,
                            ignore=shutil.ignore_patterns("fluid.*"))
            cls.fake[name] = (folder, *fake_restart(folder, after, seed, positional))
        cls.fake_out = os.path.join(base, "fake_report")
        cls.fake_run = run_report(cls.fake_out, cls.fake["R2"][0], cls.fake["R2_rigid"][0])
        cls.real_out = os.path.join(base, "real_report")
        cls.real_run = run_report(cls.real_out, os.path.join(RUNS, "R2"), RESTARTED)

    def test_the_fabricated_restart_is_one(self):
        folder, order, moved = self.fake["R2"]
        self.assertFalse(np.any(order == np.arange(len(order))))
        self.assertEqual(sorted(moved), ["/Function/OSI/0_014999999999999999",
                                         "/Function/TAWSS/0_014999999999999999",
                                         "/Function/WSS/0_014999999999999999"])
        self.assertEqual(len(self.fake["R2_rigid"][2]), 4)
        with open(os.path.join(folder, "wall.xdmf")) as f:
            text = f.read()
        self.assertEqual(text.count("[@GridType='Uniform'][2]"), 3)

    def test_fabricated_restart_gives_the_same_table(self):
        self.assertEqual(self.plain[0], 0, self.plain[1])
        self.assertEqual(self.fake_run[0], 0, self.fake_run[1])
        plain, fake = table(self.plain_out)["R2"], table(self.fake_out)["R2"]
        self.assertNotEqual(plain["wss_drop_pct"], "")
        self.assertEqual(fake, plain)  # every column, as written
        for name in ("tawss_difference_R2.png", "osi_difference_R2.png"):
            self.assertTrue(os.path.isfile(os.path.join(self.fake_out, name)), name)
        self.assertNotIn("have no twin node", self.fake_run[1])

    def test_stored_restarted_run_has_two_node_orders(self):
        with h5py.File(os.path.join(RESTARTED, "wall.h5"), "r") as h5:
            self.assertEqual(sorted(h5["Mesh"]), ["fluid", "fluid_restart1"])
            a, b = (h5["Mesh"][m]["geometry"][()] for m in ("fluid", "fluid_restart1"))
            tawss = h5["Function/TAWSS/0_014999999999999999"][()].ravel()
        self.assertFalse(np.array_equal(a, b))
        self.assertEqual(sorted(map(tuple, a)), sorted(map(tuple, b)))
        with open(os.path.join(RESTARTED, "run_complete")) as f:
            self.assertIn("ranks = 1", f.read())
        # TAWSS read with the first mesh's coordinates (the old reader) is
        # not the TAWSS at those points.
        at = lambda x: {tuple(p): v for p, v in zip(np.round(x, 9), tawss)}
        wrong, right = at(a), at(b)
        self.assertGreater(sum(abs(wrong[k] - right[k]) > 1e-3 * max(right.values())
                               for k in right), 100)

    def test_stored_restarted_run_gives_the_uninterrupted_table(self):
        self.assertEqual(self.real_run[0], 0, self.real_run[1])
        plain, real = table(self.plain_out)["R2"], table(self.real_out)["R2"]
        self.assertEqual(real["rigid_twin"], "R2_rigid")
        # Serial against 2 ranks: round-off (the stored runs agree to 1e-10).
        for c in self.COLUMNS:
            a, b = float(plain[c]), float(real[c])
            self.assertAlmostEqual(a, b, delta=1e-8 * abs(a) + 1e-15, msg=c)
        for c in ("sac_volume_variation_pct", "max_displacement_mm"):
            self.assertEqual(real[c], plain[c])

    def test_each_field_on_its_own_mesh(self):
        wall = RunFolder(RESTARTED).wall()
        self.assertEqual({n: f.mesh for n, f in wall.fields.items()},
                         {"WSS": "fluid_restart1", "WSS_systole": "fluid",
                          "TAWSS": "fluid_restart1", "OSI": "fluid_restart1"})
        self.assertEqual([round(t, 9) for t in wall.times["WSS"]], [0.005, 0.01, 0.015])
        plain = RunFolder(os.path.join(RUNS, "R2_rigid")).wall()
        for name in ("WSS_systole", "TAWSS"):
            self.assertEqual(len(wall.fields[name].x), len(plain.fields[name].x))
            self.assertEqual(wall.fields[name].bulge.sum(), plain.fields[name].bulge.sum())

    def test_rigid_summary_of_the_restarted_run(self):
        def summary(folder):
            r = subprocess.run([sys.executable, SUMMARY, folder, "--window", "0", "0.015"],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            return [line for line in r.stdout.splitlines() if " on the bulge " in line]

        plain = summary(os.path.join(RUNS, "R2_rigid"))
        self.assertEqual(len(plain), 2)
        self.assertEqual(summary(RESTARTED), plain)
        self.assertEqual(summary(self.fake["R2_rigid"][0]), plain)


def wave_speeds(out):
    with open(os.path.join(out, "pressure_wave_speed.csv")) as f:
        return {row["case"]: row for row in csv.DictReader(f)}


# The keys of a real effective case (tests/data/runs/pressure_wave_tiny) that
# the wave speed reads, with other values than the benchmark's so that a
# swapped one shows, and lengths in cm: probes are in m, so an unscaled
# radius finds no station on the wall.
SYNTHETIC_CASE = """[case]
name = 'pw_synthetic'

[fluid]
density = 1060.0

[mesh]
family = 'tube'
length_unit = 'cm'
level = 'synthetic'

    [mesh.geometry]
    length = 5.0
    radius = 0.5
    wall_thickness = 0.12

[physics]
coupling = true
fluid = true
mesh_motion = true
solid = true

[qoi]
time_series = true
{probes}
[solid]
poisson_ratio = 0.4

    [solid.youngs_modulus]
    artery = 450000.0

[time]
dt = 5e-05
t_end = 0.02
"""


class WaveSpeed(unittest.TestCase):
    """A tube run whose inner-wall stations see u_x = a(z) sin^2(pi s / T)
    for 0 < s = t - z/c < T: half of the maximum at s = T/4, an inflection
    point, where linear interpolation between samples is exact to O(dt^3)."""
    c, T, dt = 6.2, 3e-3, 5e-5  # m/s, s, s
    z_mm = (5, 10, 15, 20, 25, 30, 35, 40, 45)

    @classmethod
    def setUpClass(cls):
        cls.folder = os.path.join(WORK, "tube", "pw_synthetic")
        shutil.rmtree(cls.folder, ignore_errors=True)
        os.makedirs(cls.folder)
        names = ["A" if z == 25 else f"z{z:02d}" for z in cls.z_mm]
        # "axis" is not on the wall: no station.
        probes = "".join(f"\n    [[qoi.point_probe]]\n    name = '{n}'\n    x = {x}\n"
                         for n, x in [(n, [5e-3, 0.0, z * 1e-3]) for n, z in zip(names, cls.z_mm)]
                         + [("axis", [0.0, 0.0, 25e-3])])
        with open(os.path.join(cls.folder, "effective_case.toml"), "w") as f:
            f.write(SYNTHETIC_CASE.format(probes=probes))
        t = cls.dt * np.arange(1, 401)
        columns = {"step": np.arange(1, 401), "t": t, "sub_iterations": np.full(400, 5)}
        for n, z in zip(names + ["axis"], cls.z_mm + (25,)):
            s = t - z * 1e-3 / cls.c
            pulse = np.where((s > 0) & (s < cls.T), np.sin(np.pi * s / cls.T) ** 2, 0.0)
            # z45 barely moves (below 1 % of the others): skipped.
            a = 1e-4 * math.exp(-z / 50) * (1e-3 if z == 45 else 1.0)
            columns.update({n + "_ux": a * pulse, n + "_uy": 0 * t,
                            n + "_uz": -0.2 * a * np.sin(2 * np.pi * s / cls.T) * (pulse > 0)})
        with open(os.path.join(cls.folder, "time_series.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(columns)
            w.writerows(zip(*[[repr(float(v)) for v in col] for col in columns.values()]))
        with open(os.path.join(cls.folder, "run_complete"), "w") as f:
            f.write("# synthetic\n")
        cls.out = os.path.join(WORK, "tube_report")
        shutil.rmtree(cls.out, ignore_errors=True)
        cls.code, cls.log = run_report(cls.out, cls.folder)
        cls.row = wave_speeds(cls.out)["pw_synthetic"] if cls.code == 0 else None

    def test_the_fitted_speed_is_the_pulse_speed(self):
        self.assertEqual(self.code, 0, self.log)
        self.assertEqual(self.row["stations"], "z05;z10;z15;z20;A;z30;z35;z40")
        self.assertEqual(self.row["z_mm"], "5;10;15;20;25;30;35;40")
        self.assertIn("stations z45 skipped, maximum radial displacement below 1 %", self.log)
        self.assertAlmostEqual(float(self.row["speed_m_s"]), self.c, delta=1e-3 * self.c)
        # The sampled maximum is up to (pi dt / 2T)^2 below the pulse's, which
        # moves the half-maximum crossing earlier by up to ~0.007 dt.
        for z, arrival in zip(self.z_mm, self.row["arrival_ms"].split(";")):
            self.assertAlmostEqual(float(arrival), 1e3 * (z * 1e-3 / self.c + self.T / 4),
                                   delta=1e-2 * 1e3 * self.dt)

    def test_moens_korteweg_from_the_case(self):
        self.assertEqual(self.code, 0, self.log)
        with open(os.path.join(self.folder, "effective_case.toml"), "rb") as f:
            case = tomllib.load(f)
        cm = 1e-2
        E, nu = case["solid"]["youngs_modulus"]["artery"], case["solid"]["poisson_ratio"]
        h, R = (case["mesh"]["geometry"][k] * cm for k in ("wall_thickness", "radius"))
        c_mk = math.sqrt(E * h / (2 * case["fluid"]["density"] * R))
        c_mk_nu = math.sqrt(E * h / (2 * case["fluid"]["density"] * R * (1 - nu ** 2)))
        self.assertAlmostEqual(float(self.row["c_mk_m_s"]), c_mk, delta=1e-12 * c_mk)
        self.assertAlmostEqual(float(self.row["c_mk_nu_m_s"]), c_mk_nu, delta=1e-12 * c_mk)
        self.assertAlmostEqual(float(self.row["speed_over_c_mk"]),
                               float(self.row["speed_m_s"]) / c_mk, delta=1e-12)

    def test_report_lists_the_outputs(self):
        self.assertEqual(self.code, 0, self.log)
        with open(os.path.join(self.out, "report.md")) as f:
            text = f.read()
        for name in ("pressure_wave_speed.csv", "pressure_wave_A_pw_synthetic.csv",
                     "pressure_wave_A.png", "| pw_synthetic | synthetic | z05, z10"):
            self.assertIn(name, text)

    def test_runs_of_one_case_and_level_keep_their_own_files(self):
        # A mesh family set through [mesh.sizes]: same case name, same level.
        family = os.path.join(WORK, "tube_family")
        shutil.rmtree(family, ignore_errors=True)
        scale = {"h1.4": 0.5, "h0.99": 1.0}
        for sub, factor in scale.items():
            shutil.copytree(self.folder, os.path.join(family, sub))
            scale_column(os.path.join(family, sub, "time_series.csv"), "A_ux", factor)
        out = os.path.join(WORK, "tube_family_report")
        shutil.rmtree(out, ignore_errors=True)
        code, log = run_report(out, family)
        self.assertEqual(code, 0, log)
        for sub, factor in scale.items():
            with open(os.path.join(out, f"pressure_wave_A_pw_synthetic_{sub}.csv")) as f:
                peak = max(float(r["A_ux_mm"]) for r in csv.DictReader(f))
            self.assertAlmostEqual(peak, factor * 0.1 * math.exp(-25 / 50), delta=1e-3 * peak)
        self.assertEqual(set(wave_speeds(out)), {"pw_synthetic_h1.4", "pw_synthetic_h0.99"})


MID_SECTION = os.path.join(SOURCE, "postprocess", "mid_section.py")
MM = 1e-3
XDMF_GRID = """      <Grid Name="{name}" GridType="Uniform">
        <xi:include xpointer="xpointer(/Xdmf/Domain/Grid[@GridType='Uniform'][@Name='{mesh}']/*[self::Topology or self::Geometry])" />
        <Time Value="{time}" />
        <Attribute Name="{name}" AttributeType="{kind}" Center="Node">
          <DataItem Dimensions="{n} {k}" Format="HDF">fluid.h5:/Function/{name}/{key}</DataItem>
        </Attribute>
      </Grid>
"""


def box_mesh(xs, ys, zs, seed, jiggle_y):
    """A structured tetrahedral mesh of the box xs x ys x zs (6 tetrahedra a
    cell, the same split everywhere: conforming). The interior nodes move by
    up to 0.1 of a cell in x and z (and y if jiggle_y), the nodes renumbered
    at random, each tetrahedron's nodes in a random order. Of the nodes on
    y = 0, a third are 1.2e-18 m off it, as gmsh writes some (round-off)."""
    rng = np.random.default_rng(seed)
    grid = np.stack(np.meshgrid(xs, ys, zs, indexing="ij"), axis=-1)
    n = grid.shape[:3]
    x = grid.reshape(-1, 3).copy()
    ijk = np.stack(np.meshgrid(*map(np.arange, n), indexing="ij"), axis=-1).reshape(-1, 3)
    interior = np.all((ijk > 0) & (ijk < np.array(n) - 1), axis=1)
    h = np.array([xs[1] - xs[0], ys[1] - ys[0], zs[1] - zs[0]])
    shift = rng.uniform(-0.1, 0.1, x.shape) * h * [1, 1 if jiggle_y else 0, 1]
    x[interior] += shift[interior]
    on = np.flatnonzero(x[:, 1] == 0)
    x[on[::3], 1] = 1.2e-18 * rng.choice([-1, 1], len(on[::3]))
    index = lambda i, j, k: (i * n[1] + j) * n[2] + k
    cells = []
    for perm in ((0, 1, 2), (0, 2, 1), (1, 0, 2), (1, 2, 0), (2, 0, 1), (2, 1, 0)):
        # A path from corner 000 to 111 of the cell, one axis at a time.
        corners = [np.zeros(3, dtype=int)]
        for axis in perm:
            corners.append(corners[-1] + np.eye(3, dtype=int)[axis])
        i, j, k = np.meshgrid(*[np.arange(m - 1) for m in n], indexing="ij")
        cells.append(np.stack([index(i + c[0], j + c[1], k + c[2]).ravel()
                               for c in corners], axis=1))
    cells = np.concatenate(cells)
    order = rng.permutation(len(x))  # new node k is old node order[k]
    x, cells = x[order], np.argsort(order)[cells]
    cells = np.take_along_axis(cells, rng.random(cells.shape).argsort(axis=1), axis=1)
    return x, cells


def pressure_at(x, t):
    """The linear pressure of the synthetic runs [Pa] (x in m)."""
    return 300 * t + 20 * x[..., 0] + 70 * x[..., 1] + 50 * x[..., 2] + 0.3


def velocity_at(x, t):
    return x @ np.array([[1.0, 2.0, -3.0], [0.5, -1.0, 4.0], [2.0, 0.0, 1.0]]) \
        + [t, 0.1, -0.2]


def write_fluid_run(folder, name, x, cells, displacements, restart_after=None):
    """A tube run folder with fluid.xdmf/.h5 in DOLFINx's layout (as
    /work/s4/pw/pressure_wave_tiny): levels {t: mesh displacement (3,) or
    None}, pressure and velocity the linear fields of the reference
    coordinates. Levels after restart_after are on a copy of the mesh,
    fluid_restart1, its nodes in another order (as a restart on another
    number of ranks writes them)."""
    order = np.random.default_rng(7).permutation(len(x))  # new node k is old order[k]
    meshes = {"fluid": (x, cells), "fluid_restart1": (x[order], np.argsort(order)[cells])}
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    with open(os.path.join(folder, "effective_case.toml"), "w") as f:
        f.write(f"[case]\nname = '{name}'\n\n[mesh]\nfamily = 'tube'\nlevel = 'box'\n\n"
                "[physics]\ncoupling = true\nfluid = true\nmesh_motion = true\nsolid = true\n")
    n = len(x)
    grids = {"velocity": [], "pressure": [], "mesh_displacement": []}
    with h5py.File(os.path.join(folder, "fluid.h5"), "w") as h5:
        for mesh, (xm, cm) in meshes.items():
            if mesh == "fluid" or restart_after is not None:
                h5[f"Mesh/{mesh}/geometry"] = xm
                h5[f"Mesh/{mesh}/topology"] = cm.astype(np.int64)
        for t, d in displacements.items():
            mesh = "fluid" if restart_after is None or t <= restart_after else "fluid_restart1"
            xm = meshes[mesh][0]
            key = ("%.17g" % t).replace(".", "_")
            fields = {"velocity": velocity_at(xm, t), "pressure": pressure_at(xm, t)[:, None]}
            if d is not None:
                fields["mesh_displacement"] = np.tile(d, (n, 1))
            for field, v in fields.items():
                h5[f"Function/{field}/{key}"] = v
                grids[field].append(XDMF_GRID.format(
                    name=field, mesh=mesh, time="%.17g" % t, n=n, k=v.shape[1], key=key,
                    kind="Scalar" if v.shape[1] == 1 else "Vector"))
    mesh_grid = lambda mesh: f"""    <Grid Name="{mesh}" GridType="Uniform">
      <Topology TopologyType="Tetrahedron" NumberOfElements="{len(cells)}" NodesPerElement="4">
        <DataItem Dimensions="{len(cells)} 4" NumberType="Int" Format="HDF">fluid.h5:/Mesh/{mesh}/topology</DataItem>
      </Topology>
      <Geometry GeometryType="XYZ">
        <DataItem Dimensions="{n} 3" Format="HDF">fluid.h5:/Mesh/{mesh}/geometry</DataItem>
      </Geometry>
    </Grid>
"""
    with open(os.path.join(folder, "fluid.xdmf"), "w") as f:
        f.write('<?xml version="1.0"?>\n<Xdmf Version="3.0" '
                'xmlns:xi="http://www.w3.org/2001/XInclude">\n  <Domain>\n' + mesh_grid("fluid"))
        for field, g in grids.items():
            if g:
                f.write(f'    <Grid Name="{field}" GridType="Collection" '
                        f'CollectionType="Temporal">\n' + "".join(g) + "    </Grid>\n")
        if restart_after is not None:  # appended at the restart
            f.write(mesh_grid("fluid_restart1"))
        f.write("  </Domain>\n</Xdmf>\n")


def run_mid_section(folder, out, *options):
    r = subprocess.run([sys.executable, MID_SECTION, folder, "-o", out, *options],
                       capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


def read_sections(out, stem="mid_section"):
    """[(time, points, triangles, pressure, velocity)] of an output, read
    through its .xdmf: a Temporal collection of Triangle grids whose data
    items name datasets of the .h5 with the shapes they say."""
    import xml.etree.ElementTree as ET

    root = ET.parse(os.path.join(out, stem + ".xdmf")).getroot()
    assert root.get("Version") == "3.0"
    (collection,) = root.find("Domain")
    assert collection.get("CollectionType") == "Temporal", collection.attrib
    sections = []
    with h5py.File(os.path.join(out, stem + ".h5"), "r") as h5:
        def data(element):
            item = element.find("DataItem")
            file, path = item.text.strip().split(":")
            assert file == stem + ".h5", file
            v = h5[path][()]
            assert v.shape == tuple(int(d) for d in item.get("Dimensions").split()), path
            return v

        for grid in collection.findall("Grid"):
            topology = grid.find("Topology")
            assert topology.get("TopologyType") == "Triangle"
            tris = data(topology)
            assert int(topology.get("NumberOfElements")) == len(tris)
            attributes = {a.get("Name"): data(a) for a in grid.findall("Attribute")}
            sections.append((float(grid.find("Time").get("Value")), data(grid.find("Geometry")),
                             tris, attributes["pressure"].ravel(), attributes.get("velocity")))
    return sections


def triangle_areas(points, tris, normal_axis=1):
    """Signed areas, positive for a normal along +normal_axis."""
    u, v = (normal_axis + 1) % 3, (normal_axis + 2) % 3
    p0, p1, p2 = (points[tris[:, i]] for i in range(3))
    return 0.5 * ((p1[:, u] - p0[:, u]) * (p2[:, v] - p0[:, v])
                  - (p1[:, v] - p0[:, v]) * (p2[:, u] - p0[:, u]))


def boundary_length(points, tris):
    """Length of the edges of one triangle only, and the largest number of
    triangles on an edge."""
    edges = np.sort(np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]]), axis=1)
    unique, count = np.unique(edges, axis=0, return_counts=True)
    once = unique[count == 1]
    return np.linalg.norm(points[once[:, 0]] - points[once[:, 1]], axis=1).sum(), count.max()


class MidSection(unittest.TestCase):
    """mid_section.py on synthetic tube runs: box meshes [-5, 5] x Y x [0, 20]
    mm, pressure and velocity linear in the reference coordinates. "on":
    a node layer at y = 0 (the section is made of faces of tetrahedra),
    levels with mesh displacements (0.7, 0, 0), (0.7, 0.3, 0) mm and none;
    "off": no node on y = 0, no mesh_displacement at all, restarted after
    5 ms (the later levels on a copy of the mesh, nodes reordered)."""
    times = (0.004, 0.006, 0.008, 0.010)
    shift = {0.004: (0.7 * MM, 0, 0), 0.006: (0.7 * MM, 0.3 * MM, 0), 0.008: (0, 0, 0),
             0.010: (0.7 * MM, 0, 0)}
    width, length = 10 * MM, 20 * MM

    @classmethod
    def setUpClass(cls):
        base = os.path.join(WORK, "mid_section")
        xs, zs = np.linspace(-5, 5, 5) * MM, np.linspace(0, 20, 6) * MM
        cls.on = box_mesh(xs, np.linspace(-5, 5, 5) * MM, zs, 3, jiggle_y=False)
        cls.off = box_mesh(xs, np.linspace(-4.3, 5.7, 5) * MM, zs, 4, jiggle_y=True)
        cls.on_folder, cls.off_folder = (os.path.join(base, n) for n in ("on", "off"))
        write_fluid_run(cls.on_folder, "box_on", *cls.on, cls.shift)
        write_fluid_run(cls.off_folder, "box_off", *cls.off, dict.fromkeys(cls.times),
                        restart_after=0.005)
        cls.out = {k: os.path.join(base, "out_" + k) for k in ("reference", "deformed", "off")}
        for k in cls.out.values():
            shutil.rmtree(k, ignore_errors=True)
        cls.runs = {"reference": run_mid_section(cls.on_folder, cls.out["reference"],
                                                 "--reference"),
                    "deformed": run_mid_section(cls.on_folder, cls.out["deformed"]),
                    "off": run_mid_section(cls.off_folder, cls.out["off"])}

    def sections(self, kind):
        code, log = self.runs[kind]
        self.assertEqual(code, 0, log)
        for name in ("mid_section.xdmf", "mid_section.h5", "mid_section_axis.csv",
                     "mid_section_pressure.png"):
            self.assertGreater(os.path.getsize(os.path.join(self.out[kind], name)), 0, name)
        with open(os.path.join(self.out[kind], "mid_section_pressure.png"), "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        sections = read_sections(self.out[kind])
        self.assertEqual([round(t, 12) for t, *_ in sections], list(self.times))
        return sections

    def check_exact(self, sections, displacements):
        """Values of the linear fields at the reference positions of the cut
        points, the box's cut (area, perimeter), conforming, y = 0 exactly."""
        for t, x, tris, p, v in sections:
            d = np.array(displacements.get(t) or (0, 0, 0))
            self.assertTrue(np.all(x[:, 1] == 0), t)
            self.assertLess(np.max(np.abs(p - pressure_at(x - d, t))), 1e-12, t)
            self.assertLess(np.max(np.abs(v - velocity_at(x - d, t))), 1e-12, t)
            signed = triangle_areas(x, tris)
            # Oriented along +y, none degenerate (the smallest cut here is
            # far above round-off), no point twice.
            self.assertGreater(signed.min(), 1e-6 * signed.mean(), t)
            self.assertEqual(len(np.unique(np.round(x / MM, 9), axis=0)), len(x), t)
            self.assertAlmostEqual(signed.sum(), self.width * self.length,
                                   delta=1e-12 * self.width * self.length)
            perimeter, most = boundary_length(x, tris)
            self.assertLessEqual(most, 2)  # an edge in 2 triangles at most
            self.assertAlmostEqual(perimeter, 2 * (self.width + self.length),
                                   delta=1e-12 * self.length)
            self.assertAlmostEqual(x[:, 0].min(), -5 * MM + d[0], delta=1e-15)
            self.assertAlmostEqual(x[:, 2].max(), 20 * MM + d[2], delta=1e-15)

    def test_section_through_faces_is_exact(self):
        sections = self.sections("reference")
        self.check_exact(sections, {})
        for _, _, tris, *_ in sections:
            # The faces on y = 0: two triangles per quadrilateral, each once.
            self.assertEqual(len(tris), 2 * 4 * 5)

    def test_section_across_cells_is_exact(self):
        sections = self.sections("off")
        self.check_exact(sections, {})
        # The same cut, its points in another order after the restart.
        (_, x4, *_), (_, x6, *_) = sections[:2]
        self.assertFalse(np.array_equal(x4, x6))
        self.assertEqual(sorted(map(tuple, x4)), sorted(map(tuple, x6)))
        self.assertIn("no mesh_displacement at t = 4 ms: reference configuration",
                      self.runs["off"][1])
        self.assertGreater(len(sections[0][2]), 2 * 4 * 5)

    def test_the_deformed_section_moves_with_the_mesh(self):
        reference, deformed = self.sections("reference"), self.sections("deformed")
        self.check_exact(deformed, self.shift)
        for (t, x0, tris0, p0, v0), (_, x, tris, p, v) in zip(reference, deformed):
            if self.shift[t][1] == 0:  # moved in x only: the same cut, moved
                np.testing.assert_array_equal(tris, tris0)
                np.testing.assert_allclose(x, x0 + self.shift[t], rtol=0, atol=1e-15)
                np.testing.assert_allclose(p, p0, rtol=0, atol=1e-12)
                np.testing.assert_allclose(v, v0, rtol=0, atol=1e-12)
        with h5py.File(os.path.join(self.out["deformed"], "mid_section.h5"), "r") as h5:
            self.assertEqual(len(h5["Mesh"]), 4)  # a geometry per level
        with h5py.File(os.path.join(self.out["reference"], "mid_section.h5"), "r") as h5:
            self.assertEqual(list(h5["Mesh"]), ["mid_section"])

    def test_pressure_along_the_axis(self):
        self.sections("off")
        with open(os.path.join(self.out["off"], "mid_section_axis.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(set(rows[0]), {"t_ms", "z_mm", "p_Pa"})
        for t in self.times:
            z = np.array([float(r["z_mm"]) for r in rows if abs(float(r["t_ms"]) - 1e3 * t)
                          < 1e-9]) * MM
            p = np.array([float(r["p_Pa"]) for r in rows if abs(float(r["t_ms"]) - 1e3 * t)
                          < 1e-9])
            self.assertGreater(len(z), 5)
            self.assertTrue(np.all(np.diff(z) > 0), t)  # sorted, each point once
            self.assertAlmostEqual(z[0], 0, delta=1e-15)
            self.assertAlmostEqual(z[-1], 20 * MM, delta=1e-15)
            on_axis = pressure_at(np.column_stack([0 * z, 0 * z, z]), t)
            self.assertLess(np.max(np.abs(p - on_axis)), 1e-12)

    def test_other_planes_of_the_box(self):
        sys.path.insert(0, os.path.join(SOURCE, "postprocess"))
        import mid_section

        x, cells = self.off
        for axis, value, expected in ((0, 0.0, self.length * self.width),
                                      (2, 7.5 * MM, self.width * self.width),
                                      # Boundary faces: given by the cells
                                      # on the negative side only.
                                      (2, 20 * MM, self.width * self.width),
                                      (2, 0.0, 0.0), (2, -1 * MM, 0.0)):
            points, tris, cut = mid_section.slice_tetrahedra(
                x, cells, axis, value, {"p": pressure_at(x, 0)})
            self.assertAlmostEqual(mid_section.area(points, tris), expected,
                                   delta=1e-12 * self.length * self.width, msg=(axis, value))
            if len(tris):
                self.assertTrue(np.all(points[:, axis] == value))
                self.assertLess(np.max(np.abs(cut["p"] - pressure_at(points, 0))), 1e-12)


class MidSectionTimes(unittest.TestCase):
    """A run that stopped at 8 ms: asking for 10 ms exits 2 and writes
    nothing; report.py draws 4, 6, 8 ms and says why not 10."""

    @classmethod
    def setUpClass(cls):
        cls.folder = os.path.join(WORK, "mid_section_times", "box_short")
        x, cells = box_mesh(np.linspace(-5, 5, 3) * MM, np.linspace(-5, 5, 3) * MM,
                            np.linspace(0, 20, 4) * MM, 5, jiggle_y=False)
        write_fluid_run(cls.folder, "box_short", x, cells,
                        {t: (0, 0, 0) for t in (0.0, 0.002, 0.004, 0.006, 0.008)})

    def test_a_missing_time_exits_2_and_writes_nothing(self):
        out = os.path.join(WORK, "mid_section_times", "missing")
        shutil.rmtree(out, ignore_errors=True)
        code, log = run_mid_section(self.folder, out)
        self.assertEqual(code, 2, log)
        self.assertIn("t = 0.01 s (10 ms)", log)
        self.assertIn("5 levels: 0, 2, 4, 6, 8 ms", log)
        self.assertFalse(os.path.exists(out) and os.listdir(out), log)
        # The nearest level within half of the gap between levels (1 ms).
        code, log = run_mid_section(self.folder, out, "--times", "0.0089", "0.0091")
        self.assertEqual(code, 2, log)
        self.assertIn("t = 0.0091 s (9.1 ms);", log)
        self.assertNotIn("8.9 ms", log)
        self.assertFalse(os.path.exists(out) and os.listdir(out), log)
        code, log = run_mid_section(self.folder, out, "--times", "0.0069", "0.0089",
                                    "--reference")
        self.assertEqual(code, 0, log)
        self.assertIn("t = 6 ms (nearest to 6.9 ms)", log)
        self.assertIn("t = 8 ms (nearest to 8.9 ms)", log)

    def test_report_skips_the_times_not_reached(self):
        out = os.path.join(WORK, "mid_section_times", "report")
        shutil.rmtree(out, ignore_errors=True)
        code, log = run_report(out, self.folder)
        self.assertEqual(code, 0, log)
        self.assertIn("mid-section of box_short: t = 10 ms skipped, not reached", log)
        names = ("mid_section_box_short.png", "mid_section_box_short.xdmf",
                 "mid_section_box_short.h5", "mid_section_box_short_axis.csv")
        with open(os.path.join(out, "report.md")) as f:
            text = f.read()
        for name in names:
            self.assertGreater(os.path.getsize(os.path.join(out, name)), 0, name)
            self.assertIn(name, text)
        self.assertIn("![mid_section_box_short.png](mid_section_box_short.png)", text)
        self.assertEqual([round(t, 12) for t, *_ in read_sections(out, "mid_section_box_short")],
                         [0.004, 0.006, 0.008])


if __name__ == "__main__":
    unittest.main()
