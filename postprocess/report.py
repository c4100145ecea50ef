#!/usr/bin/python3
"""Benchmark report from run folders: Table 2 of the paper (Markdown and CSV,
the paper's values beside ours) and the figures as PNG.

Usage: postprocess/report.py RUN_OR_STUDY_FOLDER... -o REPORT_DIR
                             [--twin FSI=RIGID ...] [--views auto|on|off]
                             [--spot-radius MM] [--keep EARLIER_REPORT_DIR]
A folder without effective_case.toml (a study folder) stands for its run
sub-folders. Writes REPORT_DIR/table2.md, table2.csv (a case's finest mesh
level), table2_levels.md, table2_levels.csv (every level), report.md (tables,
figures and what was skipped) and the PNGs. --keep: the tables also hold
the rows of an earlier report (its table2_levels.csv) for each case and
level not run in this one, so that runs made at different times or on different
machines add up to one Table 2 without keeping every run folder; report.md
lists the kept rows (the figures are of this report's runs only). Missing parts (no wall.h5, no
probes, no pressure-wave run) skip their figure or column with a message.

ParaView views (--views auto, the default: when pvpython is installed, Debian
python3-paraview; on: required; off: none): postprocess/render_views.py
renders every run's views into REPORT_DIR/views (velocity on z = 0, the
warped wall, WSS/TAWSS/OSI, the pressure-wave mid-section) with a ParaView
state file per run, and report.md shows them under "ParaView views".

Table 2, per compliant aneurysm run (benchmark spec §7), over the QoI window
of its effective case (the second cycle, [1.0, 1.8] s, unless overridden):
  sac volume variation [%]   max |V/V0 - 1| (time_series sac_volume_change:
                             the fluid cells tagged sac on the moved mesh)
  dome volume variation [%]  the same of the dome (dome_volume_change: the
                             aneurysm wall's lumen patch closed by a cone
                             across the neck, docs/results/sac_volume);
                             '—' for runs without the column
  max Γ_FSI displacement     max of time_series max_displacement [mm]
  systolic WSS drop [%]      (rigid - fsi) / fsi at the impingement spot
  fundus TAWSS increase [%]  (fsi - rigid) / fsi at the fundus
  Both spots are picked on the rigid twin's dome by postprocess/spots.py
  (its docstring has the rules and their numbers), which render_views.py
  uses too to mark them:
    dome: geometry R, the wall nodes on the sphere beyond the 0.5 mm neck
      fillet (its far edge is 1.79-1.97 mm from the torus centreline,
      so no centreline distance separates it); STL domes, the nodes
      farther than lumen radius + 1.2 neck_fillet (2.0 mm) from it,
      beyond the band the neck smoothing moves;
    impingement: the dome node nearest the WSS-weighted centroid of the
      jet footprint, the dome around its largest systolic WSS where WSS is
      at least half of that (the largest itself lies at the fillet's edge
      on our meshes);
    fundus: the centre of the dome's low-TAWSS region, the dome node of
      the lowest 1.5 mm patch mean of TAWSS (two valleys of similar depth
      compete on R2_rigid; the point rule jumped 3 mm between levels);
      the columns compare the point value there;
    where the geometry is symmetric in z (R, the ellipsoid and tilted
    domes) both fields are first mirror-averaged, f(x) + f(x, y, -z) over
    2 with f linear on the wall triangles, the pick is the point with
    z >= 0 of its mirror pair, and both runs' values at a spot are
    mirror-averaged too. report.md ("Spots"), table2.md and
    table2_levels.md say where each spot is (coordinates, mirror point,
    distance from the centreline) and by which rule; the CSVs hold the
    same (impingement_x ... fundus_rule).
  And the same two around each spot (--spot-radius, 0.5 mm): the mean of
  each run over the dome nodes within the radius of the spot (and of its
  mirror point, the two means averaged), then the ratio. A wall node's WSS
  on a P1 fluid mesh is a mesh-dependent point value; the patch means show
  whether a column's change with the mesh is the pick or the flow
  (table2.csv and table2_levels.*, beside the point columns).
Rigid twin of run N: the run named N_rigid, else a rigid run on the same
mesh, else --twin N=RIGID_NAME. Wall nodes of the twins are matched by their
reference coordinates, field by field: each field is read with the mesh its
wall.xdmf entry points to (a restarted run writes the levels after the
restart, and TAWSS/OSI, on a copy of the mesh with its nodes reordered).

Pressure wave, per tube run (spec §8): u_x(A), u_z(A) [mm] against t [ms]
(pressure_wave_A.png, pressure_wave_A_<run>.csv), and the wave speed in
pressure_wave_speed.md/.csv: arrival time at each point probe on the inner
wall = first time its radial displacement reaches half of its maximum over
the run; speed = least-squares slope of z against arrival time; beside it
the Moens-Korteweg speed sqrt(E h / (2 rho_f R)), also over sqrt(1 - nu^2),
from the run's effective case. The middle cross-section (y = 0) of each tube
run's fluid.xdmf at the paper's 4, 6, 8, 10 ms, those the run has
(postprocess/mid_section.py, deformed configuration): pressure contours
mid_section_<run>.png, the section as mid_section_<run>.xdmf/.h5 and the
pressure along the axis in mid_section_<run>_axis.csv.
"""
import argparse
import csv
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mid_section  # noqa: E402
import spots  # noqa: E402
from run_folder import find_runs, match_nodes  # noqa: E402

MMHG = 133.322
# Paper Table 2: sac volume variation [%], max displacement [mm], systolic
# WSS drop [%], fundus TAWSS increase [%].
PAPER = {
    "R1": (6.8, 0.20, 4.1, 8.9),
    "R2": (11.5, 0.26, 9.8, 15.7),
    "R3": (20.9, 0.33, 22.7, 22.7),
    "S1": (12.4, 0.23, 2.5, 22.8),
    "S2": (16.7, 0.45, 16.3, 79.0),
    "S3": (12.4, 0.21, -0.8, 47.6),
}
COLUMNS = ("sac_volume_variation_pct", "max_displacement_mm", "wss_drop_pct",
           "tawss_increase_pct")
HEADINGS = ("max sac volume variation [%]", "max Γ_FSI displacement [mm]",
            "systolic WSS drop at impingement [%]", "fundus TAWSS increase [%]")
# The sac volume by the geometric definition, beside the cell-tag one (the
# paper's single value stands beside both).
DOME_COLUMN, DOME_HEADING = "dome_volume_variation_pct", "max dome volume variation [%]"
DOME_LEVEL_COLUMN = "dome_volume_pct"
# The WSS columns again, from the means over a patch around each spot.
PATCH_COLUMNS = ("wss_drop_patch_pct", "tawss_increase_patch_pct")
PATCH_HEADINGS = ("WSS drop, patch mean [%]", "TAWSS increase, patch mean [%]")
# The spot columns: the wall field, the spot (its picker in spots.py), the
# prefix of the two runs' values, the column, and its sign of FSI - rigid
# (the systolic WSS drops where the wall gives way, the TAWSS rises).
SPOT_QUANTITIES = (("WSS_systole", "impingement", "wss", "wss_drop", -1),
                   ("TAWSS", "fundus", "tawss", "tawss_increase", 1))


