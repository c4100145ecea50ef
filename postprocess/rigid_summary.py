#!/usr/bin/python3
"""Summary of a rigid aneurysm run: outlet pressure and flow-rate ranges over
the QoI window, and the largest systolic WSS and TAWSS on the bulge wall.

Usage: postprocess/rigid_summary.py RUN_FOLDER [--window 1.0 1.8]
Reads RUN_FOLDER/time_series.csv and RUN_FOLDER/wall.xdmf + wall.h5 (written
by `anxfsi run` for a rigid case; each field with the mesh its XDMF entry
names, as a restarted run writes on a reordered copy of the mesh). Wall
nodes: where WSS is non-zero (WSS_systole, TAWSS without WSS levels). Bulge:
wall nodes farther than the lumen radius (1.4 mm) from the torus centreline
circle (radius 4.3 mm, z = 0).
Runs with Debian's /usr/bin/python3 (numpy, h5py).
"""
import argparse
import csv
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from run_folder import h5_point_fields, magnitude, point_fields  # noqa: E402

MMHG = 133.322


def series(folder, t0, t1):
    with open(f"{folder}/time_series.csv") as f:
        rows = [r for r in csv.DictReader(f) if t0 <= float(r["t"]) <= t1]
    if not rows:
        sys.exit(f"{folder}/time_series.csv has no step in [{t0}, {t1}] s")
    col = lambda k: np.array([float(r[k]) for r in rows])
    return col("t"), col("Q_in"), col("Q_out"), col("P_out")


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

    # Wall nodes: WSS lives on Γ_FSI only (zero elsewhere); without WSS
    # levels, where WSS_systole or TAWSS is non-zero. Each field on the mesh
    # wall.xdmf names for it (a restarted run writes later levels on a copy
    # of the mesh with its nodes in another order).
    xdmf, h5 = f"{a.run}/wall.xdmf", f"{a.run}/wall.h5"
    read = (lambda w: point_fields(xdmf, wall_from=w)) if os.path.exists(xdmf) \
        else (lambda w: h5_point_fields(h5, wall_from=w))
    fields, times = read(("WSS",))
    if not times.get("WSS"):
        fields, _ = read(("WSS_systole", "WSS", "TAWSS"))
    counted = set()
    for name in ("WSS_systole", "TAWSS"):
        if name not in fields:
            continue
        x, v, mesh = fields[name][:3]
        rho = np.hypot(np.hypot(x[:, 0], x[:, 1]) - a.torus_radius, x[:, 2])
        bulge = (rho > a.lumen_radius * 1.0001) & (x[:, 1] > 0)
        if not counted:
            print(f"  {len(x)} wall nodes, {bulge.sum()} on the bulge")
        elif mesh not in counted:
            print(f"  ({name} on mesh {mesh}: {len(x)} wall nodes, "
                  f"{bulge.sum()} on the bulge)")
        counted.add(mesh)
        mag = magnitude(v)
        i = np.argmax(np.where(bulge, mag, -np.inf))
        print(f"  max {name:12s} on the bulge {mag[i]:8.3f} Pa "
              f"= {mag[i] * 10:8.1f} dyn/cm2 at ({x[i, 0] * 1e3:.2f}, "
              f"{x[i, 1] * 1e3:.2f}, {x[i, 2] * 1e3:.2f}) mm; "
              f"min on the bulge {mag[bulge].min():.4f} Pa, max on the "
              f"whole wall {mag.max():.3f} Pa")


if __name__ == "__main__":
    main()
