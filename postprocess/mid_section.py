#!/usr/bin/python3
"""The middle cross-section of a pressure-wave run: pressure (and velocity)
on the plane y = 0 through the tube axis at t = 4, 6, 8, 10 ms, the paper's
figure "Middle cross-section view of pressure contours".

Usage: postprocess/mid_section.py RUN [-o OUT] [--times 0.004 0.006 0.008 0.010]
                                  [--plane y] [--deformed | --reference]
Reads RUN/fluid.xdmf (+ fluid.h5), as `anxfsi run` writes it: a tetrahedral
mesh (m) and temporal collections of the point fields pressure, velocity and
mesh_displacement (the ALE displacement of the fluid nodes); each level is
read with the mesh its Grid includes (after a restart, /Mesh/<m>_restart<k>,
nodes in another order). Writes into OUT (default RUN/postprocess):
  mid_section.xdmf (+ .h5)   XDMF 3 for ParaView: a Temporal collection of
                             Triangle grids, point attributes pressure [Pa]
                             and velocity [m/s]; each level has its own
                             geometry in the deformed configuration (the cut
                             moves with the mesh) or after a restart (nodes
                             reordered), all share one otherwise
  mid_section_pressure.png   a panel per time (2 columns): filled contours of
                             the pressure in kPa, the paper's shared range
                             -0.3 ... 1.5 kPa (beyond it: the end colours),
                             z [mm] across, x [mm] up, one colour bar
  mid_section_axis.csv       t_ms, z_mm, p_Pa along the axis line x = 0 of
                             the section (y = 0 for --plane x), sorted by z
Each requested time takes the stored level nearest to it, if that is within
half of the smallest gap between levels (at least 1e-9 max(1, |t|) s);
otherwise nothing is written and the exit code is 2.

The slice (marching tetrahedra, all cells at once with numpy): with s the
signed distance of the nodes to the plane (y in the configuration shown;
set to 0 within 1e-9 of the mesh's extent, the round-off of nodes meshed on
the plane), a node is on the negative side if s < 0 and on the positive one
otherwise, nodes on the plane included. An edge with ends on both sides is cut
where s interpolates linearly to 0; a tetrahedron with one node apart gives
a triangle, two and two a quadrilateral split into two triangles. The cut
point of an edge whose positive end has s = 0 is that node, keyed by the
node; any other is keyed by the edge (its negative node, its positive one):
tetrahedra sharing an edge or a node share the point, and the triangles a
tetrahedron would give with a repeated point (a node or an edge on the
plane) are dropped. A face on the plane is then given once, by the
tetrahedron on its negative side (a boundary face: only if the mesh is on
that side). Pressure and velocity are interpolated linearly along the cut
edges as the coordinates are: exact for P1 fields. The axis line is cut
out of the section triangles the same way (linear interpolation along the
section's edges crossing x = 0, points at nodes on it keyed by the node), so
the CSV holds the breakpoints of the piecewise linear pressure along it.
Triangles are oriented with their normal along +y (+x for --plane x).
Runs with Debian's /usr/bin/python3 (numpy, h5py, matplotlib).
"""
import argparse
import csv
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from run_folder import Xdmf  # noqa: E402

PAPER_TIMES = (0.004, 0.006, 0.008, 0.010)  # s
PAPER_RANGE_KPA = (-0.3, 1.5)
AXES = "xyz"
# Per plane: the coordinates across (the tube axis z) and up the figure; the
# one up is 0 on the axis line.
IN_PLANE = {"y": (2, 0), "x": (2, 1)}
# Nodes this close to the plane, relative to the mesh's extent, are on it.
SNAP = 1e-9