def say(messages, text):
    print("report: " + text)
    messages.append(text)


def rigid_twin(fsi, rigid_runs, explicit):
    if fsi.name in explicit:
        for r in rigid_runs:
            if r.name == explicit[fsi.name]:
                return r
    # A twin shares the mesh (a study of levels has an R2_rigid per level):
    # the one named after the FSI run first, else any on the same mesh.
    same_mesh = [r for r in rigid_runs if r.mesh_key() == fsi.mesh_key()]
    for r in same_mesh:
        if r.name == fsi.name + "_rigid":
            return r
    return same_mesh[0] if same_mesh else None


def twin_nodes(fsi, rigid, field, messages, tell=True, region=None):
    """(rigid WallField, FSI WallField, j, usable) of one field, or None if
    either run lacks it: j[i] is the FSI node at the rigid node i's
    reference position (-1: none), usable the rigid nodes of `region`
    (default: the bulge) that have one. Matched per field: each field is on
    the wall nodes of the mesh it was written on (a restarted run writes on
    a copy of the mesh whose nodes are in another order). tell: say how
    many region nodes have no twin (Table 2 does; the maps, on the same
    nodes, do not repeat it)."""
    fr, ff = rigid.wall().fields.get(field), fsi.wall().fields.get(field)
    if fr is None or ff is None:
        return None
    region = fr.bulge if region is None else region(fr)
    size = np.linalg.norm(fr.x.max(axis=0) - fr.x.min(axis=0))
    j = match_nodes(fr.x, ff.x, 1e-6 * size)
    if tell and np.any(j[region] < 0):
        say(messages, f"{fsi.name}: {np.sum(j[region] < 0)} dome nodes of "
            f"{rigid.name} ({field}) have no twin node; they are left out")
    return fr, ff, j, region & (j >= 0)


def table_row(fsi, rigid, messages, spot_radius=0.5e-3):
    """Our Table 2 values of one compliant run (NaN where data is missing);
    the impingement patch column averages over the dome nodes within
    spot_radius [m] of the spot or its mirror point (none: 0), the fundus
    one over the fundus rule's patch."""
    row = {"case": fsi.name, "path": fsi.path, "level": fsi.level,
           "rigid_twin": rigid.name if rigid else "",
           "window_begin": fsi.window[0], "window_end": fsi.window[1],
           "spot_radius_mm": 1e3 * spot_radius}
    row.update({c: math.nan for c in COLUMNS + PATCH_COLUMNS + (DOME_COLUMN,)})
    add_series_columns(row, fsi, messages)
    if rigid is None:
        say(messages, f"{fsi.name}: no rigid twin, no WSS/TAWSS columns")
        return row
    wr, wf = rigid.wall(), fsi.wall()
    if wr is None or wf is None:
        say(messages, f"{fsi.name}: wall.h5 missing in "
            f"{rigid.name if wr is None else fsi.name}, no WSS/TAWSS columns")
        return row
    add_spot_columns(row, fsi, rigid, messages, spot_radius)
    return row


def add_series_columns(row, fsi, messages):
    """The sac and dome volume variations and the maximum displacement over
    the QoI window, from the run's time_series.csv."""
    s, mask = fsi.series(), fsi.in_window()
    if s is None:
        say(messages, f"{fsi.name}: no time_series.csv, no volume or displacement")
    elif not mask.any():
        say(messages, f"{fsi.name}: no step in the QoI window {fsi.window}")
    else:
        if "sac_volume_change" in s:
            row[COLUMNS[0]] = 100 * np.max(np.abs(s["sac_volume_change"][mask]))
        if "dome_volume_change" in s:
            row[DOME_COLUMN] = 100 * np.max(np.abs(s["dome_volume_change"][mask]))
        else:
            say(messages, f"{fsi.name}: no dome_volume_change in time_series.csv "
                "(a run made before that column), no dome volume")
        if "max_displacement" in s:
            row[COLUMNS[1]] = 1e3 * np.max(s["max_displacement"][mask])


def add_spot_columns(row, fsi, rigid, messages, spot_radius):
    """The WSS drop at the impingement spot and the TAWSS increase at the
    fundus, at the spot and as patch means, and the spots themselves
    (row["spots"], for the views; not a CSV column)."""
    geometry = spots.Geometry(rigid)
    row["spots"] = []
    for field, kind, value, column, sign in SPOT_QUANTITIES:
        hit = spot_values(row, fsi, rigid, geometry, field, getattr(spots, kind),
                          messages, spot_radius)
        if hit:
            row["spots"].append(hit[0])
            p, r, f, r_patch, f_patch, n = hit
            row.update({f"{column}_pct": sign * 100 * (f - r) / f,
                        f"{value}_rigid": r, f"{value}_fsi": f,
                        f"{column}_patch_pct": sign * 100 * (f_patch - r_patch) / f_patch,
                        f"{kind}_patch_nodes": n, **spot_columns(kind, p)})


def spot_values(row, fsi, rigid, geometry, field, pick, messages, spot_radius):
    """(Spot, rigid value, FSI value, rigid patch mean, FSI patch mean,
    patch nodes), or None: the Spot of the rigid twin that `pick`
    (spots.impingement or spots.fundus) finds among its dome nodes with an
    FSI twin node, the values of both runs there and their area-weighted
    means over the usable nodes within the patch radius of it (the node
    itself at least), both averaged with the mirror point's where the spot
    has one (each run's field linear on its own wall triangles there); a
    field's nodes are matched on its own. The patch radius is the one the
    pick compared where its rule compares patches (the fundus), else
    spot_radius. The spot's notes go into row["spot_notes"]."""
    twins = twin_nodes(fsi, rigid, field, messages,
                       region=lambda w: spots.dome_mask(w.x, geometry))
    if twins is None:
        say(messages, f"{fsi.name}: no {field} in both wall.h5, column skipped")
        return None
    fr, ff, j, usable = twins
    try:
        hit = pick(fr, geometry, usable)
    except ValueError as e:
        say(messages, f"{fsi.name}: {field} column skipped: {rigid.name}: {e}")
        return None
    radius = spot_radius if hit.patch_radius is None else hit.patch_radius
    row[f"{hit.kind}_patch_radius_mm"] = 1e3 * radius
    i, x = hit.index, fr.x
    points = [x[i]] if hit.mirror is None else [x[i], hit.mirror]
    areas = spots.nodal_areas(spots.WallSurface(fr.x, fr.triangles))
    values = []
    for w, take in ((fr, lambda near: fr.values[near]),
                    (ff, lambda near: ff.values[j[near]])):
        at = spots.WallSurface(w.x, w.triangles).interpolate(w.values, np.array(points))[0] \
            if hit.mirror is not None else [w.values[i if w is fr else j[i]]]
        values.append((np.mean(at), *patch_mean(take, areas, points, at, x, i, usable,
                                                radius)))
    (r, r_patch, n), (f, f_patch, _) = values
    text = f"{hit.kind} of {rigid.name} at {hit.where()}: {hit.rule}"
    print(f"report: {fsi.name}: {text}" + "".join(f"; {n}" for n in hit.notes))
    row.setdefault("spot_notes", []).append(
        f"{text}" + "".join(f"; {n}" for n in hit.notes + hit.warnings))
    for w in hit.warnings:
        say(messages, f"{fsi.name}: {hit.kind}: {w}")
    return hit, r, f, r_patch, f_patch, n


