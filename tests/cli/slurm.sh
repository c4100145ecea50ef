#!/usr/bin/env bash
# A real Slurm: a single-node cluster (Debian slurm-wlm and munge) started in
# a temporary folder runs a 2-case study written by `anxfsi study --emit
# slurm -o`. The long case is first submitted with a 1-minute --time and
# held (SIGSTOP) once it has written a checkpoint, so Slurm cuts it whatever
# the machine's speed; submit_all.sh then submits the short case, the long one
# again (it continues from its latest checkpoint) and the report job
# (--dependency=afterok on both). Before that, the long case submitted
# again with a 6-minute --time gets Slurm's SIGUSR1 300 s before its limit
# (the scripts' #SBATCH --signal=B:USR1@300): held after its first step
# until the job script has passed the signal on, it then stops after that
# step with a checkpoint and exit code 8. Checked: the cut (TIMEOUT, a
# checkpoint, no run_complete), the stop (exit code 8, its message, its
# checkpoint), the restarts, every step in time_series.csv once,
# run_complete in both folders, the report, and a last submit_all.sh that
# submits the report only; a report job waiting for the cut job is
# cancelled. The daemons are stopped at the end, also on failure.
# Exit 77 (skipped) only when Slurm cannot start here, saying why.
# Usage: slurm.sh ANXFSI SOURCE_DIR WORK_DIR
set -u
anxfsi=$1 src=$2 work=$3
PATH=$PATH:/usr/sbin:/sbin
start_time=$SECONDS

skip() {
  echo "SKIP: Slurm cannot start here: $*"
  exit 77
}
for program in munged mungekey slurmctld slurmd sbatch squeue scontrol scancel sinfo srun; do
  command -v "$program" >/dev/null ||
    skip "no $program (apt-get install slurm-wlm munge; scripts/bootstrap.sh installs them)"
done
# slurmd starts the jobs as their user, which takes root.
[ "$(id -u)" = 0 ] || skip "slurmd must run as root to start jobs (running as $(id -un))"

rm -rf "$work"
mkdir -p "$work"
# Daemon state, sockets and logs: a short path (socket names have a length
# limit) that munged accepts (the socket's folder searchable by all, the
# key's only by its owner).
run=$(mktemp -d "${TMPDIR:-/tmp}/anxfsi-slurm.XXXXXX") || skip "mktemp failed"
chmod 755 "$run"
mkdir -m 700 "$run/key"
mkdir -m 755 "$run/munge" "$run/state" "$run/spool" "$run/log"
pids=()

