#!/usr/bin/env python3
"""Compare two anxfsi checkpoints entry by entry.

Checkpoints store every field sorted by a partition-independent key (input
node or cell index), so two runs of one case on any numbers of ranks can be
compared array by array. For each entry the difference is measured against
the entry's own scale: max |a - b| / max |a| (absolute if the scale is 0).

    compare_checkpoints.py A.h5 B.h5 [--rtol 1e-10] [--skip PREFIX ...]

Prints one line per entry and exits 1 if any exceeds --rtol or the two
files do not hold the same entries (keys, shapes).
"""
import argparse
import sys

import h5py
import numpy as np


def arrays(path):
    """{entry name: (keys or None, values)} of every dataset under /data."""
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if not isinstance(obj, h5py.Dataset):
                return
            if name.endswith("/keys"):
                return
            if name.endswith("/values"):
                group = name[: -len("/values")]
                out[group] = (f["data/" + group + "/keys"][:].ravel(), obj[:])
            else:
                out[name] = (None, obj[:])
        f["data"].visititems(visit)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("a")
    parser.add_argument("b")
    parser.add_argument("--rtol", type=float, default=1e-10)
    parser.add_argument("--skip", nargs="*", default=[],
                        help="entry name prefixes to leave out")
    args = parser.parse_args()
    a, b = arrays(args.a), arrays(args.b)
    names = sorted(n for n in set(a) | set(b)
                   if not any(n.startswith(s) for s in args.skip))
    worst, failed = 0.0, False
    for name in names:
        if name not in a or name not in b:
            print(f"{name}: only in {'A' if name in a else 'B'}")
            failed = True
            continue
        (ka, va), (kb, vb) = a[name], b[name]
        if va.shape != vb.shape or (ka is not None and not np.array_equal(ka, kb)):
            print(f"{name}: shapes or keys differ {va.shape} {vb.shape}")
            failed = True
            continue
        scale = float(np.abs(va).max()) if va.size else 0.0
        diff = float(np.abs(va - vb).max()) if va.size else 0.0
        rel = diff / scale if scale > 0 else diff
        worst = max(worst, rel)
        flag = "" if rel <= args.rtol else "  > rtol"
        failed |= rel > args.rtol
        print(f"{name:45s} max|a|={scale:.3e}  max|a-b|={diff:.3e}  rel={rel:.2e}{flag}")
    print(f"worst relative difference {worst:.2e} (rtol {args.rtol:g}) over {len(names)} entries")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
