#!/usr/bin/env bash
# The main job (called by scripts/bootstrap.sh main after building): the
# coarse benchmark mesh R, its summary on 2 MPI ranks, and a short rigid R2
# run (0.1 s of the inflow ramp; --full runs the whole 1.8 s).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${ANXFSI_BUILD_DIR:-$here/build}
results=${ANXFSI_RESULTS:-$here/results}
mpirun=(mpirun --allow-run-as-root --oversubscribe -n 2)
t_end=0.1
[ "${1:-}" = "--full" ] && t_end=1.8

"$build/bin/anxfsi" mesh --family aneurysm --level coarse -o "$results/mesh/R_coarse"
"${mpirun[@]}" "$build/bin/anxfsi" info "$results/mesh/R_coarse.xdmf"
"${mpirun[@]}" "$build/bin/anxfsi" run "$here/cases/R2_rigid.toml" \
  -o "$results/R2_rigid" --set time.t_end=$t_end --set output.interval=2
echo
echo "anxfsi: mesh in $results/mesh/R_coarse.xdmf; rigid R2 (0 to $t_end s) in"
echo "$results/R2_rigid: fluid.xdmf and wall.xdmf open in ParaView,"
echo "time_series.csv has t, Q_in, Q_out, P_out per step."
