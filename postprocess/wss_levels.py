#!/usr/bin/python3
"""Haemodynamic QoIs of rigid runs at several mesh levels, with their
Richardson estimates: the WSS time-against-error table.

Usage: postprocess/wss_levels.py RUN_OR_STUDY_FOLDER... [-o TABLE.md] [--csv TABLE.csv]
Each rigid run folder (a folder without effective_case.toml stands for its
run sub-folders) gives one row: its level, the WSS recovery and velocity
degree of its case, the fluid DOFs (P1: 4 per mesh node), the wall time
(the sum of time_series.csv's time_step) and, on the dome (postprocess/spots.py):
  impingement WSS  systolic WSS at the impingement spot picked on the run
                   itself (the Table 2 spot), and its 0.5 mm patch mean
  fundus TAWSS     TAWSS at the fundus picked on the run itself (the
                   mirror-averaged point value), and the patch mean its
                   rule compares (spots.FUNDUS_PATCH_RADIUS)
  max dome TAWSS   the largest TAWSS on the dome
  mean dome OSI    the area-weighted mean OSI over the dome
Rows of one case, recovery and degree form a series over the levels. With
three or more levels the finest three give a Richardson estimate per QoI,
with h = DOFs^(-1/3) (the levels need not share one refinement ratio):
f_h = f* + C h^p solved for f*, p and C; the error column is |f - f*| / |f*|
of each level. A series that is not monotone (the differences change sign)
has no estimate: it is not in the asymptotic range, and the table says so.
A second table per series gives the spots' positions and how far each
moved from the next coarser level.
Runs with Debian's /usr/bin/python3 (numpy, h5py).
"""
import argparse
import math
import os
import re
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import spots  # noqa: E402
from run_folder import find_runs  # noqa: E402

QOIS = ("impingement_wss", "impingement_wss_patch", "fundus_tawss", "fundus_tawss_patch",
        "max_dome_tawss", "mean_dome_osi")
HEADINGS = {"impingement_wss": "systolic WSS at impingement [Pa]",
            "impingement_wss_patch": "same, 0.5 mm patch mean [Pa]",
            "fundus_tawss": "fundus TAWSS [Pa]",
            "fundus_tawss_patch": f"same, {1e3 * spots.FUNDUS_PATCH_RADIUS:g} mm patch mean "
                                  "[Pa]",
            "max_dome_tawss": "max dome TAWSS [Pa]",
            "mean_dome_osi": "mean dome OSI [-]"}
PATCH_RADIUS = 0.5e-3  # m


def fluid_dofs(run):
    """Velocity and pressure unknowns of the run's fluid, from fluid.h5's
    mesh (P1-P1: 4 per node; P2-P1: 3 per node and edge, 1 per node), or
    else from the run's log (RUN.log beside the folder, as
    bench/bench_wss_levels.sh writes it: the line "DOFs: velocity ..., total N")."""
    path = os.path.join(run.path, "fluid.h5")
    if os.path.exists(path):
        with h5py.File(path, "r") as f:
            mesh = f["Mesh"][list(f["Mesh"].keys())[0]]
            nodes = mesh["geometry"].shape[0]
            if run.case.get("fluid", {}).get("velocity_degree", 1) == 1:
                return 4 * nodes
            tets = np.asarray(mesh["topology"])
            pairs = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]
            edges = np.unique(np.sort(np.concatenate([tets[:, p] for p in pairs]), axis=1),
                              axis=0)
            return 3 * (nodes + len(edges)) + nodes
    log = run.path.rstrip("/") + ".log"
    if os.path.exists(log):
        with open(log) as f:
            for line in f:
                m = re.search(r"DOFs: .*total (\d+)", line)
                if m:
                    return int(m.group(1))
    return math.nan


def wall_time(run):
    s = run.series()
    return float(np.sum(s["time_step"])) if s is not None and "time_step" in s else math.nan


def row_of(run):
    case = run.case
    fluid = case.get("fluid", {})
    row = {"run": run.name, "path": run.path, "level": run.level,
           "recovery": fluid.get("wss_recovery", "projection"),
           "degree": fluid.get("velocity_degree", 1), "dofs": fluid_dofs(run),
           "time_s": wall_time(run)}
    row.update({q: math.nan for q in QOIS})
    wall = run.wall()
    if wall is None:
        return row, "no wall.h5"
    geometry = spots.Geometry(run)
    f = wall.fields
    notes = []
    if "WSS_systole" in f:
        w = f["WSS_systole"]
        hit = spots.impingement(w, geometry)
        row["impingement_wss"] = float(w.values[hit.index])
        near = spots.dome_mask(w.x, geometry) \
            & (np.linalg.norm(w.x - hit.x, axis=1) <= PATCH_RADIUS)
        row["impingement_wss_patch"] = float(np.mean(w.values[near]))
        row.update(impingement_x=hit.x[0], impingement_y=hit.x[1], impingement_z=hit.x[2])
    else:
        notes.append("no WSS_systole")
    if "TAWSS" in f:
        t = f["TAWSS"]
        hit = spots.fundus(t, geometry)
        row["fundus_tawss"] = float(hit.value)
        row["fundus_tawss_patch"] = hit.patch
        row["fundus_valleys"] = "; ".join([n for n in hit.notes if "valleys" in n]
                                          + hit.warnings)
        row.update(fundus_x=hit.x[0], fundus_y=hit.x[1], fundus_z=hit.x[2])
        dome = spots.dome_mask(t.x, geometry)
        row["max_dome_tawss"] = float(t.values[dome].max())
    else:
        notes.append("no TAWSS")
    if "OSI" in f:
        o = f["OSI"]
        dome = spots.dome_mask(o.x, geometry)
        area = spots.nodal_areas(spots.WallSurface(o.x, o.triangles))
        row["mean_dome_osi"] = float(np.sum((o.values * area)[dome]) / np.sum(area[dome]))
    else:
        notes.append("no OSI")
    return row, ", ".join(notes)


