#!/usr/bin/env bash
# FSI stress tests (issue #5, spec §5): drive the Dirichlet–Neumann coupling
# where partitioned schemes get into trouble, through the real FSI run
# (`anxfsi run`), and check that every run either converges or fails with a
# documented exit code and a message naming the step, and never writes a
# NaN/Inf silently.
#   added mass   pressure-wave tube (tiny), solid density 1200 -> 500 kg/m3
#                (rho_s/rho_f 1.2 -> 0.5): the added-mass effect grows as the
#                wall gets lighter than the blood it moves;
#   large steps  the same tube with dt x2 and x4 (1e-4, 2e-4 s), same steps;
#   soft wall    R2 (coarse) with the aneurysm wall at 0.17 MPa against the
#                R2 value 0.69 MPa: larger, faster interface motion
#                (ANXFSI_STRESS_E="0.1e6": the softest bulge, issue #32);
#   light wall   the tube at dt 1e-4 s with rho_s 500, 250, 150, 100 kg/m3
#                (rho_s/rho_f 0.5 -> 0.1), STEPS_TUBE steps: where the
#                first relaxed iterate overshoots the fixed point many
#                times (issue #32);
#   R2 steps     R2 (coarse) with dt x4 and x8 (0.02, 0.04 s), STEPS_R2
#                steps: the inflow ramp in a few large steps.
# Methods: aitken and iqn_ils (first omega 0.1, the cases'), constant omega
# 0.5 (tube only, as bench_fsi_coupling.sh); at most 100 sub-iterations.
# Usage: bench/bench_fsi_stress.sh [STEPS_TUBE [STEPS_R2]]   (6 4)
#   STEPS_R2 = 70 takes the soft wall through the first systole (t = 0.28 s,
#   after the 0.2 s ramp) to t = 0.35 s.
# Environment: ANXFSI_BIN (default build/bin/anxfsi), ANXFSI_STRESS_RANKS (1),
# ANXFSI_STRESS_BLOCKS ("mass steps soft light r2steps": which blocks run),
# ANXFSI_STRESS_METHODS ("aitken iqn_ils constant"; constant: tube only),
# ANXFSI_STRESS_E (aneurysm moduli of the soft block, "0.69e6 0.17e6"),
# ANXFSI_STRESS_FIELDS (1: write fields every step and scan their HDF5;
# 0: output.fields=[]), ANXFSI_RESULTS (results).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${ANXFSI_BUILD_DIR:-$here/build}
bin=${ANXFSI_BIN:-$build/bin/anxfsi}
steps_tube=${1:-6} steps_r2=${2:-4}
ranks=${ANXFSI_STRESS_RANKS:-1}
out=${ANXFSI_RESULTS:-$here/results}/bench/fsi_stress
launch=("$bin")
((ranks > 1)) && launch=(mpirun --allow-run-as-root --oversubscribe -n "$ranks" "$bin")
fields=(--set output.interval=1)
[ "${ANXFSI_STRESS_FIELDS:-1}" = 0 ] && fields=(--set 'output.fields=[]')
mkdir -p "$out"
manifest=$out/runs.tsv
: >"$manifest"

# run_one CASE VARIANT METHOD STEPS DT NAME CASE_FILE [--set ...]
run_one() {
  local label=$1 variant=$2 method=$3 steps=$4 dt=$5 name=$6 case=$7
  shift 7
  local run=$out/$name t_end t0 code
  t_end=$(/usr/bin/python3 -c "print(f'{$steps * $dt:.12g}')")
  local omega=()
  [ "$method" = constant ] && omega=(--set coupling.omega=0.5)
  rm -rf "$run" "$run".{log,exit,time}   # fresh: no resume from a previous run
  t0=$(date +%s.%N)
  set +e
  "${launch[@]}" run "$case" -o "$run" --set time.dt="$dt" \
    --set time.t_end="$t_end" --set coupling.method="$method" \
    "${omega[@]}" --set coupling.max_iterations=100 "${fields[@]}" "$@" \
    >"$run.log" 2>&1
  code=$?
  set -e
  echo "$code" >"$run.exit"
  /usr/bin/python3 -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.1f}')" \
    "$t0" "$(date +%s.%N)" >"$run.time"
  printf '%s\t%s\t%s\t%s\t%s\n' "$label" "$variant" "$method" "$steps" "$name" >>"$manifest"
  echo "  $name: exit $code, $(cat "$run.time") s" >&2
}

