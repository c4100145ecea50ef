#!/usr/bin/env bash
# A wall lighter than the blood (issue #32): the tiny pressure-wave tube at
# dt 0.1 ms with solid density RHO (ratio RHO / 1000), IQN-ILS defaults,
# STEPS steps. The wall's first solves must pass: the run converges (exit
# 0) or the coupling fails named (exit 4); a wall Newton failure (exit 1,
# which the code before the coupling's update halving gave at RHO <= 150)
# fails the test. A wall solve that fails on an overshooting update must
# stop as stalled, not grind through its 25 iterations (each then
# refactorised: 4 such solves were 3/4 of this step's time). Prints each
# step's sub-iterations and the halved updates.
#   light_wall.sh ANXFSI SOURCE_DIR WORK_DIR RHO [STEPS]
set -uo pipefail
cli=$1 src=$2 work=$3 rho=$4 steps=${5:-1}
run=$work/light_wall_rho$rho
rm -rf "$run" "$run.log"
mkdir -p "$work"
t_end=$(awk -v n="$steps" 'BEGIN { printf "%.12g", n * 1e-4 }')
"$cli" run "$src/cases/pressure_wave_C.toml" -o "$run" --set mesh.level=tiny \
  --set solid.density="$rho" --set time.dt=1e-4 --set time.t_end="$t_end" \
  --set 'output.fields=[]' --set checkpoint.interval=0 >"$run.log" 2>&1
code=$?
echo "rho_s $rho kg/m3, $steps step(s): exit $code, $(grep -c 'update halved' "$run.log") halved update(s) in ${SECONDS} s"
[ -f "$run/time_series.csv" ] &&
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
    { printf "  step %s: %s sub-iterations, |r| %s\n", $c["step"],
        $c["sub_iterations"], $c["residual"] }' "$run/time_series.csv"
if grep 'update halved' "$run.log" | grep -q 'Newton did not converge'; then
  echo "a wall solve failed at the iteration limit instead of stalling:"
  grep 'update halved' "$run.log" | grep 'Newton did not converge' | head -2
  exit 1
fi
case $code in
0) grep -q 'nan\|inf' "$run/time_series.csv" && { echo "non-finite values in time_series.csv"; exit 1; }
   exit 0 ;;
4) grep -E '^anxfsi: error: coupling step [0-9]+' "$run.log" && exit 0
   echo "exit 4 without a coupling message"; tail -5 "$run.log"; exit 1 ;;
*) grep '^anxfsi: error' "$run.log"; exit 1 ;;
esac