def _cut_table():
    """For each pattern of negative nodes of a tetrahedron (bit i: node i),
    the cut edges as (negative, positive) local nodes, in the order round
    the triangle or quadrilateral they bound."""
    table = {}
    for mask in range(1, 15):
        neg = [i for i in range(4) if mask >> i & 1]
        pos = [i for i in range(4) if not mask >> i & 1]
        if len(neg) == 1:
            corners = [(neg[0], p) for p in pos]
        elif len(pos) == 1:
            corners = [(n, pos[0]) for n in neg]
        else:  # n1-p1, n1-p2, n2-p2, n2-p1 go round the quadrilateral
            (n1, n2), (p1, p2) = neg, pos
            corners = [(n1, p1), (n1, p2), (n2, p2), (n2, p1)]
        table[mask] = np.array(corners)
    return table


CUT_TABLE = _cut_table()
SPLIT = {3: np.array([[0, 1, 2]]), 4: np.array([[0, 1, 2], [0, 2, 3]])}


def _cut_points(s, keys, n_nodes, fields):
    """`fields` {name: (N, k)} at the cut points of `keys` (negative node *
    n + positive node: linear along that edge to s = 0; node * n + node: at
    a node on the plane)."""
    a, b = keys // n_nodes, keys % n_nodes
    sa, sb = s[a], s[b]
    # s[a] < 0 <= s[b] for an edge: the denominator is positive.
    lam = np.divide(sa, sa - sb, out=np.ones_like(sa), where=a != b)[:, None]
    return {name: (1 - lam) * v[a] + lam * v[b] for name, v in fields.items()}


def signed_distance(x, coordinate, value, snap):
    """x[:, coordinate] - value, 0 within snap times the extent of x: nodes
    meshed on the plane carry round-off (1e-17 m), which would cut slivers
    of zero area next to them."""
    s = x[:, coordinate] - value
    size = np.max(np.ptp(x, axis=0)) if len(x) else 0.0
    s[np.abs(s) <= snap * size] = 0.0
    return s


def slice_tetrahedra(x, cells, axis, value=0.0, fields=None, snap=SNAP):
    """The section of a tetrahedral mesh with the plane x[:, axis] = value.

    x (N, 3) node coordinates, cells (M, 4) node indices, fields {name:
    (N,) or (N, k)} point values. Returns points (P, 3), triangles (T, 3)
    and {name: (P,) or (P, k)} the fields at the points, linear along the
    cut edges; points with x[:, axis] set to `value` exactly. Nodes within
    snap times the mesh's extent of the plane count as on it."""
    fields = fields or {}
    n = len(x)
    s = signed_distance(x, axis, value, snap)
    neg = s < 0  # a node on the plane counts as positive
    pattern = neg[cells] @ np.array([1, 2, 4, 8])
    corner_keys = []
    for mask, corners in CUT_TABLE.items():
        sel = cells[pattern == mask]
        if not len(sel):
            continue
        a, b = sel[:, corners[:, 0]], sel[:, corners[:, 1]]
        # The cut point of an edge ending on the plane is that node: shared
        # by every edge ending there, so keyed by the node.
        keys = np.where(s[b] == 0, b * n + b, a * n + b)
        corner_keys.append(keys[:, SPLIT[len(corners)]].reshape(-1, 3))
    if not corner_keys:
        return (np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64),
                {k: np.zeros((0,) + np.shape(v)[1:]) for k, v in fields.items()})
    tri_keys = np.concatenate(corner_keys)
    unique, tris = np.unique(tri_keys, return_inverse=True)
    tris = tris.reshape(-1, 3)
    # A repeated point: the triangle lies on a node or an edge on the plane.
    keep = (tris[:, 0] != tris[:, 1]) & (tris[:, 1] != tris[:, 2]) & (tris[:, 0] != tris[:, 2])
    tris = tris[keep]
    used = np.unique(tris)  # points of dropped triangles only go too
    renumber = np.full(len(unique), -1, dtype=np.int64)
    renumber[used] = np.arange(len(used))
    tris, unique = renumber[tris], unique[used]
    shaped = {k: np.asarray(v, dtype=float).reshape(n, -1) for k, v in fields.items()}
    at = _cut_points(s, unique, n, {"x": np.asarray(x, dtype=float), **shaped})
    points = at.pop("x")
    points[:, axis] = value
    # Orient every triangle with its normal along +axis.
    u, v = (axis + 1) % 3, (axis + 2) % 3
    p0, p1, p2 = points[tris[:, 0]], points[tris[:, 1]], points[tris[:, 2]]
    normal = (p1[:, u] - p0[:, u]) * (p2[:, v] - p0[:, v]) \
        - (p1[:, v] - p0[:, v]) * (p2[:, u] - p0[:, u])
    flip = normal < 0
    tris[flip] = tris[flip][:, [0, 2, 1]]
    values = {k: at[k].reshape(-1) if np.ndim(fields[k]) == 1 else at[k] for k in fields}
    return points, tris, values


