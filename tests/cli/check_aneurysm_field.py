#!/usr/bin/python3
"""The `aneurysm` field of a run folder against its mesh's tag.

  check_aneurysm_field.py RUN_DIR MESH [FILE...]
      MESH: the domain file's stem, or a mesh cache folder (the domain whose
      fluid nodes are the run's is taken). FILE (default wall.xdmf) holds the field `aneurysm` once, 0 or 1 at
      every node (to 1e-12), 1 at exactly the nodes of the lumen (fsi) facets of the
      solid cells tagged `aneurysm` in the domain file (the one the
      run read), compared by coordinates; prints the counts.
  check_aneurysm_field.py --none RUN_DIR [FILE...]
      FILE has no `aneurysm` field (a domain without an aneurysm wall).
"""
import glob
import os
import sys
import tomllib

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "postprocess"))
from run_folder import UNIT_SCALE, Xdmf  # noqa: E402

ANEURYSM, FSI = 4, 3  # cpp/anxfsi/core/tags.h


def tagged_wall(stem):
    """(lumen facets, coordinates (N, 3) in the mesh's unit) of the
    aneurysm wall of a domain file."""
    with h5py.File(stem + ".h5", "r") as h5:
        x = np.asarray(h5["Mesh/solid/geometry"])
        cells = np.asarray(h5["Mesh/solid/topology"])
        cell_tags = np.asarray(h5["MeshTags/solid_cells/values"]).ravel()
        facets = np.asarray(h5["MeshTags/solid_facets/topology"])
        facet_tags = np.asarray(h5["MeshTags/solid_facets/values"]).ravel()
    weak = cells[cell_tags == ANEURYSM]
    faces = np.sort(np.concatenate([weak[:, [1, 2, 3]], weak[:, [0, 2, 3]],
                                    weak[:, [0, 1, 3]], weak[:, [0, 1, 2]]]), axis=1)
    lumen = np.sort(facets[facet_tags == FSI], axis=1)
    known = {tuple(f) for f in faces}
    on = np.array([tuple(f) in known for f in lumen], dtype=bool)
    return int(on.sum()), x[np.unique(lumen[on])]


def marker(path):
    """(values, coordinates) of the one `aneurysm` level of an XDMF file,
    or None without it."""
    with Xdmf(path) as f:
        found = [a for a in f.attributes if a.name == "aneurysm"]
        if not found:
            return None
        if len(found) != 1:
            sys.exit(f"{path}: {len(found)} levels of `aneurysm`, expected 1")
        return np.asarray(found[0].values(), float).ravel(), found[0].mesh.x


def by_coordinates(x):
    return x[np.lexsort(x.T[::-1])]


def domain_of(mesh, x, scale):
    """The stem of the domain file `mesh` names, or of the one in the cache
    folder `mesh` whose fluid nodes (in m) are x."""
    if not os.path.isdir(mesh):
        return mesh
    want, found = by_coordinates(x), []
    for h5 in sorted(glob.glob(os.path.join(mesh, "*.h5"))):
        with h5py.File(h5, "r") as f:
            if "Mesh/fluid/geometry" not in f or f["Mesh/fluid/geometry"].shape != x.shape:
                continue
            y = by_coordinates(np.asarray(f["Mesh/fluid/geometry"]) * scale)
        if np.abs(y - want).max() <= 1e-12 * np.abs(want).max():
            found.append(h5[:-3])
    if len(found) != 1:  # e.g. one mesh tagged by a ball and by "auto"
        sys.exit(f"{mesh}: {len(found)} domain files have the run's {len(x)} fluid nodes "
                 f"({', '.join(found)}): name the domain's stem")
    return found[0]


def main(argv):
    if argv[0] == "--none":
        for name in argv[2:] or ["wall.xdmf"]:
            if not os.path.exists(os.path.join(argv[1], name)):
                print(f"{name}: not written")
                continue
            if marker(os.path.join(argv[1], name)) is not None:
                sys.exit(f"{name}: an `aneurysm` field on a mesh without an aneurysm wall")
            print(f"{name}: no `aneurysm` field, as expected")
        return
    run, mesh = argv[0], argv[1]
    with open(os.path.join(run, "effective_case.toml"), "rb") as f:
        scale = UNIT_SCALE[tomllib.load(f).get("mesh", {}).get("length_unit", "mm")]
    tag = None
    for name in argv[2:] or ["wall.xdmf"]:
        found = marker(os.path.join(run, name))
        if found is None:
            sys.exit(f"{name}: no `aneurysm` field")
        values, x = found
        if tag is None:
            facets, expected = tag = tagged_wall(domain_of(mesh, x, scale))
            expected = expected * scale
        # DOLFINx writes P1 values through the basis: 1 to round-off.
        if np.abs(values - values.round()).max() > 1e-12 or not np.isin(values.round(),
                                                                         (0, 1)).all():
            sys.exit(f"{name}: `aneurysm` has values other than 0 and 1")
        marked = x[values > 0.5]
        print(f"{name}: `aneurysm` marks {len(marked)} of {len(values)} nodes; the mesh's "
              f"aneurysm wall: {facets} lumen facets, {len(expected)} nodes")
        if len(marked) != len(expected):
            sys.exit(f"{name}: {len(marked)} marked nodes, the tag has {len(expected)}")
        scale = np.abs(expected).max()
        gap = np.abs(by_coordinates(marked) - by_coordinates(expected)).max()
        if gap > 1e-12 * scale:
            sys.exit(f"{name}: the marked nodes are not the tag's (up to {gap:g} m apart)")


if __name__ == "__main__":
    main(sys.argv[1:])
