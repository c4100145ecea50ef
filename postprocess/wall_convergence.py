#!/usr/bin/python3
"""The static wall convergence table: max |u| and the lumen volume change of
every solid-only inflation run under a study folder
(cases/studies/wall_convergence.toml), by displacement degree and mesh
level, with the change from one level to the next and, where three levels
of one degree exist, the Richardson limit.

Usage: postprocess/wall_convergence.py STUDY_FOLDER [-o OUT_DIR]
Writes OUT_DIR/wall_convergence.csv and prints a markdown table. Reads each
run's effective_case.toml, history.csv (row 0: the unloaded reference) and
run.log (unknowns). Runs with Debian's /usr/bin/python3.
"""
import argparse
import csv
import math
import os
import re
import tomllib

LEVELS = ["coarse", "medium", "fine", "paper"]


def read_run(folder):
    with open(os.path.join(folder, "effective_case.toml"), "rb") as f:
        case = tomllib.load(f)
    with open(os.path.join(folder, "history.csv")) as f:
        rows = list(csv.DictReader(f))
    if not rows or rows[0]["step"] != "0":
        raise SystemExit(f"{folder}/history.csv: no reference row 0")
    v0 = float(rows[0]["lumen_volume_m3"])
    last = rows[-1]
    dofs = ""
    log = os.path.join(folder, "run.log")
    if os.path.exists(log):
        with open(log) as f:
            m = re.search(r"solid mesh:.*\n\s*DOFs: .*total (\d+)", f.read())
        if m:
            dofs = int(m.group(1))
    return {
        "level": case["mesh"]["level"],
        "degree": int(case["solid"].get("displacement_degree", 1)),
        "weak_region": case["mesh"].get("weak_region", ""),
        "dofs": dofs,
        "max_u_mm": float(last["max_displacement_m"]) * 1e3,
        "dV_pct": (float(last["lumen_volume_m3"]) / v0 - 1) * 100,
        "seconds": sum(float(r["seconds"]) for r in rows),
        "folder": os.path.basename(folder),
    }


def richardson(a, b, c):
    """Limit of a sequence a, b, c of equal refinement ratio (None if it
    does not converge monotonically)."""
    d1, d2 = b - a, c - b
    if d1 == 0 or d2 / d1 <= 0 or d2 / d1 >= 1:
        return None
    return c + d2 * (d2 / d1) / (1 - d2 / d1)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("study")
    parser.add_argument("-o", "--output", default=None)
    args = parser.parse_args()
    runs = []
    for name in sorted(os.listdir(args.study)):
        folder = os.path.join(args.study, name)
        if os.path.exists(os.path.join(folder, "run_complete")):
            runs.append(read_run(folder))
    runs.sort(key=lambda r: (r["degree"], LEVELS.index(r["level"])))
    print("| wall | level | unknowns | max abs u [mm] | change | lumen dV/V [%]"
          " | change | wall time [s] |")
    print("|---|---|---|---|---|---|---|---|")
    previous = {}
    for r in runs:
        p = previous.get(r["degree"])
        du = f"{(r['max_u_mm'] / p['max_u_mm'] - 1) * 100:+.1f} %" if p else ""
        dv = f"{(r['dV_pct'] / p['dV_pct'] - 1) * 100:+.1f} %" if p else ""
        print(f"| P{r['degree']}-P1 | {r['level']} | {r['dofs']:,} | "
              f"{r['max_u_mm']:.4f} | {du} | {r['dV_pct']:.3f} | {dv} | "
              f"{r['seconds']:.0f} |")
        previous[r["degree"]] = r
    for degree in sorted({r["degree"] for r in runs}):
        seq = [r for r in runs if r["degree"] == degree]
        if len(seq) >= 3:
            for key, unit in (("max_u_mm", "mm"), ("dV_pct", "%")):
                lim = richardson(*[r[key] for r in seq[-3:]])
                text = f"{lim:.4f} {unit}" if lim else "no monotone limit"
                print(f"Richardson limit of P{degree} {key} "
                      f"({', '.join(r['level'] for r in seq[-3:])}): {text}")
    if args.output:
        os.makedirs(args.output, exist_ok=True)
        with open(os.path.join(args.output, "wall_convergence.csv"), "w",
                  newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(runs[0].keys()))
            w.writeheader()
            w.writerows(runs)
    if not math.isfinite(sum(r["max_u_mm"] for r in runs)):
        raise SystemExit("non-finite displacement in a run")


if __name__ == "__main__":
    main()
