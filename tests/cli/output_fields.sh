#!/usr/bin/env bash
# output.fields selects what is written (and computed): a rigid run asked for
# only "wss" writes WSS levels into wall.xdmf and no fluid.xdmf; a coupled
# run asked for only "pressure" writes pressure alone into fluid.xdmf and no
# solid.xdmf; a solid-only run asked for "displacement" writes no wall
# velocity; the closing line names the files that exist.
#   output_fields.sh ANXFSI SOURCE_DIR WORK_DIR
set -euo pipefail
cli=$1 src=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
cd "$work"
export ANXFSI_MESH_CACHE=${ANXFSI_MESH_CACHE:-$work/mesh-cache}
fail() {
  echo "FAIL: $*"
  exit 1
}
levels() { grep -c "<Attribute Name=\"$2\"" "$1" || true; } # levels of a field
# The aneurysm cases on a small mesh (core 1 mm, thin boundary layer, one
# wall layer).
small_mesh=(--set mesh.sizes.core_size=1.0 --set mesh.sizes.bl_first_layer=0.1
  --set mesh.sizes.bl_total=0.2 --set mesh.sizes.solid_layers=1)
# solid_run FOLDER FIELDS: the R2 wall inflated in two load steps.
solid_run() {
  "$cli" run "$src/cases/R2_wall_inflation.toml" -o "$1" "${small_mesh[@]}" \
    --set solid.load_steps=2 --set "output.fields=$2" >"$1.log" 2>&1 ||
    fail "solid-only run $1: $(tail -n 3 "$1.log")"
}

"$cli" run "$src/cases/R2_rigid.toml" -o rigid "${small_mesh[@]}" --set time.t_end=0.01 \
  --set output.interval=1 --set 'output.fields=["wss"]' \
  --set qoi.wss=false --set qoi.tawss_osi=false >rigid.log 2>&1 ||
  fail "rigid run: $(tail -n 3 rigid.log)"
[ ! -e rigid/fluid.xdmf ] || fail "rigid: fluid.xdmf written without velocity or pressure"
[ "$(levels rigid/wall.xdmf WSS)" = 2 ] ||
  fail "rigid: $(levels rigid/wall.xdmf WSS) WSS levels in wall.xdmf, expected 2"
grep -q "results in rigid (wall.xdmf, time_series.csv)" rigid.log ||
  fail "rigid: closing line: $(grep 'results in' rigid.log)"

"$cli" run "$src/cases/pressure_wave_C.toml" -o fsi --set mesh.level=tiny \
  --set time.t_end=1e-4 --set output.interval=1 \
  --set 'output.fields=["pressure"]' >fsi.log 2>&1 ||
  fail "coupled run: $(tail -n 3 fsi.log)"
[ ! -e fsi/solid.xdmf ] || fail "coupled: solid.xdmf written without displacement"
[ "$(levels fsi/fluid.xdmf pressure)" = 3 ] ||
  fail "coupled: $(levels fsi/fluid.xdmf pressure) pressure levels, expected 3 (t = 0 and 2 steps)"
for f in velocity mesh_displacement; do
  [ "$(levels fsi/fluid.xdmf $f)" = 0 ] || fail "coupled: $f written, not asked for"
done
grep -q "results in fsi (fluid.xdmf, time_series.csv)" fsi.log ||
  fail "coupled: closing line: $(grep 'results in' fsi.log)"

solid_run solid '["displacement"]'
[ "$(levels solid/displacement.xdmf displacement)" = 3 ] ||
  fail "solid-only: $(levels solid/displacement.xdmf displacement) displacement levels, expected 3"
[ "$(levels solid/displacement.xdmf velocity)" = 0 ] ||
  fail "solid-only: the wall velocity written, not asked for"
solid_run solid_none '["pressure"]'
[ ! -e solid_none/displacement.xdmf ] ||
  fail "solid-only: displacement.xdmf written with neither displacement nor velocity asked for"
echo "output.fields: rigid [wss], coupled [pressure] and solid-only [displacement] write what they ask for"