def patch_mean(v, areas, points, interpolated, x, i, usable, radius):
    """The mean of v(near), weighted by the nodes' wall areas, over the
    usable nodes (positions x) within radius of each point (the spot node i
    itself at least; about a mirror point without nodes so near, the value
    interpolated there), averaged over the points; and the number of nodes.
    Area-weighted: the graded meshes' wall nodes are denser near the neck."""
    means, count = [], 0
    rank = spots.coordinate_rank(x)
    for k, p in enumerate(points):
        near = usable & (np.linalg.norm(x - p, axis=1) <= radius)
        if k == 0:
            near[i] = True
        # Summed in coordinate order: the same bits for a restarted run's
        # wall, whose file lists the nodes in another order.
        near = np.flatnonzero(near)
        near = near[np.argsort(rank[near])]
        means.append(np.average(v(near), weights=areas[near]) if len(near)
                     else interpolated[k])
        count += len(near)
    return np.mean(means), count


def spot_columns(kind, hit):
    """The CSV columns of a Spot: where it is, its mirror point, its
    centreline distance [m] and which rule picked it."""
    m = hit.mirror if hit.mirror is not None else (math.nan,) * 3
    return {f"{kind}_x": hit.x[0], f"{kind}_y": hit.x[1], f"{kind}_z": hit.x[2],
            f"{kind}_mirror_x": m[0], f"{kind}_mirror_y": m[1], f"{kind}_mirror_z": m[2],
            f"{kind}_centreline_distance": hit.centreline_distance,
            f"{kind}_rule": hit.rule}


def label(name):
    """The paper's row of a run (R2, S1, ...), or the run's own name."""
    return name[:-len("_rigid")] if name.endswith("_rigid") else name


# Mesh levels from coarse to fine: Table 2 shows a case's finest level run.
# The graded family (docs/meshing.md): its own sequence, whose changes in
# table2_levels are from its own coarser level, never from a uniform one.
GRADED_LEVELS = ("L1", "L2", "L3", "L4")
LEVEL_COLUMNS = ("sac_volume_pct", "max_displacement_mm", "wss_drop_pct",
                 "tawss_increase_pct")


# Both families by the size of their fluid meshes (docs/meshing.md: L1
# 18k fluid DOFs < coarse 21k < L2 44k < medium 118k ~ L3 117k < fine),
# which is what "the finest level run" of a case compares.
BY_SIZE = ("tiny", "L1", "coarse", "L2", "mid", "medium", "L3", "fine", "L4")


def level_rank(level):
    return BY_SIZE.index(level) if level in BY_SIZE else -1


def level_family(level):
    return "graded" if level in GRADED_LEVELS else "uniform"


# Per row, after the Table 2 columns: where its numbers come from (the
# twin, the window, the spots and both runs' values there) and how many
# nodes each patch mean has.
SPOT_COLUMNS = ("rigid_twin", "window_begin", "window_end", "wss_rigid", "wss_fsi",
                "impingement_x", "impingement_y", "impingement_z", "tawss_rigid",
                "tawss_fsi", "fundus_x", "fundus_y", "fundus_z")
PATCH_NODE_COLUMNS = ("impingement_patch_nodes", "fundus_patch_nodes")
# The radius of each patch [mm]: --spot-radius, or the fundus rule's own.
PATCH_RADIUS_COLUMNS = ("impingement_patch_radius_mm", "fundus_patch_radius_mm")
# Where each spot is beyond its coordinates (spot_columns): the mirror
# point (empty without one), the distance from the torus centreline [m],
# the rule that picked it.
PLACE_COLUMNS = tuple(f"{k}_{c}" for k in ("impingement", "fundus")
                      for c in ("mirror_x", "mirror_y", "mirror_z",
                                "centreline_distance", "rule"))
TEXT_COLUMNS = ("rigid_twin", "impingement_rule", "fundus_rule")
EXTRA = SPOT_COLUMNS + PATCH_NODE_COLUMNS + PATCH_RADIUS_COLUMNS + PLACE_COLUMNS


def level_change(v, p, relative):
    """' (+x %)' relative to the coarser value p, or, for the WSS columns
    (themselves percentages of a difference, often near zero, where a
    relative change says nothing), ' (+x pp)' in percentage points."""
    if math.isnan(p) or math.isnan(v) or (relative and p == 0):
        return ""
    return f" ({100 * (v - p) / abs(p):+.1f} %)" if relative else f" ({v - p:+.1f} pp)"


