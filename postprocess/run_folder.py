"""Reading anxfsi run folders: the effective case, time_series.csv, the wall
quantities in wall.h5 and the line probes probe_t<t>.csv.

A run folder holds what `anxfsi run` wrote (see docs/reproducing.md):
  effective_case.toml   every value the run used (its kind, mesh, QoI window)
  time_series.csv       one row per step; rigid: t,Q_in,Q_out,P_out,...
                        (several outlets: Q_out their sum, P_out outlet_1's,
                        then Q_out_k,P_out_k per outlet at the end);
                        FSI: step,t,sub_iterations,...,sac_volume_change,...
  wall.xdmf (+ .h5)     DOLFINx XDMF data: /Mesh/<m>/geometry and
                        /Function/<name>/<time> (WSS, WSS_systole, TAWSS, OSI;
                        since 2026-12-25 also `aneurysm`, 1 on the aneurysm
                        wall's nodes, written once at the first level)
                        on the reference mesh (point data, one row per node);
                        after a restart the later levels are on a copy of
                        the mesh, /Mesh/<m>_restart<k>, nodes in another
                        order: the .xdmf says which mesh each level is on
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
MARKER = "aneurysm"  # the wall field of the aneurysm region (app/aneurysm_marker.h)


class RunFolder:
    """One run folder; its parts are read on first use."""

    def __init__(self, path):
        self.path = os.path.abspath(path)
        with open(os.path.join(path, "effective_case.toml"), "rb") as f:
            self.case = tomllib.load(f)
        self.name = self.case.get("case", {}).get("name", os.path.basename(self.path))
        self.label = self.name  # unique among a report's runs: label_runs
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
        self._series = self._wall = self._region = None

    def mesh_key(self):
        """What makes two runs share a mesh (twins must). Where a mesh is
        cached does not change it."""
        mesh = {k: v for k, v in self.case.get("mesh", {}).items() if k != "cache_dir"}
        return repr(sorted(mesh.items()))

    def geometry_m(self, key, default_mm):
        mesh = self.case.get("mesh", {})
        scale = UNIT_SCALE.get(mesh.get("length_unit", "mm"), 1e-3)
        return mesh.get("geometry", {}).get(key, default_mm) * scale

    def aneurysm_region(self):
        """A surface mesh's AneurysmRegion ([mesh.surface]): the run's own
        `aneurysm` wall field if wall.h5 has one, else the case's aneurysm
        ball; None for the benchmark's own geometries (their dome rules are
        geometric, postprocess/spots.py).
        Raises ValueError naming the case if there is neither."""
        mesh = self.case.get("mesh", {})
        if mesh.get("family") != "surface":
            return None
        if self._region is None:
            wall = self.wall()
            marker = wall.fields.get(MARKER) if wall is not None else None
            if marker is not None and (marker.values > 0.5).any():
                self._region = AneurysmRegion.of_field(marker)
            else:
                self._region = AneurysmRegion.of_ball(*self._case_ball())
        return self._region

    def _case_ball(self):
        """(centre (3,) [m], radius [m]) of [mesh.surface]'s aneurysm ball."""
        mesh = self.case.get("mesh", {})
        ball = mesh.get("surface", {})
        if ball.get("aneurysm") == "auto":
            raise ValueError(f"{self.name}: [mesh.surface] aneurysm = \"auto\": the region "
                             f"found is not in the run's output files (no `{MARKER}` field "
                             "in wall.h5: a run from before 2026-12-25, or no wall "
                             "output); rerun it, or give the case's aneurysm_centre and "
                             "aneurysm_radius to pick spots")
        if "aneurysm_centre" not in ball:
            raise ValueError(f"{self.name}: a surface mesh without [mesh.surface] "
                             "aneurysm_centre and aneurysm_radius has no aneurysm region")
        scale = UNIT_SCALE.get(mesh.get("length_unit", "mm"), 1e-3)
        return np.asarray(ball["aneurysm_centre"], dtype=float) * scale, \
            float(ball["aneurysm_radius"]) * scale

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


