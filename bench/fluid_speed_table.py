"""The tables of bench/bench_fluid_speed.sh: per binary (old, new) the
fluid's seconds per phase (the --timings summary of each run's log, max
over ranks), its solver counts, the coupling's and the QoIs, and new/old.
Usage: fluid_speed_table.py OUT T_CK T_END H BINARY..."""
import csv
import sys

# --timings rows (DOLFINx timers, max over ranks) -> column names.
PHASES = (("fluid: assemble residual", "residual"),
          ("fluid: assemble Jacobian", "matrix"),
          ("fluid: preconditioner set-up", "PC set-up"),
          ("fluid: linear solve", "linear solve"),
          ("fluid: step", "fluid solve_step"))


def krylov_iterations(log):
    """Summed iterations of the fluid's Krylov solves (their
    -fluid_ksp_converged_reason lines in `log`)."""
    total = 0
    for line in open(log):
        if line.startswith("Linear fluid_ solve") and "iterations" in line:
            total += int(line.split("iterations")[-1])
    return total


def timings(log):
    """name -> (reps, total seconds) of the --timings summary in `log`."""
    table = {}
    for line in open(log):
        if "|" not in line:
            continue
        name, _, rest = line.partition("|")
        numbers = rest.split()
        try:
            table[name.strip()] = (int(numbers[0]), float(numbers[-1]))
        except (ValueError, IndexError):
            continue
    return table


def summary(out, run, peak):
    rows = list(csv.DictReader(open(f"{out}/{run}/time_series.csv")))
    total = {k: sum(float(r[k]) for r in rows)
             for k in ("time_fluid", "time_solid", "time_motion",
                       "fluid_newton", "sub_iterations")}
    total["steps"] = len(rows)
    t = timings(f"{out}/{run}.log")
    total["krylov_its"] = krylov_iterations(f"{out}/{run}.log")
    for name, column in PHASES:
        total[column] = t.get(name, (0, 0.0))[1]
    # Krylov: the linear solve without its set-up.
    total["Krylov"] = total["linear solve"] - total["PC set-up"]
    total["PC set-ups"] = t.get("fluid: preconditioner set-up", (0, 0))[0]
    if peak:
        total["qoi"] = (max(float(r["A_ux"]) for r in rows) * 1e3,)
    else:
        last = rows[-1]
        total["qoi"] = (max(float(r["max_displacement"]) for r in rows) * 1e3,
                        max(float(r["sac_volume_change"]) for r in rows) * 100,
                        float(last["max_displacement"]) * 1e3,
                        float(last["sac_volume_change"]) * 100)
    return total


COLUMNS = ("sub_iterations", "fluid_newton", "krylov_its", "time_fluid", "fluid solve_step",
           "residual", "matrix", "PC set-up", "Krylov", "time_motion",
           "time_solid")
HEADS = ("sub-its", "fluid solves", "Krylov its", "fluid [s]", "of which solve_step [s]",
         "residual asm [s]", "matrix asm [s]", "PC set-up [s]", "Krylov [s]",
         "motion [s]", "wall [s]")


def print_table(out, case, peak, title, binaries):
    print(f"\n{title}\n")
    qoi = ("peak u_x(A) [mm]" if peak else
           "window max |u| [mm] | max dV_sac [%] | last max |u| [mm] | "
           "last dV_sac [%]")
    print("| binary | steps | " + " | ".join(HEADS) + f" | fluid/motion | "
          f"{qoi} |")
    print("|---" * (4 + len(HEADS) + (1 if peak else 4)) + "|")
    runs = {w: summary(out, f"{case}_{w}", peak) for w in binaries}
    for w, d in runs.items():
        cells = [f"{d[k]:.0f}" if k in ("sub_iterations", "fluid_newton", "krylov_its")
                 else f"{d[k]:.1f}" for k in COLUMNS]
        ratio = d["time_fluid"] / d["time_motion"] if d["time_motion"] else 0
        q = " | ".join(f"{v:.7f}" for v in d["qoi"])
        print(f"| {w} | {d['steps']} | " + " | ".join(cells) +
              f" | {ratio:.1f} | {q} |")
    if "old" not in runs:
        return
    o, n = runs["old"], runs["new"]
    cells = [f"{n[k] / o[k]:.2f}" if o[k] else "" for k in COLUMNS]
    q = " | ".join(f"{b / a - 1:+.1e}" for a, b in zip(o["qoi"], n["qoi"]))
    print("| new/old | | " + " | ".join(cells) + f" | | {q} |")


def main():
    out, t_ck, t_end, h, *binaries = sys.argv[1:]
    print_table(out, "R2", False,
                f"R2 coarse, 2 ranks, IQN-ILS, t = {t_ck}-{t_end} s", binaries)
    print_table(out, "tube", True,
                f"pressure wave, h = {h} mm, dt 0.1 ms, 1 rank", binaries)


if __name__ == "__main__":
    main()