def write_levels(rows, out_dir):
    """table2_levels.csv / .md: every compliant run by case and mesh level,
    with the change from the next coarser level of the same case. The CSV
    holds whole rows (the spots and the twins' values too), so that a later
    report can --keep them."""
    rows = sorted(rows, key=lambda r: (label(r["case"]), level_family(r["level"]) == "graded",
                                       level_rank(r["level"])))
    shown = (COLUMNS[0], DOME_COLUMN, *COLUMNS[1:], *PATCH_COLUMNS)
    with open(os.path.join(out_dir, "table2_levels.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["case", "level", LEVEL_COLUMNS[0], DOME_LEVEL_COLUMN, *LEVEL_COLUMNS[1:],
                    *PATCH_COLUMNS, "spot_radius_mm", *EXTRA])
        for r in rows:
            w.writerow([label(r["case"]), r["level"],
                        *[r.get(c, math.nan) for c in shown], r["spot_radius_mm"],
                        *[r.get(e, "") for e in EXTRA]])
    fmt = lambda v, d: "—" if math.isnan(v) else f"{v:.{d}f}"
    lines = ["| case | level | " + " | ".join((HEADINGS[0], DOME_HEADING, *HEADINGS[1:],
                                               *PATCH_HEADINGS)) + " |",
             "|---" * (2 + len(shown)) + "|"]
    previous = {}
    for r in rows:
        k, family = label(r["case"]), level_family(r["level"])
        cells = []
        for i, (c, d) in enumerate(zip(shown, (2, 2, 3, 1, 1, 1, 1))):
            v, p = r.get(c, math.nan), previous.get((k, family), {}).get(c, math.nan)
            cells.append(fmt(v, d) + level_change(v, p, relative=i < 3))
        lines.append(f"| {k} | {r['level'] or '—'} | " + " | ".join(cells) + " |")
        previous[(k, family)] = r

    def radii(column, default):
        found = sorted({float(r[column]) for r in rows if r.get(column, "") != ""}
                       or {default})
        return ", ".join(f"{x:g}" for x in found)

    text = ("\n".join(lines) + "\n\nIn brackets: the change from the next coarser "
            "level run of the same case and mesh family (uniform: coarse, medium, ...; "
            "graded: L1, L2, ...), relative for the sac volumes and the "
            "displacement, in percentage points (pp) for the WSS columns. "
            "Patch mean: each run's area-weighted mean over the dome nodes within "
            f"{radii(PATCH_RADIUS_COLUMNS[0], rows[0]['spot_radius_mm'])} mm of the "
            f"impingement spot and {radii(PATCH_RADIUS_COLUMNS[1], rows[0]['spot_radius_mm'])}"
            " mm of the fundus (the fundus rule's patch), and of their mirror points "
            "(rows before 2026-12-24: unweighted, `spot_radius_mm` for both).\n\n"
            + spot_table(rows))
    with open(os.path.join(out_dir, "table2_levels.md"), "w") as f:
        f.write(text)
    return text


def kept_rows(folder):
    """The rows of an earlier report's table2_levels.csv (FOLDER/), as
    table_row makes them. Columns a row lacks there (a report written before
    the levels CSV held whole rows) are taken from FOLDER/table2.csv where
    its case and level match, else left empty."""
    path = os.path.join(folder, "table2_levels.csv")
    try:
        with open(path, newline="") as f:
            levels = list(csv.DictReader(f))
    except OSError as e:
        raise SystemExit(f"report: --keep {folder}: cannot read {path} ({e.strerror})")
    missing = {"case", "level", *LEVEL_COLUMNS} - set(levels[0] if levels else ())
    if missing:
        raise SystemExit(f"report: --keep {folder}: {path} has no column "
                         + ", ".join(sorted(missing)))
    finest = {}
    if os.path.isfile(os.path.join(folder, "table2.csv")):
        with open(os.path.join(folder, "table2.csv"), newline="") as f:
            finest = {(r["case"], r.get("level", "")): r for r in csv.DictReader(f)}

    def number(text, what):
        try:
            return float(text) if text not in ("", None) else math.nan
        except ValueError:
            raise SystemExit(f"report: --keep {folder}: {path}: {what} is '{text}', "
                             "not a number")

    rows = []
    for n, r in enumerate(levels, start=2):
        both = {**finest.get((r["case"], r["level"]), {}),
                **{k: v for k, v in r.items() if v not in ("", None)}}
        row = {"case": r["case"], "level": r["level"], "kept_from": path}
        for ours, theirs in zip(COLUMNS, LEVEL_COLUMNS):
            row[ours] = number(both.get(theirs, both.get(ours)), f"line {n}, {theirs}")
        for c in PATCH_COLUMNS + ("spot_radius_mm",):
            row[c] = number(both.get(c), f"line {n}, {c}")
        # A report from before the dome column: NaN.
        row[DOME_COLUMN] = number(both.get(DOME_LEVEL_COLUMN, both.get(DOME_COLUMN)),
                                  f"line {n}, {DOME_LEVEL_COLUMN}")
        for e in EXTRA:
            v = both.get(e, "")
            if v != "" and e not in TEXT_COLUMNS:
                v = number(v, f"line {n}, {e}")
                v = int(v) if e in PATCH_NODE_COLUMNS else v
            row[e] = v
        rows.append(row)
    return rows


def merge_kept(rows, kept, spot_radius_mm, messages):
    """The kept rows of every (case, level) this report's rows do not have;
    a kept row of another spot radius is kept with a message (its patch
    columns are of its own radius, the spot_radius_mm column says which)."""
    ours = {(label(r["case"]), r["level"]) for r in rows}
    added = [k for k in kept if (label(k["case"]), k["level"]) not in ours]
    for k in added:
        print(f"report: {k['case']} {k['level'] or '(no level)'}: kept from "
              f"{k['kept_from']}")
        if not math.isclose(k["spot_radius_mm"], spot_radius_mm):
            say(messages, f"{k['case']} {k['level']}: its patch columns are over "
                f"{k['spot_radius_mm']:g} mm, not {spot_radius_mm:g} mm")
    return added


def spot_table(rows):
    """Where each row's spots are (Markdown), and the rules that picked
    them; "" if no row has a spot."""
    def number(r, key):
        v = r.get(key, "")
        return math.nan if v in ("", None) else float(v)

    def point(r, kind, prefix=""):
        v = [number(r, f"{kind}_{prefix}{c}") for c in "xyz"]
        return "—" if any(math.isnan(c) for c in v) else \
            "(" + ", ".join(f"{1e3 * c:.2f}" for c in v) + ")"

    def distance(r, kind):
        d = number(r, f"{kind}_centreline_distance")
        return "—" if math.isnan(d) else f"{1e3 * d:.2f}"

    rows = [r for r in rows if r.get("impingement_x", "") != "" or r.get("fundus_x", "") != ""]
    if not rows:
        return ""
    lines = ["Spots, picked on the rigid twin (coordinates in mm; d: distance from the "
             "torus centreline [mm]; mirror: the point (x, y, -z) whose value is "
             "averaged with the spot's):", "",
             "| case | level | impingement | d | mirror | fundus | d | mirror |",
             "|---" * 8 + "|"]
    rules = []
    for r in rows:
        lines.append(f"| {label(r['case'])} | {r['level'] or '—'} | "
                     + " | ".join(f"{point(r, k)} | {distance(r, k)} | "
                                  f"{point(r, k, 'mirror_')}"
                                  for k in ("impingement", "fundus")) + " |")
        for k in ("impingement", "fundus"):
            if r.get(f"{k}_rule") and (k, r[f"{k}_rule"]) not in rules:
                rules.append((k, r[f"{k}_rule"]))
    lines += [""] + [f"- {k}: {rule}" for k, rule in rules]
    lines += ["", "(rows kept from an earlier report without these columns show —; the "
              "rules: postprocess/spots.py)"] if any(r.get("kept_from") for r in rows) else []
    return "\n".join(lines) + "\n"


