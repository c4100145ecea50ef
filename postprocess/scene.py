"""Where render_views.py looks: the two cameras, the slice plane and the
caps' cut of a run's geometry, with the words the titles use for them.

Benchmark geometries (torus + dome, STL domes): fixed, the torus plane
z = 0 seen from +z (dome up) and the sac seen from the dome (+y); the
inlet and outlet caps lie on y = 0 and are cut away from the wall maps.

A segmented vessel (mesh.family "surface"): no axis means anything, so
the scene comes from the lumen wall's nodes and the aneurysm region's
centre c (the centroid of the run's `aneurysm` wall field, or the case's
aneurysm ball's centre: run_folder.AneurysmRegion): the vessel's plane is the one through c normal to the wall
nodes' least principal axis n (a bifurcation and its dome lie about in
one plane); the front camera looks along n with the dome up (the
direction from the wall nodes' centroid to c, made normal to n), the
dome camera looks at the dome along that direction. The openings are
not planes of one axis, so nothing is cut: the caps' small discs show
in the wall maps. Pure numpy (no ParaView): tests run it with python3.
"""
import math

import numpy as np

# (direction from the focal point to the camera, view up)
FRONT = ((0.0, 0.0, 1.0), (0.0, 1.0, 0.0))  # the torus plane z = 0, dome up
DOME = ((0.0, 1.0, 0.0), (0.0, 0.0, -1.0))  # down onto the sac from +y, x to the right


class Scene:
    """front, dome: cameras (direction, up); slice_origin, slice_normal:
    the plane the velocity is shown on (and the warped wall is halved by);
    caps: (origin, normal) of the cut that removes the caps from the wall
    maps (the side the normal points to is kept), or None; plane, front_view,
    dome_view: what the titles say of them."""

    def __init__(self, front, dome, slice_origin, slice_normal, caps, plane, front_view,
                 dome_view):
        self.front, self.dome, self.caps = front, dome, caps
        self.slice_origin = tuple(float(c) for c in slice_origin)
        self.slice_normal = tuple(float(c) for c in slice_normal)
        self.plane, self.front_view, self.dome_view = plane, front_view, dome_view


def benchmark_scene():
    return Scene(FRONT, DOME, (0, 0, 0), (0, 0, 1), ((0, 1e-9, 0), (0, 1, 0)),
                 "the torus plane z = 0", "from +z (x right, y up)",
                 "from the dome (+y: x right, z down)")


def vessel_scene(x, centre, centre_name="the aneurysm ball's centre"):
    """The scene of a segmented vessel from its wall nodes x (N, 3) and the
    aneurysm region's centre (3,), both in m, named centre_name (module
    docstring)."""
    x, centre = np.asarray(x, float), np.asarray(centre, float)
    mean = x.mean(axis=0)
    axes = np.linalg.svd(x - mean, full_matrices=False)[2]  # rows: principal axes
    n = axes[2]
    up = centre - mean - ((centre - mean) @ n) * n
    if np.linalg.norm(up) < 1e-12 * np.linalg.norm(x.max(axis=0) - x.min(axis=0)):
        up = axes[0]  # the dome at the centroid: the vessel's long axis up
    up = up / np.linalg.norm(up)
    # the dome camera's up: the vessel's long axis, made normal to the view
    along = axes[0] - (axes[0] @ up) * up
    dome_up = along / np.linalg.norm(along) if np.linalg.norm(along) > 1e-9 else n
    vec = lambda v: "(" + ", ".join(f"{c:.2f}" for c in v) + ")"
    return Scene((tuple(n), tuple(up)), (tuple(up), tuple(dome_up)), centre, n, None,
                 f"the vessel's plane through {centre_name} (normal {vec(n)})",
                 "along the plane's normal, the dome up",
                 f"from the dome (along {vec(up)})")


def scene_of(run):
    """The Scene of a RunFolder (None if a surface run has no wall file to
    take the vessel's shape from)."""
    if run.family != "surface":
        return benchmark_scene()
    wall = run.wall()
    if wall is None or not wall.fields:
        return None
    region = run.aneurysm_region()
    return vessel_scene(next(iter(wall.fields.values())).x, region.centre,
                        region.centre_name)


def text_orientation(camera):
    """VTK Orientation angles [deg] that turn a text lying in the x-y plane,
    reading along +x, to face the camera: x to the screen's right, y to its
    up, z to the camera. vtkProp3D builds its matrix as Rz(g) Rx(a) Ry(b)
    from Orientation = (a, b, g) (RotateY applied first)."""
    d, up = (np.array(v, float) for v in camera)
    d, up = d / np.linalg.norm(d), up / np.linalg.norm(up)
    right = np.cross(up, d)
    m = np.column_stack([right, up, d])
    a = math.asin(max(-1.0, min(1.0, m[2, 1])))
    if abs(math.cos(a)) > 1e-9:
        g = math.atan2(-m[0, 1], m[1, 1])
        b = math.atan2(-m[2, 0], m[2, 2])
    else:  # gimbal lock: the rotation about y folds into z's
        g, b = math.atan2(m[1, 0], m[0, 0]), 0.0
    return [math.degrees(a), math.degrees(b), math.degrees(g)]
