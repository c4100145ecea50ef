#!/usr/bin/env bash
# The aneurysm region in the run's files (docs/case-files.md, [output]): a
# rigid run on the small R mesh writes the field `aneurysm` once into
# wall.xdmf and fluid.xdmf, 1 at exactly the nodes of the mesh's aneurysm
# wall (tests/cli/check_aneurysm_field.py, against the domain file); its
# restart keeps it (one level, readable); 2 ranks write the same nodes; a
# coupled run writes it too; the pressure-wave tube (no aneurysm) has none.
#   aneurysm_field.sh ANXFSI SOURCE_DIR WORK_DIR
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
check=(/usr/bin/python3 "$src/tests/cli/check_aneurysm_field.py")
mpi=(mpirun --allow-run-as-root --oversubscribe --bind-to none -n 2)
small=(--set mesh.sizes.core_size=1.0 --set mesh.sizes.bl_first_layer=0.1
  --set mesh.sizes.bl_total=0.2 --set mesh.sizes.solid_layers=1
  --set output.interval=1)
run() { # FOLDER LAUNCHER... -- ARGS...: a run that must succeed
  local out=$1
  shift
  "$@" >"$out.log" 2>&1 || fail "$out: $(tail -n 3 "$out.log")"
  grep -q "^aneurysm region: .* wall nodes" "$out.log" ||
    [ "$out" = tube ] || fail "$out: the region is not printed"
}
run rigid "$cli" run "$src/cases/R2_rigid.toml" -o rigid "${small[@]}" --set time.t_end=0.01
"${check[@]}" rigid "$ANXFSI_MESH_CACHE" wall.xdmf fluid.xdmf
run rigid "$cli" run "$src/cases/R2_rigid.toml" -o rigid "${small[@]}" --set time.t_end=0.015 \
  --restart latest
"${check[@]}" rigid "$ANXFSI_MESH_CACHE" wall.xdmf fluid.xdmf
run np2 "${mpi[@]}" "$cli" run "$src/cases/R2_rigid.toml" -o np2 "${small[@]}" --set time.t_end=0.005
"${check[@]}" np2 "$ANXFSI_MESH_CACHE" wall.xdmf fluid.xdmf
run fsi "$cli" run "$src/cases/R2.toml" -o fsi "${small[@]}" --set time.t_end=0.005
"${check[@]}" fsi "$ANXFSI_MESH_CACHE" wall.xdmf fluid.xdmf
run tube "$cli" run "$src/cases/pressure_wave_C.toml" -o tube --set mesh.level=tiny \
  --set time.t_end=5e-5 --set output.interval=1
"${check[@]}" --none tube wall.xdmf fluid.xdmf
echo "aneurysm field: rigid, restarted, 2 ranks and coupled match the mesh's tag; the tube has none"
