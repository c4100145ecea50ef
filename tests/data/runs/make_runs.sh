#!/usr/bin/env bash
# How the stored run folders of tests/data/runs were made (rerun it to
# regenerate them; its run time: docs/reproducing.md, "Test runs").
#   R2_rigid/           a real rigid run: cases/R2_rigid.toml, 3 steps
#   R2/                 a real FSI run: cases/R2.toml, 3 steps (time_series.csv,
#                       effective_case.toml, run_complete), plus a SYNTHETIC
#                       the FSI run of this code version writes no wall
#                       quantities yet (see that script)
#   pressure_wave_tiny/ a real FSI run: cases/pressure_wave_C.toml on the tiny
#                       tube, 2 steps with IQN-ILS, time series only
#   restarted/R2_rigid_2to1/  the rigid run again, WSS every step, stopped
#                       after step 2 on 2 ranks and restarted from that
#                       checkpoint on 1 rank: wall.h5 holds the mesh twice
#                       (fluid, fluid_restart1), nodes in the 2-rank and the
#                       serial order; fluid.* and checkpoints/ not kept.
#                       One level deeper, so that a report on
#                       tests/data/runs does not see two R2_rigid runs
# Both aneurysm runs use one very coarse mesh (core 1.0 mm, 2-layer 0.2 mm
# boundary layer, 1 wall layer: 3690 fluid and 1440 solid tetrahedra) and a
# QoI window shortened to the 3 steps, so Table 2 can be computed from them.
# Usage: tests/data/runs/make_runs.sh [BUILD_DIR]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../../.." && pwd)
anxfsi=${1:-$src/build}/bin/anxfsi
mpirun="mpirun --allow-run-as-root --oversubscribe --bind-to none -n 2"
export ANXFSI_MESH_CACHE=${ANXFSI_MESH_CACHE:-$src/build/tests/mesh-cache}
tiny=(--set mesh.sizes.core_size=1.0 --set mesh.sizes.bl_first_layer=0.1
      --set mesh.sizes.bl_total=0.2 --set mesh.sizes.solid_layers=1)
short=(--set time.t_end=0.015 --set "qoi.window=[0.0,0.015]"
       --set "qoi.snapshot_times=[0.01]" --set output.interval=3
       --set 'qoi.line_probe=[{name="y_axis",start=[0.0,0.0,0.0],end=[0.0,9.6e-3,0.0],points=49,times=[0.01]}]')

rm -rf "$here/R2_rigid" "$here/R2" "$here/pressure_wave_tiny" "$here/restarted"
$mpirun "$anxfsi" run "$src/cases/R2_rigid.toml" -o "$here/R2_rigid" "${tiny[@]}" "${short[@]}"
$mpirun "$anxfsi" run "$src/cases/R2.toml" -o "$here/R2" "${tiny[@]}" "${short[@]}" \
  --set "output.fields=[]"
$mpirun "$anxfsi" run "$src/cases/pressure_wave_C.toml" -o "$here/pressure_wave_tiny" \
  --set mesh.level=tiny --set time.t_end=1e-4 --set coupling.method=iqn_ils \
  --set "output.fields=[]"
restarted=$here/restarted/R2_rigid_2to1
$mpirun "$anxfsi" run "$src/cases/R2_rigid.toml" -o "$restarted" "${tiny[@]}" "${short[@]}" \
  --set output.interval=1 --set time.t_end=0.01
"$anxfsi" run "$src/cases/R2_rigid.toml" -o "$restarted" "${tiny[@]}" "${short[@]}" \
  --set output.interval=1 --restart latest
rm -rf "$restarted/checkpoints" "$restarted"/fluid.*
du -sh "$here"