class XdmfMesh:
    """A mesh of an XDMF file: the Uniform Grid holding its Geometry (name),
    the geometry's data reference (its identity) and, read on first use, x
    (N, 3), the tetrahedra and the topology's shape."""

    def __init__(self, xdmf, name, geometry, topology):
        self.xdmf, self.name, self._geometry, self._topology = xdmf, name, geometry, topology
        self.key = xdmf.data_key(geometry.find("DataItem"))
        self._x = None
        self._cells = None

    @property
    def x(self):
        if self._x is None:
            x = np.asarray(self.xdmf.data(self._geometry.find("DataItem")), dtype=float)
            kind = self._geometry.get("GeometryType", "XYZ")
            if kind == "XY":
                x = x.reshape(-1, 2)
                x = np.column_stack([x, np.zeros(len(x))])
            elif kind != "XYZ":
                raise ValueError(f"{self.xdmf.path}: mesh {self.name}: GeometryType "
                                 f"{kind} is not supported")
            self._x = x.reshape(-1, 3)
        return self._x

    @property
    def cells(self):
        """The tetrahedra (M, 4) (of higher-order cells: their first four
        nodes, the vertices)."""
        if self._cells is None:
            item = self._topology.find("DataItem") if self._topology is not None else None
            if item is None:
                raise ValueError(f"{self.xdmf.path}: mesh {self.name} has no topology")
            kind = self._topology.get("TopologyType", "")
            if not kind.lower().startswith("tetrahedron"):
                raise ValueError(f"{self.xdmf.path}: mesh {self.name} is of "
                                 f"{kind or 'unknown'} cells, not tetrahedra")
            c = np.asarray(self.xdmf.data(item))
            self._cells = c.reshape(len(c), -1)[:, :4].astype(np.int64)
        return self._cells

    def connectivity(self):
        """The topology's connectivity array as written (None without one)."""
        if self._topology is None or self._topology.find("DataItem") is None:
            return None
        return np.asarray(self.xdmf.data(self._topology.find("DataItem")))

    def topology_shape(self):
        """Shape of the connectivity array (cells, nodes per cell), or None."""
        if self._topology is None or self._topology.find("DataItem") is None:
            return None
        return self.xdmf.shape(self._topology.find("DataItem"))


class XdmfAttribute:
    """One Attribute of an XDMF file at one time: name, time, center, the
    mesh (XdmfMesh) of its Grid; values() reads it."""

    def __init__(self, xdmf, name, time, center, mesh, item):
        self.xdmf, self.name, self.time, self.center, self.mesh = xdmf, name, time, center, mesh
        self._item = item

    def values(self):
        return self.xdmf.data(self._item)


