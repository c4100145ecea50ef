#!/usr/bin/python3
"""Summary of a rigid aneurysm run: outlet pressure and flow-rate ranges over
the QoI window, and the largest systolic WSS and TAWSS on the bulge wall.

Usage: postprocess/rigid_summary.py RUN_FOLDER [--window 1.0 1.8]
Reads RUN_FOLDER/time_series.csv and RUN_FOLDER/wall.h5 (written by
`anxfsi run` for a rigid case). Bulge: wall nodes farther than the lumen
radius (1.4 mm) from the torus centreline circle (radius 4.3 mm, z = 0).
Runs with Debian's /usr/bin/python3 (numpy, h5py).
"""
import argparse
import csv
import sys

import h5py
import numpy as np

MMHG = 133.322


def series(folder, t0, t1):
    with open(f"{folder}/time_series.csv") as f:
        rows = [r for r in csv.DictReader(f) if t0 <= float(r["t"]) <= t1]
    if not rows:
        sys.exit(f"{folder}/time_series.csv has no step in [{t0}, {t1}] s")
    col = lambda k: np.array([float(r[k]) for r in rows])
    return col("t"), col("Q_in"), col("Q_out"), col("P_out")


def last_function(h5, name):
    group = h5["Function"][name]
    # DOLFINx names datasets by time with "_" for "." ("1_08" is t = 1.08)
    key = max(group.keys(), key=lambda k: float(k.replace("_", ".")))
    return np.asarray(group[key])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("run")
    parser.add_argument("--window", nargs=2, type=float, default=[1.0, 1.8])
    parser.add_argument("--torus-radius", type=float, default=4.3e-3)
    parser.add_argument("--lumen-radius", type=float, default=1.4e-3)
    a = parser.parse_args()

    t, q_in, q_out, p_out = series(a.run, *a.window)
    print(f"window [{a.window[0]}, {a.window[1]}] s, {len(t)} steps")
    print(f"  Q_in   {q_in.min() * 1e6:.4f} .. {q_in.max() * 1e6:.4f} mL/s")
    print(f"  P_out  {p_out.min() / MMHG:.2f} .. {p_out.max() / MMHG:.2f} mmHg"
          f"  ({p_out.min():.1f} .. {p_out.max():.1f} Pa)")
    print(f"  max |Q_in - Q_out| / Q_in = {np.max(np.abs(q_in - q_out) / q_in):.2e}")

    with h5py.File(f"{a.run}/wall.h5", "r") as h5:
        mesh = list(h5["Mesh"].keys())[0]
        x = np.asarray(h5["Mesh"][mesh]["geometry"])
        names = list(h5["Function"].keys())
        rho = np.hypot(np.hypot(x[:, 0], x[:, 1]) - a.torus_radius, x[:, 2])
        # Wall nodes: WSS lives on Γ_FSI only (zero elsewhere).
        snapshots = h5["Function"]["WSS"]
        on_wall = np.zeros(len(x), dtype=bool)
        for key in snapshots:
            mag = np.linalg.norm(np.asarray(snapshots[key]), axis=1)
            # (round-off leaves ~1e-17 Pa next to the wall)
            on_wall |= mag > 1e-9 * max(mag.max(), 1e-300)
        bulge = on_wall & (rho > a.lumen_radius * 1.0001) & (x[:, 1] > 0)
        print(f"  {on_wall.sum()} wall nodes, {bulge.sum()} on the bulge")
        for name in ("WSS_systole", "TAWSS"):
            if name not in names:
                continue
            v = last_function(h5, name)
            mag = np.linalg.norm(v, axis=1) if v.ndim == 2 and v.shape[1] > 1 else v.ravel()
            i = np.argmax(np.where(bulge, mag, -np.inf))
            print(f"  max {name:12s} on the bulge {mag[i]:8.3f} Pa "
                  f"= {mag[i] * 10:8.1f} dyn/cm2 at ({x[i, 0] * 1e3:.2f}, "
                  f"{x[i, 1] * 1e3:.2f}, {x[i, 2] * 1e3:.2f}) mm; "
                  f"min on the bulge {mag[bulge].min():.4f} Pa, max on the "
                  f"whole wall {mag[on_wall].max():.3f} Pa")


if __name__ == "__main__":
    main()
