"""Renders one frame of a granbeam output in ParaView, as ParaView opens it: the XDMF sidecar
(<file>.h5.xdmf) read by the reader ParaView picks for it (OpenDataFile: the XDMF 3 reader).

    pvpython --force-offscreen-rendering analysis/python/render_frame.py --in bending.h5 \\
        --out frame.png [--frame N] [--size 1600x900]

The grains are spheres of their radius (a Glyph filter on the vertex cells) coloured by speed
|velocity|, the membrane a translucent surface; the camera looks at the beam's front (-y) from
slightly above and to the side. --frame counts from 0 (negative: from the end; default -1, the
last). Needs an X display: without one run it under
`xvfb-run -a -s "-screen 0 1280x1024x24 -noreset"` (make render does; -noreset, because ParaView
opens the display again right after closing its first connection and a resetting Xvfb refuses
it). Prints one line: the frame, its time, the grain and membrane counts and the speed range.
The PNG is written to <out>.tmp.<pid>.png and renamed. Exit codes: 0 done, 1 a failed write,
2 bad input (a missing file or sidecar, a frame out of range, an unusable --out); errors are one
line.
"""
import argparse
import os
import sys

PROG = "render_frame"


def fail(message, code=2):
    print(f"{PROG}: {message}", file=sys.stderr)
    sys.exit(code)


def parse_args():
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    ap.add_argument("--in", dest="path_in", required=True, metavar="FILE.h5",
                    help="a granbeam output with its sidecar FILE.h5.xdmf")
    ap.add_argument("--out", dest="path_out", required=True, metavar="FIG.png")
    ap.add_argument("--frame", type=int, default=-1,
                    help="frame, from 0 (negative: from the end; default -1, the last)")
    ap.add_argument("--size", default="1600x900", help="image size in pixels, WxH")
    a = ap.parse_args()
    try:
        w, h = (int(v) for v in a.size.lower().split("x"))
        if not (16 <= w <= 8192 and 16 <= h <= 8192):
            raise ValueError
    except ValueError:
        fail(f"--size {a.size}: not WxH with 16 .. 8192 pixels each")
    a.size = [w, h]
    return a


def check_paths(a):
    if not os.path.exists(a.path_in):
        fail(f"{a.path_in}: no such file")
    if not os.path.isfile(a.path_in):
        fail(f"{a.path_in}: not a regular file")
    sidecar = os.path.abspath(a.path_in + ".xdmf")
    if not os.path.isfile(sidecar):
        fail(f"{a.path_in}: no sidecar {a.path_in}.xdmf (granbeam writes one next to every output)")
    folder = os.path.dirname(a.path_out) or "."
    if not os.path.basename(a.path_out):
        fail(f"--out '{a.path_out}': not a file name")
    if not os.path.isdir(folder):
        fail(f"--out {a.path_out}: output folder '{folder}' does not exist")
    if not os.access(folder, os.W_OK):
        fail(f"--out {a.path_out}: output folder '{folder}' is not writable")
    if os.path.exists(a.path_out) and not os.path.isfile(a.path_out):
        fail(f"--out {a.path_out}: exists and is not a regular file")
    return sidecar


def fit_camera(view, sources, t):
    """An orthographic view of the front (-y), from a little above and to the side, whose scale
    fits the bounding box of the sources' data (with a margin) into the image."""
    import math

    lo, hi = [math.inf] * 3, [-math.inf] * 3
    for src in sources:
        src.UpdatePipeline(t)
        b = src.GetDataInformation().GetBounds()
        lo = [min(lo[i], b[2 * i]) for i in range(3)]
        hi = [max(hi[i], b[2 * i + 1]) for i in range(3)]
    centre = [(lo[i] + hi[i]) / 2 for i in range(3)]
    direction = [0.3, -1.0, 0.35]  # from the centre towards the camera
    norm = math.sqrt(sum(d * d for d in direction))
    back = [d / norm for d in direction]
    up = [0.0, 0.0, 1.0]
    dot = sum(u * w for u, w in zip(up, back))
    up = [u - dot * w for u, w in zip(up, back)]
    norm = math.sqrt(sum(u * u for u in up))
    up = [u / norm for u in up]
    right = [up[1] * back[2] - up[2] * back[1], up[2] * back[0] - up[0] * back[2],
             up[0] * back[1] - up[1] * back[0]]
    corners = [[(lo, hi)[(c >> i) & 1][i] - centre[i] for i in range(3)] for c in range(8)]
    width = max(sum(p * r for p, r in zip(c, right)) for c in corners) * 2
    height = max(sum(p * u for p, u in zip(c, up)) for c in corners) * 2
    w, h = view.ViewSize
    extent = max(width, height, 1e-12)
    view.CameraParallelProjection = 1
    view.CameraFocalPoint = centre
    view.CameraPosition = [centre[i] + 10 * extent * back[i] for i in range(3)]
    view.CameraViewUp = up
    # The scalar bar takes the right edge of the image: fit the beam into 80% of its width.
    view.CameraParallelScale = 0.5 * max(height * 1.15, width / (0.8 * w / h))