class Xdmf:
    """The Attributes of an XDMF file (DOLFINx's XDMFFile output), each with
    the mesh of its own Grid: the Geometry of the Grid itself or the one an
    xi:include xpointer points to (DOLFINx: /Xdmf/Domain/Grid[@GridType=
    'Uniform'][@Name='<mesh>'] or [1], /*[self::Topology or self::Geometry]).
    A restarted run's file holds several meshes (<mesh>_restart<k>, nodes in
    another order), so the mesh is per Attribute. HDF data items are read
    from the HDF5 file named in them, relative to the XDMF file; XML items
    inline. Use as a context manager (closes the HDF5 files)."""

    XI = "{http://www.w3.org/2001/XInclude}include"

    def __init__(self, path):
        import xml.etree.ElementTree as ET

        self.path = path
        self.folder = os.path.dirname(os.path.abspath(path))
        self.root = ET.parse(path).getroot()
        self._parent = {c: p for p in self.root.iter() for c in p}
        self._files = {}
        self.meshes = {}  # by data key of the geometry
        self.attributes = []
        for grid in self.root.iter("Grid"):
            if grid.get("GridType", "Uniform") != "Uniform" or grid.find("Attribute") is None:
                continue
            mesh = self._mesh(grid)
            time = grid.find("Time")
            for a in grid.findall("Attribute"):
                item = a.find("DataItem")
                if item is None:
                    raise ValueError(f"{path}: Attribute {a.get('Name')} has no DataItem")
                t = float(time.get("Value")) if time is not None else self._time_of(item)
                self.attributes.append(XdmfAttribute(self, a.get("Name"), t,
                                                     a.get("Center", "Node"), mesh, item))

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        for f in self._files.values():
            f.close()
        self._files = {}

    def _time_of(self, item):
        """Without a Time element: DOLFINx's dataset name ("1_08"), else 0."""
        try:
            return h5_time(item.text.strip().rsplit("/", 1)[-1])
        except ValueError:
            return 0.0

    def _mesh(self, grid):
        """The XdmfMesh of a Uniform Grid (its own Geometry or an included one)."""
        parts = {}
        for child in grid:
            if child.tag in ("Geometry", "Topology"):
                parts.setdefault(child.tag, (child, grid))
            elif child.tag == self.XI:
                for element in self._include(child):
                    if element.tag in ("Geometry", "Topology"):
                        parts.setdefault(element.tag, (element, self._parent.get(element)))
        if "Geometry" not in parts:
            raise ValueError(f"{self.path}: Grid {grid.get('Name')} has no Geometry")
        geometry, owner = parts["Geometry"]
        topology = parts.get("Topology", (None, None))[0]
        mesh = XdmfMesh(self, owner.get("Name", "") if owner is not None else "",
                        geometry, topology)
        return self.meshes.setdefault(mesh.key, mesh)

    def _include(self, include):
        """The elements an xi:include xpointer(...) selects (absolute paths of
        steps NAME or *, predicates [@A='v'], [n], [self::A or self::B])."""
        if include.get("href"):
            raise ValueError(f"{self.path}: xi:include of another file is not supported")
        m = re.fullmatch(r"\s*xpointer\((.*)\)\s*", include.get("xpointer", ""))
        if not m:
            raise ValueError(f"{self.path}: xi:include without xpointer(...): "
                             f"{include.get('xpointer')!r}")
        steps = re.findall(r"/([^/\[]+)((?:\[[^\]]*\])*)", m.group(1))
        if not steps or "".join("/" + n + p for n, p in steps) != m.group(1).strip():
            raise ValueError(f"{self.path}: cannot follow xpointer {m.group(1)!r}")
        nodes = [None]  # the document node: its only child is the root
        for name, predicates in steps:
            found = []
            for node in nodes:
                children = [self.root] if node is None else list(node)
                current = [c for c in children if isinstance(c.tag, str)
                           and (name == "*" or c.tag == name)]
                for p in re.findall(r"\[([^\]]*)\]", predicates):
                    current = self._predicate(current, p.strip())
                found += current
            nodes = found
        return nodes

    def _predicate(self, elements, p):
        if re.fullmatch(r"\d+", p):
            k = int(p)
            return elements[k - 1:k]
        m = re.fullmatch(r"@([\w:.-]+)\s*=\s*(['\"])(.*)\2", p)
        if m:
            return [e for e in elements if e.get(m.group(1)) == m.group(3)]
        names = re.findall(r"self::([\w:.-]+)", p)
        if names and re.fullmatch(r"self::[\w:.-]+(\s+or\s+self::[\w:.-]+)*", p):
            return [e for e in elements if e.tag in names]
        raise ValueError(f"{self.path}: xpointer predicate [{p}] is not supported")

    def _hdf(self, item):
        file, sep, dataset = item.text.strip().partition(":")
        if not sep:
            raise ValueError(f"{self.path}: HDF DataItem {item.text.strip()!r} "
                             "is not FILE:/PATH")
        path = os.path.join(self.folder, file)
        if path not in self._files:
            import h5py

            self._files[path] = h5py.File(path, "r")
        return self._files[path], dataset

    def data_key(self, item):
        """What identifies a data item: (HDF5 file, dataset), or the element."""
        if item is None:
            raise ValueError(f"{self.path}: a Geometry without DataItem")
        if item.get("Format", "XML") == "HDF":
            file, _, dataset = item.text.strip().partition(":")
            return os.path.normpath(os.path.join(self.folder, file)), dataset
        return id(item)

    def shape(self, item):
        if item.get("Format", "XML") == "HDF":
            f, dataset = self._hdf(item)
            return f[dataset].shape
        return tuple(int(d) for d in item.get("Dimensions", "").split())

    def data(self, item):
        fmt = item.get("Format", "XML")
        if fmt == "HDF":
            f, dataset = self._hdf(item)
            return np.asarray(f[dataset])
        if fmt == "XML":
            dims = tuple(int(d) for d in item.get("Dimensions", "").split())
            values = np.array(item.text.split(), dtype=float)
            return values.reshape(dims) if dims else values
        raise ValueError(f"{self.path}: DataItem Format {fmt} is not supported")


