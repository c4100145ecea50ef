#!/usr/bin/env bash
# Run every benchmark in build/bench and keep its table in results/bench/.
#   scripts/run-bench.sh [NAME ...]   (default: all; NAME like bench_meshing)
# Extra arguments for one benchmark: ANXFSI_BENCH_ARGS="coarse medium".
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${ANXFSI_BUILD_DIR:-$here/build}
out=${ANXFSI_RESULTS:-$here/results}/bench
mkdir -p "$out"
names=("$@")
if ((${#names[@]} == 0)); then
  for b in "$build"/bench/bench_*; do
    [ -x "$b" ] && [ -f "$b" ] && names+=("$(basename "$b")")
  done
  # Benchmarks driving whole runs through the CLI are scripts.
  for b in "$here"/bench/bench_*.sh; do names+=("$(basename "$b" .sh)"); done
fi
for name in "${names[@]}"; do
  echo "== $name"
  # shellcheck disable=SC2086
  if [ -f "$here/bench/$name.sh" ]; then
    "$here/bench/$name.sh" ${ANXFSI_BENCH_ARGS:-} | tee "$out/$name.txt"
  else
    "$build/bench/$name" ${ANXFSI_BENCH_ARGS:-} | tee "$out/$name.txt"
  fi
done
echo "anxfsi: tables in $out"
