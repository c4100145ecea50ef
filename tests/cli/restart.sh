#!/usr/bin/env bash
# Checkpoint/restart and kill -9 (issue #6, items 1-3), on the tiny
# pressure-wave tube (FSI) and the tiny R mesh (rigid):
#   restart.sh ANXFSI SOURCE_DIR WORK_DIR TEST
# TEST is one of
#   fsi_serial  4 steps (P1 wall), then --restart latest to 6: the checkpoint of step 6,
#               the XDMF levels and the time series equal the uninterrupted
#               run's bit for bit (serial runs are deterministic)
#   fsi_p2      fsi_serial with the case's quadratic wall
#               (solid.displacement_degree = 2, edge dofs in the
#               checkpoint): bit for bit
#   fsi_p2_velocity  fsi_serial with the P2 fluid (fluid.velocity_degree
#               = 2: the fluid's edge dofs in the checkpoint, the wall's
#               velocity interpolated to them): bit for bit
#   fsi_np2     the same as fsi_serial on 2 ranks, the fluid's Krylov
#               tolerance at 1e-12 (np2 below): fields to 1e-10 of their
#               scale (the IQN-ILS difference columns, round-off-level
#               differences of converged iterates, are left out)
#   fsi_ranks   a serial checkpoint continued on 2 ranks: within the
#               coupling tolerance (1e-6 of the field scale)
#   kill        a 2-rank run killed with SIGKILL right after its third
#               checkpoint: every output written is readable; the restart
#               matches the uninterrupted run as in fsi_np2
#   rigid       a rigid run with TAWSS/OSI continued from step 2 of 4: bit
#               for bit, TAWSS and OSI included
#   fsi_serial_newton, rigid_newton: the same with fluid.scheme = "newton"
#               (the other tests run the default, "semi_implicit")
#   rigid_p2    rigid with fluid.velocity_degree = 2 (P2-P1 Taylor-Hood,
#               edge dofs in the fluid's checkpoint): bit for bit, and the
#               last step's Q_out, P_out and mean inlet pressure against
#               stored values (relative 1e-6)
#   errors      no checkpoint, another case's physics, another dt, a garbage
#               file: exit code 2 and a message naming the cause
#   failures    a rigid run whose inflow becomes 1e300 m^3/s at step 3 stops
#               with exit code 6 (not finite) and leaves a checkpoint of step
#               2 and readable outputs; a wall loaded far beyond its
#               strength stops with exit code 7 (inverted element)
#   coupling_failure  a coupled run whose coupling fails at step 2 (one
#               sub-iteration allowed, a tolerance only step 1 meets) stops
#               with exit code 4 and writes its failure checkpoint of step
#               1 (no regular one is due); its outputs stay readable;
#               `--restart latest` with the case's coupling settings
#               continues from step 1 and completes
#   stop_serial a coupled run sent SIGTERM once it has done two steps
#               finishes its step K, checkpoints it, says so and exits with
#               code 8; `--restart latest` continues from K and ends with
#               the uninterrupted run's checkpoint, XDMF levels and time
#               series bit for bit. The same for a rigid run (SIGUSR1).
#   stop_np2    a 2-rank coupled run whose mpirun gets SIGUSR1 (mpirun
#               forwards it to the ranks; what Slurm sends with
#               --signal=USR1@...): all ranks stop after the same step
#               (exit code 8 through mpirun), and the restart on 2 ranks
#               matches the uninterrupted run to 1e-9 of the field scale
#               (np2 below; its 10 steps end in chord iterations, which stop
#               at the fluid's Newton tolerance 1e-8 |F_0|, not the Krylov
#               one: 1.1e-10 in the fluid's last level on 2026-12-25, the
#               other fields within 1e-11)
set -euo pipefail
cli=$1 src=$2 work=$3 test=$4
py=/usr/bin/python3
compare=("$py" "$src/postprocess/compare_checkpoints.py")
# The kept Jacobian's last contraction is the ratio of the wall's last two
# Newton increments, near round-off at the tube's tolerance (1e-13 m): on 2
# ranks it differs by ~1e-7 relative where the fields differ by 1e-13.
contraction=(solid/jacobian/contraction solid/analysed_jacobian/contraction)
outputs=("$py" "$src/tests/cli/check_outputs.py")
mpi=(mpirun --allow-run-as-root --oversubscribe --bind-to none)
# IQN-ILS with reuse: its columns of past steps are part of the state. The
# P1 wall, the cheaper one; fsi_p2 checks the case's default P2 wall.
pw=("$src/cases/pressure_wave_C.toml" --set mesh.level=tiny
    --set checkpoint.interval=2 --set output.interval=1
    --set coupling.method=iqn_ils --set coupling.iqn_reuse=2
    --set solid.displacement_degree=1)
