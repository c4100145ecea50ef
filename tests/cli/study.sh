#!/usr/bin/env bash
# `anxfsi study` end to end on real runs: a tiny study (two rigid R2 cases of
# one and twelve steps on a very coarse mesh, and a case whose mesh file is
# garbage) runs two at a time, reports the failure with its exit code and
# the progress of the running cases, resumes (complete cases are skipped),
# continues a case cut short from its latest checkpoint on 2 MPI ranks (the
# default mpirun launcher), lists the states (--dry-run), writes Slurm scripts and
# moves the study with -o. (tests/cli/slurm.sh submits them to a real Slurm.)
# Usage: study.sh ANXFSI SOURCE_DIR WORK_DIR
set -u
anxfsi=$1 src=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
out=$work/out
cat >"$work/tiny.toml" <<EOF
[study]
name = "tiny"
output = "$out"
parallel = 2
set = ["output.fields=[]", "qoi.wss=false", "qoi.tawss_osi=false"]

[[grid]]
files = ["$src/cases/R2_rigid.toml"]
# The newton fluid and 12 steps: long enough for the 0.5 s progress report
# to see the second case running on an idle machine (3 newton steps were
# not always; semi-implicit steps are faster still).
set = ["mesh.sizes.core_size=1.0", "mesh.sizes.bl_first_layer=0.1",
       "mesh.sizes.bl_total=0.2", "mesh.sizes.solid_layers=1",
       "fluid.scheme=\"newton\"", "checkpoint.interval=4"]
[grid.vary]
"time.t_end" = [0.005, 0.06]

[[case]]
file = "$src/tests/cli/garbage_mesh.toml"

[slurm]
partition = "short"
time = "00:10:00"
EOF

fail() {
  echo "FAIL: $*"
  exit 1
}
expect() { # expect CODE LOG command...
  local want=$1 log=$2
  shift 2
  "$@" >"$log" 2>&1
  local code=$?
  [ "$code" = "$want" ] || { cat "$log"; fail "exit code $code (expected $want) from: $*"; }
}
has() { # has REGEX FILE
  grep -Eq -- "$1" "$2" || { cat "$2"; fail "no /$1/ in $2"; }
}

one=R2_rigid_t_end-0.005 two=R2_rigid_t_end-0.06
expect 1 "$work/first.log" "$anxfsi" study "$work/tiny.toml" --progress-interval 0.5
has "\[done\] $one" "$work/first.log"
has "\[done\] $two" "$work/first.log"
has "$two +t = 0\.0[0-9]+ / 0\.060 s \([0-9]{1,2} %\)" "$work/first.log" # progress
has "\[FAIL\] garbage_mesh: exit code 2 .*garbage.msh" "$work/first.log"
has "3 cases, 2 succeeded, 0 skipped \(complete\), 1 failed" "$work/first.log"
has "garbage_mesh +FAILED +2 " "$work/first.log"
has '^case = "R2_rigid"$' "$out/$two/run_complete"
[ "$(tail -n +2 "$out/$two/time_series.csv" | wc -l)" = 12 ] || fail "$two: not 12 steps"

expect 1 "$work/second.log" "$anxfsi" study "$work/tiny.toml"
has "\[skip\] $one: complete" "$work/second.log"
has "\[skip\] $two: complete" "$work/second.log"
has "1 of 3 cases to run" "$work/second.log"
has "\[FAIL\] garbage_mesh: exit code 2" "$work/second.log"

# A case cut after step 8 (its last checkpoint) continues from there, its
# log appended to, on 2 ranks.
rm "$out/$two/run_complete" "$out/$two/checkpoints/checkpoint_00000012.h5"
expect 0 "$work/third.log" "$anxfsi" study "$work/tiny.toml" --only "$two" -j 1 --ranks 2
has "\[rerun\] $two: incomplete" "$work/third.log"
has "\[start\] $two \(2 ranks, 12 steps, from its latest checkpoint\)" "$work/third.log"
has '^ranks = 2$' "$out/$two/run_complete" # run through the default mpirun
has "1 cases, 1 succeeded" "$work/third.log"
has "restart: from .*checkpoint_00000008.h5" "$out/$two/run.log"
has "^step 12/12 " "$out/$two/run.log"
[ "$(grep -c '^step 1/12 ' "$out/$two/run.log")" = 1 ] || fail "$two: run.log not appended to"
[ "$(tail -n +2 "$out/$two/time_series.csv" | cut -d, -f1 | sort -u | wc -l)" = 12 ] ||
  fail "$two: time_series.csv has not 12 distinct steps after the restart"

expect 0 "$work/list.log" "$anxfsi" study "$work/tiny.toml" --dry-run
has "$one: complete, 1 steps, 1 rank" "$work/list.log"
has "garbage_mesh: incomplete" "$work/list.log"

expect 0 "$work/slurm.log" "$anxfsi" study "$work/tiny.toml" --emit slurm --ranks 4
has "wrote 3 job scripts" "$work/slurm.log"
for c in "$one" "$two" garbage_mesh; do
  job=$out/slurm/$c.sbatch
  has "^#SBATCH --ntasks=4$" "$job"
  has "^#SBATCH --partition=short$" "$job"
  has "^'srun' '[^']*anxfsi' 'run' '$src/(cases|tests/cli)/[a-zA-Z_0-9]+.toml' '-o' '$out/$c'" "$job"
  bash -n "$job" || fail "$job: shell syntax"
done
[ "$(grep -c '|| submit ' "$out/slurm/submit_all.sh")" = 3 ] || fail "submit_all.sh: not 3 jobs"
has "sbatch --parsable .*'$out/slurm/report.sbatch'" "$out/slurm/submit_all.sh"
bash -n "$out/slurm/submit_all.sh" || fail "submit_all.sh: shell syntax"
bash -n "$out/slurm/report.sbatch" || fail "report.sbatch: shell syntax"

# -o puts the study elsewhere: every case folder under it.
expect 0 "$work/moved.log" "$anxfsi" study "$work/tiny.toml" --dry-run -o "$work/moved"
has "3 cases into $work/moved," "$work/moved.log"
has "$two: pending, 12 steps.*" "$work/moved.log"
has " -o $work/moved/$two " "$work/moved.log"

expect 2 "$work/bad.log" "$anxfsi" study "$work/tiny.toml" --set time.dt=-1
has "time.dt: must be > 0" "$work/bad.log"
echo "ok: study ran, resumed, reran, listed and wrote Slurm scripts"