def slice_triangles(points, tris, coordinate, value=0.0, fields=None, snap=SNAP):
    """The line where a triangle mesh crosses points[:, coordinate] = value,
    as its points (cut edges, nodes on the line; each once) and the fields
    there, linear along the edges: (points (P, 3), {name: values})."""
    fields = fields or {}
    n = len(points)
    s = signed_distance(points, coordinate, value, snap)
    neg = s < 0
    keys = []
    for i, j in ((0, 1), (1, 2), (0, 2)):
        a, b = tris[:, i], tris[:, j]
        cut = neg[a] != neg[b]
        a, b = np.where(neg[a], a, b)[cut], np.where(neg[a], b, a)[cut]
        keys.append(np.where(s[b] == 0, b * n + b, a * n + b))
    on = np.flatnonzero(s == 0)  # nodes on the line, also those not on a cut edge
    on = on[np.isin(on, tris)]
    keys = np.unique(np.concatenate(keys + [on * n + on]))
    shaped = {k: np.asarray(v, dtype=float).reshape(n, -1) for k, v in fields.items()}
    at = _cut_points(s, keys, n, {"x": np.asarray(points, dtype=float), **shaped})
    line = at.pop("x")
    line[:, coordinate] = value
    return line, {k: at[k].reshape(-1) if np.ndim(fields[k]) == 1 else at[k] for k in fields}


def area(points, tris):
    """Total area of a triangle mesh."""
    p0, p1, p2 = points[tris[:, 0]], points[tris[:, 1]], points[tris[:, 2]]
    return 0.5 * np.linalg.norm(np.cross(p1 - p0, p2 - p0), axis=1).sum()


def ms(t):
    return f"{1e3 * t:.6g} ms"


def match_times(requested, levels):
    """(found, missing): found [(requested, level)] for the requested times
    with a stored level within half of the smallest gap between levels (at
    least 1e-9 max(1, |t|)), missing the others."""
    levels = np.sort(np.asarray(levels, dtype=float))
    gap = np.min(np.diff(levels)) if len(levels) > 1 else 0.0
    found, missing = [], []
    for t in requested:
        if len(levels):
            k = int(np.argmin(np.abs(levels - t)))
            if abs(levels[k] - t) <= max(0.5 * gap, 1e-9 * max(1.0, abs(t))):
                found.append((t, float(levels[k])))
                continue
        missing.append(t)
    return found, missing


def describe_levels(levels):
    levels = sorted(levels)
    if len(levels) > 12:
        shown = ", ".join(f"{1e3 * t:.6g}" for t in levels[:5]) + ", ..., " \
            + ", ".join(f"{1e3 * t:.6g}" for t in levels[-5:])
    else:
        shown = ", ".join(f"{1e3 * t:.6g}" for t in levels)
    return f"{len(levels)} levels: {shown} ms" if levels else "no level"