def write_table(rows, out_dir):
    finest = sorted(rows, key=lambda r: level_rank(r["level"]))
    ours = {label(r["case"]): r for r in finest}
    order = list(PAPER) + sorted(k for k in ours if k not in PAPER)
    extra = ("level", *SPOT_COLUMNS, *PATCH_COLUMNS, "spot_radius_mm", *PATCH_NODE_COLUMNS,
             *PATCH_RADIUS_COLUMNS, *PLACE_COLUMNS)
    fmt = lambda v, d: "—" if v is None or (isinstance(v, float) and math.isnan(v)) \
        else f"{v:.{d}f}"
    with open(os.path.join(out_dir, "table2.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["case", *[h for c in COLUMNS for h in (c, "paper_" + c)
                              + ((DOME_COLUMN,) if c == COLUMNS[0] else ())], *extra])
        for k in order:
            r, p = ours.get(k, {}), PAPER.get(k, (None,) * 4)
            w.writerow([k, *[x for c, pv in zip(COLUMNS, p)
                             for x in (r.get(c, ""), "" if pv is None else pv)
                             + ((r.get(DOME_COLUMN, ""),) if c == COLUMNS[0] else ())],
                        *[r.get(e, "") for e in extra]])
    lines = ["| case | " + " | ".join(f"{h} ours | paper" for h in HEADINGS[:1])
             + f" | {DOME_HEADING} | "
             + " | ".join(f"{h} ours | paper" for h in HEADINGS[1:]) + " | rigid twin |",
             "|---" * (3 + 2 * len(COLUMNS)) + "|"]
    for k in order:
        r, p = ours.get(k, {}), PAPER.get(k, (None,) * 4)
        cells = []
        for c, pv, d in zip(COLUMNS, p, (1, 2, 1, 1)):
            cells += [fmt(r.get(c), d + 1), fmt(pv, d)]
            if c == COLUMNS[0]:
                cells.append(fmt(r.get(DOME_COLUMN), d + 1))
        lines.append(f"| {k} | " + " | ".join(cells) + f" | {r.get('rigid_twin') or '—'} |")
    text = "\n".join(lines) + "\n\n" + spot_table([ours[k] for k in order if k in ours])
    with open(os.path.join(out_dir, "table2.md"), "w") as f:
        f.write(text)
    return text


# --- pressure-wave speed ------------------------------------------------------

def moens_korteweg(run):
    """c_MK = sqrt(E h / (2 rho_f R)) and the same with 1/(1 - nu^2) [m/s]
    from the run's effective case (NaN without a wall)."""
    solid = run.case.get("solid", {})
    # Defaults of docs/case-files.md; the tube's wall cells are all `artery`.
    E = solid.get("youngs_modulus", {}).get("artery", 6.9e6)
    nu = solid.get("poisson_ratio", 0.45)
    rho_f = run.case.get("fluid", {}).get("density", 1000.0)
    h, R = run.geometry_m("wall_thickness", 1.0), run.geometry_m("radius", 5.0)
    if not (E > 0 and h > 0 and R > 0):
        return math.nan, math.nan
    c = math.sqrt(E * h / (2 * rho_f * R))
    return c, c / math.sqrt(1 - nu ** 2)


def wall_stations(run):
    """(z [m], probe name, radial displacement [m] per step) of the point
    probes on the inner wall, sorted by z."""
    s, R = run.series(), run.geometry_m("radius", 5.0)
    stations = []
    for probe in run.case.get("qoi", {}).get("point_probe", []):
        x, y, z = probe["x"]
        r = math.hypot(x, y)
        if abs(r - R) <= 1e-3 * R and {probe["name"] + "_ux", probe["name"] + "_uy"} <= set(s):
            u_r = (x * s[probe["name"] + "_ux"] + y * s[probe["name"] + "_uy"]) / r
            stations.append((z, probe["name"], u_r))
    return sorted(stations, key=lambda st: st[0])


def wave_speed(run, messages):
    """Arrival times at the wall stations and the wave speed fitted to them.

    Arrival at a station: the first time its radial displacement reaches half
    of its maximum over the run (linear between samples). Stations whose
    maximum is below 1 % of the largest station's see no pulse (round-off,
    clamped ends); a station whose maximum is its last sample has not seen
    the pulse pass yet. Speed: least-squares slope of z against arrival."""
    c_mk, c_mk_nu = moens_korteweg(run)
    result = {"case": run.label, "level": run.level, "arrivals": [], "speed": math.nan,
              "fit_rms": math.nan, "c_mk": c_mk, "c_mk_nu": c_mk_nu}
    s = run.series()
    if s is None or "t" not in s:
        say(messages, f"wave speed of {run.name}: no time_series.csv")
        return result
    stations = wall_stations(run)
    if not stations:
        say(messages, f"wave speed of {run.name}: no point probe on the inner wall")
        return result
    t = s["t"]
    largest = max(np.max(u) for _, _, u in stations)
    skipped = {"weak": [], "rising": [], "early": []}
    for z, name, u in stations:
        peak = np.max(u)
        k = int(np.argmax(u >= peak / 2))  # first sample at half the maximum
        if largest <= 0 or peak < 0.01 * largest:
            skipped["weak"].append(name)
        elif np.argmax(u) == len(u) - 1:
            skipped["rising"].append(name)
        elif k == 0:
            skipped["early"].append(name)
        else:
            arrival = t[k - 1] + (peak / 2 - u[k - 1]) / (u[k] - u[k - 1]) * (t[k] - t[k - 1])
            result["arrivals"].append((name, z, peak, arrival))
    why = {"weak": "maximum radial displacement below 1 % of the largest station's",
           "rising": "still rising at the last step (the pulse has not passed)",
           "early": "already above half its maximum at the first step"}
    for reason, names in skipped.items():
        if names:
            say(messages, f"wave speed of {run.name}: stations {', '.join(names)} "
                f"skipped, {why[reason]}")
    if len(result["arrivals"]) < 2:
        say(messages, f"wave speed of {run.name}: fewer than 2 stations with an "
            "arrival time, no speed")
        return result
    _, z, _, arrival = map(np.array, zip(*result["arrivals"]))
    slope, offset = np.polyfit(arrival, z, 1)
    result["speed"] = slope
    result["fit_rms"] = np.sqrt(np.mean((z - slope * arrival - offset) ** 2))
    print(f"report: wave speed of {run.name}: {slope:.4g} m/s (fit RMS "
          f"{1e3 * result['fit_rms']:.2g} mm) from stations "
          f"{', '.join(n for n, *_ in result['arrivals'])}; c_MK {c_mk:.4g} m/s, "
          f"with 1 - nu^2 {c_mk_nu:.4g} m/s")
    return result