tube=$here/cases/pressure_wave_C.toml
blocks=" ${ANXFSI_STRESS_BLOCKS:-mass steps soft light r2steps} "
read -ra methods <<<"${ANXFSI_STRESS_METHODS:-aitken iqn_ils constant}"
[[ $blocks == *" mass "* ]] && for rho in 1200 1000 750 500; do
  for method in "${methods[@]}"; do
    run_one tube "rho_s $rho (ratio $(/usr/bin/python3 -c "print($rho / 1000)"))" \
      "$method" "$steps_tube" 5e-5 "tube_rho${rho}_$method" "$tube" \
      --set mesh.level=tiny --set solid.density="$rho"
  done
done
[[ $blocks == *" steps "* ]] && for dt in 1e-4 2e-4; do
  for method in "${methods[@]}"; do
    run_one tube "dt $dt s (rho_s 1200)" "$method" "$steps_tube" "$dt" \
      "tube_dt${dt}_$method" "$tube" --set mesh.level=tiny
  done
done
[[ $blocks == *" light "* ]] && for rho in 500 250 150 100; do
  for method in "${methods[@]}"; do
    run_one tube "rho_s $rho (ratio $(/usr/bin/python3 -c "print($rho / 1000)")), dt 1e-4 s" \
      "$method" "$steps_tube" 1e-4 "tube_light_rho${rho}_$method" "$tube" \
      --set mesh.level=tiny --set solid.density="$rho"
  done
done
[[ $blocks == *" r2steps "* ]] && for dt in 2e-2 4e-2; do
  for method in "${methods[@]}"; do
    [ "$method" = constant ] && continue
    run_one R2 "dt $dt s (x$(/usr/bin/python3 -c "print(round($dt / 5e-3))"))" \
      "$method" "$steps_r2" "$dt" "R2_dt${dt}_$method" "$here/cases/R2.toml" \
      --set mesh.level=coarse
  done
done
[[ $blocks == *" soft "* ]] && for e in ${ANXFSI_STRESS_E:-0.69e6 0.17e6}; do
  for method in "${methods[@]}"; do
    [ "$method" = constant ] && continue
    run_one R2 "E_aneurysm $e Pa" "$method" "$steps_r2" 5e-3 \
      "R2_E${e}_$method" "$here/cases/R2.toml" --set mesh.level=coarse \
      --set solid.youngs_modulus.aneurysm="$e"
  done
done

/usr/bin/python3 - "$out" "$ranks" <<'EOF'
import csv, glob, math, os, re, sys, tomllib
import h5py, numpy as np

out, ranks = sys.argv[1:]
documented = {0, 1, 2, 3, 4, 5, 6, 7}           # docs/exit-codes.md


def md(text):
    return text.replace("|", "\\|")


