"""Reading anxfsi run folders: the effective case, time_series.csv, the wall
quantities in wall.h5 and the line probes probe_t<t>.csv.

A run folder holds what `anxfsi run` wrote (see docs/reproducing.md):
  effective_case.toml   every value the run used (its kind, mesh, QoI window)
  time_series.csv       one row per step; rigid: t,Q_in,Q_out,P_out,...;
                        FSI: step,t,sub_iterations,...,sac_volume_change,...
  wall.h5 (+ .xdmf)     DOLFINx XDMF data: /Mesh/<m>/geometry and
                        /Function/<name>/<time> (WSS, WSS_systole, TAWSS, OSI)
                        on the reference mesh (point data, one row per node)
  probe_t<t>.csv        x,y,z,v_x,v_y,v_z along a line probe at time t
  run_complete          written last by a successful run
Every part but effective_case.toml is optional: readers return None.
Runs with Debian's /usr/bin/python3 (numpy, h5py; tomllib from Python 3.11).
"""
import csv
import glob
import os
import re
import tomllib

import numpy as np

# Benchmark geometry defaults (mm), docs/case-files.md [mesh.geometry].
TORUS_RADIUS_MM = 4.3
LUMEN_RADIUS_MM = 1.4
UNIT_SCALE = {"m": 1.0, "cm": 1e-2, "mm": 1e-3}


class RunFolder:
    """One run folder; its parts are read on first use."""

    def __init__(self, path):
        self.path = os.path.abspath(path)
        with open(os.path.join(path, "effective_case.toml"), "rb") as f:
            self.case = tomllib.load(f)
        self.name = self.case.get("case", {}).get("name", os.path.basename(self.path))
        physics = self.case.get("physics", {})
        if physics.get("coupling"):
            self.kind = "fsi"
        elif physics.get("fluid", True) and not physics.get("solid"):
            self.kind = "rigid"
        else:
            self.kind = "solid"
        mesh = self.case.get("mesh", {})
        self.family = mesh.get("family", "aneurysm")
        self.level = mesh.get("level", "")
        qoi = self.case.get("qoi", {})
        self.window = tuple(qoi.get("window", (1.0, 1.8)))
        snapshots = qoi.get("snapshot_times", [1.08])
        self.systole = snapshots[0] if snapshots else self.window[0]
        self.complete = os.path.exists(os.path.join(path, "run_complete"))
        self._series = self._wall = None

    def mesh_key(self):
        """What makes two runs share a mesh (twins must)."""
        return repr(sorted(self.case.get("mesh", {}).items()))

    def geometry_m(self, key, default_mm):
        mesh = self.case.get("mesh", {})
        scale = UNIT_SCALE.get(mesh.get("length_unit", "mm"), 1e-3)
        return mesh.get("geometry", {}).get(key, default_mm) * scale

    def series(self):
        """time_series.csv as a dict of numpy arrays, or None."""
        if self._series is None:
            self._series = read_csv(os.path.join(self.path, "time_series.csv"))
        return self._series or None

    def in_window(self):
        """Mask of the time-series rows in the QoI window (None if no series)."""
        s = self.series()
        if s is None or "t" not in s:
            return None
        t0, t1 = self.window
        eps = 1e-9 * max(1.0, abs(t1))
        return (s["t"] >= t0 - eps) & (s["t"] <= t1 + eps)

    def wall(self):
        """The wall quantities (WallData), or None without wall.h5."""
        if self._wall is None:
            f = os.path.join(self.path, "wall.h5")
            self._wall = WallData(f, self) if os.path.exists(f) else False
        return self._wall or None

    def probes(self):
        """{time [s]: dict of arrays x,y,z,v_x,v_y,v_z} of the line probes."""
        out = {}
        for f in sorted(glob.glob(os.path.join(self.path, "probe_t*.csv"))):
            m = re.search(r"probe_t([0-9.eE+-]+)\.csv$", f)
            data = read_csv(f)
            if m and data:
                out[float(m.group(1))] = data
        return out


