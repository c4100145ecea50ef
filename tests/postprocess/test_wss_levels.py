#!/usr/bin/python3
"""postprocess/wss_levels.py's Richardson estimate and levels table:
  - f_h = f* + C h^p sampled at three levels of non-constant ratio gives
    f* and p back to round-off, for p = 1, 2 and 1.3 and both signs of C;
  - a series whose differences change sign, or one with a missing value,
    has no estimate;
  - the table of three synthetic rows (sampled from f* + C h^p with
    h = DOFs^(-1/3)) prints f* and each level's error |f - f*| / |f*|,
    and two rows say that three are needed;
  - the spots' table gives each level's spot positions and how far each
    moved from the next coarser level;
  - the fluid DOFs of the stored R2_rigid run (tests/data/runs): 4 per node
    for P1-P1; for P2-P1 3 (nodes + edges) + nodes, the edges checked by
    Euler's relation V - E + F - T = 1 of the (contractible) fluid domain.

Usage: test_wss_levels.py
"""
import math
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(HERE)), "postprocess"))
import wss_levels  # noqa: E402
from run_folder import RunFolder  # noqa: E402

RIGID = os.path.join(os.path.dirname(os.path.dirname(HERE)), "tests", "data", "runs",
                     "R2_rigid")


def sampled(f_star, c, p, hs):
    return [f_star + c * h ** p for h in hs]


class Richardson(unittest.TestCase):
    def test_recovers_limit_and_order(self):
        hs = [0.8, 0.5, 0.3]  # ratios 1.6 and 1.67
        for p in (1.0, 2.0, 1.3):
            for c in (3.0, -0.7):
                est = wss_levels.richardson(hs, sampled(31.5, c, p, hs))
                self.assertIsNotNone(est)
                self.assertAlmostEqual(est[0], 31.5, places=9)
                self.assertAlmostEqual(est[1], p, places=6)

    def test_no_estimate_outside_the_asymptotic_range(self):
        self.assertIsNone(wss_levels.richardson([0.8, 0.5, 0.3], [44.9, 35.0, 40.2]))
        self.assertIsNone(wss_levels.richardson([0.8, 0.5, 0.3], [1.0, 1.0, 1.0]))
        self.assertIsNone(wss_levels.richardson([0.8, 0.5, 0.3], [1.0, math.nan, 2.0]))


class Table(unittest.TestCase):
    def rows(self, dofs):
        out = []
        for level, n in zip(("L1", "L2", "L3"), dofs):
            h = n ** (-1 / 3)
            row = {"run": "R2_rigid", "level": level, "recovery": "boundary_flux",
                   "degree": 1, "dofs": n, "time_s": 10.0}
            for i, q in enumerate(wss_levels.QOIS):
                row[q] = 10.0 * (i + 1) + 500.0 * h ** 2
            out.append(row)
        return out

    def test_three_levels_give_the_limit(self):
        text = wss_levels.table(self.rows([18120, 43556, 116748]))
        self.assertIn("Richardson (finest 3)", text)
        self.assertIn("10 (p = 2.00)", text)
        self.assertIn("50 (p = 2.00)", text)
        finest = 10.0 + 500.0 * 116748 ** (-2 / 3)
        self.assertIn(f"{finest:.4g} ({100 * (finest - 10) / 10:.1f} %)", text)

    def test_spot_movements(self):
        rows = self.rows([18120, 43556, 116748])
        for k, r in enumerate(rows):  # impingement 0.1 mm apart, fundus 3-4-5
            r.update(impingement_x=2e-3 + 1e-4 * k, impingement_y=6.4e-3, impingement_z=0.0,
                     fundus_x=-2e-3 + [0, 3e-3, 3e-3][k], fundus_y=7.5e-3 + [0, 4e-3, 4e-3][k],
                     fundus_z=0.0, fundus_valleys="two valleys" if k == 2 else "")
        text = wss_levels.table(rows)
        self.assertIn("| L1 | (2.00, 6.40, 0.00) |  | (-2.00, 7.50, 0.00) |  |", text)
        self.assertIn("| L2 | (2.10, 6.40, 0.00) | 0.10 | (1.00, 11.50, 0.00) | 5.00 |", text)
        self.assertIn("| L3 | (2.20, 6.40, 0.00) | 0.10 | (1.00, 11.50, 0.00) | 0.00 |", text)
        self.assertIn("- L3: two valleys", text)
        self.assertAlmostEqual(rows[1]["fundus_moved_mm"], 5.0)

    def test_two_levels_say_so(self):
        text = wss_levels.table(self.rows([18120, 43556]))
        self.assertIn("no Richardson estimate; it needs 3", text)


class FluidDofs(unittest.TestCase):
    def test_p1_and_p2_counts(self):
        import h5py
        import numpy as np

        run = RunFolder(RIGID)
        with h5py.File(os.path.join(RIGID, "fluid.h5"), "r") as f:
            mesh = f["Mesh"][list(f["Mesh"].keys())[0]]
            nodes, tets = mesh["geometry"].shape[0], np.asarray(mesh["topology"])
        self.assertEqual(wss_levels.fluid_dofs(run), 4 * nodes)
        faces = np.sort(np.concatenate([tets[:, [0, 1, 2]], tets[:, [0, 1, 3]],
                                        tets[:, [0, 2, 3]], tets[:, [1, 2, 3]]]), axis=1)
        _, count = np.unique(faces, axis=0, return_counts=True)
        n_faces = len(count)
        edges = nodes + n_faces - len(tets) - 1  # Euler: V - E + F - T = 1
        run.case.setdefault("fluid", {})["velocity_degree"] = 2
        got = wss_levels.fluid_dofs(run)
        print(f"stored R2_rigid: {nodes} nodes, {edges} edges (Euler), {len(tets)} tets: "
              f"P1-P1 {4 * nodes}, P2-P1 {got} DOFs")
        self.assertEqual(got, 3 * (nodes + edges) + nodes)


if __name__ == "__main__":
    unittest.main()