# The 2-rank comparisons (fsi_np2, kill, stop_np2) solve the fluid to a
# Krylov tolerance of 1e-12: at the default 1e-8 two uninterrupted 2-rank
# runs end up to 2.1e-10 apart (the parallel MUMPS wall is not bitwise
# reproducible, and GMRES stopped at 1e-8 passes that round-off on at the
# size of its tolerance), so a restart that lost state could hide in
# that; at 1e-12 runs and restarts agree to 2e-12 (2026-12-25,
# docs/results/fluid_speed).
np2=(--set 'petsc.fluid_.ksp_rtol="1e-12"')
dt=5e-5
t() { awk -v n="$1" -v dt="$dt" 'BEGIN { printf "%.10g", n * dt }'; } # time of step N
ck() { printf '%s/checkpoints/checkpoint_%08d.h5' "$1" "$2"; }
rm -rf "$work/$test"
mkdir -p "$work/$test"
cd "$work/$test"
# TEST_newton: TEST with fluid.scheme = "newton" (the cases' default is
# "semi_implicit", whose state, the two previous levels, is the
# checkpoint's fluid state too).
scheme=()
if [[ $test == *_newton ]]; then
  test=${test%_newton}
  scheme=(--set 'fluid.scheme="newton"')
fi
stored=() # rigid_p2: Q_out, P_out, p_in_mean at t = 0.02 s (2026-12-24)
if [[ $test == rigid_p2 ]]; then
  test=rigid
  scheme=(--set fluid.velocity_degree=2)
  stored=(1.777936856e-07 31.02461776 63.29015502)
fi
pw+=("${scheme[@]}")

run_and_restart() { # run_and_restart LAUNCH_FIRST LAUNCH_SECOND DIR
  $1 "$cli" run "${pw[@]}" -o "$3" --set time.t_end="$(t 4)" >"$3.log" 2>&1
  $2 "$cli" run "${pw[@]}" -o "$3" --set time.t_end="$(t 6)" \
    --restart latest >"$3.restart.log" 2>&1
  grep -q "restart: from .*checkpoint_00000004.h5" "$3.restart.log"
}

# progress LOG FIRST LAST WHAT: the log has one line per step FIRST..LAST,
# "step k/LAST  t = ...", WHAT on it, then its wall time and the ETA ("done"
# on the last); without --verbose no line per sub-iteration or phase.
progress() {
  local lines
  lines=$(grep -E "^step [0-9]+/$3  t = [0-9.e-]+ s  $4 .* [0-9.e+-]+ s  (ETA [0-9hms]+|done)\$" "$1" |
    awk '{ split($2, k, "/"); print k[1] }' | tr '\n' ' ')
  [ "$lines" = "$(seq -s ' ' "$2" "$3") " ] ||
    { echo "$1: progress lines for steps [$lines], expected $2..$3:"; cat "$1"; exit 1; }
  ! grep -E "^mesh_motion:|Newton [0-9]+ \|R\||fluid/solid/motion|Krylov" "$1" ||
    { echo "$1: detail lines without --verbose"; exit 1; }
  echo "ok: $1 has one progress line per step, $2 to $3"
}