def richardson(h, f):
    """(f*, p) from f_i = f* + C h_i^p at three levels h (coarse to fine),
    or None if the differences change sign or p is outside (0.25, 8)."""
    if not all(map(math.isfinite, [*h, *f])):
        return None
    (h1, h2, h3), (f1, f2, f3) = h, f
    d12, d23 = f1 - f2, f2 - f3
    if d23 == 0 or d12 * d23 <= 0:
        return None
    target = d12 / d23

    def g(p):
        return (h1 ** p - h2 ** p) / (h2 ** p - h3 ** p) - target

    lo, hi = 0.25, 8.0
    if g(lo) * g(hi) > 0:
        return None
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if g(lo) * g(mid) <= 0:
            hi = mid
        else:
            lo = mid
    p = 0.5 * (lo + hi)
    c = d23 / (h2 ** p - h3 ** p)
    return f3 - c * h3 ** p, p


def series_key(row):
    return (row["run"], row["recovery"], row["degree"])


def table(rows):
    out = []
    groups = {}
    for r in rows:
        groups.setdefault(series_key(r), []).append(r)
    for key, members in groups.items():
        members.sort(key=lambda r: r["dofs"])
        out.append(f"\n### {key[0]}, WSS recovery {key[1]}, velocity P{key[2]}\n")
        out += qoi_table(members) + [""] + spot_table(members)
    return "\n".join(out)


def qoi_table(members):
    """The QoIs per level (coarse to fine), with the Richardson estimate of
    the finest three and each of their errors."""
    head = ["level", "fluid DOFs", "wall time [s]"] + [HEADINGS[q] for q in QOIS]
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    estimates, fine = {}, []
    if len(members) >= 3:
        fine = members[-3:]
        h = [r["dofs"] ** (-1 / 3) for r in fine]
        estimates = {q: richardson(h, [r[q] for r in fine]) for q in QOIS}
    for r in members:
        cells = [r["level"], f"{r['dofs']:,.0f}", f"{r['time_s']:.0f}"]
        for q in QOIS:
            v, est = r[q], estimates.get(q)
            err = f" ({100 * abs(v - est[0]) / abs(est[0]):.1f} %)" \
                if est and r in fine else ""
            cells.append(f"{v:.4g}{err}" if not math.isnan(v) else "-")
        out.append("| " + " | ".join(cells) + " |")
    if len(members) < 3:
        return out + [f"\n({len(members)} level(s): no Richardson estimate; it needs 3)"]
    cells = ["Richardson (finest 3)", "", ""]
    for q in QOIS:
        est = estimates[q]
        if est:
            cells.append(f"{est[0]:.4g} (p = {est[1]:.2f})")
        elif not all(math.isfinite(r[q]) for r in fine):
            cells.append("incomplete")
        else:
            cells.append("not monotone")
    return out + ["| " + " | ".join(cells) + " |"]


def spot_table(members):
    """Where each level's spots are [mm] and how far each moved from the
    next coarser level's; then the fundus valleys of each level."""
    out = ["| level | impingement [mm] | moved [mm] | fundus [mm] | moved [mm] |",
           "|---|---|---|---|---|"]
    before = None
    for r in members:
        cells = [r["level"]]
        for kind in ("impingement", "fundus"):
            p = np.array([r.get(f"{kind}_{c}", math.nan) for c in "xyz"], dtype=float)
            cells.append("(" + ", ".join(f"{1e3 * c:.2f}" for c in p) + ")"
                         if np.isfinite(p).all() else "-")
            moved = 1e3 * np.linalg.norm(p - before[kind]) if before else math.nan
            cells.append(f"{moved:.2f}" if math.isfinite(moved) else "")
            r[f"{kind}_moved_mm"] = moved
        before = {k: np.array([r.get(f"{k}_{c}", math.nan) for c in "xyz"], dtype=float)
                  for k in ("impingement", "fundus")}
        out.append("| " + " | ".join(cells) + " |")
    out.append("")
    out += [f"- {r['level']}: {r['fundus_valleys']}" for r in members if r.get("fundus_valleys")]
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+")
    parser.add_argument("-o", "--output", help="write the Markdown table here too")
    parser.add_argument("--csv", help="write the rows as CSV")
    a = parser.parse_args()
    rows = []
    for run in find_runs(a.runs):
        if run.kind != "rigid":
            continue
        row, note = row_of(run)
        if note:
            print(f"wss_levels: {run.name} ({run.level}): {note}")
        rows.append(row)
    if not rows:
        sys.exit("wss_levels: no rigid run folder among the arguments")
    text = ("Errors in brackets: |f - f*| / |f*| against the Richardson estimate f* of "
            "the finest three levels (h = DOFs^(-1/3)).\n" + table(rows))
    print(text)
    if a.output:
        with open(a.output, "w") as f:
            f.write(text + "\n")
    if a.csv:
        keys = ["run", "level", "recovery", "degree", "dofs", "time_s", *QOIS,
                "impingement_x", "impingement_y", "impingement_z", "impingement_moved_mm",
                "fundus_x", "fundus_y", "fundus_z", "fundus_moved_mm"]
        with open(a.csv, "w") as f:
            f.write(",".join(keys) + "\n")
            for r in rows:
                f.write(",".join(str(r.get(k, "")) for k in keys) + "\n")


if __name__ == "__main__":
    main()