def nan_check(run):
    """Non-finite values in time_series.csv, the step lines of the log and
    every floating-point dataset of the run's HDF5 files (fields and
    checkpoints)."""
    found, scanned = [], []
    ts = f"{run}/time_series.csv"
    if os.path.exists(ts):
        rows = list(csv.DictReader(open(ts)))
        scanned.append(f"csv {len(rows)} rows")
        for row in rows:
            for key, value in row.items():
                try:
                    ok = math.isfinite(float(value))
                except (TypeError, ValueError):
                    ok = False
                if not ok:
                    found.append(f"csv {key}={value!r} at step {row.get('step')}")
    for line in open(run + ".log", errors="replace"):
        if line.startswith("step ") and re.search(r"\b-?(nan|inf)\b", line, re.I):
            found.append("log: " + line.split("  ")[0] + " prints nan/inf")
    files = sorted(glob.glob(f"{run}/**/*.h5", recursive=True))
    datasets = 0
    for path in files:
        try:
            with h5py.File(path, "r") as f:
                def visit(name, obj):
                    nonlocal datasets
                    if isinstance(obj, h5py.Dataset) and obj.dtype.kind in "fc":
                        datasets += 1
                        a = obj[()]
                        bad = np.size(a) - np.count_nonzero(np.isfinite(a))
                        if bad:
                            found.append(f"{os.path.relpath(path, run)}:{name} "
                                         f"{bad} of {np.size(a)} non-finite")
                f.visititems(visit)
        except OSError as e:
            found.append(f"{os.path.relpath(path, run)} unreadable ({e})")
    if files:
        scanned.append(f"{len(files)} h5, {datasets} datasets")
    if found:
        return "**" + md("; ".join(found[:3])) + \
            (f" (+{len(found) - 3} more)" if len(found) > 3 else "") + "**"
    return "clean (" + ", ".join(scanned) + ")" if scanned else "nothing written"


print(f"FSI stress tests, {ranks} rank(s); tube: level tiny, tolerance "
      "1e-12 m; R2: coarse, tolerance 1e-7 m; first omega 0.1 (constant: "
      "0.5), at most 100 sub-iterations")
print("| case | variant | method | steps done / asked | sub-its mean | max | "
      "halved updates | final coupling residual [m] | exit | first error "
      "line | NaN check | wall [s] |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for line in open(f"{out}/runs.tsv"):
    label, variant, method, asked, name = line.rstrip("\n").split("\t")
    run = f"{out}/{name}"
    code = int(open(run + ".exit").read())
    wall = open(run + ".time").read().strip()
    ts = f"{run}/time_series.csv"
    rows = list(csv.DictReader(open(ts))) if os.path.exists(ts) else []
    its = [float(r["sub_iterations"]) for r in rows]
    log = open(run + ".log", errors="replace").read().splitlines()
    error = next((l for l in log if l.startswith("anxfsi: error")), "")
    # Accelerator updates halved after a solver failed on them.
    halved = sum("update halved" in l for l in log)
    # The failing step's residual is only in its message.
    residual = f"{float(rows[-1]['residual']):.2e}" if rows else "-"
    m = re.search(r"\|r\|/sqrt\(N\) (?:= |is )?(\S+)(?: >| \(|$)", error) or \
        re.search(r"grew from \S+ to (\S+)", error)
    if code != 0 and m:
        residual += f" (failed step: {m.group(1)})"
    notes = []
    if code not in documented:
        notes.append("undocumented exit code")
    if code != 0 and not error:
        notes.append("no 'anxfsi: error' line")
    if error and not re.search(r"\bstep \d+", error):
        notes.append("message names no step")
    if code == 0 and (len(rows) != int(asked) or not os.path.exists(f"{run}/run_complete")):
        notes.append("exit 0 but the run is incomplete")
    eff = f"{run}/effective_case.toml"
    if code == 0 and rows and os.path.exists(eff):
        c = tomllib.load(open(eff, "rb"))["coupling"]
        if any(float(r["residual"]) >= c["tolerance"] for r in rows):
            notes.append("a step was accepted above the tolerance")
        if max(its) > c["max_iterations"]:
            notes.append("more sub-iterations than max_iterations")
    msg = error.removeprefix("anxfsi: error: ")
    if len(msg) > 400:
        msg = msg[:400] + "…"
    msg = md(msg) if msg else "-"
    if notes:
        msg += " **[" + "; ".join(notes) + "]**"
    mean = f"{sum(its) / len(its):.1f}" if its else "-"
    top = f"{max(its):.0f}" if its else "-"
    print(f"| {label} | {variant} | {method} | {len(rows)} / {asked} | {mean} | "
          f"{top} | {halved} | {md(residual)} | {code} | {msg} | {nan_check(run)} | {wall} |")
EOF
