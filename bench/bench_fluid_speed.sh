#!/usr/bin/env bash
# The coupled fluid's cost per phase, two binaries in one sitting: R2 coarse
# (2 ranks, IQN-ILS) from rest to WINDOW_END, and the pressure-wave tube at h = 2.0 mm (level C's recipe, 18.9k fluid
# + 5.5k wall tets, dt 0.1 ms, 1 rank). Prints per binary the fluid's
# seconds per phase (from --timings: residual and matrix assembly,
# preconditioner set-up, Krylov solve, the whole fluid in the coupling),
# the fluid's linear solves and Krylov iterations, the sub-iterations, the mesh
# motion's seconds and the QoIs, and the new/old ratios.
# Usage: bench/bench_fluid_speed.sh [OLD_BIN_DIR [NEW_BIN_DIR]]
#   e.g. cp -r build/bin /tmp/bin-old before a change, rebuild, then
#   bench/bench_fluid_speed.sh /tmp/bin-old   (NEW_BIN_DIR: build/bin).
#   OLD_BIN_DIR = "options" compares the new binary with itself under
#   OLD_OPTIONS (default: the first iterate not extrapolated).
#   Without OLD_BIN_DIR (scripts/run-bench.sh) only the new rows.
# Environment: WINDOW_END (0.1 s), TUBE_END (9e-3 s), TUBE_H (2.0 mm).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
new=${2:-${ANXFSI_BUILD_DIR:-$here/build}/bin}
old=${1:-}
old_options=${OLD_OPTIONS:-petsc.fluid_.extrapolate_first_iterate=\"0\"}
binaries=(new)
[ -n "$old" ] && binaries=(old new)
out=${ANXFSI_RESULTS:-$here/results}/bench/fluid_speed
t_end=${WINDOW_END:-0.1}
tube_end=${TUBE_END:-9e-3} h=${TUBE_H:-2.0}
mpirun=(mpirun --allow-run-as-root --oversubscribe -n 2)
mkdir -p "$out"
# Every fluid Krylov solve logs its iterations (counted by the table).
export PETSC_OPTIONS="${PETSC_OPTIONS:-} -fluid_ksp_converged_reason"
r2=("$here/cases/R2.toml" --set coupling.method=iqn_ils
  --set 'output.fields=[]')
h_bl=$(/usr/bin/python3 -c "print($h / 10)")
tube=("$here/cases/pressure_wave_C.toml" --set mesh.sizes.core_size="$h"
  --set mesh.sizes.bl_first_layer="$h_bl" --set mesh.sizes.bl_total="$h"
  --set mesh.sizes.solid_layers=2 --set time.dt=1e-4
  --set time.t_end="$tube_end" --set checkpoint.interval=0
  --set 'output.fields=[]')

for which in "${binaries[@]}"; do
  bin=$new extra=()
  if [ $which = old ]; then
    bin=$old
    [ "$old" = options ] && bin=$new && extra=(--set "$old_options")
  fi
  rm -rf "$out/R2_$which" "$out/tube_$which"
  "${mpirun[@]}" "$bin/anxfsi" run "${r2[@]}" -o "$out/R2_$which" \
    --set time.t_end="$t_end" --set checkpoint.interval=0 \
    "${extra[@]}" --timings >"$out/R2_$which.log" 2>&1
  "$bin/anxfsi" run "${tube[@]}" -o "$out/tube_$which" "${extra[@]}" \
    --timings >"$out/tube_$which.log" 2>&1
done

/usr/bin/python3 "$here/bench/fluid_speed_table.py" "$out" 0 "$t_end" \
  "$h" "${binaries[@]}"
