#!/usr/bin/env bash
# The main job (called by scripts/bootstrap.sh main after building): the
# coarse benchmark mesh R and its summary on 2 MPI ranks, then the rigid
# twin R2_rigid and the compliant-wall case R2 (FSI, P2-P1 wall) over the
# whole 0-1.8 s, and the report with the R2 row of Table 2 beside the
# paper's. --short runs only the first 0.1 s of R2 (the inflow ramp: no
# Table 2 row) for a quick look.
# Both runs checkpoint every 0.1 s: after an interruption, the same command
# continues them (--restart latest) instead of starting again.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${ANXFSI_BUILD_DIR:-$here/build}
results=${ANXFSI_RESULTS:-$here/results}
mpirun=(mpirun --allow-run-as-root --oversubscribe -n 2)
short=false
[ "${1:-}" = "--short" ] && short=true
t_end=1.8
$short && t_end=0.1

# The simulated time a run folder has reached (0 without one).
reached() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "t") c = i }
    NR > 1 { t = $c } END { print t + 0 }' "$1/time_series.csv" 2>/dev/null ||
    echo 0
}

# run CASE FOLDER [--set ...]: a run that reached t_end is kept, a started
# one continued from its latest checkpoint (also past an earlier t_end).
run() {
  local case=$1 folder=$2
  shift 2
  if ! $short && awk -v t="$(reached "$folder")" -v e="$t_end" \
    'BEGIN { exit !(t >= e - 1e-9) }'; then
    echo "anxfsi: $folder has reached t = $t_end s, kept (delete it to run again)"
    return
  fi
  local restart=()
  compgen -G "$folder/checkpoints/checkpoint_*.h5" >/dev/null && ! $short &&
    restart=(--restart latest)
  SECONDS=0
  "${mpirun[@]}" "$build/bin/anxfsi" run "$here/cases/$case.toml" \
    -o "$folder" "${restart[@]}" "$@"
  echo "anxfsi: $case took $((SECONDS / 60)) min $((SECONDS % 60)) s"
}

start=$(date +%s)
"$build/bin/anxfsi" mesh --family aneurysm --level coarse -o "$results/mesh/R_coarse"
"${mpirun[@]}" "$build/bin/anxfsi" info "$results/mesh/R_coarse.xdmf"
runs=("$results/R2")
if ! $short; then
  run R2_rigid "$results/R2_rigid"
  runs+=("$results/R2_rigid")
fi
# IQN-ILS instead of the paper's Aitken: the same fixed point to the same
# tolerance (Table 2's columns agree to 0.1 %, docs/reproducing.md), in
# 1.90 sub-iterations per step (96f7645) against Aitken's 2.38 (30b9533).
run R2 "$results/R2" --set time.t_end=$t_end --set coupling.method=iqn_ils
/usr/bin/python3 "$here/postprocess/report.py" "${runs[@]}" -o "$results/report"

elapsed=$(($(date +%s) - start))
echo
if ! $short; then
  echo "Table 2, row R2 (coarse mesh: not shown to be mesh-converged yet,"
  echo "see docs/results/), ours | paper:"
  grep -E '^\| case |^\|---|^\| R2 ' "$results/report/table2.md"
  echo
fi
echo "anxfsi: main job done in $((elapsed / 60)) min $((elapsed % 60)) s."
echo "Mesh in $results/mesh/R_coarse.xdmf; R2 FSI (0 to $t_end s) in"
echo "$results/R2: fluid.xdmf (velocity, pressure, mesh displacement) and"
echo "solid.xdmf (wall displacement) open in ParaView; time_series.csv has per"
echo "step the coupling sub-iterations, max wall displacement, sac volume"
echo "change, Q_in, Q_out, P_out and the time per phase."
$short || echo "R2_rigid (the rigid twin) in $results/R2_rigid."
echo "Report: $results/report/report.md and table2.md (plots beside them)."
$short && echo "(Table 2 needs the whole 0-1.8 s: scripts/run-main.sh without --short)"
exit 0
