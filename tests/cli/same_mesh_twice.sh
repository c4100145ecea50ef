#!/usr/bin/env bash
# Generate one mesh twice with `anxfsi mesh` (two processes) and check that
# both files hold identical data, compared exactly (the HDF5 files differ in
# their object timestamps, so not byte for byte):
#   same_mesh_twice.sh CLI OUTPUT_DIR mesh-options...
set -euo pipefail
cli=$1 out=$2
shift 2
rm -rf "$out"
for run in first second; do
  "$cli" mesh "$@" -o "$out/$run/mesh" >/dev/null
done
/usr/bin/python3 - "$out/first/mesh.h5" "$out/second/mesh.h5" <<'PY'
import sys
import h5py
import numpy as np

def datasets(group, path=""):
    names = []
    for key, item in group.items():
        if isinstance(item, h5py.Group):
            names += datasets(item, path + "/" + key)
        else:
            names.append(path + "/" + key)
    return names

a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
names = datasets(a)
if names != datasets(b):
    sys.exit("the two files hold different datasets")
for name in names:
    if not np.array_equal(a[name][()], b[name][()]):
        sys.exit(f"{name} differs between the two generations")
print(f"identical: {len(names)} datasets "
      f"({', '.join(f'{n} {a[n].shape}' for n in names if 'geometry' in n)})")
PY
