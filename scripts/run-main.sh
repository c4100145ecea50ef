#!/usr/bin/env bash
# The main job (called by scripts/bootstrap.sh main after building): generate
# the coarse benchmark mesh R and summarise it on 2 MPI ranks.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${ANXFSI_BUILD_DIR:-$here/build}
out=${ANXFSI_RESULTS:-$here/results}/mesh
mpirun=(mpirun --allow-run-as-root --oversubscribe -n 2)

"$build/bin/anxfsi" mesh --family aneurysm --level coarse -o "$out/R_coarse"
"${mpirun[@]}" "$build/bin/anxfsi" info "$out/R_coarse.xdmf"
echo
echo "anxfsi: the coarse R mesh is in $out/R_coarse.xdmf (grids fluid, solid"
echo "and their *_cells / *_facets tags; open it in ParaView)."