def wall_triangles(topology, on_wall):
    """The wall triangles (K, 3), as indices into the wall nodes (those
    where on_wall), of a mesh's topology: of a surface mesh its triangles,
    of a tetrahedral one its boundary faces whose nodes are all on the wall
    (the inlet and outlet caps have nodes off the wall)."""
    cells = np.asarray(topology, dtype=np.int64)
    cells = cells.reshape(len(cells), -1)
    if cells.shape[1] == 3:
        faces = cells
    else:
        cells = cells[:, :4]
        faces = np.concatenate([cells[:, [1, 2, 3]], cells[:, [0, 2, 3]],
                                cells[:, [0, 1, 3]], cells[:, [0, 1, 2]]])
        key = np.sort(faces, axis=1)
        _, first, count = np.unique(key, axis=0, return_index=True, return_counts=True)
        faces = faces[first[count == 1]]  # a boundary face belongs to one cell
    faces = faces[on_wall[faces].all(axis=1)]
    index = np.cumsum(on_wall) - 1  # mesh node -> wall node
    return index[faces]


def point_fields(xdmf_path, wall_from=("WSS_systole", "WSS", "TAWSS")):
    """The last write of every node-centred Attribute of a wall XDMF file,
    on the wall nodes of its own mesh: {name: (x (N, 3), values (N,) or
    (N, k), mesh name, time, wall triangles (K, 3) or None)}, and {name:
    sorted times}. The triangles (wall_triangles) index the wall nodes;
    None where the mesh has no topology.

    Wall nodes, per mesh: all of a surface mesh (triangles); on a volume
    mesh the nodes where a `wall_from` field written on that mesh is
    non-zero at some time (WSS is zero off Γ_FSI; round-off leaves ~1e-17 Pa
    next to it). A mesh that carries none of them takes the wall nodes of
    the other meshes, matched by coordinates."""
    with Xdmf(xdmf_path) as f:
        nodal = [a for a in f.attributes if a.center == "Node"]
        last = {}
        for a in nodal:  # the last write (TAWSS/OSI: once); ties: the later entry
            if a.name not in last or a.time >= last[a.name].time:
                last[a.name] = a
        times = {n: sorted({a.time for a in nodal if a.name == n}) for n in last}
        on_wall = {}
        for key, mesh in f.meshes.items():
            shape = mesh.topology_shape()
            if shape is not None and len(shape) == 2 and shape[1] == 3:
                on_wall[key] = np.ones(len(mesh.x), dtype=bool)
                continue
            mask, seen = np.zeros(len(mesh.x), dtype=bool), False
            for a in nodal:
                if a.mesh is mesh and a.name in wall_from:
                    v = a.values()
                    mag = np.linalg.norm(v.reshape(len(v), -1), axis=1)
                    mask |= mag > 1e-9 * max(mag.max(), 1e-300)
                    seen = True
            on_wall[key] = mask if seen else None
        known = [k for k, m in on_wall.items() if m is not None]
        for key, mask in on_wall.items():
            if mask is None:  # borrow the wall of the meshes that know it
                x = f.meshes[key].x
                size = max(np.linalg.norm(x.max(axis=0) - x.min(axis=0)), 1e-300)
                mask = np.zeros(len(x), dtype=bool)
                for k in known:
                    j = match_nodes(x, f.meshes[k].x, 1e-6 * size)
                    mask |= (j >= 0) & on_wall[k][np.maximum(j, 0)]
                on_wall[key] = mask
        fields, triangles = {}, {}
        for name, a in last.items():
            v, mask = a.values(), on_wall[a.mesh.key]
            if len(v) != len(mask):
                raise ValueError(f"{xdmf_path}: {name} at t = {a.time}: {len(v)} values "
                                 f"on mesh {a.mesh.name} of {len(mask)} nodes")
            if a.mesh.key not in triangles:
                c = a.mesh.connectivity()
                triangles[a.mesh.key] = None if c is None else wall_triangles(c, mask)
            fields[name] = (a.mesh.x[mask], v[mask], a.mesh.name, a.time,
                            triangles[a.mesh.key])
    return fields, times