class FluidSeries:
    """The levels of a fluid.xdmf: levels() the times that have pressure,
    level(t) the mesh and point fields of one. A context manager."""

    def __init__(self, path):
        self.path = path
        self.xdmf = Xdmf(path)
        self.by_name = {}
        for a in self.xdmf.attributes:
            if a.center == "Node":
                self.by_name.setdefault(a.name, {})[a.time] = a

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.xdmf.close()

    def levels(self):
        return sorted(self.by_name.get("pressure", {}))

    def has(self, name, t):
        return t in self.by_name.get(name, {})

    def level(self, t, names=("pressure", "velocity", "mesh_displacement")):
        """(x (N, 3) reference coordinates, cells, {name: values}) at a level
        time; the fields given that are stored there, all on one mesh."""
        attributes = {n: self.by_name[n][t] for n in names if self.has(n, t)}
        meshes = {a.mesh.key for a in attributes.values()}
        if len(meshes) != 1:
            raise ValueError(f"{self.path}: at t = {ms(t)} the fields "
                             f"{', '.join(attributes)} are on {len(meshes)} meshes")
        mesh = next(iter(attributes.values())).mesh
        values = {}
        for n, a in attributes.items():
            v = np.asarray(a.values(), dtype=float)
            if len(v) != len(mesh.x):
                raise ValueError(f"{self.path}: {n} at t = {ms(t)}: {len(v)} values on "
                                 f"mesh {mesh.name} of {len(mesh.x)} nodes")
            values[n] = v.reshape(len(v), -1)
        values["pressure"] = values["pressure"].reshape(-1)
        return mesh.x, mesh.cells, values


class Section:
    """The section at one level: time (the level's), requested, points,
    triangles, pressure (P,), velocity (P, 3) or None, the axis line
    (z [m] sorted, p [Pa]), deformed (whether nodes were moved)."""

    def __init__(self, fluid, requested, t, plane, deformed, messages):
        x, cells, v = fluid.level(t)
        self.time, self.requested, self.deformed = t, requested, deformed
        if deformed and "mesh_displacement" in v:
            x = x + v["mesh_displacement"]
        elif deformed:
            self.deformed = False
            messages.append(f"no mesh_displacement at t = {ms(t)}: reference configuration")
        fields = {k: v[k] for k in ("pressure", "velocity") if k in v}
        self.points, self.triangles, cut = slice_tetrahedra(x, cells, AXES.index(plane),
                                                            0.0, fields)
        self.pressure, self.velocity = cut["pressure"], cut.get("velocity")
        along, line = IN_PLANE[plane]
        if len(self.triangles):
            pts, on_axis = slice_triangles(self.points, self.triangles, line, 0.0,
                                           {"pressure": self.pressure})
            order = np.argsort(pts[:, along], kind="stable")
            self.axis_z, self.axis_p = pts[order, along], on_axis["pressure"][order]
        else:
            self.axis_z = self.axis_p = np.zeros(0)


def time_key(t):
    """DOLFINx's dataset name of a time ("0_0040000000000000001")."""
    return ("%.17g" % t).replace(".", "_")


def _xdmf_text(h5_name, sections, shared):
    """The XDMF 3 file of the sections; `shared`: one geometry for all."""
    def item(dims, path, number="Float", precision=8):
        return (f'<DataItem Dimensions="{" ".join(map(str, dims))}" NumberType="{number}" '
                f'Precision="{precision}" Format="HDF">{h5_name}:{path}</DataItem>')

    lines = ['<?xml version="1.0"?>',
             '<Xdmf Version="3.0" xmlns:xi="http://www.w3.org/2001/XInclude">',
             "  <Domain>",
             '    <Grid Name="mid_section" GridType="Collection" CollectionType="Temporal">']
    for s in sections:
        mesh = "/Mesh/mid_section" if shared else f"/Mesh/{time_key(s.time)}"
        lines += [
            '      <Grid Name="mid_section" GridType="Uniform">',
            f'        <Time Value="{s.time!r}" />',
            f'        <Topology TopologyType="Triangle" NumberOfElements="{len(s.triangles)}" '
            'NodesPerElement="3">',
            "          " + item((len(s.triangles), 3), mesh + "/topology", "Int"),
            "        </Topology>",
            '        <Geometry GeometryType="XYZ">',
            "          " + item((len(s.points), 3), mesh + "/geometry"),
            "        </Geometry>",
            '        <Attribute Name="pressure" AttributeType="Scalar" Center="Node">',
            "          " + item((len(s.points), 1), f"/Function/pressure/{time_key(s.time)}"),
            "        </Attribute>"]
        if s.velocity is not None:
            lines += [
                '        <Attribute Name="velocity" AttributeType="Vector" Center="Node">',
                "          " + item((len(s.points), 3), f"/Function/velocity/{time_key(s.time)}"),
                "        </Attribute>"]
        lines.append("      </Grid>")
    lines += ["    </Grid>", "  </Domain>", "</Xdmf>", ""]
    return "\n".join(lines)


