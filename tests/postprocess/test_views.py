#!/usr/bin/python3
"""ParaView views (postprocess/render_views.py through report.py --views on)
of three real runs: a coupled R2 with every field (tests/data/views/R2), its
rigid twin (tests/data/runs/R2_rigid) and a pressure-wave tube with the mesh
displacement (tests/data/views/pressure_wave_tiny). What was drawn is
checked against the run's own files, read here with h5py:
  - velocity slice: the largest |v| on z = 0 of the ALE-deformed fluid and
    the slice's bounds equal those of the section cut here from the
    tetrahedra (mid_section.slice_tetrahedra, numpy); the colour range is
    0 ... that |v|; the FSI run is drawn deformed, the rigid one not;
  - warped wall: the bounds of x and of x + S u over the solid nodes, S a
    1-2-5 factor moving the wall by at most 5 % of its size (and the next
    one by more), the largest |u| in mm;
  - WSS at systole, TAWSS, OSI: the largest value on the wall, the colour
    ranges (log max/100 ... max in Pa; OSI 0 ... 0.5), the units on the bars,
    the caps at y = 0 cut away;
  - Table 2's spots on the wall views: those of postprocess/spots.py for the
    run (report.py passes them), listed in the title, the fundus (z >= 0 by
    its rule, so facing the +z camera) drawn in its magenta in the view from +z;
  - mid-section: the pressure range [kPa] at the level shown equals that of
    mid_section.py's section y = 0 (deformed);
  - images: the size of their layout, the data drawn over a good part of
    them in many colours, the colour bars in the map's end colours;
  - the .pvsm of R2 and of the tube: loaded in pvpython, it reads that
    run's XDMF files and renders every view again identical to its PNG;
  - report.md shows every PNG and names each state file.
Skipped (exit 77) only without pvpython (Debian python3-paraview).

Usage: test_views.py [WORK_DIR]   (ctest passes a folder in the build tree)
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(SOURCE, "postprocess"))
import mid_section  # noqa: E402
import spots  # noqa: E402
from run_folder import RunFolder, Xdmf  # noqa: E402

DATA = os.path.join(SOURCE, "tests", "data")
RUNS = {"R2": os.path.join(DATA, "views", "R2"),
        "R2_rigid": os.path.join(DATA, "runs", "R2_rigid"),
        "pressure_wave_tiny": os.path.join(DATA, "views", "pressure_wave_tiny")}
VIEWS = {"R2": {"velocity_slice", "wall_warped", "wss_systole", "tawss", "osi"},
         "R2_rigid": {"velocity_slice", "wss_systole", "tawss", "osi"},
         "pressure_wave_tiny": {"mid_section"}}
WORK = sys.argv.pop(1) if len(sys.argv) > 1 else tempfile.mkdtemp()
REPORT_DIR = os.path.join(WORK, "report")
LOG = ""


def setUpModule():
    global LOG
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    start = time.time()
    r = subprocess.run([sys.executable, os.path.join(SOURCE, "postprocess", "report.py"),
                        *RUNS.values(), "-o", REPORT_DIR, "--views", "on"],
                       capture_output=True, text=True)
    LOG = r.stdout + r.stderr
    print(f"report.py with views: {time.time() - start:.1f} s, exit {r.returncode}")
    if r.returncode != 0:
        raise RuntimeError(LOG)


def info(run):
    with open(os.path.join(REPORT_DIR, "views", f"{run}_views.json")) as f:
        return json.load(f)


def field(path, name, t):
    """(x (N, 3), cells (M, 4), values (N, k)) of a function at time t."""
    with Xdmf(path) as xdmf:
        a = min((a for a in xdmf.attributes if a.name == name), key=lambda a: abs(a.time - t))
        v = np.asarray(a.values(), dtype=float)
        return a.mesh.x.copy(), a.mesh.cells.copy(), v.reshape(len(v), -1), a.time


def box(x):
    return np.column_stack([x.min(axis=0), x.max(axis=0)]).ravel()


def png(path):
    import matplotlib.image as image

    return np.round(image.imread(path)[..., :3] * 255).astype(int)


class Views(unittest.TestCase):
    def test_every_view_of_every_run(self):
        with open(os.path.join(REPORT_DIR, "views", "index.json")) as f:
            index = json.load(f)
        self.assertEqual({e["run"] for e in index}, set(RUNS))
        for run in RUNS:
            self.assertEqual(set(info(run)["views"]), VIEWS[run], run)
        self.assertIn("R2_rigid: warped wall skipped, no displacement", LOG)

    def test_velocity_slice(self):
        for run, deformed in (("R2", True), ("R2_rigid", False)):
            v = info(run)["views"]["velocity_slice"]
            path = os.path.join(RUNS[run], "fluid.xdmf")
            x, cells, u, t = field(path, "velocity", v["time"])
            self.assertEqual(t, v["time"])
            self.assertEqual(v["deformed"], deformed, run)
            if deformed:
                x = x + field(path, "mesh_displacement", t)[2]
            pts, tris, cut = mid_section.slice_tetrahedra(x, cells, 2, 0.0, {"v": u})
            speed = np.linalg.norm(cut["v"], axis=1)
            self.assertGreater(len(tris), 100, run)
            self.assertAlmostEqual(v["velocity_range"][1] / speed.max(), 1, delta=1e-6)
            self.assertEqual(v["colour_range"], [0.0, v["velocity_range"][1]])
            # ParaView's cut points are single precision
            np.testing.assert_allclose(v["slice_bounds"][:4], box(pts)[:4], rtol=0,
                                       atol=1e-6 * np.ptp(x))
            self.assertLess(max(map(abs, v["slice_bounds"][4:])), 1e-12)
            self.assertIn("z = 0", v["title"])

    def test_wall_warped(self):
        v = info("R2")["views"]["wall_warped"]
        x, _, u, t = field(os.path.join(RUNS["R2"], "solid.xdmf"), "displacement", v["time"])
        s, umax = v["warp_scale"], np.linalg.norm(u, axis=1).max()
        np.testing.assert_allclose(v["reference_bounds"], box(x), atol=1e-12)
        np.testing.assert_allclose(v["warped_bounds"], box(x + s * u), atol=1e-12)
        self.assertAlmostEqual(v["displacement_mm_range"][1] / (1e3 * umax), 1, delta=1e-6)
        mantissa = s / 10 ** math.floor(math.log10(s))
        self.assertIn(round(mantissa, 9), (1, 2, 5))
        size = np.linalg.norm(np.ptp(x, axis=0))
        following = s * {1: 2, 2: 2.5, 5: 2}[round(mantissa)]
        self.assertLessEqual(s * umax, 0.05 * size * (1 + 1e-9))
        self.assertGreater(following * umax, 0.05 * size)
        self.assertIn(f"x {s:g}", v["title"])

    def test_wall_fields(self):
        for run in ("R2", "R2_rigid"):
            for name, array in (("wss_systole", "WSS_systole"), ("tawss", "TAWSS"),
                                ("osi", "OSI")):
                v = info(run)["views"][name]
                x, _, values, t = field(os.path.join(RUNS[run], "wall.xdmf"), array, v["time"])
                self.assertEqual(t, v["time"])
                largest = np.linalg.norm(values, axis=1).max()
                # clip points at y = 1e-9 m carry the cap ring's values to 1e-6
                self.assertAlmostEqual(v["field_range"][1] / largest, 1, delta=1e-5, msg=name)
                if array == "OSI":
                    self.assertEqual((v["colour_range"], v["log_scale"]), ([0.0, 0.5], False))
                    self.assertEqual(v["label"], "OSI [-]")
                else:
                    self.assertTrue(v["log_scale"])
                    np.testing.assert_allclose(v["colour_range"], [largest / 100, largest],
                                               rtol=1e-5)
                    self.assertTrue(v["label"].endswith("[Pa]"), v["label"])
                b = v["bounds"]
                self.assertGreaterEqual(b[2], 0.0)  # the caps at y = 0 are cut away
                tawss = field(os.path.join(RUNS[run], "wall.xdmf"), "TAWSS", 0.0)[2]
                wall = tawss[:, 0] > 0  # the wall nodes (same mesh in these runs)
                np.testing.assert_allclose(np.array(b)[[0, 1, 3, 4, 5]],
                                           box(x[wall])[[0, 1, 3, 4, 5]], atol=1e-9)

    def test_spots_on_the_wall_views(self):
        for run in ("R2", "R2_rigid"):
            # no FSI run here has a rigid twin on its mesh: each its own spots
            want = {p.kind: p for p in spots.pick(RunFolder(RUNS[run]))}
            self.assertEqual(set(want), {"impingement", "fundus"})
            for name in ("wss_systole", "tawss", "osi"):
                v = info(run)["views"][name]
                got = {p["kind"]: p for p in v["spots"]}
                self.assertEqual(set(got), set(want), f"{run} {name}")
                for kind, p in want.items():
                    np.testing.assert_allclose(got[kind]["x"], p.x, rtol=0, atol=1e-15)
                    self.assertIn(f"{kind} (", v["title"])
                    self.assertIn("(" + ", ".join(f"{1e3 * c:.2f}" for c in p.x) + ") mm",
                                  v["title"])
                self.assertGreaterEqual(got["fundus"]["x"][2], 0)
                image = png(v["png"])
                left = image[:, : image.shape[1] // 2]
                magenta = np.all(np.abs(left - [255, 0, 255]) <= 6, axis=2)
                self.assertGreater(magenta.sum(), 50, f"{run} {name}: no fundus marker")

    def test_mid_section(self):
        v = info("pressure_wave_tiny")["views"]["mid_section"]
        path = os.path.join(RUNS["pressure_wave_tiny"], "fluid.xdmf")
        with mid_section.FluidSeries(path) as fluid:
            self.assertEqual(v["times"], [max(fluid.levels())])  # no 4-10 ms: the last
            for t, (lo, hi) in zip(v["times"], v["pressure_kPa_ranges"]):
                s = mid_section.Section(fluid, t, t, "y", True, [])
                self.assertTrue(s.deformed)
                # single precision in ParaView's slice
                self.assertAlmostEqual(lo, s.pressure.min() / 1e3, delta=1e-6 * abs(hi))
                self.assertAlmostEqual(hi, s.pressure.max() / 1e3, delta=1e-6 * abs(hi))
                self.assertGreater(hi, 0.1)  # the pulse has entered
        self.assertTrue(v["deformed"] and v["wall_section"])
        self.assertEqual(v["colour_range"], [-0.3, 1.5])

    def test_images(self):
        for run in RUNS:
            for name, v in info(run)["views"].items():
                image = png(v["png"])
                height, width, _ = image.shape
                panels = 2 if name in ("wall_warped", "wss_systole", "tawss", "osi") else 1
                panel = image[:, : width // panels]
                data = panel[:, : int(0.8 * panel.shape[1])]
                drawn = np.any(data < 245, axis=2)
                self.assertGreater(drawn.mean(), 0.15, f"{run} {name}: mostly blank")
                colours = {tuple(c) for c in (data[drawn] // 8)}
                self.assertGreater(len(colours), 40, f"{run} {name}: flat")
                for end in v["colours"]:  # the colour bar, unlit, in the map's end colours
                    gap = np.abs(panel - np.array(end)).max(axis=2).min()
                    self.assertLessEqual(gap, 6, f"{run} {name}: no bar colour {end}")

    def test_state_files_reopen_the_views(self):
        script = os.path.join(WORK, "load_states.py")
        with open(script, "w") as f:
            f.write(LOAD_STATES)
        out = os.path.join(WORK, "states")
        # R2_rigid's state is made by the same code as R2's (minus a view)
        runs = ("R2", "pressure_wave_tiny")
        states = [info(run)["state"] for run in runs]
        # Debian's ParaView renders through X only: Xvfb without a display
        x = [] if os.environ.get("DISPLAY") else \
            ["xvfb-run", "-a", "-s", "-screen 0 1920x1200x24 -noreset"]
        r = subprocess.run([*x, "pvpython", script, out, *states], capture_output=True,
                           text=True)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        with open(os.path.join(out, "loaded.json")) as f:
            loaded = json.load(f)
        for run, state in zip(runs, states):
            got = loaded[state]
            xdmf = sorted(os.path.join(RUNS[run], n) for n in ("fluid.xdmf", "solid.xdmf",
                                                                 "wall.xdmf")
                          if os.path.exists(os.path.join(RUNS[run], n)))
            self.assertEqual(sorted(got["files"]), xdmf, run)
            views = info(run)["views"]
            self.assertEqual(len(got["layouts"]), len(views), run)
            self.assertEqual(set(got["layouts"]), set(views), run)
            for name, again in got["layouts"].items():
                a, b = png(again), png(views[name]["png"])
                self.assertEqual(a.shape, b.shape, f"{run} {name}")
                self.assertLess(np.abs(a - b).mean(), 0.5, f"{run} {name}")

    def test_report_shows_the_views(self):
        with open(os.path.join(REPORT_DIR, "report.md")) as f:
            text = f.read()
        self.assertIn("## ParaView views", text)
        for run in RUNS:
            i = info(run)
            self.assertIn(f"`views/{os.path.basename(i['state'])}`", text)
            for v in i["views"].values():
                self.assertIn(f"](views/{os.path.basename(v['png'])})", text)


# pvpython: load each state file, list its readers' files and save each
# layout (render_views.py names a layout after its view).
LOAD_STATES = '''
import json, os, sys
from paraview import simple as pv
out, states = sys.argv[1], sys.argv[2:]
os.makedirs(out, exist_ok=True)
loaded = {}
for k, state in enumerate(states):
    pv.ResetSession()
    pv.LoadState(state)
    files = [f for p in pv.GetSources().values() if hasattr(p, "FileName")
             for f in p.FileName]
    layouts = {}
    for (name, _), layout in pv.GetLayouts().items():
        path = os.path.join(out, f"{k}_{name}.png")
        size = layout.GetSize()
        pv.SaveScreenshot(path, layout, ImageResolution=[size[0], size[1]])
        layouts[name] = path
    loaded[state] = {"files": files, "layouts": layouts}
with open(os.path.join(out, "loaded.json"), "w") as f:
    json.dump(loaded, f)
sys.stdout.flush()
os._exit(0)  # no clean-up: under Xvfb it ends in an X error
'''

if __name__ == "__main__":
    if shutil.which("pvpython") is None:
        print("skipped: pvpython is not installed (Debian: apt-get install python3-paraview; "
              "scripts/bootstrap.sh installs it)")
        sys.exit(77)
    unittest.main()
