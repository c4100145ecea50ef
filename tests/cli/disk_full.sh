#!/usr/bin/env bash
# Output file system full: before the run (exit code 2, refused before any
# solve) and during the run (exit code 1, the message says the folder's file
# system is full). Mounts a 128 kB tmpfs, so it needs root; exits 77
# (skipped) where it cannot mount.   disk_full.sh ANXFSI CASE
set -u
cli=$1 case=$2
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
exit $fail
