#!/usr/bin/python3
"""postprocess/report.py on the stored run folders of tests/data/runs: the
Table 2 numbers equal those recomputed here from the raw files (with code of
its own: csv rows, h5py arrays, wall nodes matched through a dictionary of
rounded coordinates), the paper's values stand beside ours, every figure is
a non-empty PNG, and missing parts skip with a message instead of failing.
The pressure-wave speed on a synthetic tube run (a pulse delayed by z/c)
is c, and c_MK is the one of its case. Restarted runs (wall.h5 holding the
mesh twice, nodes in two orders, the .xdmf saying which level is on which):
a restart fabricated from the stored runs gives exactly their Table 2
columns, the real restarted rigid run of data/runs/restarted those of the
uninterrupted one, and rigid_summary.py the same summary.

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
        sys.path.insert(0, os.path.join(SOURCE, "postprocess"))
        from run_folder import RunFolder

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


if __name__ == "__main__":
    unittest.main()
