"""The views users look at, rendered from a run folder's XDMF files with
ParaView, and a ParaView state file that opens the same views interactively.

Usage: pvpython postprocess/render_views.py RUN... [-o OUT] [--warp-scale S]
                                           [--spots SPOTS.json]
Needs pvpython from Debian's python3-paraview (the `paraview` package has the
GUI only). Debian's ParaView renders through X only (no EGL or OSMesa
build): without $DISPLAY the script runs itself again inside Xvfb
(xvfb-run, Debian xvfb and xauth).

Per run folder (as `anxfsi run` writes it), into OUT (default RUN/views):
  aneurysm runs, at the systolic snapshot (qoi.snapshot_times[0], the
  stored level nearest to it):
    <run>_velocity_slice.png  |v| [m/s] on the torus plane z = 0 of the
        fluid in its deformed (ALE) configuration, uniform-length arrows for
        the direction, the wall's section (solid slice, deformed) in grey and
        the lumen outline in black; seen from +z
    <run>_wall_warped.png     the wall (solid.xdmf) warped by its
        displacement times the factor in the title (--warp-scale, default
        the largest 1-2-5 number moving it by at most 5 % of its size),
        coloured by |u| [mm]; from +z its half z < 0 with the reference
        wall's section z = 0 in black lines, and from the dome
  and on the lumen wall (wall.xdmf, reference configuration; the inlet and
  outlet caps at y = 0 cut away), from +z and from the dome:
    <run>_wss_systole.png  |WSS| at systole [Pa], logarithmic colour scale
                           over [max / 100, max]: the sac's values are a
                           decade or two below the parent artery's
    <run>_tawss.png        TAWSS [Pa], the same
    <run>_osi.png          OSI [-], linear over its range 0 ... 0.5
  with Table 2's spots marked on each (postprocess/spots.py): the
  impingement spot a black sphere, the fundus a magenta one, each labelled
  (the label darker; the impingement's to the right, the fundus' left),
  and their mirror points (x, y, -z) as smaller spheres; the spots of
  --spots FILE (report.py writes the rigid twin's for an FSI run), else
  those of the run's own fields
  tube runs (pressure wave): <run>_mid_section.png, pressure [kPa] on the
    middle section y = 0 (deformed if fluid.xdmf has mesh_displacement) at
    the paper's 4, 6, 8, 10 ms (those the run has; else its last level),
    colour range -0.3 ... 1.5 kPa as the paper's, the wall's section grey
  <run>_views.pvsm   ParaView state of all of them (a layout tab per view,
                     each pinned to its time; absolute paths to the run's
                     XDMF files): File > Load State in the GUI
  <run>_views.json   what was drawn: time, field ranges, colour ranges and
                     end colours, bounds, warp scale, titles (tests compare
                     them with the data)
  index.json         (with -o) the runs rendered and their .json files
  A segmented vessel's runs (mesh.family "surface") are seen by the same
  views with cameras of their own (postprocess/scene.py): the velocity on
  the vessel's plane through the aneurysm ball's centre, seen along its
  normal with the dome up, and the wall from there and from the dome;
  nothing is cut from the wall maps (the caps show as small discs).
<run> is the folder's name, or parent_folder where two given share a name.
A view whose file or field is missing is skipped with a message. Exit 1 if a
run folder cannot be read, 0 otherwise.
"""
import argparse
import json
import math
import os
import sys
import time
import tomllib
import xml.etree.ElementTree as ET

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import spots as table2_spots  # noqa: E402
from run_folder import RunFolder  # noqa: E402
from scene import benchmark_scene, scene_of, text_orientation  # noqa: E402

try:
    from paraview import simple as pv
except ImportError:
    sys.exit("render_views: needs ParaView's Python: run it with pvpython "
             "(Debian: apt-get install python3-paraview)")

SIZE = (1200, 800)
PAPER_TIMES = (4e-3, 6e-3, 8e-3, 10e-3)  # s, the paper's mid-section figure
PRESSURE_RANGE_KPA = (-0.3, 1.5)         # the paper's shared colour range
OSI_RANGE = (0.0, 0.5)                   # OSI's whole range
BLACK, GREY, WHITE = [0.0, 0.0, 0.0], [0.6, 0.6, 0.6], [1.0, 1.0, 1.0]


