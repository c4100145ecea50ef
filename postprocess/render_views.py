"""Standard views of anxfsi XDMF outputs rendered to PNG with ParaView.

Usage: pvpython postprocess/render_views.py FILE.xdmf... -o OUT_DIR
For each file: the last time step, coloured by its most telling point array
(WSS/TAWSS/OSI on wall files, velocity on fluid files, displacement on solid
files), seen along -z (the torus plane) and along -y (from the dome).
Writes OUT_DIR/<folder>_<file stem>_<view>.png; exits 1 if a file cannot be opened.
Needs ParaView's pvpython (Debian package paraview), not /usr/bin/python3.
"""
import argparse
import os
import sys

from paraview import simple as pv

PREFERRED = ("WSS_systole", "TAWSS", "OSI", "WSS", "velocity", "u", "displacement")
VIEWS = {"front": ((0, 0, 1), (0, 1, 0)), "dome": ((0, 1, 0), (0, 0, 1))}


def render(path, out_dir):
    reader = pv.Xdmf3ReaderS(FileName=[path])
    times = list(reader.TimestepValues) if reader.TimestepValues else [0.0]
    if not isinstance(times, list):
        times = [times]
    reader.UpdatePipeline(time=times[-1])
    arrays = list(reader.PointData.keys())
    name = next((a for p in PREFERRED for a in arrays if a == p),
                arrays[0] if arrays else None)
    view = pv.CreateRenderView()
    view.ViewSize = [1200, 800]
    view.ViewTime = times[-1]
    shown = pv.Show(reader, view)
    if name:
        pv.ColorBy(shown, ("POINTS", name, "Magnitude"))
        shown.RescaleTransferFunctionToDataRange(True, False)
        shown.SetScalarBarVisibility(view, True)
    written = []
    # <run folder>_<file>: every run has its own wall.xdmf
    stem = os.path.basename(os.path.dirname(path)) + "_" + \
        os.path.splitext(os.path.basename(path))[0]
    for view_name, (normal, up) in VIEWS.items():
        view.CameraPosition = normal
        view.CameraFocalPoint = (0, 0, 0)
        view.CameraViewUp = up
        view.ResetCamera()
        png = os.path.join(out_dir, f"{stem}_{view_name}.png")
        pv.SaveScreenshot(png, view, ImageResolution=[1200, 800])
        written.append(png)
    pv.Delete(view)
    pv.Delete(reader)
    print(f"render_views: {path}: {len(arrays)} point arrays, coloured by {name}, "
          f"t = {times[-1]}: {', '.join(written)}")
    return written


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("files", nargs="+")
    parser.add_argument("-o", "--output", required=True)
    a = parser.parse_args()
    os.makedirs(a.output, exist_ok=True)
    failed = 0
    for f in a.files:
        try:
            render(os.path.abspath(f), a.output)
        except Exception as e:  # report every file, then fail
            print(f"render_views: {f}: cannot render: {e}")
            failed += 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