def write_wave_speeds(results, out_dir):
    """pressure_wave_speed.csv (a row per run, station lists joined by ";")
    and .md (a summary row per run, then each run's arrival times)."""
    g = lambda v, d: "—" if math.isnan(v) else f"{v:.{d}f}"
    with open(os.path.join(out_dir, "pressure_wave_speed.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["case", "level", "stations", "z_mm", "arrival_ms", "speed_m_s",
                    "fit_rms_mm", "c_mk_m_s", "c_mk_nu_m_s", "speed_over_c_mk",
                    "speed_over_c_mk_nu"])
        for r in results:
            a = r["arrivals"]
            w.writerow([r["case"], r["level"], ";".join(n for n, *_ in a),
                        ";".join(f"{1e3 * z:g}" for _, z, _, _ in a),
                        ";".join(f"{1e3 * t:.9g}" for *_, t in a), r["speed"],
                        1e3 * r["fit_rms"], r["c_mk"], r["c_mk_nu"],
                        r["speed"] / r["c_mk"], r["speed"] / r["c_mk_nu"]])
    lines = ["Wave speed: least-squares slope of z against the arrival time at the "
             "inner-wall stations (first time the radial displacement u_r, u_x at "
             "y = 0, reaches half its maximum over the run). "
             "c_MK = sqrt(E h / (2 rho_f R)); c_MK,ν = c_MK / sqrt(1 − ν²).", "",
             "| case | level | stations | speed [m/s] | fit RMS [mm] | c_MK [m/s] "
             "| c_MK,ν [m/s] | speed / c_MK | speed / c_MK,ν |",
             "|---" * 9 + "|"]
    for r in results:
        lines.append(f"| {r['case']} | {r['level'] or '—'} | "
                     f"{', '.join(n for n, *_ in r['arrivals']) or '—'} | "
                     f"{g(r['speed'], 3)} | {g(1e3 * r['fit_rms'], 4)} | "
                     f"{g(r['c_mk'], 3)} | {g(r['c_mk_nu'], 3)} | "
                     f"{g(r['speed'] / r['c_mk'], 3)} | {g(r['speed'] / r['c_mk_nu'], 3)} |")
    for r in results:
        if r["arrivals"]:
            lines += ["", f"{r['case']}:", "", "| station | z [mm] | max u_r [mm] "
                      "| arrival [ms] |", "|---|---|---|---|"]
            lines += [f"| {n} | {1e3 * z:.1f} | {1e3 * peak:.4g} | {1e3 * t:.4f} |"
                      for n, z, peak, t in r["arrivals"]]
    text = "\n".join(lines) + "\n"
    with open(os.path.join(out_dir, "pressure_wave_speed.md"), "w") as f:
        f.write(text)
    return text


# --- figures -----------------------------------------------------------------

def figure(n_panels=1, width=6.4):
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, n_panels, figsize=(width * n_panels, 4.2), squeeze=False)
    return fig, axes[0]


def save(fig, out_dir, name, written):
    import matplotlib.pyplot as plt

    path = os.path.join(out_dir, name)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    written.append(name)


def plot_inflow_pressure(runs, out_dir, written, messages):
    runs = [r for r in runs if r.family == "aneurysm" and r.series() is not None
            and {"t", "Q_in", "P_out"} <= set(r.series())]
    if not runs:
        return say(messages, "inflow/outlet pressure: no aneurysm run with a time series")
    fig, (a, b) = figure(2)
    for r in runs:
        s = r.series()
        a.plot(s["t"], s["Q_in"] * 1e6, label=r.name)
        b.plot(s["t"], s["P_out"] / MMHG, label=r.name)
    a.set(xlabel="t [s]", ylabel="Q_in [mL/s]", title="inflow waveform")
    b.set(xlabel="t [s]", ylabel="P_out [mmHg]", title="outlet pressure")
    a.legend(fontsize=7)
    save(fig, out_dir, "inflow_outlet_pressure.png", written)


def plot_pressure_wave(runs, out_dir, written, messages, data):
    """u_x(A), u_z(A) of every tube run: one figure, and per run the curves
    as pressure_wave_A_<run>.csv (t [ms], displacements [mm])."""
    tube = []
    for r in runs:
        s = r.series()
        if r.family == "tube" and s is not None:
            probes = [k[:-3] for k in s if k.endswith("_ux") and k[:-3] + "_uz" in s]
            if probes:
                tube.append((r, "A" if "A" in probes else probes[0]))
    if not tube:
        return say(messages, "pressure wave: no tube run with a point probe")
    fig, (a, b) = figure(2)
    for r, p in tube:
        s = r.series()
        name = r.label if r.label != r.name else f"{r.name} (level {r.level})"
        a.plot(s["t"] * 1e3, s[p + "_ux"] * 1e3, label=name)
        b.plot(s["t"] * 1e3, s[p + "_uz"] * 1e3, label=name)
        path = f"pressure_wave_A_{r.label}.csv"
        with open(os.path.join(out_dir, path), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["t_ms", f"{p}_ux_mm", f"{p}_uz_mm"])
            w.writerows(zip(s["t"] * 1e3, s[p + "_ux"] * 1e3, s[p + "_uz"] * 1e3))
        data.append(path)
    a.set(xlabel="t [ms]", ylabel=f"u_x({tube[0][1]}) [mm]", title="radial displacement")
    b.set(xlabel="t [ms]", ylabel=f"u_z({tube[0][1]}) [mm]", title="axial displacement")
    a.legend(fontsize=7)
    save(fig, out_dir, "pressure_wave_A.png", written)


def plot_mid_sections(runs, out_dir, written, messages, data):
    """The middle cross-section of every tube run with a fluid.xdmf holding
    pressure, at the paper's times it has reached (mid_section.py)."""
    for r in runs:
        if r.family != "tube":
            continue
        path = os.path.join(r.path, "fluid.xdmf")
        if not os.path.exists(path):
            say(messages, f"mid-section of {r.name}: no fluid.xdmf")
            continue
        notes = []
        try:
            with mid_section.FluidSeries(path) as fluid:
                levels = fluid.levels()
                if not levels:
                    say(messages, f"mid-section of {r.name}: no pressure in fluid.xdmf")
                    continue
                found, missing = mid_section.match_times(mid_section.PAPER_TIMES, levels)
                for t in missing:
                    why = "not reached" if t > max(levels) else "no level near it"
                    say(messages, f"mid-section of {r.name}: t = {mid_section.ms(t)} "
                        f"skipped, {why} ({mid_section.describe_levels(levels)})")
                if not found:
                    continue
                for req, t in found:
                    if abs(t - req) > 1e-9 * max(1.0, abs(req)):
                        say(messages, f"mid-section of {r.name}: t = {mid_section.ms(req)} "
                            f"drawn with the nearest level, {mid_section.ms(t)}")
                stem = f"mid_section_{r.label}"
                names, _ = mid_section.write_sections(
                    fluid, out_dir, found, stem=stem, png=stem + ".png",
                    title=f"{r.name}: pressure on the middle cross-section y = 0",
                    messages=notes)
        except (OSError, ValueError) as e:
            say(messages, f"mid-section of {r.name}: {e}")
            continue
        for n in notes:
            say(messages, f"mid-section of {r.name}: {n}")
        xdmf, h5, axis, png = names
        written.append(png)
        data.extend((xdmf, h5, axis))


