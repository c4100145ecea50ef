#!/usr/bin/env bash
# Coupling benchmark: sub-iterations per step and time per step by phase
# for Aitken, IQN-ILS and constant relaxation, through the real FSI run
# (`anxfsi run`), on the pressure-wave tube (dt 0.05 and 0.1 ms) or on R2
# at the coarse level (the case's dt, 5 ms).
# Usage: bench/bench_fsi_coupling.sh [LEVEL [STEPS [RANKS]]]   (tiny 4 2)
#   LEVEL: a tube mesh level (tiny, C, M, F), or R2.
#   R2 from rest: STEPS = 60 reaches t = 0.3 s, past the first systole
#   (0.28 s); the inflow ramp alone (t < 0.05 s) needs 1-3 sub-iterations.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${ANXFSI_BUILD_DIR:-$here/build}
level=${1:-tiny} steps=${2:-4} ranks=${3:-2}
out=${ANXFSI_RESULTS:-$here/results}/bench/fsi_coupling_$level
mpirun=(mpirun --allow-run-as-root --oversubscribe -n "$ranks")
mkdir -p "$out"

if [ "$level" = R2 ]; then
  case_file=$here/cases/R2.toml dts=(5e-3) mesh=(--set mesh.level=coarse)
  title="R2, level coarse"
else
  case_file=$here/cases/pressure_wave_C.toml dts=(5e-5 1e-4)
  mesh=(--set mesh.level="$level") title="pressure wave, level $level"
fi

for dt in "${dts[@]}"; do
  for method in aitken iqn_ils constant; do
    run=$out/${method}_dt$dt
    t_end=$(/usr/bin/python3 -c "print($steps * $dt)")
    # The spec's first relaxation (0.1, the case's) for the accelerators;
    # a constant 0.1 would need hundreds of sub-iterations.
    omega=()
    [ "$method" = constant ] && omega=(--set coupling.omega=0.5)
    set +e
    "${mpirun[@]}" "$build/bin/anxfsi" run "$case_file" \
      -o "$run" "${mesh[@]}" --set time.dt="$dt" \
      --set time.t_end="$t_end" --set coupling.method="$method" \
      "${omega[@]}" --set coupling.max_iterations=100 \
      --set 'output.fields=[]' >"$run.log" 2>&1
    echo $? >"$run.exit"
    set -e
  done
done

/usr/bin/python3 - "$out" "$title" "$ranks" <<'EOF'
import csv, glob, os, sys
out, title, ranks = sys.argv[1:]
print(f"{title}, {ranks} ranks (first omega 0.1; "
      "constant omega 0.5; at most 100 sub-iterations)")
print("| dt [ms] | method | steps | sub-its mean | max | fluid s/step | "
      "solid s/step | motion s/step | max abs u [mm] | exit |")
print("|---|---|---|---|---|---|---|---|---|---|")
for run in sorted(glob.glob(f"{out}/*_dt*")):
    if not os.path.isdir(run):
        continue
    method, dt = os.path.basename(run).rsplit("_dt", 1)
    code = open(run + ".exit").read().strip()
    rows = list(csv.DictReader(open(f"{run}/time_series.csv"))) \
        if os.path.exists(f"{run}/time_series.csv") else []
    if not rows:
        print(f"| {float(dt)*1e3:g} | {method} | 0 | - | - | - | - | - | - | {code} |")
        continue
    col = lambda k: [float(r[k]) for r in rows]
    n = len(rows)
    its = col("sub_iterations")
    print(f"| {float(dt)*1e3:g} | {method} | {n} | {sum(its)/n:.1f} | "
          f"{max(its):.0f} | {sum(col('time_fluid'))/n:.2f} | "
          f"{sum(col('time_solid'))/n:.2f} | {sum(col('time_motion'))/n:.3f} | "
          f"{max(col('max_displacement'))*1e3:.4e} | {code} |")
EOF