def h5_point_fields(h5_path, wall_from=("WSS_systole", "WSS", "TAWSS")):
    """point_fields() without the XDMF file: only a wall.h5 with one mesh
    says which mesh its fields are on."""
    import h5py

    with h5py.File(h5_path, "r") as h5:
        meshes = list(h5.get("Mesh", {}).keys())
        if len(meshes) != 1:
            raise ValueError(f"{h5_path}: {len(meshes)} meshes ({', '.join(meshes)}) and "
                             "no .xdmf beside it to tell which one each field is on")
        mesh = h5["Mesh"][meshes[0]]
        x = np.asarray(mesh["geometry"], dtype=float)
        topology = np.asarray(mesh["topology"])
        topology_shape = topology.shape
        functions = {}
        for name in h5.get("Function", {}):
            group = h5["Function"][name]
            functions[name] = {h5_time(k): np.asarray(group[k]) for k in group}
    if len(topology_shape) == 2 and topology_shape[1] == 3:
        on_wall = np.ones(len(x), dtype=bool)
    else:
        on_wall = np.zeros(len(x), dtype=bool)
        for name in wall_from:
            for v in functions.get(name, {}).values():
                mag = np.linalg.norm(v.reshape(len(v), -1), axis=1)
                on_wall |= mag > 1e-9 * max(mag.max(), 1e-300)
    triangles = wall_triangles(topology, on_wall)
    fields = {n: (x[on_wall], by_time[max(by_time)][on_wall], meshes[0], max(by_time),
                  triangles) for n, by_time in functions.items() if by_time}
    return fields, {n: sorted(v) for n, v in functions.items()}


def magnitude(v):
    """|v| of a vector field (N, k > 1), the values of a scalar one."""
    return np.linalg.norm(v, axis=1) if v.ndim == 2 and v.shape[1] > 1 else v.reshape(len(v))


class AneurysmRegion:
    """A segmented vessel's aneurysm region on its wall: contains(x), the
    mask of wall points x (N, 3) [m] in it; centre (3,) [m], the point
    distances are measured from, and centre_name, what it is; describe().

    of_field: the run's `aneurysm` field (the mesh's aneurysm wall tag): the
    wall nodes where it is 1, matched to other meshes' nodes by
    coordinates; the centre is the area-weighted centroid of the wall
    triangles with all three nodes marked (it lies inside the sac, as a
    ball's centre does; no ball is fitted). of_ball: the case's ball, the
    wall nodes inside it and its centre."""

    def __init__(self, contains, centre, centre_name, description):
        self.contains, self.centre = contains, np.asarray(centre, dtype=float)
        self.centre_name, self._description = centre_name, description

    def describe(self):
        return self._description

    @classmethod
    def of_ball(cls, centre, radius):
        mm = lambda v: f"{1e3 * v:g}"
        return cls(lambda x: np.linalg.norm(x - centre, axis=1) < radius, centre,
                   "the aneurysm ball's centre",
                   "the aneurysm ball of the surface mesh (centre ("
                   + ", ".join(mm(c) for c in centre) + f") mm, radius {mm(radius)} mm)")

    @classmethod
    def of_field(cls, marker):
        on = marker.values > 0.5
        nodes = marker.x[on]
        area, centre = 0.0, nodes.mean(axis=0)
        if marker.triangles is not None and len(marker.triangles):
            t = marker.triangles[on[marker.triangles].all(axis=1)]
            a, b, c = (marker.x[t[:, i]] for i in range(3))
            w = np.linalg.norm(np.cross(b - a, c - a), axis=1) / 2
            if w.sum() > 0:
                area, centre = w.sum(), ((a + b + c) / 3 * w[:, None]).sum(axis=0) / w.sum()
        size = max(np.linalg.norm(marker.x.max(axis=0) - marker.x.min(axis=0)), 1e-300)
        mm = lambda v: "(" + ", ".join(f"{1e3 * c:.2f}" for c in v) + ") mm"
        return cls(lambda x: match_nodes(np.asarray(x, float), nodes, 1e-6 * size) >= 0,
                   centre, "the aneurysm region's centroid",
                   f"the aneurysm region of the mesh (the `{MARKER}` field of wall.xdmf: "
                   f"{on.sum()} wall nodes, {1e6 * area:.3g} mm2, centroid {mm(centre)})")


