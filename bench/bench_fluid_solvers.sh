#!/usr/bin/env bash
# Fluid linear solvers on developed flow: rigid R2 is run once per mesh
# level to the end of the inflow ramp (t = 0.2 s, full physiological flow,
# shear-thinned viscosity), checkpointed there, and every solver then
# restarts from that checkpoint for a few steps. Prints DOFs, Newton
# iterations per step, Krylov iterations per Newton iteration and time per
# step (assembly, linear solves). Flow from rest (bench_rigid_aneurysm) is
# viscous-dominated and flatters or penalises solvers differently.
# Usage: bench/bench_fluid_solvers.sh [STEPS [RANKS [LEVEL ...]]]
#        (default: 4 1 coarse medium)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${ANXFSI_BUILD_DIR:-$here/build}
steps=${1:-4} ranks=${2:-1}
shift $(($# > 2 ? 2 : $#))
levels=("$@")
[ ${#levels[@]} -gt 0 ] || levels=(coarse medium)
out=${ANXFSI_RESULTS:-$here/results}/bench/fluid_solvers
mpirun=(mpirun --allow-run-as-root --oversubscribe -n "$ranks")
case=$here/cases/R2_rigid.toml
t_state=0.2 state_step=40 dt=0.005
quiet=(-v --set output.interval=100000 --set qoi.tawss_osi=false
  --set 'qoi.snapshot_times=[]')
mkdir -p "$out"

# name | case overrides (ILU(0) on the velocity block unless said)
solvers=(
  "selfp, AMG(u)|fluid.schur_preconditioner=\"selfp\" petsc.fluid_.fieldsplit_u_pc_type=\"hypre\""
  "selfp|fluid.schur_preconditioner=\"selfp\""
  "Cahouet-Chabard (default)|fluid.schur_preconditioner=\"cahouet_chabard\""
  "Cahouet-Chabard, no grad-div|petsc.fluid_.schur_weights=\"0,0,0\""
  "PCD|fluid.schur_preconditioner=\"pcd\""
  "MUMPS|petsc.fluid_.ksp_type=\"preonly\" petsc.fluid_.pc_type=\"lu\" petsc.fluid_.pc_factor_mat_solver_type=\"mumps\""
)

for level in "${levels[@]}"; do
  state=$out/state_$level
  if [ ! -f "$state/checkpoints/checkpoint_$(printf %08d $state_step).h5" ]; then
    echo "developing the flow on the $level mesh (0 to $t_state s) ..." >&2
    rm -rf "$state"
    "${mpirun[@]}" "$build/bin/anxfsi" run "$case" -o "$state" \
      --set mesh.level="\"$level\"" --set time.t_end=$t_state \
      --set checkpoint.interval=$state_step "${quiet[@]}" >"$state.log" 2>&1
  fi
  for entry in "${solvers[@]}"; do
    name=${entry%%|*}
    # A direct solve costs minutes per step beyond the coarse mesh.
    [[ $name == MUMPS* && $level != coarse ]] && continue
    read -ra overrides <<<"${entry#*|}"
    sets=()
    for o in "${overrides[@]}"; do sets+=(--set "$o"); done
    run=$out/${level}_$(echo "$name" | tr -c 'A-Za-z0-9\n' _)
    rm -rf "$run"
    cp -r "$state" "$run"
    rm -f "$run/run_complete"
    t_end=$(/usr/bin/python3 -c "print($t_state + $steps * $dt)")
    set +e
    "${mpirun[@]}" "$build/bin/anxfsi" run "$case" -o "$run" --restart latest \
      --set mesh.level="\"$level\"" --set time.t_end="$t_end" "${quiet[@]}" \
      "${sets[@]}" >"$run.log" 2>&1
    echo $? >"$run.exit"
    set -e
    echo "$level|$name|$run" >>"$out/runs.$$"
  done
done

/usr/bin/python3 - "$out/runs.$$" "$ranks" "$steps" <<'EOF'
import re, sys
runs, ranks, steps = sys.argv[1], sys.argv[2], sys.argv[3]
print(f"rigid R2 from developed flow (t = 0.2 s), {steps} steps of 5 ms, "
      f"{ranks} rank(s); Newton to 1e-8 |F_0|, Krylov rtol 1e-8")
print("| level | DOFs | solver | Newton/step | Krylov/Newton | "
      "assemble s/step | solve s/step | exit |")
print("|---|---|---|---|---|---|---|---|")
step = re.compile(r"^t = .*Newton (\d+)\s+Krylov (\d+).*assemble ([\d.]+) s"
                  r"\s+solve ([\d.]+) s")
for line in open(runs):
    level, name, run = line.strip().split("|")
    log = open(run + ".log").read().splitlines()
    code = open(run + ".exit").read().strip()
    dofs = next((l.split("total")[1].split(";")[0].strip() for l in log
                 if "DOFs:" in l), "?")
    rows = [step.match(l) for l in log]
    rows = [tuple(float(g) for g in m.groups()) for m in rows if m]
    if not rows:
        print(f"| {level} | {dofs} | {name} | - | - | - | - | {code} |")
        continue
    n = len(rows)
    newton = sum(r[0] for r in rows)
    krylov = sum(r[1] for r in rows)
    print(f"| {level} | {dofs} | {name} | {newton / n:.2f} | "
          f"{krylov / newton:.1f} | {sum(r[2] for r in rows) / n:.2f} | "
          f"{sum(r[3] for r in rows) / n:.2f} | {code} |")
EOF
rm -f "$out/runs.$$"
