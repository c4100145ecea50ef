#!/usr/bin/env bash
# Output file system full: before the run (exit code 2, refused before any
# solve), during the run (exit code 1, the message says the folder's file
# system is full) and while a checkpoint is written (exit code 1 naming the
# checkpoint and "disk full?"; the partial checkpoint removed, the earlier
# ones and the outputs readable; no crash at exit, which HDF5 1.10 caused
# after a failed close). A real ENOSPC: mounts tmpfs file systems (128 kB
# and 3 MB), so it needs root; exits 77 (skipped) where it cannot mount.
#   disk_full.sh ANXFSI CASE TUBE_CASE
set -u
cli=$1 case=$2 tube=$3
py=/usr/bin/python3
here=$(cd "$(dirname "$0")" && pwd)
mnt=$(mktemp -d)
if ! mount -t tmpfs -o size=128k tmpfs "$mnt" 2>/dev/null; then
  echo "skipped: cannot mount a tmpfs here"
  rmdir "$mnt"
  exit 77
fi
trap 'umount "$mnt"; rmdir "$mnt"' EXIT
fail=0
check() { # check WANT_CODE REGEX OUTPUT CODE
  if [ "$4" != "$1" ] || ! grep -Eq -- "$2" <<<"$3"; then
    printf 'expected exit %s and /%s/, got exit %s:\n%s\n' "$1" "$2" "$4" "$3"
    fail=1
  else
    echo "ok: exit $4, output matches /$2/"
  fi
}

# The mesh and results need far more than 128 kB: the first write fails.
out=$("$cli" run "$case" -o "$mnt/during" --set time.t_end=0.01 2>&1)
check 1 "anxfsi: error: .*file system of output folder $mnt/during is full" "$out" $?

# A file system that is full already: refused before the mesh is read.
dd if=/dev/zero of="$mnt/filler" bs=4k 2>/dev/null
out=$("$cli" run "$case" -o "$mnt/before" 2>&1)
check 2 "output folder $mnt/before" "$out" $?
grep -q "fluid mesh" <<<"$out" && { echo "the mesh was read before the check"; fail=1; }

# 3 MB: the tiny tube's mesh, fields and two checkpoints (1.0 and 1.3 MB)
# fit, the third does not (checkpoint.keep = 2 prunes only once a new one
# is complete).
umount "$mnt"
mount -t tmpfs -o size=3m tmpfs "$mnt"
out=$("$cli" run "$tube" -o "$mnt/checkpoint" --set mesh.level=tiny \
  --set solid.displacement_degree=1 --set checkpoint.interval=1 \
  --set output.interval=1 --set time.t_end=4e-4 2>&1)
check 1 "^anxfsi: error: $mnt/checkpoint/checkpoints/checkpoint_0000000[0-9].h5.tmp: cannot write .*\\(disk full\\?\\)" "$out" $?
grep -q "Segmentation\|signal" <<<"$out" && { echo "crashed after the error"; fail=1; }
if ls "$mnt/checkpoint/checkpoints/"*.tmp 2>/dev/null; then
  echo "the partial checkpoint is left"
  fail=1
fi
last=$(ls "$mnt/checkpoint/checkpoints" | tail -1)
last=${last#checkpoint_}
last=$((10#${last%.h5}))
echo "checkpoints left: $(ls "$mnt/checkpoint/checkpoints" | tr '\n' ' ')"
for f in "$mnt/checkpoint/checkpoints/"*.h5; do
  "$py" -c "import h5py, sys; assert h5py.File(sys.argv[1]).attrs['complete'] == 1" "$f" ||
    { echo "$f is not a complete checkpoint"; fail=1; }
done
"$py" "$here/check_outputs.py" readable "$mnt/checkpoint" "$last" || fail=1
exit $fail