class WallField:
    """One wall quantity at its last write, on the wall nodes of the mesh it
    was written on: x (N, 3) [m], values (N,) (|v| of a vector field), bulge
    (N,) mask, mesh (its name in the XDMF file), time, triangles (K, 3) of
    the wall surface over these nodes (None if the file has no topology)."""

    def __init__(self, name, x, values, mesh, time, triangles, run):
        self.name, self.x, self.values, self.mesh, self.time = name, x, values, mesh, time
        self.triangles = triangles
        self._run, self._bulge = run, None

    @property
    def bulge(self):
        """A segmented vessel: its aneurysm region (RunFolder.aneurysm_region);
        the benchmark: the wall nodes outside the torus lumen, on the dome
        side. On first use: the region may need the run's other fields."""
        if self._bulge is None:
            x, run = self.x, self._run
            region = run.aneurysm_region()
            if region is not None:
                self._bulge = region.contains(x)
            else:
                rho = np.hypot(np.hypot(x[:, 0], x[:, 1])
                               - run.geometry_m("torus_radius", TORUS_RADIUS_MM), x[:, 2])
                self._bulge = (rho > run.geometry_m("lumen_radius", LUMEN_RADIUS_MM)
                               * 1.0001) & (x[:, 1] > 0)
        return self._bulge


class WallData:
    """The wall quantities of wall.xdmf/wall.h5: fields {name: WallField}
    (WSS, WSS_systole, TAWSS, OSI, aneurysm), times {name: sorted times written}.

    Each field carries the coordinates of its own mesh: a restarted run
    writes the time levels after the restart (and TAWSS/OSI at the end) on
    a new copy of the mesh whose nodes are in another order, so fields of
    one run are compared node by node only through match_nodes. wall.xdmf
    says which mesh each field is on; without it wall.h5 must hold one."""

    def __init__(self, path, run):
        xdmf = os.path.splitext(path)[0] + ".xdmf"
        fields, self.times = point_fields(xdmf) if os.path.exists(xdmf) \
            else h5_point_fields(path)
        self.fields = {n: WallField(n, x, magnitude(v), mesh, t, tri, run)
                       for n, (x, v, mesh, t, tri) in fields.items()}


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
    (a study folder) contributes its sub-folders that have one. Each gets
    a `label` unique among them (see label_runs)."""
    runs = []
    for p in paths:
        if os.path.exists(os.path.join(p, "effective_case.toml")):
            runs.append(RunFolder(p))
        elif os.path.isdir(p):
            for sub in sorted(os.listdir(p)):
                if os.path.exists(os.path.join(p, sub, "effective_case.toml")):
                    runs.append(RunFolder(os.path.join(p, sub)))
    label_runs(runs)
    return runs


def label_runs(runs):
    """run.label: the case name; for runs that share it, name_level; where
    that is shared too (sizes set through [mesh.sizes]), name_folder. It
    names the per-run files of a report, which must not overwrite each
    other."""
    def unique(key):
        return lambda r: sum(key(o) == key(r) for o in runs) == 1
    by_name, by_level = (lambda r: r.name), (lambda r: (r.name, r.level))
    for r in runs:
        if unique(by_name)(r):
            r.label = r.name
        elif r.level and unique(by_level)(r):
            r.label = f"{r.name}_{r.level}"
        else:
            r.label = f"{r.name}_{os.path.basename(r.path)}"
    seen = {}
    for r in runs:  # the same folder name under two parents
        n = seen[r.label] = seen.get(r.label, 0) + 1
        if n > 1:
            r.label = f"{r.label}_{n}"
