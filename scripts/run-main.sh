#!/usr/bin/env bash
# The main job (called by scripts/bootstrap.sh main after building): the
# coarse benchmark mesh R, its summary on 2 MPI ranks, and the compliant-wall
# case R2 (FSI) over a short horizon (0.1 s of the inflow ramp), followed by
# the report. --full runs the whole 0-1.8 s of R2 and of its rigid twin, so
# that the report has the Table 2 row (hours on 2 cores).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${ANXFSI_BUILD_DIR:-$here/build}
results=${ANXFSI_RESULTS:-$here/results}
mpirun=(mpirun --allow-run-as-root --oversubscribe -n 2)
full=false
[ "${1:-}" = "--full" ] && full=true
t_end=0.1
$full && t_end=1.8

"$build/bin/anxfsi" mesh --family aneurysm --level coarse -o "$results/mesh/R_coarse"
"${mpirun[@]}" "$build/bin/anxfsi" info "$results/mesh/R_coarse.xdmf"
runs=("$results/R2")
if $full; then
  "${mpirun[@]}" "$build/bin/anxfsi" run "$here/cases/R2_rigid.toml" \
    -o "$results/R2_rigid"
  runs+=("$results/R2_rigid")
fi
"${mpirun[@]}" "$build/bin/anxfsi" run "$here/cases/R2.toml" \
  -o "$results/R2" --set time.t_end=$t_end --set output.interval=2
/usr/bin/python3 "$here/postprocess/report.py" "${runs[@]}" -o "$results/report"

echo
echo "anxfsi: mesh in $results/mesh/R_coarse.xdmf; R2 FSI (0 to $t_end s) in"
echo "$results/R2: fluid.xdmf (velocity, pressure, mesh displacement) and"
echo "solid.xdmf (wall displacement) open in ParaView; time_series.csv has per"
echo "step the coupling sub-iterations, max wall displacement, sac volume"
echo "change, Q_in, Q_out, P_out and the time per phase."
echo "QoI summary: $results/report/report.md and table2.md (plots beside them)."
$full || echo "(Table 2's WSS/TAWSS columns need the full run: scripts/run-main.sh --full)"