# stop_and_continue LAUNCH SIGNAL CASE_ARGS...: the run of 10 steps (no
# regular checkpoint before the last) as `full`; again as `part`, sent
# SIGNAL once two steps are in its time series: exit code 8 after step K,
# the message, a checkpoint of K, no run_complete; then `--restart latest`
# runs K+1..10 and completes.
stop_and_continue() {
  local launch=$1 signal=$2 code=0 k
  shift 2
  local steps=(--set checkpoint.interval=100 --set time.t_end="$(t 10)")
  [[ $* == *R2_rigid* ]] && steps=(--set time.t_end=0.05)
  $launch "$cli" run "$@" "${steps[@]}" -o full >full.log 2>&1
  $launch "$cli" run "$@" "${steps[@]}" -o part >part.log 2>&1 &
  local pid=$!
  for _ in $(seq 600); do
    [ -f part/time_series.csv ] && [ "$(wc -l <part/time_series.csv)" -ge 3 ] && break
    sleep 0.1
  done
  kill -"$signal" "$pid"
  wait "$pid" || code=$?
  tail -2 part.log
  [ "$code" = 8 ] || { echo "expected exit 8, got $code"; cat part.log; exit 1; }
  k=$(sed -n "s/^anxfsi: stopped by SIG$signal after step \([0-9]*\)\/10 (t = .* s): its checkpoint is in part\/checkpoints (continue with anxfsi run CASE --restart latest)\$/\1/p" part.log)
  [ -n "$k" ] && [ "$k" -ge 2 ] && [ "$k" -lt 10 ] || { echo "no stop message"; cat part.log; exit 1; }
  grep -q "^checkpoint: step $k " part.log
  [ "$(ls part/checkpoints)" = "$(basename "$(ck part "$k")")" ]
  [ ! -e part/run_complete ] || { echo "a stopped run left run_complete"; exit 1; }
  [ "$(($(wc -l <part/time_series.csv) - 1))" = "$k" ]
  $launch "$cli" run "$@" "${steps[@]}" -o part --restart latest >part.restart.log 2>&1
  grep -q "restart: from .*$(basename "$(ck part "$k")")" part.restart.log
  [ -e part/run_complete ] || { echo "the restart did not complete"; exit 1; }
  echo "ok: stopped by SIG$signal after step $k of 10 (exit 8), continued to 10"
}

case $test in
fsi_serial)
  "$cli" run "${pw[@]}" -o full --set time.t_end="$(t 6)" >full.log 2>&1
  run_and_restart "" "" part
  "${compare[@]}" "$(ck full 6)" "$(ck part 6)" --rtol 0
  "${outputs[@]}" same full part 0
  progress full.log 1 6 "sub-iterations [0-9]+"
  progress part.restart.log 5 6 "sub-iterations [0-9]+"
  # The tube has no sac: its lines print no sac volume change.
  ! grep -q "dV_sac" full.log || { echo "full.log: dV_sac without a sac"; exit 1; }
  # --verbose: the step's phases, and the sub-iterations' solver lines.
  "$cli" run "${pw[@]}" -o verbose --set time.t_end="$(t 1)" -v >verbose.log 2>&1
  for line in "^step 1/1  t = " "^  Q_in .*fluid/solid/motion" "^mesh_motion: " \
    "^solid step 1 .*Newton 1 \|R\|"; do
    grep -Eq "$line" verbose.log || { echo "verbose.log: no /$line/"; cat verbose.log; exit 1; }
  done
  ;;
fsi_p2)
  pw+=(--set solid.displacement_degree=2)
  "$cli" run "${pw[@]}" -o full --set time.t_end="$(t 6)" >full.log 2>&1
  run_and_restart "" "" part
  "${compare[@]}" "$(ck full 6)" "$(ck part 6)" --rtol 0
  "${outputs[@]}" same full part 0
  ;;