def say(text):
    print("render_views: " + text, flush=True)


def collections(path):
    """{function: its times} of the temporal collections of a dolfinx XDMF
    file, in file order: the blocks Xdmf3ReaderT gives, one per function."""
    domain = ET.parse(path).getroot().find("Domain")
    return {g.get("Name"): [float(t.get("Value")) for t in g.iter("Time")]
            for g in domain.findall("Grid") if g.get("GridType") == "Collection"}


class Fields:
    """A dolfinx XDMF file: one reader, a block per function.
    `dataset(t, names)` joins the named functions at time t into one
    unstructured grid (they must be on one mesh then, as `anxfsi run` writes
    them), pinned to t (ForceTime): a state file opens each view at its own
    time whatever the animation time is."""

    def __init__(self, path):
        self.path = path
        self.field_times = collections(path)
        self.names = list(self.field_times)
        self.reader = pv.Xdmf3ReaderT(registrationName=os.path.basename(path),
                                      FileName=[path])
        times = self.reader.TimestepValues
        try:
            self.times = [float(t) for t in times] or [0.0]
        except TypeError:  # one level: a number, not a list
            self.times = [float(times)]

    def has(self, name):
        return name in self.field_times

    def dataset(self, t, *names):
        if len(self.names) == 1:  # one function: the reader gives no blocks
            assert names == tuple(self.names), (names, self.names)
            joined = self.reader
        else:
            blocks = [pv.ExtractBlock(registrationName=n, Input=self.reader,
                                      Selectors=[f"/Root/Block{self.names.index(n)}"])
                      for n in names]
            joined = pv.MergeBlocks(
                registrationName="merged " + "+".join(names),
                Input=pv.AppendAttributes(registrationName="+".join(names), Input=blocks)
                if len(blocks) > 1 else blocks[0])
        return pv.ForceTime(registrationName=f"{'+'.join(names)} at t = {t:.6g} s",
                            Input=joined, ForcedTime=t, IgnorePipelineTime=1)


def nearest(times, t):
    return min(times, key=lambda s: abs(s - t))


def fetch_range(source, array, component=-1, time=None):
    source.UpdatePipeline(time)
    a = source.PointData[array]
    return list(a.GetRange(component)) if a is not None else None


def bounds(source, time=None):
    source.UpdatePipeline(time)
    return list(source.GetDataInformation().GetBounds())


def make_view(time, size=SIZE):
    view = pv.CreateRenderView()
    view.ViewSize = list(size)
    view.ViewTime = time
    view.UseColorPaletteForBackground = 0
    view.Background = WHITE
    view.OrientationAxesVisibility = 0  # it would hide data; titles say the axes
    view.CameraParallelProjection = 1
    return view


def title(view, text, where="Upper Center"):
    t = pv.Text(registrationName="title", Text=text)
    rep = pv.Show(t, view)
    rep.WindowLocation = where
    rep.Justification = "Left" if "Left" in where else "Center"
    rep.Color = BLACK
    rep.FontSize = 13
    return t


def colour(rep, view, array, component, label, rng, preset):
    """Colour `rep` by a point array (its transfer function, ParaView's one
    per array name) over the fixed range `rng`, with a labelled colour bar."""
    pv.ColorBy(rep, ("POINTS", array) + ((component,) if component else ()))
    lut = pv.GetColorTransferFunction(array)
    lut.ApplyPreset(preset, True)
    lut.AutomaticRescaleRangeMode = "Never"
    lut.RescaleTransferFunction(*rng)
    pv.GetOpacityTransferFunction(array).RescaleTransferFunction(*rng)
    bar = pv.GetScalarBar(lut, view)
    bar.Title = label
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = BLACK
    bar.TitleFontSize = bar.LabelFontSize = 14
    bar.RangeLabelFormat = "%-#.3g"
    bar.WindowLocation = "Any Location"
    bar.Orientation = "Vertical"
    bar.Position = [0.87, 0.12]
    bar.ScalarBarLength = 0.6
    rep.SetScalarBarVisibility(view, True)
    return lut


def end_colours(array):
    """RGB (0-255) of the lowest and highest colour of an array's map."""
    p = list(pv.GetColorTransferFunction(array).RGBPoints)
    return [[round(255 * c) for c in p[1:4]], [round(255 * c) for c in p[-3:]]]