def main():
    a = parse_args()
    # An absolute path: given a bare file name the XDMF 3 reader looks for the HDF5 file under a
    # wrong name (docs/checkpoint-format.md, "Sidecar for ParaView").
    sidecar = check_paths(a)

    from paraview.simple import (Calculator, ColorBy, ExtractCellsByType, GetActiveViewOrCreate,
                                 GetColorTransferFunction, GetScalarBar, Glyph, OpenDataFile,
                                 Render, SaveScreenshot, Show, Text)

    reader = OpenDataFile(sidecar)
    if reader is None:
        fail(f"{sidecar}: ParaView cannot open it")
    tv = reader.TimestepValues
    times = list(tv) if isinstance(tv, (list, tuple)) or hasattr(tv, "__len__") else [float(tv)]
    if not times:
        fail(f"{sidecar}: no time steps")
    if not -len(times) <= a.frame < len(times):
        fail(f"--frame {a.frame}: {a.path_in} has frames 0 .. {len(times) - 1}")
    k = a.frame % len(times)
    t = float(times[k])

    # The reader's output holds the grains (vertex cells) and the membrane (triangles) as pieces of
    # one data set; split them by cell type.
    grains = ExtractCellsByType(Input=reader, CellTypes=["Vertex", "Polyvertex"])
    membrane = ExtractCellsByType(Input=reader, CellTypes=["Triangle"])
    speed = Calculator(Input=grains, ResultArrayName="speed", Function="mag(velocity)")
    speed.UpdatePipeline(t)
    membrane.UpdatePipeline(t)
    n_grains = speed.GetDataInformation().GetNumberOfPoints()
    n_vertices = membrane.GetDataInformation().GetNumberOfPoints()
    if n_grains == 0:
        fail(f"{sidecar}: no grains in frame {k}")
    vmin, vmax = speed.PointData["speed"].GetRange()

    # Glyph's sphere has radius 0.5: scale factor 2 makes a sphere of the grain's radius.
    spheres = Glyph(Input=speed, GlyphType="Sphere", ScaleArray=["POINTS", "radius"],
                    ScaleFactor=2.0, GlyphMode="All Points",
                    OrientationArray=["POINTS", "No orientation array"])
    spheres.GlyphType.ThetaResolution = 24
    spheres.GlyphType.PhiResolution = 16

    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = a.size
    view.ViewTime = t
    view.OrientationAxesVisibility = 0
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.Background = [1.0, 1.0, 1.0]

    shown = Show(spheres, view)
    ColorBy(shown, ("POINTS", "speed"))
    lut = GetColorTransferFunction("speed")
    lut.ApplyPreset("Viridis (matplotlib)", True)
    lut.RescaleTransferFunction(vmin, vmax if vmax > vmin else vmin + 1e-12)
    bar = GetScalarBar(lut, view)
    bar.Title, bar.ComponentTitle = "grain speed (m/s)", ""
    bar.TitleColor = bar.LabelColor = [0.0, 0.0, 0.0]
    shown.SetScalarBarVisibility(view, True)
    if n_vertices:
        skin = Show(membrane, view)
        skin.ColorArrayName = ["POINTS", ""]
        skin.DiffuseColor = skin.AmbientColor = [0.62, 0.62, 0.68]
        skin.Opacity = 0.25
    label = Text(Text=f"{os.path.basename(a.path_in)}: frame {k} of {len(times)}, t = {t:.6g} s")
    caption = Show(label, view)
    caption.Color, caption.FontSize = [0.0, 0.0, 0.0], 14
    caption.WindowLocation = "Upper Left Corner"

    Render(view)  # the first render resets the camera: place it afterwards
    fit_camera(view, [spheres] + ([membrane] if n_vertices else []), t)
    Render(view)

    tmp = f"{a.path_out}.tmp.{os.getpid()}.png"
    try:
        SaveScreenshot(tmp, view, ImageResolution=a.size)
        if not os.path.isfile(tmp) or os.path.getsize(tmp) == 0:
            raise OSError("ParaView wrote no image")
        os.replace(tmp, a.path_out)
    except OSError as e:
        if os.path.exists(tmp):
            os.remove(tmp)
        fail(f"cannot write {a.path_out}: {e.strerror or e}", 1)
    print(f"{PROG}: {a.path_in}: frame {k} of {len(times)} (t = {t:.9g} s), {n_grains} grains, "
          f"{n_vertices} membrane vertices, speed {vmin:.6g} .. {vmax:.6g} m/s -> {a.path_out}")


if __name__ == "__main__":
    main()
