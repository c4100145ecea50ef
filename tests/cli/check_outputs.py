#!/usr/bin/env python3
"""Output checks of the restart tests (tests/cli/restart.sh).

  check_outputs.py readable DIR [MIN_ROWS]
      every XDMF file in DIR parses, its HDF5 file opens, every dataset a
      time level points to exists and is finite; time_series.csv has at
      least MIN_ROWS complete data rows. Prints what it found.
  check_outputs.py same A B [RTOL]
      A and B hold the same XDMF time levels (each once) with the same data
      to RTOL (relative to each dataset's max), and time_series.csv rows
      agree in every column except the wall times and the converged
      coupling residual (round-off level) to RTOL of the column's max.
"""
import csv
import glob
import os
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np


def levels(xdmf):
    """[(series name, time, [(h5 file, path)])] of an XDMF file."""
    out = []
    root = ET.parse(xdmf).getroot()
    for series in root.iter("Grid"):
        if series.get("GridType") != "Collection":
            continue
        for grid in series.findall("Grid"):
            t = float(grid.find("Time").get("Value"))
            items = [d.text.strip().split(":", 1) for d in grid.iter("DataItem")]
            out.append((series.get("Name"), t, items))
    return out


def read(folder, h5name, path):
    with h5py.File(os.path.join(folder, h5name), "r") as f:
        return f[path][:]


def readable(folder, min_rows):
    for xdmf in sorted(glob.glob(os.path.join(folder, "*.xdmf"))):
        found = levels(xdmf)
        for name, t, items in found:
            for h5name, path in items:
                data = read(folder, h5name, path)
                if not np.all(np.isfinite(data)):
                    sys.exit(f"{xdmf}: {name} at t = {t}: not finite")
        times = sorted({t for _, t, _ in found})
        print(f"{os.path.basename(xdmf)}: {len(found)} levels readable, "
              f"t in [{times[0] if times else '-'}, {times[-1] if times else '-'}]")
    with open(os.path.join(folder, "time_series.csv")) as f:
        rows = list(csv.reader(f))
    header, data = rows[0], rows[1:]
    complete = [r for r in data if len(r) == len(header) and all(r)]
    if len(complete) != len(data):
        sys.exit(f"time_series.csv: {len(data) - len(complete)} incomplete rows")
    if len(complete) < min_rows:
        sys.exit(f"time_series.csv: {len(complete)} rows, expected >= {min_rows}")
    print(f"time_series.csv: {len(complete)} complete rows")


def same(a, b, rtol):
    worst = 0.0
    for xdmf in sorted(glob.glob(os.path.join(a, "*.xdmf"))):
        name = os.path.basename(xdmf)
        la, lb = levels(xdmf), levels(os.path.join(b, name))
        keys_a = [(s, t) for s, t, _ in la]
        keys_b = [(s, t) for s, t, _ in lb]
        if len(set(keys_b)) != len(keys_b):
            sys.exit(f"{b}/{name}: a time level appears twice")
        if sorted(keys_a) != sorted(keys_b):
            sys.exit(f"{name}: time levels differ:\n {sorted(keys_a)}\n {sorted(keys_b)}")
        items_b = {(s, t): i for s, t, i in lb}
        for s, t, items in la:
            for (ha, pa), (hb, pb) in zip(items, items_b[(s, t)]):
                x, y = read(a, ha, pa), read(b, hb, pb)
                if x.shape != y.shape:
                    sys.exit(f"{name}: {s} at t = {t}: shapes {x.shape} {y.shape}")
                if "/Mesh/" in pa:
                    continue  # the nodes' order follows the partition
                scale = np.abs(x).max()
                rel = np.abs(x - y).max() / scale if scale > 0 else np.abs(y).max()
                worst = max(worst, rel)
                if rel > rtol:
                    sys.exit(f"{name}: {s} at t = {t}: relative difference {rel:.2e} > {rtol:g}")
        print(f"{name}: {len(la)} levels agree")
    ra = list(csv.DictReader(open(os.path.join(a, "time_series.csv"))))
    rb = list(csv.DictReader(open(os.path.join(b, "time_series.csv"))))
    if len(ra) != len(rb):
        sys.exit(f"time_series.csv: {len(ra)} rows against {len(rb)}")
    for i, (x, y) in enumerate(zip(ra, rb)):
        for k in x:
            # Wall times, and the coupling residual at convergence (round-
            # off level: it depends on the order of parallel sums).
            if k.startswith("time") or k == "residual":
                continue
            u, v = float(x[k]), float(y[k])
            col = [abs(float(r[k])) for r in ra]
            scale = max(col) if max(col) > 0 else 1.0
            if abs(u - v) > rtol * scale:
                sys.exit(f"time_series.csv row {i + 1} {k}: {u} against {v}")
    print(f"time_series.csv: {len(ra)} rows agree; worst field difference {worst:.2e}")


if __name__ == "__main__":
    if sys.argv[1] == "readable":
        readable(sys.argv[2], int(sys.argv[3]) if len(sys.argv) > 3 else 0)
    elif sys.argv[1] == "same":
        same(sys.argv[2], sys.argv[3], float(sys.argv[4]) if len(sys.argv) > 4 else 1e-12)
    else:
        sys.exit(__doc__)
