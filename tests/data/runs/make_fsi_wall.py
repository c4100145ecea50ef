#!/usr/bin/python3
"""SYNTHETIC wall quantities for the stored FSI run folder (test data only).

The FSI run of this code version writes no wall.h5 yet, so the report's WSS
and TAWSS columns are tested on a stand-in: the rigid twin's wall.h5 with
  - its nodes renumbered by a fixed random permutation (twin files need not
    share a node order: the report matches nodes by coordinates), and
  - its fields scaled by smooth factors of position, so the FSI values differ
    from the rigid ones by a few percent to tens of percent, differently at
    every node:  WSS x (0.9 + 0.05 cos(x / 1 mm)),
                 TAWSS x (1.1 + 0.05 sin(z / 1 mm)),
                 OSI + 0.02 (1 + sin(y / 1 mm)).
The layout (/Mesh/<name>/geometry and topology, /Function/<name>/<time>) and
wall.xdmf are those the rigid run writes.
Usage: make_fsi_wall.py RIGID_RUN FSI_RUN
"""
import shutil
import sys

import h5py
import numpy as np


def main(rigid, fsi):
    rng = np.random.default_rng(7)
    with h5py.File(f"{rigid}/wall.h5", "r") as src, h5py.File(f"{fsi}/wall.h5", "w") as out:
        name = list(src["Mesh"].keys())[0]
        x = src["Mesh"][name]["geometry"][()]
        perm = rng.permutation(len(x))  # new node i is old node perm[i]
        new_index = np.empty_like(perm)
        new_index[perm] = np.arange(len(x))
        out[f"Mesh/{name}/geometry"] = x[perm]
        out[f"Mesh/{name}/topology"] = new_index[src["Mesh"][name]["topology"][()]]
        mm = x[perm] * 1e3
        factor = {"WSS": 0.9 + 0.05 * np.cos(mm[:, 0]),
                  "WSS_systole": 0.9 + 0.05 * np.cos(mm[:, 0]),
                  "TAWSS": 1.1 + 0.05 * np.sin(mm[:, 2])}
        for field, group in src["Function"].items():
            for t, data in group.items():
                v = data[()][perm]
                if field == "OSI":
                    on_wall = v[:, 0] != 0
                    v[on_wall, 0] += 0.02 * (1 + np.sin(mm[on_wall, 1]))
                else:
                    v = v * factor[field][:, None]
                out[f"Function/{field}/{t}"] = v
    shutil.copy(f"{rigid}/wall.xdmf", f"{fsi}/wall.xdmf")


if __name__ == "__main__":
    main(*sys.argv[1:3])