def _write_h5(path, sections, shared, attrs):
    import h5py

    with h5py.File(path, "w") as h5:
        for k, v in attrs.items():
            h5.attrs[k] = v
        for i, s in enumerate(sections):
            if not shared or i == 0:
                mesh = "Mesh/mid_section" if shared else f"Mesh/{time_key(s.time)}"
                h5[mesh + "/geometry"] = s.points
                h5[mesh + "/topology"] = s.triangles.astype(np.int64)
            h5[f"Function/pressure/{time_key(s.time)}"] = s.pressure.reshape(-1, 1)
            if s.velocity is not None:
                h5[f"Function/velocity/{time_key(s.time)}"] = s.velocity


def _plot(path, sections, plane, title):
    import matplotlib.pyplot as plt
    from matplotlib.tri import Triangulation

    across, up = IN_PLANE[plane]
    n = len(sections)
    cols, rows = min(n, 2), math.ceil(n / 2)
    fig, axes = plt.subplots(rows, cols, figsize=(5.6 * cols + 1.0, 1.7 * rows + 0.5),
                             squeeze=False, layout="constrained")
    levels = np.linspace(*PAPER_RANGE_KPA, 19)  # 0.1 kPa apart
    filled = None
    for a, s in zip(axes.ravel(), sections):
        if len(s.triangles):
            tri = Triangulation(1e3 * s.points[:, across], 1e3 * s.points[:, up], s.triangles)
            filled = a.tricontourf(tri, 1e-3 * s.pressure, levels=levels, cmap="jet",
                                   extend="both")
        a.set(xlabel=f"{AXES[across]} [mm]", ylabel=f"{AXES[up]} [mm]", aspect="equal",
              title=f"t = {1e3 * s.time:.4g} ms")
    for a in axes.ravel()[n:]:
        a.set_visible(False)
    if filled is not None:
        fig.colorbar(filled, ax=axes.ravel().tolist(), label="pressure [kPa]",
                     ticks=np.linspace(*PAPER_RANGE_KPA, 7))
    fig.suptitle(title)
    fig.savefig(path, dpi=110, format="png")  # the path is a temporary name
    plt.close(fig)