def plain(rep, rgb):
    """One colour, no array."""
    rep.ColorArrayName = ["POINTS", ""]
    rep.AmbientColor = rep.DiffuseColor = rgb


def place_camera(view, camera, b, margin=1.08, bar=0.17):
    """Parallel projection along `camera` = (direction to the camera, up)
    framing the bounds `b` in the view's left 1 - `bar` (the colour bar's
    room on the right). The scale comes from the bounds' extent across and
    up the screen (ResetCamera before the first render sees no data)."""
    d, up = (np.array(v, float) for v in camera)
    d, up = d / np.linalg.norm(d), up / np.linalg.norm(up)
    right = np.cross(-d, up)
    c = np.array([(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2])
    half = np.array([b[1] - b[0], b[3] - b[2], b[5] - b[4]]) / 2
    reach = lambda axis: float(np.abs(axis) @ half)  # box half-extent along axis
    width, height = view.ViewSize
    scale = margin * max(reach(up), reach(right) * height / (width * (1 - bar)))
    # shift the focus right so that the data sits left of the colour bar
    c = c + right * bar * scale * width / height
    diag = float(np.linalg.norm(half)) * 2 or 1.0
    view.CameraFocalPoint = list(c)
    view.CameraPosition = list(c + 4 * diag * d)
    view.CameraViewUp = list(up)
    view.CameraParallelScale = scale


def save(views, layout_name, png, size):
    """A layout holding `views` side by side, saved as one PNG."""
    layout = pv.CreateLayout(layout_name)
    if len(views) == 1:
        layout.AssignView(0, views[0])
    else:
        layout.SplitHorizontal(0, 0.5)
        layout.AssignView(1, views[0])
        layout.AssignView(2, views[1])
    layout.SetSize(*size)
    pv.SaveScreenshot(png, layout, ImageResolution=list(size))
    return layout


def vertical_layout(views, layout_name, png, size):
    """Views stacked top to bottom (the mid-section times)."""
    layout = pv.CreateLayout(layout_name)
    cell, left = 0, len(views)
    for v in views[:-1]:
        layout.SplitVertical(cell, 1.0 / left)
        layout.AssignView(2 * cell + 1, v)
        cell, left = 2 * cell + 2, left - 1
    layout.AssignView(cell, views[-1])
    layout.SetSize(*size)
    pv.SaveScreenshot(png, layout, ImageResolution=list(size))
    return layout


def nice_scale(target):
    """The 1-2-5 number at or below `target` (a warp factor), at least 1."""
    if not target > 1:
        return 1.0
    p = 10 ** math.floor(math.log10(target))
    return max(m * p for m in (1, 2, 5) if m * p <= target)


# --- aneurysm views ------------------------------------------------------------

def plane_cut(name, source, normal, clip=False, origin=(0, 0, 0)):
    """Slice (or, with clip, the half on the negative side) of `source` by
    the plane through `origin` with this normal."""
    f = pv.Clip(registrationName=name, Input=source) if clip else \
        pv.Slice(registrationName=name, Input=source)
    key = "ClipType" if clip else "SliceType"
    setattr(f, key, "Plane")
    getattr(f, key).Origin = list(origin)
    getattr(f, key).Normal = list(normal)
    if clip:
        f.Invert = 1  # keep the side the normal points away from
    return f


def velocity_slice(run, fluid, solid, t, out, info, scene):
    have_md = fluid.has("mesh_displacement")
    data = fluid.dataset(t, "velocity", *(("mesh_displacement",) if have_md else ()))
    shown = pv.WarpByVector(registrationName="ALE configuration", Input=data,
                            Vectors=["POINTS", "mesh_displacement"], ScaleFactor=1.0) \
        if have_md else data
    cut = plane_cut("velocity plane", shown, scene.slice_normal, origin=scene.slice_origin)
    vrange = fetch_range(cut, "velocity", -1, t)
    if vrange is None or cut.GetDataInformation().GetNumberOfPoints() == 0:
        return say(f"{run}: velocity slice skipped, the fluid does not cross {scene.plane}")
    view = make_view(t)
    rep = pv.Show(cut, view)
    colour(rep, view, "velocity", "Magnitude", "velocity magnitude [m/s]",
           (0.0, vrange[1]), "Turbo")
    outline = pv.FeatureEdges(registrationName="lumen outline", Input=cut)
    outline.FeatureEdges = 0
    outline.NonManifoldEdges = 0
    e = pv.Show(outline, view)
    plain(e, BLACK)
    e.LineWidth = 2.0
    b = bounds(cut, t)
    size = max(b[1] - b[0], b[3] - b[2])
    # Arrows where the flow moves (1 % of the largest speed): a node at rest
    # on the rigid wall has no direction.
    speed = pv.Calculator(registrationName="speed", Input=cut, ResultArrayName="speed",
                          Function="mag(velocity)")
    moving = pv.Threshold(registrationName="moving", Input=speed,
                          Scalars=["POINTS", "speed"], LowerThreshold=0.01 * vrange[1],
                          UpperThreshold=1e30, ThresholdMethod="Between")
    arrows = pv.Glyph(registrationName="direction", Input=pv.ExtractSurface(Input=moving),
                      GlyphType="Arrow")
    arrows.OrientationArray = ["POINTS", "velocity"]
    arrows.ScaleArray = ["POINTS", "No scale array"]
    arrows.ScaleFactor = 0.025 * size
    arrows.GlyphMode = "Uniform Spatial Distribution (Surface Sampling)"
    arrows.MaximumNumberOfSamplePoints = 600
    a = pv.Show(arrows, view)
    plain(a, BLACK)
    wall_note = "lumen outline black"
    if solid is not None and solid.has("displacement"):
        wall = pv.WarpByVector(registrationName="deformed wall",
                               Input=solid.dataset(t, "displacement"),
                               Vectors=["POINTS", "displacement"], ScaleFactor=1.0)
        ring = plane_cut("wall section", wall, scene.slice_normal, origin=scene.slice_origin)
        r = pv.Show(ring, view)
        plain(r, GREY)
        b = bounds(ring, t)
        wall_note = "deformed wall grey, lumen outline black"
    text = (f"{run}: velocity on {scene.plane}, t = {t:.3f} s, "
            f"{'deformed (ALE)' if have_md else 'reference'} configuration "
            f"({wall_note}; arrows: direction)\nseen {scene.front_view}")
    title(view, text)
    place_camera(view, scene.front, b)
    png = os.path.join(out, f"{run}_velocity_slice.png")
    save([view], "velocity_slice", png, SIZE)
    info["velocity_slice"] = {"png": png, "time": t, "title": text,
                              "colour_range": [0.0, vrange[1]], "velocity_range": vrange,
                              "slice_bounds": bounds(cut, t), "view_bounds": b,
                              "deformed": have_md, "colours": end_colours("velocity")}
    return png


def wall_warped(run, solid, t, scale, out, info, scene):
    data = solid.dataset(t, "displacement")
    mm = pv.Calculator(registrationName="u [mm]", Input=data,
                       ResultArrayName="displacement_mm",
                       Function="mag(displacement)*1000")
    urange = fetch_range(mm, "displacement_mm", 0, t)
    ref = bounds(data, t)
    size = math.dist(ref[0::2], ref[1::2])
    if scale is None:  # the largest 1-2-5 factor that moves the wall <= 5 % of its size
        scale = nice_scale(0.05 * size / max(urange[1] * 1e-3, 1e-30))
    warped = pv.WarpByVector(registrationName=f"warped x{scale:g}", Input=mm,
                             Vectors=["POINTS", "displacement"], ScaleFactor=scale)
    # From the front: the back half of the warped wall (behind the slice
    # plane), its cut face beside the reference wall's section there (black
    # lines); from the dome: the whole warped wall.
    cut = dict(origin=scene.slice_origin)
    half = pv.ExtractSurface(registrationName="warped wall, back half",
                             Input=plane_cut("clip", warped, scene.slice_normal, True, **cut))
    whole = pv.ExtractSurface(registrationName="warped wall", Input=warped)
    section = pv.FeatureEdges(registrationName="reference section edges",
                              Input=plane_cut("reference section", data, scene.slice_normal,
                                              **cut))
    section.FeatureEdges = 0
    section.NonManifoldEdges = 0
    views = []
    for camera, surface in ((scene.front, half), (scene.dome, whole)):
        view = make_view(t, (SIZE[0] // 2 + 300, SIZE[1]))
        rep = pv.Show(surface, view)
        colour(rep, view, "displacement_mm", None, "displacement magnitude [mm]",
               (0.0, urange[1]), "Plasma (matplotlib)")
        if camera is scene.front:
            e = pv.Show(section, view)
            plain(e, BLACK)
            e.LineWidth = 2.0
        place_camera(view, camera, bounds(warped, t))
        views.append(view)
    text = (f"{run}: wall warped by its displacement x {scale:g}, t = {t:.3f} s, "
            f"largest displacement {urange[1]:.3g} mm\n"
            f"left: the half behind {scene.plane}, seen {scene.front_view}, black the "
            f"reference wall's section there; right: {scene.dome_view}")
    title(views[0], text, "Upper Left Corner")
    png = os.path.join(out, f"{run}_wall_warped.png")
    save(views, "wall_warped", png, (2 * (SIZE[0] // 2 + 300), SIZE[1]))
    info["wall_warped"] = {"png": png, "time": t, "title": text, "warp_scale": scale,
                           "displacement_mm_range": urange, "reference_bounds": ref,
                           "warped_bounds": bounds(warped, t),
                           "colour_range": [0.0, urange[1]],
                           "colours": end_colours("displacement_mm")}
    return png


WALL_FIELDS = (  # view, array, component, colour bar label, what, preset
    ("wss_systole", "WSS_systole", "Magnitude", "WSS magnitude [Pa]", "WSS at systole",
     "Viridis (matplotlib)"),
    ("tawss", "TAWSS", None, "TAWSS [Pa]", "TAWSS over the QoI window",
     "Viridis (matplotlib)"),
    ("osi", "OSI", None, "OSI [-]", "OSI over the QoI window", "Jet"),
)


SPOT_COLOURS = {"impingement": BLACK, "fundus": [1.0, 0.0, 1.0]}  # not in the maps


def mark_spots(view, camera, marks, size):
    """Spheres at the spots (radius 2 % of the wall's size `size`; mirror
    points half as large) and a label beside each, facing the camera;
    drawn unlit so that they keep their colour."""
    for spot in marks:
        rgb = SPOT_COLOURS[spot["kind"]]
        points = [(spot["x"], 0.02 * size)]
        if spot["mirror"] is not None and abs(spot["x"][2]) > 1e-9:
            points.append((spot["mirror"], 0.01 * size))
        for k, (x, radius) in enumerate(points):
            ball = pv.Sphere(registrationName=f"{spot['kind']} spot" + (" mirror" if k else ""),
                             Center=list(x), Radius=radius, ThetaResolution=24,
                             PhiResolution=24)
            rep = pv.Show(ball, view)
            plain(rep, rgb)
            rep.Ambient, rep.Diffuse = 1.0, 0.0
        text = pv.a3DText(registrationName=f"{spot['kind']} label", Text=spot["kind"])
        rep = pv.Show(text, view)
        plain(rep, [0.6 * c for c in rgb])  # darker: the sphere's colour is its own
        rep.Ambient, rep.Diffuse = 1.0, 0.0
        d, up = (np.array(v, float) for v in camera)
        right = np.cross(-d, up) / np.linalg.norm(np.cross(-d, up))
        scale = 0.025 * size
        rep.Scale = [scale] * 3
        # the impingement label right of its spot (the jet's spot is on the
        # distal, right side of the dome), the fundus' left: apart where the
        # two spots are close on screen (a3DText: ~0.62 per letter)
        shift = 0.025 * size if spot["kind"] == "impingement" \
            else -(0.025 * size + 0.62 * scale * len(spot["kind"]))
        rep.Position = list(np.array(spot["x"]) + shift * right + 0.025 * size * up
                            + 0.1 * size * d)
        # a3DText lies in the x-y plane reading along +x: turned to face the camera
        rep.Orientation = text_orientation(camera)


def wall_views(run, wall, out, info, scene, marks=()):
    """WSS at systole, TAWSS, OSI on the lumen wall. WSS and TAWSS span two
    decades between the sac and the parent artery: a logarithmic colour
    scale over [max / 100, max] (lower values take the lowest colour), so
    that the sac shows its pattern beside the artery. OSI: linear, 0 ... 0.5."""
    written = []
    for name, array, component, label, what, preset in WALL_FIELDS:
        if not wall.has(array):
            say(f"{run}: {name} skipped, no {array} in {wall.path}")
            continue
        t = wall.field_times[array][-1]
        surface = pv.ExtractSurface(registrationName=f"{array} on the wall",
                                    Input=wall.dataset(t, array))
        lumen = surface
        if scene.caps is not None:  # the benchmark's caps lie on y = 0: cut away
            lumen = pv.Clip(registrationName="caps cut", Input=surface)
            lumen.ClipType = "Plane"
            lumen.ClipType.Origin = list(scene.caps[0])
            lumen.ClipType.Normal = list(scene.caps[1])
            lumen.Invert = 0
        rng = fetch_range(lumen, array, -1 if component else 0, t)
        log = array != "OSI" and rng[1] > 0
        crange = [rng[1] / 100, rng[1]] if log else list(OSI_RANGE)
        views = []
        for camera in (scene.front, scene.dome):
            view = make_view(t, (SIZE[0] // 2 + 300, SIZE[1]))
            rep = pv.Show(lumen, view)
            lut = colour(rep, view, array, component, label, crange, preset)
            if log:
                lut.UseLogScale = 1
                lut.RescaleTransferFunction(*crange)
            b = bounds(lumen, t)
            mark_spots(view, camera, marks, math.dist(b[0::2], b[1::2]))
            place_camera(view, camera, b)
            views.append(view)
        text = (f"{run}: {what} on the lumen wall, left {scene.front_view}, "
                f"right {scene.dome_view}")
        for spot in marks:
            text += (f"\n{spot['kind']} ({'black' if spot['kind'] == 'impingement' else 'magenta'}"
                     f", picked on {spot['picked_on']}): ("
                     + ", ".join(f"{1e3 * c:.2f}" for c in spot["x"]) + ") mm, "
                     f"{1e3 * spot.get('reference_distance', spot['centreline_distance']):.2f}"
                     f" mm from {spot.get('reference', 'the centreline')}")
        if log:
            text += (f"\nlogarithmic colour scale, {crange[0]:.3g} ... {crange[1]:.3g} Pa "
                     "(the largest value / 100 ... the largest)")
        title(views[0], text, "Upper Left Corner")
        png = os.path.join(out, f"{run}_{name}.png")
        save(views, name, png, (2 * (SIZE[0] // 2 + 300), SIZE[1]))
        info[name] = {"png": png, "time": t, "title": text, "label": label,
                      "spots": list(marks),
                      "field_range": rng, "colour_range": crange, "log_scale": log,
                      "colours": end_colours(array),
                      "bounds": bounds(lumen, t)}
        written.append(png)
    return written


# --- tube view -----------------------------------------------------------------

def mid_section(run, fluid, solid, out, info):
    found = []
    for want in PAPER_TIMES:
        t = nearest(fluid.times, want)
        if abs(t - want) < 1e-9 * max(1.0, want) + 1e-7:
            found.append(t)
    if not found:
        found = [fluid.times[-1]]
        say(f"{run}: mid-section: none of the paper's 4, 6, 8, 10 ms stored, "
            f"the last level ({1e3 * found[0]:.3g} ms) instead")
    have_md = fluid.has("mesh_displacement")

    def section(t):
        """(pressure [kPa] on y = 0, the wall's section or None) at time t.
        The wall in the fluid's configuration: deformed with it, else the
        reference one too (a deformed wall round a reference fluid would
        leave a gap of the displacement between them)."""
        data = fluid.dataset(t, "pressure", *(("mesh_displacement",) if have_md else ()))
        shown = pv.WarpByVector(registrationName="ALE configuration", Input=data,
                                Vectors=["POINTS", "mesh_displacement"],
                                ScaleFactor=1.0) if have_md else data
        kpa = pv.Calculator(registrationName="p [kPa]",
                            Input=plane_cut("middle section y = 0", shown, (0, 1, 0)),
                            ResultArrayName="pressure_kPa", Function="pressure/1000")
        if solid is None or not solid.has("displacement"):
            return kpa, None
        wall = solid.dataset(nearest(solid.times, t), "displacement")
        if have_md:
            wall = pv.WarpByVector(registrationName="deformed wall", Input=wall,
                                   Vectors=["POINTS", "displacement"], ScaleFactor=1.0)
        return kpa, plane_cut("wall section y = 0", wall, (0, 1, 0))

    views, ranges = [], []
    panel = None
    for t in found:
        kpa, ring = section(t)
        b = bounds(ring if ring is not None else kpa, t)
        if panel is None:  # as wide as the section is long, with the bar's room
            panel = (int(300 * 1.1 * (b[5] - b[4]) / (1.3 * max(b[1] - b[0], 1e-30) * 0.83)),
                     300)
        view = make_view(t, panel)
        rep = pv.Show(kpa, view)
        colour(rep, view, "pressure_kPa", None, "p [kPa]",
               PRESSURE_RANGE_KPA, "Cool to Warm")
        bar = pv.GetScalarBar(pv.GetColorTransferFunction("pressure_kPa"), view)
        bar.Position, bar.ScalarBarLength = [0.92, 0.05], 0.9
        if ring is not None:
            plain(pv.Show(ring, view), GREY)
        t_text = pv.Text(registrationName=f"t = {1e3 * t:.3g} ms",
                         Text=f"t = {1e3 * t:.3g} ms")
        tr = pv.Show(t_text, view)
        tr.WindowLocation = "Upper Left Corner"
        tr.Color = BLACK
        tr.FontSize = 12
        # z to the right, x up: from +y with x as the view's up
        place_camera(view, ((0, 1, 0), (1, 0, 0)), b, 1.3)
        views.append(view)
        ranges.append(fetch_range(kpa, "pressure_kPa", 0, t))
    text = (f"{run}: pressure on the middle section y = 0 "
            f"({'deformed' if have_md else 'reference'} configuration; wall grey), "
            "seen from +y: z (the axis) to the right, x up")
    title(views[0], text, "Upper Center")
    png = os.path.join(out, f"{run}_mid_section.png")
    vertical_layout(views, "mid_section", png, (panel[0], panel[1] * len(views)))
    info["mid_section"] = {"png": png, "times": found, "title": text,
                           "pressure_kPa_ranges": ranges,
                           "colour_range": list(PRESSURE_RANGE_KPA),
                           "slice_bounds": bounds(kpa, found[-1]), "deformed": have_md,
                           "wall_section": ring is not None,
                           "colours": end_colours("pressure_kPa")}
    return png


# --- per run -------------------------------------------------------------------

def spots_of(folder, given):
    """The spots to mark on a run's wall views (dicts of Spot.as_dict with
    picked_on): those `given` for the folder (--spots), else the run's own."""
    if folder in given:
        return given[folder]["spots"]
    try:
        run = RunFolder(folder)
        marks = table2_spots.pick(run)
    except (OSError, ValueError) as e:
        say(f"{folder}: no spots marked: {e}")
        return []
    return [{**m.as_dict(), "picked_on": f"{run.name} itself"} for m in marks]


def render_run(folder, run, out, warp_scale, given_spots=None):
    """The views of one run folder, named `run` in file names and titles."""
    start = time.time()
    with open(os.path.join(folder, "effective_case.toml"), "rb") as f:
        case = tomllib.load(f)
    family = case.get("mesh", {}).get("family", "aneurysm")
    os.makedirs(out, exist_ok=True)
    pv.ResetSession()
    open_file = lambda name: Fields(os.path.join(folder, name)) \
        if os.path.exists(os.path.join(folder, name)) else None
    fluid, solid, wall = (open_file(n) for n in ("fluid.xdmf", "solid.xdmf", "wall.xdmf"))
    info = {"run": run, "folder": folder, "family": family, "views": {}}
    views, written = info["views"], []
    if family == "tube":
        if fluid and fluid.has("pressure"):
            written.append(mid_section(run, fluid, solid, out, views))
        else:
            say(f"{run}: mid-section skipped, no pressure in fluid.xdmf")
    else:
        scene = scene_of(RunFolder(folder))
        if scene is None:
            say(f"{run}: no wall.h5 to take the vessel's shape from: the benchmark's cameras")
            scene = benchmark_scene()
        info["scene"] = {"front": scene.front, "dome": scene.dome,
                         "slice_origin": scene.slice_origin, "slice_normal": scene.slice_normal,
                         "caps_cut": scene.caps}
        snapshots = case.get("qoi", {}).get("snapshot_times", [])
        if fluid and fluid.has("velocity"):
            t = nearest(fluid.times, snapshots[0] if snapshots else fluid.times[-1])
            written.append(velocity_slice(run, fluid, solid, t, out, views, scene))
        else:
            say(f"{run}: velocity slice skipped, no velocity in fluid.xdmf")
        if solid and solid.has("displacement"):
            t = nearest(solid.times, snapshots[0] if snapshots else solid.times[-1])
            written.append(wall_warped(run, solid, t, warp_scale, out, views, scene))
        else:
            say(f"{run}: warped wall skipped, no displacement in solid.xdmf (rigid run?)")
        if wall:
            written += wall_views(run, wall, out, views, scene,
                                  spots_of(folder, given_spots or {}))
        else:
            say(f"{run}: WSS, TAWSS, OSI skipped, no wall.xdmf")
    written = [w for w in written if w]
    rendered = time.time()
    state = os.path.join(out, f"{run}_views.pvsm") if written else None
    if state:
        pv.SaveState(state)
    info["state"] = state
    with open(os.path.join(out, f"{run}_views.json"), "w") as f:
        json.dump(info, f, indent=1)
    say(f"{run}: {len(written)} views: " + ", ".join(os.path.basename(w) for w in written)
        + (f"; state {state}" if state else "; no state file")
        + f" ({rendered - start:.1f} s, state {time.time() - rendered:.1f} s)")
    return written


def names(folders):
    """A file name per run folder: its own, or parent_folder where two share
    a name (a study's mesh levels)."""
    base = [os.path.basename(f) for f in folders]
    return [b if base.count(b) == 1 else
            os.path.basename(os.path.dirname(f)) + "_" + b for f, b in zip(folders, base)]


def in_x_server(argv):
    """Run again inside Xvfb when there is no display: Debian's ParaView
    renders through X only. -noreset: the server otherwise resets as its
    last client leaves, and a window opened then fails ("bad X server
    connection")."""
    if os.environ.get("DISPLAY") or os.environ.get("ANXFSI_NO_XVFB"):
        return
    import shutil

    if not shutil.which("xvfb-run"):
        sys.exit("render_views: no $DISPLAY and no xvfb-run (Debian: apt-get install "
                 "xvfb xauth); ParaView here renders through X only")
    pvpython = shutil.which("pvpython") or sys.executable
    os.environ["ANXFSI_NO_XVFB"] = "1"
    os.execvp("xvfb-run", ["xvfb-run", "-a", "-s", "-screen 0 1920x1200x24 -noreset",
                           pvpython, os.path.abspath(__file__), *argv])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+", help="run folders (with effective_case.toml)")
    parser.add_argument("-o", "--output", help="folder for the PNGs, .pvsm and .json "
                        "(default: RUN/views of each run)")
    parser.add_argument("--warp-scale", type=float, default=None,
                        help="factor of the warped wall (default: the largest of "
                        "1, 2, 5, 10, ... moving it by at most 5 %% of its size)")
    parser.add_argument("--spots", help="JSON {run folder: {'spots': [...]}} of the spots "
                        "to mark (report.py: the rigid twin's); default: each run's own")
    a = parser.parse_args()
    in_x_server(sys.argv[1:])
    folders = [os.path.abspath(f).rstrip("/") for f in a.runs]
    given = {}
    if a.spots:
        with open(a.spots) as f:
            given = {os.path.abspath(k).rstrip("/"): v for k, v in json.load(f).items()}
    failed, index = 0, []
    for folder, run in zip(folders, names(folders)):
        out = os.path.abspath(a.output or os.path.join(folder, "views"))
        try:
            render_run(folder, run, out, a.warp_scale, given)
            index.append({"run": run, "folder": folder,
                          "json": os.path.join(out, f"{run}_views.json")})
        except Exception as e:  # report every run, then fail
            say(f"{folder}: cannot render: {type(e).__name__}: {e}")
            failed += 1
    if a.output:
        with open(os.path.join(a.output, "index.json"), "w") as f:
            json.dump(index, f, indent=1)
    return 1 if failed else 0


if __name__ == "__main__":
    code = main()
    # Leave without ParaView's clean-up: under Xvfb, destroying the render
    # windows at exit raises an X error (GLXBadContext) whose handler exits 1
    # after every image and state file is written.
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)