fsi_p2_velocity)
  pw+=(--set fluid.velocity_degree=2)
  "$cli" run "${pw[@]}" -o full --set time.t_end="$(t 6)" >full.log 2>&1
  run_and_restart "" "" part
  grep -q "P2-P1 Taylor-Hood" full.log
  "${compare[@]}" "$(ck full 6)" "$(ck part 6)" --rtol 0
  "${outputs[@]}" same full part 0
  ;;
fsi_np2)
  pw+=("${np2[@]}")
  "${mpi[@]}" -n 2 "$cli" run "${pw[@]}" -o full --set time.t_end="$(t 6)" >full.log 2>&1
  run_and_restart "${mpi[*]} -n 2" "${mpi[*]} -n 2" part
  "${compare[@]}" "$(ck full 6)" "$(ck part 6)" --rtol 1e-10 --skip coupling/ \
    "${contraction[@]}"
  "${outputs[@]}" readable part 6
  ;;
fsi_ranks)
  "$cli" run "${pw[@]}" -o full --set time.t_end="$(t 6)" >full.log 2>&1
  run_and_restart "" "${mpi[*]} -n 2" part
  "${compare[@]}" "$(ck full 6)" "$(ck part 6)" --rtol 1e-6 --skip coupling/ \
    "${contraction[@]}"
  "${outputs[@]}" readable part 6
  ;;
kill)
  pw+=("${np2[@]}")
  "${mpi[@]}" -n 2 "$cli" run "${pw[@]}" -o full --set time.t_end="$(t 8)" \
    --set checkpoint.interval=1 >full.log 2>&1
  setsid "${mpi[@]}" -n 2 "$cli" run "${pw[@]}" -o killed \
    --set time.t_end="$(t 8)" --set checkpoint.interval=1 >killed.log 2>&1 &
  pid=$!
  for _ in $(seq 600); do
    [ -f "$(ck killed 3)" ] && break
    sleep 0.2
  done
  [ -f "$(ck killed 3)" ] || { echo "no third checkpoint"; cat killed.log; exit 1; }
  kill -KILL -- "-$pid"
  wait "$pid" || true
  while pgrep -f "run .* -o killed" >/dev/null; do sleep 0.2; done
  echo "killed after: $(ls killed/checkpoints | tr '\n' ' ')"
  "${outputs[@]}" readable killed 3
  "${mpi[@]}" -n 2 "$cli" run "${pw[@]}" -o killed --set time.t_end="$(t 8)" \
    --set checkpoint.interval=1 --restart latest >restart.log 2>&1
  grep "restart: from" restart.log
  "${compare[@]}" "$(ck full 8)" "$(ck killed 8)" --rtol 1e-10 --skip coupling/ \
    "${contraction[@]}"
  "${outputs[@]}" readable killed 8
  ;;