def write_sections(fluid, out_dir, found, plane="y", deformed=True, stem="mid_section",
                   png=None, title=None, messages=None):
    """Cut the levels `found` [(requested, level time)] of a FluidSeries
    and write OUT/<stem>.xdmf, .h5, <stem>_axis.csv and the figure `png`
    (default <stem>_pressure.png); each file under a temporary name first,
    so that an error leaves none half-written. Returns (the written file
    names, the sections)."""
    messages = [] if messages is None else messages
    sections = [Section(fluid, req, t, plane, deformed, messages) for req, t in found]
    for s in sections:
        if not len(s.triangles):
            messages.append(f"the plane {plane} = 0 misses the mesh at t = {ms(s.time)}")
    if any(s.velocity is None for s in sections):
        messages.append("velocity is not stored at every level: pressure only")
        for s in sections:
            s.velocity = None
    # One geometry for all levels only if every cut is the same: a deformed
    # one moves, and after a restart the nodes (so the points) are reordered.
    first = sections[0]
    shared = all(np.array_equal(s.points, first.points)
                 and np.array_equal(s.triangles, first.triangles) for s in sections)
    png = png or f"{stem}_pressure.png"
    names = [f"{stem}.xdmf", f"{stem}.h5", f"{stem}_axis.csv", png]
    os.makedirs(out_dir, exist_ok=True)
    tmp = {n: os.path.join(out_dir, f".{n}.tmp") for n in names}
    try:
        _write_h5(tmp[names[1]], sections, shared,
                  {"source": os.path.abspath(fluid.path), "plane": f"{plane} = 0",
                   "deformed": [s.deformed for s in sections],
                   "requested_times": [req for req, _ in found]})
        with open(tmp[names[0]], "w") as f:
            f.write(_xdmf_text(names[1], sections, shared))
        with open(tmp[names[2]], "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["t_ms", "z_mm", "p_Pa"])
            for s in sections:
                w.writerows((repr(1e3 * s.time), repr(1e3 * z), repr(p))
                            for z, p in zip(s.axis_z, s.axis_p))
        _plot(tmp[png], sections, plane, title or os.path.basename(
            os.path.dirname(os.path.abspath(fluid.path))))
        for n in names:
            os.replace(tmp[n], os.path.join(out_dir, n))
    finally:
        for p in tmp.values():
            if os.path.exists(p):
                os.remove(p)
    return names, sections


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("run", help="run folder (with fluid.xdmf)")
    parser.add_argument("-o", "--output", help="output folder (default RUN/postprocess)")
    parser.add_argument("--times", nargs="+", type=float, default=list(PAPER_TIMES),
                        help="times [s] (default the paper's 4, 6, 8, 10 ms)")
    parser.add_argument("--plane", choices=("y", "x"), default="y",
                        help="the plane through the axis: y = 0 (default) or x = 0")
    config = parser.add_mutually_exclusive_group()
    config.add_argument("--deformed", dest="deformed", action="store_true", default=True,
                        help="nodes moved by mesh_displacement (default)")
    config.add_argument("--reference", dest="deformed", action="store_false",
                        help="the reference configuration")
    a = parser.parse_args(argv)

    path = os.path.join(a.run, "fluid.xdmf")
    if not os.path.exists(path):
        print(f"mid_section: no fluid.xdmf in {a.run}")
        return 2
    import time

    start = time.perf_counter()
    out = a.output or os.path.join(a.run, "postprocess")
    with FluidSeries(path) as fluid:
        levels = fluid.levels()
        if not levels:
            print(f"mid_section: {path} has no pressure")
            return 2
        found, missing = match_times(a.times, levels)
        if missing:
            print(f"mid_section: no level of {path} at t = "
                  f"{', '.join(f'{t:g} s ({ms(t)})' for t in missing)}; the run has "
                  f"{describe_levels(levels)}. Nothing written.")
            return 2
        import matplotlib

        matplotlib.use("Agg")
        messages = []
        names, sections = write_sections(fluid, out, found, a.plane, a.deformed,
                                         messages=messages)
    for m in messages:
        print("mid_section: " + m)
    for s in sections:
        near = "" if abs(s.time - s.requested) <= 1e-9 * max(1.0, abs(s.requested)) \
            else f" (nearest to {ms(s.requested)})"
        p = s.pressure if len(s.pressure) else np.zeros(1)
        print(f"mid_section: t = {ms(s.time)}{near}: {len(s.triangles)} triangles, "
              f"{len(s.points)} points, pressure {p.min():.6g} .. {p.max():.6g} Pa, "
              f"{'deformed' if s.deformed else 'reference'} configuration")
    print(f"mid_section: wrote {out}/" + ", ".join(names)
          + f" in {time.perf_counter() - start:.2f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