show_logs() {
  for log in "$run"/log/*; do
    [ -f "$log" ] || continue
    echo "--- $log (last 20 lines)"
    tail -n 20 "$log"
  done
}
stop_slurm() {
  [ -n "${watchdog:-}" ] && kill "$watchdog" 2>/dev/null
  # Jobs first (their processes outlive slurmd), then the daemons.
  if [ -n "${ctld_pid:-}" ] && kill -0 "$ctld_pid" 2>/dev/null; then
    local jobs
    jobs=$(squeue -h -o %i 2>/dev/null)
    [ -n "$jobs" ] && scancel $jobs 2>/dev/null
    for _ in $(seq 30); do
      [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break
      sleep 1
    done
  fi
  for pid in "${pids[@]}"; do
    kill "$pid" 2>/dev/null
  done
  for pid in "${pids[@]}"; do
    wait "$pid" 2>/dev/null
  done
  mkdir -p "$work/slurm-logs"
  cp -r "$run/log/." "$work/slurm-logs/" 2>/dev/null
  rm -rf "$run"
}
trap stop_slurm EXIT
trap 'exit 130' INT TERM
fail() {
  echo "FAIL: $*"
  show_logs
  exit 1
}
has() { # has REGEX FILE
  grep -Eq -- "$1" "$2" || {
    cat "$2"
    fail "no /$1/ in $2"
  }
}

# Two free TCP ports for slurmctld and slurmd.
read -r ctld_port slurmd_port < <(/usr/bin/python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s:
    x.bind(("127.0.0.1", 0))
print(*(x.getsockname()[1] for x in s))') || skip "no free TCP ports"

mungekey --create --keyfile="$run/key/munge.key" >"$run/log/mungekey.log" 2>&1 ||
  skip "mungekey failed: $(cat "$run/log/mungekey.log")"
munged --foreground --key-file="$run/key/munge.key" --socket="$run/munge/socket" \
  --pid-file="$run/munge/munged.pid" --seed-file="$run/key/seed" \
  --log-file="$run/log/munged.log" >"$run/log/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 20); do
  [ -S "$run/munge/socket" ] && break
  sleep 0.5
done
[ -S "$run/munge/socket" ] || skip "munged did not start: $(tail -n 3 "$run/log/munged.out")"

host=$(hostname -s)
# (nproc alone obeys OMP_NUM_THREADS, which the test suite sets to 1.)
cpus=$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc)
node=anxfsi-node
export SLURM_CONF=$run/slurm.conf
cat >"$SLURM_CONF" <<EOF
# A single-node cluster for tests/cli/slurm.sh: root daemons without systemd
# or cgroups (process tracking from /proc, no task binding), no accounting.
ClusterName=anxfsi-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$run/munge/socket
StateSaveLocation=$run/state
SlurmdSpoolDir=$run/spool
SlurmctldPidFile=$run/slurmctld.pid
SlurmdPidFile=$run/slurmd.pid
SlurmctldLogFile=$run/log/slurmctld.log
SlurmdLogFile=$run/log/slurmd.log
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=pmix
ReturnToService=2
# Jobs past their limit get SIGTERM, and SIGKILL 5 s later.
KillWait=5
OverTimeLimit=0
# Finished jobs stay visible to scontrol for 10 minutes.
MinJobAge=600
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -D -f "$SLURM_CONF" >"$run/log/slurmctld.out" 2>&1 &
ctld_pid=$!
pids+=($ctld_pid)
slurmd -D -f "$SLURM_CONF" -N "$node" >"$run/log/slurmd.out" 2>&1 &
pids+=($!)
# ctest stops a test past its timeout with SIGKILL, which runs no trap: a
# watchdog cancels the jobs and stops the daemons then.
(
  while kill -0 $$ 2>/dev/null; do sleep 2; done
  stop_slurm
) >/dev/null 2>&1 &
watchdog=$!
for _ in $(seq 60); do
  state=$(sinfo -h -n "$node" -o %T 2>/dev/null)
  [ "$state" = idle ] && break
  sleep 0.5
done
if [ "${state:-}" != idle ]; then
  show_logs
  skip "the node is not idle after 30 s (state '${state:-none}'; logs above)"
fi
timeout 60 srun --time=1 -n 1 true >"$run/log/srun-true.out" 2>&1 ||
  {
    show_logs
    skip "a one-task job does not run: $(tail -n 3 "$run/log/srun-true.out")"
  }
echo "slurm: up in $((SECONDS - start_time)) s (ports $ctld_port, $slurmd_port; $run)"

# The job's state (COMPLETED, TIMEOUT, CANCELLED, ...).
job_state() {
  scontrol show job -o "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | cut -d= -f2
}
# wait_jobs SECONDS ID...: until none of the jobs is pending or running.
wait_jobs() {
  local deadline=$((SECONDS + $1)) id busy
  shift
  while ((SECONDS < deadline)); do
    busy=0
    for id in "$@"; do
      case $(job_state "$id") in
      PENDING | RUNNING | CONFIGURING | COMPLETING | SUSPENDED | REQUEUED) busy=1 ;;
      esac
    done
    ((busy)) || return 0
    sleep 2
  done
  squeue
  fail "jobs $* not finished after $1 s"
}
expect_state() { # expect_state ID STATE WHAT
  local s
  s=$(job_state "$1")
  [ "$s" = "$2" ] || {
    scontrol show job "$1"
    fail "$3: job $1 is $s (expected $2)"
  }
}
# submitted SUBMIT_LOG NAME: the job id submit_all.sh printed for a script.
submitted() { awk -v name="/$2.sbatch:" 'index($0, name) { print $NF }' "$1"; }

# Two rigid R2 cases on the coarse mesh, checkpoints every 10 steps:
# "short" (2 steps on 2 ranks: srun starts the Open MPI ranks) and "long"
# (40 steps on 1 rank). Slurm enforces the 1-minute --time 60-90 s after the
# start (its limit check runs every 30 s), by which time a fast machine may
# have run 150 steps: the test holds the long run once it has written its
# checkpoint at step 20, so its first submission outlasts any limit.
long_steps=40
hold_after=20
short_ranks=$((cpus >= 2 ? 2 : 1))
out=$work/out
cat >"$work/study.toml" <<EOF
[study]
name = "slurm"
output = "$work/not-here" # moved by -o
set = ["output.fields=[]", "qoi.wss=false", "qoi.tawss_osi=false",
       "checkpoint.interval=10"]

[[case]]
file = "$src/cases/R2_rigid.toml"
name = "short"
ranks = $short_ranks
set = ["time.t_end=0.01"]

[[case]]
file = "$src/cases/R2_rigid.toml"
name = "long"
set = ["time.t_end=$(awk -v n=$long_steps 'BEGIN { print n * 0.005 }')"]

[slurm]
time = "00:10:00"
EOF
"$anxfsi" study "$work/study.toml" --emit slurm -o "$out" >"$work/emit.log" 2>&1 ||
  fail "--emit slurm: $(cat "$work/emit.log")"
has "wrote 2 job scripts and the report job" "$work/emit.log"
[ -e "$work/not-here" ] && fail "-o: the study's own output folder was created"
for f in short.sbatch long.sbatch report.sbatch submit_all.sh; do
  [ -x "$out/slurm/$f" ] || fail "no $out/slurm/$f"
done

# 1. The long case alone with a 1-minute limit: Slurm cuts it.
# A report job waiting for it is cancelled when it is cut.
# (--signal=B:USR1@1 replaces the script's 300 s margin, longer than this
# limit: the signal comes with the cut, to a held run.)
long1=$(sbatch --parsable --time=1 --signal=B:USR1@1 "$out/slurm/long.sbatch") || fail "sbatch long.sbatch"
report1=$(sbatch --parsable --dependency=afterok:"$long1" "$out/slurm/report.sbatch") ||
  fail "sbatch report.sbatch"
# Held with SIGSTOP (the test runs as root on the job's node): Slurm's time
# limit sends SIGCONT, SIGTERM and, KillWait later, SIGKILL, so the job ends
# as one cut by its limit. The running step is lost; the checkpoint stays.
deadline=$((SECONDS + 120))
until grep -q "^checkpoint: step $hold_after " "$out/long/slurm-$long1.log" 2>/dev/null; do
  ((SECONDS < deadline)) || fail "long: no checkpoint at step $hold_after after 120 s"
  # One reading: two could straddle the job's start (PENDING, then RUNNING).
  state=$(job_state "$long1")
  [ "$state" = RUNNING ] || [ "$state" = PENDING ] ||
    fail "long ended ($state) before its checkpoint at step $hold_after"
  sleep 0.2
done
held=$(pgrep -f -- "^$anxfsi run .* -o $out/long ")
[ -n "$held" ] || fail "long: no anxfsi process to hold"
kill -STOP $held || fail "long: kill -STOP $held"
wait_jobs 240 "$long1" "$report1"
[ "$(job_state "$long1")" = COMPLETED ] &&
  fail "long ran its $long_steps steps within the 1-minute limit: this machine needs a longer case"
expect_state "$long1" TIMEOUT "long with --time=1"
expect_state "$report1" CANCELLED "the report job after the cut job"
[ -e "$out/report" ] && fail "the report job ran after the cut job"
has "DUE TO TIME LIMIT" "$out/long/slurm-$long1.log"
[ -e "$out/long/run_complete" ] && fail "long: run_complete after the cut"
compgen -G "$out/long/checkpoints/checkpoint_*.h5" >/dev/null ||
  fail "long: no checkpoint after $(tail -n +2 "$out/long/time_series.csv" | wc -l) steps"
cut_at=$(tail -n +2 "$out/long/time_series.csv" | wc -l)
((cut_at >= hold_after && cut_at < long_steps)) ||
  fail "long: $cut_at rows in time_series.csv after the cut (held after step $hold_after)"
echo "slurm: long cut by its time limit after $cut_at of $long_steps steps, $(scontrol show job -o "$long1" | grep -o 'RunTime=[^ ]*') ($((SECONDS - start_time)) s)"

# 2. submit_all.sh: short, long again (from its checkpoint), the report after
# both.
# 1b. The long case again with a 6-minute limit: Slurm's SIGUSR1 300 s
# before it (sent 60-90 s after the start: Slurm checks limits every 30 s).
# The run is held after its first step so that the remaining steps cannot
# all run before the signal; once the job script has passed it on (its
# log says so), the run resumes, ends that step, checkpoints it and stops.
rows_before=$(tail -n +2 "$out/long/time_series.csv" | wc -l)
# Submitted at the cut's step: the first submission wrote its last row.
stop1=$(sbatch --parsable --time=6 "$out/slurm/long.sbatch") || fail "sbatch long.sbatch (6 min)"
deadline=$((SECONDS + 120))
until (($(tail -n +2 "$out/long/time_series.csv" | wc -l) > rows_before)); do
  ((SECONDS < deadline)) || fail "long (6 min): no step after 120 s"
  state=$(job_state "$stop1")
  [ "$state" = RUNNING ] || [ "$state" = PENDING ] || fail "long (6 min) ended ($state) before its first step"
  sleep 0.2
done
held=$(pgrep -f -- "^$anxfsi run .* -o $out/long ")
[ -n "$held" ] || fail "long (6 min): no anxfsi process to hold"
kill -STOP $held || fail "long (6 min): kill -STOP $held"
deadline=$((SECONDS + 180))
until grep -q "^anxfsi job: SIGUSR1, passed on to the run" "$out/long/slurm-$stop1.log" 2>/dev/null; do
  ((SECONDS < deadline)) || { kill -CONT $held; fail "long (6 min): no SIGUSR1 from Slurm after 180 s"; }
  sleep 1
done
kill -CONT $held
wait_jobs 120 "$stop1"
expect_state "$stop1" FAILED "long stopped by SIGUSR1"
scontrol show job -o "$stop1" | grep -q "ExitCode=8:0" ||
  fail "long (6 min): $(scontrol show job -o "$stop1" | grep -o 'ExitCode=[^ ]*'), expected 8:0"
stopped_at=$(sed -n 's/^anxfsi: stopped by SIGUSR1 after step \([0-9]*\)\/'$long_steps' (t = .*): its checkpoint is in .*/\1/p' "$out/long/slurm-$stop1.log")
[ -n "$stopped_at" ] || { cat "$out/long/slurm-$stop1.log"; fail "long (6 min): no stop message"; }
has "^checkpoint: step $stopped_at " "$out/long/slurm-$stop1.log"
[ "$(tail -n +2 "$out/long/time_series.csv" | wc -l)" = "$stopped_at" ] ||
  fail "long (6 min): time_series.csv does not end at the stop's step $stopped_at"
[ -e "$out/long/run_complete" ] && fail "long: run_complete after the stop"
echo "slurm: long stopped by Slurm's SIGUSR1 after step $stopped_at (exit code 8, $((SECONDS - start_time)) s)"

bash "$out/slurm/submit_all.sh" >"$work/submit2.log" 2>&1 || fail "submit_all.sh: $(cat "$work/submit2.log")"
short=$(submitted "$work/submit2.log" short)
long2=$(submitted "$work/submit2.log" long)
report=$(submitted "$work/submit2.log" report)
[ -n "$short" ] && [ -n "$long2" ] && [ -n "$report" ] ||
  fail "submit_all.sh did not submit short, long and the report: $(cat "$work/submit2.log")"
dependency=$(scontrol show job -o "$report" | grep -o 'Dependency=[^ ]*')
[[ $dependency == *afterok:$short* && $dependency == *afterok:$long2* ]] ||
  fail "the report job does not wait for $short and $long2: $dependency"
wait_jobs 600 "$short" "$long2" "$report"
expect_state "$short" COMPLETED short
expect_state "$long2" COMPLETED "long, submitted again"
expect_state "$report" COMPLETED report
has "restart: from $out/long/checkpoints/checkpoint_[0-9]+\.h5" "$out/long/slurm-$long2.log"
grep -q "restart: from" "$out/short/slurm-$short.log" && fail "short restarted without a checkpoint"
for c in short long; do
  has '^case = "R2_rigid"$' "$out/$c/run_complete"
done
has "^ranks = $short_ranks$" "$out/short/run_complete"
steps=$(tail -n +2 "$out/long/time_series.csv" | wc -l)
[ "$steps" = $long_steps ] || fail "long: $steps rows in time_series.csv (expected $long_steps, each step once)"
[ "$(cut -d, -f1 "$out/long/time_series.csv" | tail -n +2 | sort -u | wc -l)" = $long_steps ] ||
  fail "long: a time repeated in time_series.csv"
has "Runs: .*$out/long.*$out/short|Runs: .*$out/short.*$out/long" "$out/report/report.md"
[ -s "$out/report/inflow_outlet_pressure.png" ] || fail "report: no inflow_outlet_pressure.png"
# afterok: the report started once long had ended.
time_of() { scontrol show job -o "$1" | grep -o "$2=[^ ]*" | cut -d= -f2; }
[[ ! $(time_of "$report" StartTime) < $(time_of "$long2" EndTime) ]] ||
  fail "the report started at $(time_of "$report" StartTime), before long ended ($(time_of "$long2" EndTime))"

# 3. Everything complete: submit_all.sh submits the report only.
bash "$out/slurm/submit_all.sh" >"$work/submit3.log" 2>&1 || fail "submit_all.sh: $(cat "$work/submit3.log")"
[ "$(wc -l <"$work/submit3.log")" = 1 ] || fail "complete study: $(cat "$work/submit3.log")"
report3=$(submitted "$work/submit3.log" report)
wait_jobs 120 "$report3"
expect_state "$report3" COMPLETED "report of the complete study"
echo "ok: a real Slurm cut the long case, continued it from its checkpoint, ran both cases and the report ($((SECONDS - start_time)) s)"