rigid)
  export ANXFSI_MESH_CACHE=${ANXFSI_MESH_CACHE:-$work/mesh-cache}
  r=("$src/cases/R2_rigid.toml" --set mesh.sizes.core_size=1.0
     --set mesh.sizes.bl_first_layer=0.1 --set mesh.sizes.bl_total=0.2
     --set mesh.sizes.solid_layers=1 --set "qoi.window=[0.0,0.02]"
     --set "qoi.snapshot_times=[0.01]" --set output.interval=1
     --set checkpoint.interval=2 "${scheme[@]}")
  "$cli" run "${r[@]}" -o full --set time.t_end=0.02 >full.log 2>&1
  "$cli" run "${r[@]}" -o part --set time.t_end=0.01 >part.log 2>&1
  "$cli" run "${r[@]}" -o part --set time.t_end=0.02 --restart latest >part.restart.log 2>&1
  "${compare[@]}" "$(ck full 4)" "$(ck part 4)" --rtol 0
  "${outputs[@]}" same full part 0
  grep -q 'Name="TAWSS"' part/wall.xdmf
  progress full.log 1 4 "Newton [0-9]+"
  progress part.restart.log 3 4 "Newton [0-9]+"
  if ((${#stored[@]})); then
    tail -n 1 full/time_series.csv | awk -F, -v s="${stored[*]}" '
      BEGIN { split(s, v, " ") }
      { for (k = 1; k <= 3; ++k) {
          d = ($(k + 2) - v[k]) / v[k]; if (d < 0) d = -d
          if (d > 1e-6) { printf "column %d: %s, stored %s\n", k + 2, $(k + 2), v[k]; bad = 1 } }
        exit bad }'
    echo "ok: Q_out, P_out, p_in_mean as stored"
  fi
  ;;
errors)
  expect() { # expect REGEX COMMAND...: exit code 2 and REGEX in the output
    local out code=0
    out=$("${@:2}" 2>&1) || code=$?
    if [ "$code" != 2 ] || ! grep -Eq -- "$1" <<<"$out"; then
      printf 'expected exit 2 and /%s/, got %s:\n%s\n' "$1" "$code" "$out"
      exit 1
    fi
    echo "ok: exit 2, /$1/"
  }
  expect "none/checkpoints: no checkpoint" "$cli" run "${pw[@]}" -o none --restart latest
  "$cli" run "${pw[@]}" -o base --set time.t_end="$(t 2)" >base.log 2>&1
  expect "written for another case: .\[solid.youngs_modulus\] artery = 300000.0. in the checkpoint" \
    "$cli" run "${pw[@]}" -o base --set solid.youngs_modulus.artery=1e6 --restart latest
  expect "written for another case: .\[time\] dt = 5e-05. in the checkpoint" \
    "$cli" run "${pw[@]}" -o base --set time.dt=1e-4 --restart latest
  head -c 3000 /dev/urandom >garbage.h5
  expect "garbage.h5" "$cli" run "${pw[@]}" -o base --restart garbage.h5
  expect "nowhere.h5" "$cli" run "${pw[@]}" -o base --restart nowhere.h5
  ;;
failures)
  export ANXFSI_MESH_CACHE=${ANXFSI_MESH_CACHE:-$work/mesh-cache}
  printf 't,Q\n0,1e-6\n0.0125,1e-6\n0.013,1e300\n0.8,1e300\n' >blowup.csv
  code=0
  "$cli" run "$src/cases/R2_rigid.toml" -o blowup --set mesh.sizes.core_size=1.0 \
    --set mesh.sizes.bl_first_layer=0.1 --set mesh.sizes.bl_total=0.2 \
    --set mesh.sizes.solid_layers=1 --set time.t_end=0.03 --set output.interval=1 \
    --set checkpoint.interval=100 \
    --set "boundary.inlet.waveform={kind=\"csv\",file=\"$PWD/blowup.csv\"}" \
    >blowup.log 2>&1 || code=$?
  tail -3 blowup.log
  [ "$code" = 6 ] || { echo "expected exit 6, got $code"; exit 1; }
  grep -q "error: .*not finite at t = 0.015" blowup.log
  grep -q "checkpoint: step 2 " blowup.log
  "${outputs[@]}" readable blowup 2
  "$py" -c "import h5py, sys; f = h5py.File(sys.argv[1]); assert f.attrs['complete'] == 1" \
    "$(ck blowup 2)"
  code=0
  # 5e7 Pa (37000x the pulse): up to 2e7 Pa the solid's Newton stalls
  # (5 backtracked iterations without halving |R|, exit 1) before any
  # element inverts, depending on the fluid loads (before the stall check,
  # 2e5-2e6 Pa failed at the iteration limit and 5e6 Pa inverted).
  "$cli" run "${pw[@]}" -o inverted --set boundary.inlet.pressure=5e7 \
    --set time.t_end="$(t 4)" >inverted.log 2>&1 || code=$?
  tail -2 inverted.log
  [ "$code" = 7 ] || { echo "expected exit 7, got $code"; exit 1; }
  grep -q "error: solid step 1 .*inverted element" inverted.log
  ;;
coupling_failure)
  # One sub-iteration allowed and a tolerance (1e-5 m) that step 1's first
  # residual (2.0e-6 m, from the zero guess) meets: step 1 takes the
  # unrelaxed first iterate, a wall that overshoots (4.1 um where the
  # converged step has 1.25 um), and step 2 starts 9e-5 m or more from its
  # fixed point. Deterministic: the margins are 5x and 9x, not round-off.
  # BDF1 fluid, for which those margins were measured (from the overshot
  # wall, the case's BDF2 inverts a solid element in step 2 instead).
  fail=(--set checkpoint.interval=100 --set time.t_end="$(t 4)"
    --set fluid.bdf_order=1)
  code=0
  "$cli" run "${pw[@]}" "${fail[@]}" -o failed --set coupling.max_iterations=1 \
    --set coupling.tolerance=1e-5 >failed.log 2>&1 || code=$?
  grep "^step " failed.log | cut -c1-70
  tail -3 failed.log
  [ "$code" = 4 ] || { echo "expected exit 4, got $code"; exit 1; }
  grep -q "error: coupling step 2: not converged in 1 sub-iterations" failed.log
  grep -q "^checkpoint: step 1 " failed.log
  grep -q "last checkpoint: step 1 in .*(anxfsi run CASE --restart latest)" failed.log
  [ ! -e failed/run_complete ] || { echo "a failed run left run_complete"; exit 1; }
  [ "$(ls failed/checkpoints)" = "checkpoint_00000001.h5" ]
  "${outputs[@]}" readable failed 1
  "$py" -c "import h5py, sys; f = h5py.File(sys.argv[1]); assert f.attrs['complete'] == 1" \
    "$(ck failed 1)"
  head -2 failed/time_series.csv >step_1.csv
  # The case's own coupling settings (those of the other tests) fix it.
  "$cli" run "${pw[@]}" "${fail[@]}" -o failed --restart latest >restart.log 2>&1
  grep -q "restart: from .*checkpoint_00000001.h5" restart.log
  grep "^step " restart.log | cut -c1-70
  [ -e failed/run_complete ] || { echo "the restart did not complete"; exit 1; }
  "${outputs[@]}" readable failed 4
  cmp <(head -2 failed/time_series.csv) step_1.csv
  [ "$(($(wc -l <failed/time_series.csv) - 1))" = 4 ]
  ;;
