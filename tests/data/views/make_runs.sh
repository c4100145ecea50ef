#!/usr/bin/env bash
# How the run folders of tests/data/views (the ParaView views' test data,
# tests/postprocess/test_views.py) were made; rerun it to regenerate them
# (its run time: docs/reproducing.md, "Test runs").
#   R2/                  a real coupled run: cases/R2.toml on the test mesh of
#                        tests/data/runs (core 1.0 mm), 3 steps of 5 ms, every
#                        field (velocity, pressure, mesh_displacement, WSS,
#                        displacement) at 0 and 15 ms
#   pressure_wave_tiny/  a real run: cases/pressure_wave_C.toml on the tiny
#                        tube, 20 steps of 0.05 ms (the pulse 5 mm in), fields
#                        pressure, mesh_displacement and the wall's
#                        displacement at 0 and 1 ms
# checkpoints/ is not kept.
# Usage: tests/data/views/make_runs.sh [BUILD_DIR]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../../.." && pwd)
anxfsi=${1:-$src/build}/bin/anxfsi
export ANXFSI_MESH_CACHE=${ANXFSI_MESH_CACHE:-$src/build/tests/mesh-cache}
tiny=(--set mesh.sizes.core_size=1.0 --set mesh.sizes.bl_first_layer=0.1
      --set mesh.sizes.bl_total=0.2 --set mesh.sizes.solid_layers=1)
short=(--set time.t_end=0.015 --set "qoi.window=[0.0,0.015]"
       --set "qoi.snapshot_times=[0.01]" --set output.interval=3)

rm -rf "$here/R2" "$here/pressure_wave_tiny"
"$anxfsi" run "$src/cases/R2.toml" -o "$here/R2" "${tiny[@]}" "${short[@]}"
"$anxfsi" run "$src/cases/pressure_wave_C.toml" -o "$here/pressure_wave_tiny" \
  --set mesh.level=tiny --set time.t_end=1e-3 --set output.interval=20 \
  --set 'output.fields=["pressure","displacement","mesh_displacement"]'
rm -rf "$here/R2/checkpoints" "$here/pressure_wave_tiny/checkpoints"
du -sh "$here"
