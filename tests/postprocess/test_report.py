#!/usr/bin/python3
"""postprocess/report.py on the stored run folders of tests/data/runs: the
Table 2 numbers equal those recomputed here from the raw files (with code of
its own: csv rows, h5py arrays, wall nodes matched through a dictionary of
rounded coordinates), the paper's values stand beside ours, every figure is
a non-empty PNG, and missing parts skip with a message instead of failing.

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
WORK = sys.argv.pop(1) if len(sys.argv) > 1 else tempfile.mkdtemp()
FIGURES = ("inflow_outlet_pressure.png", "pressure_wave_A.png", "velocity_profiles.png",
           "sac_volume.png", "coupling_iterations.png", "tawss_difference_R2.png",
           "osi_difference_R2.png")


def run_report(out, *folders):
    r = subprocess.run([sys.executable, REPORT, *folders, "-o", out],
                       capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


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


class Report(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.out = os.path.join(WORK, "report")
        shutil.rmtree(cls.out, ignore_errors=True)
        cls.code, cls.log = run_report(cls.out, RUNS)  # the folder of runs

    def test_runs_and_writes_every_figure(self):
        self.assertEqual(self.code, 0, self.log)
        for name in FIGURES + ("table2.md", "table2.csv", "report.md"):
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
        self.assertGreater(displacement, 0)
        self.assertAlmostEqual(float(row["sac_volume_variation_pct"]), volume, delta=1e-12 * volume)
        self.assertAlmostEqual(float(row["max_displacement_mm"]), displacement,
                               delta=1e-12 * displacement)

    def test_wss_and_tawss_at_the_rigid_spots(self):
        rigid = wall_nodes(os.path.join(RUNS, "R2_rigid", "wall.h5"))
        fsi = wall_nodes(os.path.join(RUNS, "R2", "wall.h5"))
        bulge = [k for k in rigid
                 if math.hypot(math.hypot(k[0], k[1]) - 4.3e-3, k[2]) > 1.4e-3 * 1.0001
                 and k[1] > 0]
        self.assertGreater(len(bulge), 20)
        spot = max(bulge, key=lambda k: rigid[k][0])
        fundus = min(bulge, key=lambda k: rigid[k][1])
        self.assertNotEqual(spot, fundus)
        drop = 100 * (rigid[spot][0] - fsi[spot][0]) / fsi[spot][0]
        rise = 100 * (fsi[fundus][1] - rigid[fundus][1]) / fsi[fundus][1]
        row = table(self.out)["R2"]
        self.assertEqual(row["rigid_twin"], "R2_rigid")
        self.assertAlmostEqual(float(row["wss_drop_pct"]), drop, delta=1e-9 * abs(drop))
        self.assertAlmostEqual(float(row["tawss_increase_pct"]), rise, delta=1e-9 * abs(rise))
        for axis, value in zip("xyz", spot):
            self.assertAlmostEqual(float(row["impingement_" + axis]), value, delta=1e-9)
        for axis, value in zip("xyz", fundus):
            self.assertAlmostEqual(float(row["fundus_" + axis]), value, delta=1e-9)

    def test_twin_files_order_their_nodes_differently(self):
        # The matching by coordinates is what the numbers above rely on.
        with h5py.File(os.path.join(RUNS, "R2_rigid", "wall.h5")) as a, \
                h5py.File(os.path.join(RUNS, "R2", "wall.h5")) as b:
            xa = list(a["Mesh"].values())[0]["geometry"][()]
            xb = list(b["Mesh"].values())[0]["geometry"][()]
        self.assertEqual(xa.shape, xb.shape)
        self.assertFalse(np.array_equal(xa, xb))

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
        shutil.copytree(os.path.join(RUNS, "R2"), folder)
        path = os.path.join(folder, "effective_case.toml")
        with open(path) as f:
            text = f.read()
        self.assertIn("name = 'R2'", text)
        with open(path, "w") as f:
            f.write(text.replace("name = 'R2'", "name = 'R1'"))
        out = os.path.join(WORK, "renamed_report")
        code, log = run_report(out, folder, os.path.join(RUNS, "R2_rigid"))
        self.assertEqual(code, 0, log)
        r1, r2 = table(out)["R1"], table(self.out)["R2"]
        self.assertEqual(r1["rigid_twin"], "R2_rigid")
        self.assertEqual(r1["wss_drop_pct"], r2["wss_drop_pct"])
        self.assertEqual(r1["paper_wss_drop_pct"], "4.1")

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


if __name__ == "__main__":
    unittest.main()