stop_serial)
  stop_and_continue "" TERM "${pw[@]}"
  "${compare[@]}" "$(ck full 10)" "$(ck part 10)" --rtol 0
  "${outputs[@]}" same full part 0
  export ANXFSI_MESH_CACHE=${ANXFSI_MESH_CACHE:-$work/mesh-cache}
  mkdir -p rigid && cd rigid
  stop_and_continue "" USR1 "$src/cases/R2_rigid.toml" \
    --set mesh.sizes.core_size=1.0 --set mesh.sizes.bl_first_layer=0.1 \
    --set mesh.sizes.bl_total=0.2 --set mesh.sizes.solid_layers=1 \
    --set "qoi.window=[0.0,0.05]" --set output.interval=1 \
    --set time.dt=5e-3 --set checkpoint.interval=100
  "${compare[@]}" "$(ck full 10)" "$(ck part 10)" --rtol 0
  "${outputs[@]}" same full part 0
  ;;
stop_np2)
  stop_and_continue "${mpi[*]} -n 2" USR1 "${pw[@]}" "${np2[@]}"
  "${compare[@]}" "$(ck full 10)" "$(ck part 10)" --rtol 1e-9 --skip coupling/ \
    "${contraction[@]}"
  "${outputs[@]}" readable part 10
  ;;
*)
  echo "unknown test $test" >&2
  exit 2
  ;;
esac
echo "$test: passed"