def plot_velocity_profiles(runs, out_dir, written, messages):
    pairs = [(r, "rigid") for r in runs if r.kind == "rigid" and r.probes()]
    pairs += [(f, "FSI") for f in runs if f.kind == "fsi" and f.family == "aneurysm"
              and f.probes()]
    if not pairs:
        return say(messages, "velocity profiles: no probe_t*.csv in any run")
    if not any(kind == "FSI" for _, kind in pairs):
        say(messages, "velocity profiles: no FSI run has probes, rigid only")
    fig, (a, b) = figure(2)
    for r, kind in pairs:
        probes = r.probes()
        t = min(probes, key=lambda t: abs(t - r.systole))
        p = probes[t]
        style = "-" if kind == "rigid" else "--"
        a.plot(p["y"] * 1e3, p["v_x"], style, label=f"{r.name} ({kind}, t = {t:.3f} s)")
        b.plot(p["y"] * 1e3, p["v_y"], style, label=f"{r.name} ({kind})")
    a.set(xlabel="y [mm]", ylabel="v_x [m/s]", title="v_x along the y axis")
    b.set(xlabel="y [mm]", ylabel="v_y [m/s]", title="v_y along the y axis")
    a.legend(fontsize=7)
    save(fig, out_dir, "velocity_profiles.png", written)


def plot_fsi_series(runs, out_dir, written, messages, column, ylabel, scale, name, title,
                    families=("aneurysm",)):
    """One panel per mesh family (the tube's milliseconds apart from the
    aneurysm's seconds)."""
    runs = [r for r in runs if r.kind == "fsi" and r.family in families
            and r.series() is not None and column in r.series()]
    if not runs:
        return say(messages, f"{name}: no FSI run with {column}")
    present = [f for f in families if any(r.family == f for r in runs)]
    fig, axes = figure(len(present))
    for a, family in zip(axes, present):
        for r in runs:
            if r.family == family:
                s = r.series()
                a.plot(s["t"], s[column] * scale, marker="." if len(s["t"]) < 50 else None,
                       label=r.name)
        a.set(xlabel="t [s]", ylabel=ylabel, title=f"{title} ({family})")
        a.legend(fontsize=7)
    save(fig, out_dir, name, written)


def plot_difference_maps(fsi, rigid, stem, out_dir, written, messages):
    import matplotlib.colors as colors

    wr, wf = rigid.wall(), fsi.wall()
    if wr is None or wf is None:
        return say(messages, f"difference maps of {fsi.name}: wall.h5 missing")
    for field, unit in (("TAWSS", "Pa"), ("OSI", "")):
        twins = twin_nodes(fsi, rigid, field, messages, tell=False)
        if twins is None:
            say(messages, f"{field} difference map of {fsi.name}: no {field}")
            continue
        fr, ff, j, keep = twins
        x = fr.x[keep] * 1e3
        d = fr.values[keep] - ff.values[j[keep]]
        lim = max(np.max(np.abs(d)), 1e-30)
        fig, axes = figure(2, 5.2)
        for a, (i, k, view) in zip(axes, ((0, 1, "side view (x, y)"),
                                          (0, 2, "from the dome (x, z)"))):
            order = np.argsort(x[:, 3 - i - k])  # far nodes first
            sc = a.scatter(x[order, i], x[order, k], c=d[order], s=8, cmap="RdBu_r",
                           norm=colors.Normalize(-lim, lim))
            a.set(xlabel="xyz"[i] + " [mm]", ylabel="xyz"[k] + " [mm]", title=view,
                  aspect="equal")
        fig.colorbar(sc, ax=axes, label=f"{field} rigid − FSI" + (f" [{unit}]" if unit else ""))
        fig.suptitle(f"{stem}: {field} difference on the bulge ({keep.sum()} nodes)")
        path = f"{field.lower()}_difference_{stem}.png"
        import matplotlib.pyplot as plt

        fig.savefig(os.path.join(out_dir, path), dpi=110)
        plt.close(fig)
        written.append(path)


# --- ParaView views -------------------------------------------------------------

def view_spots(runs, rows, twins):
    """{run folder: {"spots": [...]}} for render_views.py --spots: an FSI
    run's Table 2 spots (picked on its rigid twin), a rigid twin's the same,
    another rigid run its own (spots.pick)."""
    out = {}
    for r in rows:
        twin = twins.get(r.get("path"))
        if twin is not None and r.get("spots"):
            marks = [{**p.as_dict(), "picked_on": twin.name} for p in r["spots"]]
            out[r["path"]] = {"spots": marks}
            out.setdefault(twin.path, {"spots": marks})
    for run in runs:
        if run.kind == "rigid" and run.path not in out and run.family == "aneurysm":
            out[run.path] = {"spots": [{**p.as_dict(), "picked_on": run.name}
                                       for p in spots.pick(run)]}
    return out


def paraview_views(runs, out_dir, mode, messages, marks=None):
    """Render the runs' views with pvpython (render_views.py) into
    out_dir/views; the Markdown that shows them, "" if none. Returns
    without rendering when mode is off, or auto without pvpython. marks:
    the spots to draw on each run's wall (view_spots)."""
    import json
    import shutil
    import subprocess

    if mode == "off":
        return ""
    pvpython = shutil.which("pvpython")
    if pvpython is None:
        say(messages, "ParaView views: skipped, no pvpython (Debian: apt-get install "
            "python3-paraview)")
        if mode == "on":
            raise SystemExit("report: --views on needs pvpython")
        return ""
    folder = os.path.join(out_dir, "views")
    script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "render_views.py")
    os.makedirs(folder, exist_ok=True)
    spots_file = os.path.join(folder, "spots.json")
    with open(spots_file, "w") as f:
        json.dump(marks or {}, f, indent=1)
    r = subprocess.run([pvpython, script, *[run.path for run in runs], "-o", folder,
                        "--spots", spots_file], capture_output=True, text=True)
    log = [line for line in (r.stdout + r.stderr).splitlines()
           if line.startswith("render_views:")]
    for line in log:
        print("report: " + line)
        if "skipped" in line or "cannot" in line:
            messages.append(line)
    if r.returncode != 0:
        say(messages, f"ParaView views: render_views.py exited {r.returncode}")
    try:
        with open(os.path.join(folder, "index.json")) as f:
            index = json.load(f)
    except (OSError, ValueError):
        say(messages, "ParaView views: no views/index.json, none shown")
        return ""
    text = []
    for entry in index:
        with open(entry["json"]) as f:
            info = json.load(f)
        if not info["views"]:
            continue
        text.append(f"### {entry['run']}\n\nParaView state (File > Load State): "
                    f"`views/{os.path.basename(info['state'])}`, reading "
                    f"{entry['folder']}\n")
        for name, view in info["views"].items():
            png = "views/" + os.path.basename(view["png"])
            text.append(f"![{view['title'].splitlines()[0]}]({png})\n")
    if r.returncode == 0 and not text:
        say(messages, "ParaView views: no run has fields to show (fluid, solid or wall .xdmf)")
    return "\n".join(text) + "\n" if text else ""


