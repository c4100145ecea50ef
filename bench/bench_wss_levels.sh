#!/usr/bin/env bash
# WSS time against error: rigid R2 over 0 - T_END at each mesh level and
# WSS recovery, RANKS ranks; postprocess/wss_levels.py prints per run the
# fluid DOFs, the wall time, the systolic impingement WSS, the fundus TAWSS,
# the largest dome TAWSS and the mean dome OSI, and their Richardson
# estimates over the finest three levels with each level's error.
# Usage: bench/bench_wss_levels.sh
# Environment: LEVELS ("L1 L2 L3", the graded family), RECOVERIES ("projection
# boundary_flux"), RANKS (2), T_END (1.8; the QoI window is [1.0, T_END]).
# Runs already complete are kept, interrupted ones resume from their latest
# checkpoint (delete results/bench/wss_levels to redo).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${ANXFSI_BUILD_DIR:-$here/build}
out=${ANXFSI_RESULTS:-$here/results}/bench/wss_levels
levels=(${LEVELS:-L1 L2 L3})
recoveries=(${RECOVERIES:-projection boundary_flux})
ranks=${RANKS:-2} t_end=${T_END:-1.8}
mpirun=(mpirun --allow-run-as-root --oversubscribe --bind-to none -n "$ranks")
mkdir -p "$out"

for level in "${levels[@]}"; do
  for recovery in "${recoveries[@]}"; do
    dir=$out/R2_rigid_${level}_$recovery
    [ -f "$dir/run_complete" ] && continue
    restart=()
    compgen -G "$dir/checkpoints/checkpoint_*.h5" >/dev/null && restart=(--restart latest)
    echo "rigid R2, $level, $recovery, to $t_end s ${restart[*]} ..." >&2
    "${mpirun[@]}" "$build/bin/anxfsi" run "$here/cases/R2_rigid.toml" -o "$dir" \
      --set mesh.level="\"$level\"" --set fluid.wss_recovery="\"$recovery\"" \
      --set time.t_end="$t_end" --set output.fields='["wss"]' "${restart[@]}" \
      >>"$dir.log" 2>&1 || echo "  failed (exit $?): $dir.log" >&2
  done
done
/usr/bin/python3 "$here/postprocess/wss_levels.py" "$out" -o "$out/table.md" \
  --csv "$out/table.csv"
