#!/usr/bin/env bash
# Fluid time scheme: time against error over fluid.scheme and dt (issue 15).
#   womersley  build/bench/bench_fluid womersley: both schemes against the
#              analytic solution (meshes x dt)
#   r2         rigid R2, coarse, RANKS ranks, each scheme from rest to T_END
#              (developed flow after the 0.2 s ramp): per-step time, linear
#              solves and Krylov iterations over (T_DEV, T_END], and the QoIs
#              against newton at the same dt: P_out, Q_out over (T_DEV,
#              T_END], bulge WSS at T_END, TAWSS and OSI over [T_DEV, T_END]
#   reuse      the same sitting: each scheme's state at T_DEV continued for
#              REUSE_STEPS steps with and without the reuse of the pressure
#              Laplacian's AMG and of the field-split preconditioner (and
#              BASELINE's newton from its own state), ROUNDS times in turn
#              so that a changing machine load hits every variant alike
# Usage: bench/bench_fluid_scheme.sh [womersley] [r2] [reuse]  (default: all)
# Environment: RANKS (2), DTS ("0.005"), T_DEV (0.2), T_END (0.3),
# REUSE_STEPS (8), ROUNDS (2), BASELINE (another anxfsi binary, e.g. one built before
# the set-up reuse: its newton joins the r2 table as "newton (BASELINE)").
# Runs already complete are kept, interrupted ones resume from their latest
# checkpoint (delete results/bench/fluid_scheme to redo).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${ANXFSI_BUILD_DIR:-$here/build}
out=${ANXFSI_RESULTS:-$here/results}/bench/fluid_scheme
ranks=${RANKS:-2} dts=(${DTS:-0.005}) t_dev=${T_DEV:-0.2} t_end=${T_END:-0.3}
reuse_steps=${REUSE_STEPS:-8} rounds=${ROUNDS:-2} baseline=${BASELINE:-}
parts=("$@")
[ ${#parts[@]} -gt 0 ] || parts=(womersley r2 reuse)
mpirun=(mpirun --allow-run-as-root --oversubscribe --bind-to none -n "$ranks")
case=$here/cases/R2_rigid.toml
py=/usr/bin/python3
mkdir -p "$out"
want() { [[ " ${parts[*]} " == *" $1 "* ]]; }
steps_of() { $py -c "print(round($1 / $2))"; }
quiet=(-v --set output.interval=100000 --set qoi.tawss_osi=true
  --set "qoi.window=[$t_dev,$t_end]" --set "qoi.snapshot_times=[$t_end]")

if want womersley; then
  "${mpirun[@]}" "$build/bench/bench_fluid" womersley | tee "$out/womersley.md"
fi

# Checkpoints every ~0.1 s of simulated time, on a step count that divides
# T_DEV's so that the reuse part finds the state at T_DEV, all of them kept:
# an interrupted run resumes from its latest (coarse mesh, ~1 MB each).
ck_every() { $py -c "n=round($1/$2); print(max(k for k in range(1, n+1) if n % k == 0 and k <= max(1, round(0.1/$2))))"; }
ck_keep() { $py -c "print(round($t_end / $2) // $1 + 1)"; } # EVERY DT

# run_r2 BINARY SCHEME DT DIR: SCHEME "" for BASELINE (an older binary that
# knows no fluid.scheme: its runs are newton).
run_r2() {
  [ -f "$4/run_complete" ] && return 0
  local every restart=() scheme_set=()
  every=$(ck_every "$t_dev" "$3")
  [ -n "$2" ] && scheme_set=(--set fluid.scheme="\"$2\"")
  if compgen -G "$4/checkpoints/checkpoint_*.h5" >/dev/null; then
    restart=(--restart latest)
  else
    rm -rf "$4"
    : >"$4.log"
  fi
  echo "rigid R2 coarse, ${2:-baseline newton}, dt $3 s, to $t_end s ($1) ${restart[*]} ..." >&2
  set +e
  "${mpirun[@]}" "$1" run "$case" -o "$4" --set time.dt="$3" \
    --set time.t_end="$t_end" "${scheme_set[@]}" \
    --set checkpoint.interval="$every" \
    --set checkpoint.keep="$(ck_keep "$every" "$3")" "${quiet[@]}" "${restart[@]}" >>"$4.log" 2>&1
  echo $? >"$4.exit"
  set -e
}

if want r2 || want reuse; then
  for dt in "${dts[@]}"; do
    for scheme in newton semi_implicit; do
      run_r2 "$build/bin/anxfsi" $scheme "$dt" "$out/r2_${scheme}_dt$dt"
    done
    [ -z "$baseline" ] || run_r2 "$baseline" "" "$dt" "$out/r2_baseline_dt$dt"
  done
fi

if want r2; then
  $py - "$out" "$t_dev" "$t_end" "$ranks" "$here/postprocess" "${dts[@]}" <<'EOF'
import os, sys
import numpy as np
out, t_dev, t_end, ranks, post = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4], sys.argv[5]
dts = sys.argv[6:]
sys.path.insert(0, post)
from run_folder import RunFolder, match_nodes, read_csv

def series(run):
    s = read_csv(os.path.join(run, "time_series.csv"))
    keep = s["t"] > t_dev + 1e-9
    return {k: np.asarray(v)[keep] for k, v in s.items()}

def wall(run, field):
    try:
        return RunFolder(run).wall().fields.get(field)
    except Exception:
        return None

def field_difference(ref, run, field):
    """max over bulge nodes of |f - f_ref| / max over bulge |f_ref| (OSI:
    the absolute difference)."""
    a, b = wall(ref, field), wall(run, field)
    if a is None or b is None:
        return "-"
    size = np.linalg.norm(a.x.max(axis=0) - a.x.min(axis=0))
    j = match_nodes(a.x, b.x, 1e-6 * size)
    m = a.bulge & (j >= 0)
    d = np.abs(b.values[j[m]] - a.values[m])
    if field == "OSI":
        return f"{d.max():.1e} abs ({np.abs(a.values[m]).max():.3f})"
    return f"{100 * d.max() / np.abs(a.values[m]).max():.2f} %"

print(f"\nrigid R2, coarse, {ranks} ranks, from rest; timed over "
      f"t in ({t_dev}, {t_end}] s (developed flow); QoIs against newton at the "
      "same dt: P_out, Q_out, mean inlet pressure: max over the window of |x - x_newton| / max |x_newton|, "
      "bulge fields max over the bulge nodes of |f - f_newton| / max |f_newton| "
      f"(OSI: absolute), WSS at t = {t_end} s, TAWSS/OSI over [{t_dev}, {t_end}] s\n")
print("| dt [s] | scheme | exit | steps timed | fluid s/step (median) | time / newton's | "
      "linear solves/step | Krylov/step | P_out | Q_out | mean inlet p | bulge WSS | "
      "bulge TAWSS | bulge OSI (max OSI) |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for dt in dts:
    ref = os.path.join(out, f"r2_newton_dt{dt}")
    try:
        sr = series(ref)
        t_ref = np.median(sr["time_step"])
    except Exception:
        sr, t_ref = None, float("nan")
    for name in ["baseline", "newton", "semi_implicit"]:
        run = os.path.join(out, f"r2_{name}_dt{dt}")
        if not os.path.isdir(run):
            continue
        code = open(run + ".exit").read().strip() if os.path.exists(run + ".exit") else "-"
        try:
            s = series(run)
        except Exception:
            print(f"| {dt} | {name} | {code} | 0 | - | - | - | - | - | - | - | - | - | - |")
            continue
        n = len(s["t"])
        ts = np.median(s["time_step"])
        row = [dt, "newton (BASELINE binary)" if name == "baseline" else name,
               code, n, f"{ts:.3f}", f"{ts / t_ref:.2f}",
               f"{s['newton'].mean():.2f}", f"{s['krylov'].mean():.1f}"]
        for col in ("P_out", "Q_out", "p_in_mean"):
            if sr is None or len(sr[col]) != n:
                row.append("-")
            else:
                row.append(f"{100 * np.abs(s[col] - sr[col]).max() / np.abs(sr[col]).max():.3f} %")
        for field in ("WSS_systole", "TAWSS", "OSI"):
            row.append(field_difference(ref, run, field))
        print("| " + " | ".join(str(x) for x in row) + " |")

# Newton's own time error: every run against newton at the smallest dt.
fine = min(dts, key=float)
ref = os.path.join(out, f"r2_newton_dt{fine}")
if len(dts) > 1 and os.path.isdir(ref):
    print(f"\nthe same runs against newton at the smallest dt ({fine} s): the "
          "time series at the coarser run's times, the bulge fields, as above\n")
    print("| dt [s] | scheme | P_out | Q_out | mean inlet p | bulge WSS | bulge TAWSS | bulge OSI (max OSI) |")
    print("|---|---|---|---|---|---|---|---|")
    sr = series(ref)
    for dt in sorted(dts, key=float, reverse=True):
        for name in ["newton", "semi_implicit"]:
            run = os.path.join(out, f"r2_{name}_dt{dt}")
            if not os.path.isdir(run) or run == ref:
                continue
            s = series(run)
            # Every step of the coarser run is a step of the finer one.
            j = np.searchsorted(sr["t"], s["t"] - 1e-9)
            j = np.minimum(j, len(sr["t"]) - 1)
            same = np.abs(sr["t"][j] - s["t"]) < 1e-9
            cols = [f"{100 * np.abs(s[c][same] - sr[c][j[same]]).max() / np.abs(sr[c]).max():.3f} %"
                    if same.all() else "-" for c in ("P_out", "Q_out", "p_in_mean")]
            print(f"| {dt} | {name} | " + " | ".join(cols + [
                field_difference(ref, run, f) for f in ("WSS_systole", "TAWSS", "OSI")]) + " |")
EOF
fi

if want reuse; then
  dt=${dts[0]}
  state_step=$(steps_of "$t_dev" "$dt")
  t_stop=$($py -c "print($t_dev + $reuse_steps * $dt)")
  runs=$out/reuse_runs.txt
  : >"$runs"
  # name | scheme | PETSc options (set-up reuse switches)
  variants=(
    "newton, no reuse (as before)|newton|reuse_laplacian=\"0\" reuse_growth=\"0\""
    "newton, Laplacian AMG reuse|newton|reuse_growth=\"0\""
    "newton, both (default)|newton|"
    "semi_implicit, no reuse|semi_implicit|reuse_laplacian=\"0\" reuse_growth=\"0\""
    "semi_implicit, both (default)|semi_implicit|"
  )
  [ -n "$baseline" ] && variants=("newton (BASELINE binary)|baseline|" "${variants[@]}")
  for round in $(seq "$rounds"); do
  for entry in "${variants[@]}"; do
    IFS='|' read -r name scheme options <<<"$entry"
    state=$out/r2_${scheme}_dt$dt
    ck=$(printf '%s/checkpoints/checkpoint_%08d.h5' "$state" "$state_step")
    [ -f "$ck" ] || { echo "no checkpoint $ck: run the r2 part first" >&2; exit 1; }
    run=$out/reuse_$(echo "$name" | tr -c 'A-Za-z0-9\n' _)_$round
    rm -rf "$run"
    cp -r "$state" "$run"
    rm -f "$run/run_complete"
    sets=()
    for o in $options; do sets+=(--set "petsc.fluid_.$o"); done
    bin=$build/bin/anxfsi scheme_set=(--set fluid.scheme="\"$scheme\"")
    [ "$scheme" = baseline ] && bin=$baseline scheme_set=()
    set +e
    "${mpirun[@]}" "$bin" run "$case" -o "$run" \
      --restart "$run/checkpoints/$(basename "$ck")" --set time.dt="$dt" \
      --set time.t_end="$t_stop" "${scheme_set[@]}" \
      --set checkpoint.interval=0 "${quiet[@]}" "${sets[@]}" >"$run.log" 2>&1
    echo $? >"$run.exit"
    set -e
    echo "$name|$run" >>"$runs"
  done
  done
  $py - "$runs" "$reuse_steps" "$dt" "$t_dev" "$ranks" "$rounds" <<'EOF'
import re, sys
from collections import OrderedDict
import numpy as np
runs, steps, dt, t_dev, ranks, rounds = sys.argv[1:7]
print(f"\nthe same sitting: rigid R2 coarse, {ranks} ranks, {steps} steps of {dt} s "
      f"from each scheme's state at t = {t_dev} s, {rounds} round(s) of all variants "
      "in turn; per-step medians over the rounds' steps (the first step after a "
      "restart builds everything; means in the solver columns)\n")
print("| variant | exit | steps | s/step (median) | / newton (no reuse) | assemble s/step | "
      "solve s/step | of which set-up | preconditioners/step | Laplacian AMGs/step | "
      "linear solves/step | Krylov/step |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
step = re.compile(r"^t = .*Newton (\d+)\s+Krylov (\d+).*assemble ([\d.]+) s\s+solve "
                  r"([\d.]+) s(?:\s+\(set-up ([\d.]+) s: (\d+) preconditioners, (\d+) Laplacian)?")
data = OrderedDict()
for line in open(runs):
    name, run = line.strip().split("|")
    d = data.setdefault(name, {"codes": [], "rows": []})
    d["codes"].append(open(run + ".exit").read().strip())
    for l in open(run + ".log"):
        m = step.match(l)
        if m:
            d["rows"].append([float(x) if x is not None else float("nan") for x in m.groups()])
ref = None
for name, d in data.items():
    if name.startswith("newton, no reuse") and d["rows"]:
        r = np.array(d["rows"])
        ref = np.median(r[:, 2] + r[:, 3])
for name, d in data.items():
    code = ",".join(sorted(set(d["codes"])))
    if not d["rows"]:
        print(f"| {name} | {code} | 0 | - | - | - | - | - | - | - | - | - |")
        continue
    r = np.array(d["rows"])
    total = np.median(r[:, 2] + r[:, 3])
    mean = np.nanmean(r, axis=0) if not np.isnan(r[:, 4]).all() else r.mean(axis=0)
    cell = lambda i, f: "-" if np.isnan(r[:, i]).all() else format(np.nanmean(r[:, i]), f)
    ratio = f"{total / ref:.2f}" if ref else "-"
    print(f"| {name} | {code} | {len(r)} | {total:.3f} | {ratio} | {np.median(r[:, 2]):.3f} | "
          f"{np.median(r[:, 3]):.3f} | {cell(4, '.3f')} | {cell(5, '.2f')} | {cell(6, '.2f')} | "
          f"{r[:, 0].mean():.2f} | {r[:, 1].mean():.1f} |")
EOF
fi