def parse_arguments(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+", help="run folders or study folders")
    parser.add_argument("-o", "--output", required=True, help="report folder")
    parser.add_argument("--twin", action="append", default=[],
                        help="FSI=RIGID: the rigid twin of an FSI run")
    parser.add_argument("--views", choices=("auto", "on", "off"), default="auto",
                        help="ParaView views of the runs (auto: if pvpython is installed)")
    parser.add_argument("--spot-radius", type=float, default=0.5, metavar="MM",
                        help="radius of the patch around the impingement spot for the "
                        "patch-mean WSS column [mm] (default 0.5; the fundus column "
                        "uses the fundus rule's own patch, spots.FUNDUS_PATCH_RADIUS)")
    parser.add_argument("--keep", metavar="REPORT_DIR",
                        help="also show the Table 2 rows of an earlier report "
                        "(its table2_levels.csv) for each case and level not run here")
    a = parser.parse_args(argv)
    if not a.spot_radius >= 0:
        parser.error(f"--spot-radius {a.spot_radius}: must be >= 0 (mm)")
    return a


def plot_figures(runs, fsi, twins, out_dir, written, messages, data):
    """Every figure of the report; the pressure-wave speed section ("" without
    a tube run)."""
    plot_inflow_pressure(runs, out_dir, written, messages)
    plot_pressure_wave(runs, out_dir, written, messages, data)
    plot_mid_sections(runs, out_dir, written, messages, data)
    tube, speeds = [r for r in runs if r.family == "tube"], ""
    if tube:
        speeds = write_wave_speeds([wave_speed(r, messages) for r in tube], out_dir)
    else:
        say(messages, "pressure-wave speed: no tube run")
    plot_velocity_profiles(runs, out_dir, written, messages)
    plot_fsi_series(runs, out_dir, written, messages, "sac_volume_change",
                    "V_sac / V_sac,0 − 1 [%]", 100, "sac_volume.png", "sac volume")
    plot_fsi_series(runs, out_dir, written, messages, "sub_iterations",
                    "coupling sub-iterations", 1, "coupling_iterations.png",
                    "coupling sub-iterations per step", families=("aneurysm", "tube"))
    for f in fsi:
        if twins[f.path]:
            several = sum(g.name == f.name for g in fsi) > 1
            stem = f"{f.name}_{f.level}" if several and f.level else f.name
            plot_difference_maps(f, twins[f.path], stem, out_dir, written, messages)
    return speeds


def write_report_md(out_dir, runs, sections, rows, kept, written, data, messages):
    """report.md: the tables, spots, figures, views, wave speed and what was
    skipped; `sections` the texts of table, levels, views and speeds."""
    table, levels, views, speeds = sections
    with open(os.path.join(out_dir, "report.md"), "w") as out:
        out.write("# Benchmark report\n\nRuns: " + ", ".join(
            f"`{r.name}` ({r.kind}, {r.path})" for r in runs) + "\n\n## Table 2\n\n")
        out.write(table + "\n(data: table2.csv; a case run at several mesh levels "
                  "shows its finest here)\n\n")
        if levels:
            out.write("## Table 2 by mesh level\n\n" + levels
                      + "\n(data: table2_levels.csv)\n\n")
        noted = [r for r in rows if r.get("spot_notes")]
        if noted:
            out.write("## Spots\n\nPicked on the rigid twin (postprocess/spots.py: the "
                      "dome, the impingement footprint, the mirror-averaged fundus):\n\n")
            for r in noted:
                out.writelines(f"- {r['case']} {r['level'] or ''}: {n}\n"
                               for n in r["spot_notes"])
            out.write("\n")
        if kept:
            out.write(f"Kept from `{kept[0]['kept_from']}` (not run in this report): "
                      + ", ".join(f"{k['case']} {k['level'] or '(no level)'}" for k in kept)
                      + "\n\n")
        out.write("## Figures\n\n")
        out.writelines(f"![{p}]({p})\n\n" for p in written)
        if data:
            out.write("Data of the figures: " + ", ".join(data) + "\n\n")
        if views:
            out.write("## ParaView views\n\n" + views)
        if speeds:
            out.write("## Pressure-wave speed\n\n" + speeds
                      + "\n(data: pressure_wave_speed.csv, pressure_wave_speed.md)\n\n")
        if messages:
            out.write("## Skipped or incomplete\n\n")
            out.writelines(f"- {m}\n" for m in messages)


def main(argv=None):
    a = parse_arguments(argv)
    import matplotlib

    matplotlib.use("Agg")
    runs = find_runs(a.runs)
    if not runs:
        print(f"report: no run folder (with effective_case.toml) in {a.runs}")
        return 2
    os.makedirs(a.output, exist_ok=True)
    explicit = dict(t.split("=", 1) for t in a.twin)
    messages, written, data = [], [], []  # data: CSV files beside the figures
    print(f"report: {len(runs)} runs: " + ", ".join(f"{r.name} ({r.kind})" for r in runs))
    for r in runs:
        if not r.complete:
            say(messages, f"{r.name}: no run_complete marker (unfinished run?)")

    rigid = [r for r in runs if r.kind == "rigid"]
    fsi = [r for r in runs if r.kind == "fsi" and r.family == "aneurysm"]
    # By folder: a study of mesh levels has several runs of one name.
    twins = {f.path: rigid_twin(f, rigid, explicit) for f in fsi}
    rows = [table_row(f, twins[f.path], messages, 1e-3 * a.spot_radius) for f in fsi]
    kept = merge_kept(rows, kept_rows(a.keep), a.spot_radius, messages) if a.keep else []
    rows += kept
    table = write_table(rows, a.output)
    levels = write_levels(rows, a.output) if rows else ""

    speeds = plot_figures(runs, fsi, twins, a.output, written, messages, data)
    views = paraview_views(runs, a.output, a.views, messages,
                           view_spots(runs, rows, {f.path: twins[f.path] for f in fsi}))
    write_report_md(a.output, runs, (table, levels, views, speeds), rows, kept,
                    written, data, messages)
    print(f"report: wrote {a.output}/report.md, table2.md, table2.csv, table2_levels.csv, "
          + "".join(f"{p}, " for p in data) + ("pressure_wave_speed.md, .csv, " if speeds else "")
          + f"and {len(written)} figures")
    return 0


if __name__ == "__main__":
    sys.exit(main())