def read_csv(path):
    """A numeric CSV with a header as {column: array}; {} if absent/empty."""
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        return {}
    header, body = rows[0], [r for r in rows[1:] if r]
    return {k: np.array([float(r[i]) for r in body]) for i, k in enumerate(header)
            if all(i < len(r) for r in body)}


def h5_time(key):
    """The time of a DOLFINx XDMF dataset name ("1_08" is t = 1.08)."""
    return float(key.replace("_", "."))


class WallData:
    """Point data of wall.h5 restricted to the wall nodes: x (N, 3) [m] and
    named nodal fields, |vector| for vector fields (WSS, WSS_systole)."""

    def __init__(self, path, run):
        import h5py

        with h5py.File(path, "r") as h5:
            mesh = h5["Mesh"][list(h5["Mesh"].keys())[0]]
            x = np.asarray(mesh["geometry"], dtype=float)
            topology = np.asarray(mesh["topology"])
            functions = {}
            for name in h5.get("Function", {}):
                group = h5["Function"][name]
                functions[name] = {h5_time(k): np.asarray(group[k]) for k in group}
        self.times = {n: sorted(v) for n, v in functions.items()}
        fields = {}
        for name, by_time in functions.items():
            v = by_time[max(by_time)]  # the last write (TAWSS/OSI: once)
            fields[name] = np.linalg.norm(v, axis=1) if v.ndim == 2 and v.shape[1] > 1 \
                else v.reshape(len(v))
        # A surface mesh is all wall; on a volume mesh WSS is zero off Γ_FSI
        # (round-off leaves ~1e-17 Pa next to it).
        if topology.ndim == 2 and topology.shape[1] == 3:
            on_wall = np.ones(len(x), dtype=bool)
        else:
            on_wall = np.zeros(len(x), dtype=bool)
            for name in ("WSS_systole", "WSS", "TAWSS"):
                for v in functions.get(name, {}).values():
                    mag = np.linalg.norm(v.reshape(len(v), -1), axis=1)
                    on_wall |= mag > 1e-9 * max(mag.max(), 1e-300)
        self.x = x[on_wall]
        self.fields = {n: f[on_wall] for n, f in fields.items()}
        rho = np.hypot(np.hypot(self.x[:, 0], self.x[:, 1])
                       - run.geometry_m("torus_radius", TORUS_RADIUS_MM), self.x[:, 2])
        # The bulge: wall nodes outside the torus lumen, on the dome side.
        self.bulge = (rho > run.geometry_m("lumen_radius", LUMEN_RADIUS_MM) * 1.0001) \
            & (self.x[:, 1] > 0)


def match_nodes(x_from, x_to, tolerance):
    """For each point of x_from the index of the same point in x_to (-1 if
    none within tolerance): twin runs share the reference wall, whatever the
    node order of their files."""
    try:
        from scipy.spatial import cKDTree

        d, j = cKDTree(x_to).query(x_from)
    except ImportError:  # brute force in blocks
        j = np.empty(len(x_from), dtype=int)
        d = np.empty(len(x_from))
        for s in range(0, len(x_from), 512):
            dist = np.linalg.norm(x_from[s:s + 512, None, :] - x_to[None, :, :], axis=2)
            j[s:s + 512] = dist.argmin(axis=1)
            d[s:s + 512] = dist.min(axis=1)
    return np.where(d <= tolerance, j, -1)


def find_runs(paths):
    """Run folders among `paths`; a folder without effective_case.toml
    (a study folder) contributes its sub-folders that have one."""
    runs = []
    for p in paths:
        if os.path.exists(os.path.join(p, "effective_case.toml")):
            runs.append(RunFolder(p))
        elif os.path.isdir(p):
            for sub in sorted(os.listdir(p)):
                if os.path.exists(os.path.join(p, sub, "effective_case.toml")):
                    runs.append(RunFolder(os.path.join(p, sub)))
    return runs
