"""Opens the XDMF sidecars of small granbeam outputs in ParaView and checks them against the HDF5.

Run by pvpython (ctest label "paraview"):
    pvpython tests/paraview/check_sidecars.py <bin dir> <scratch dir> <source dir>
Makes a granbeam-run output with forces, a membrane scene and the tiny beam's prepare, jam and bend
outputs (tests/python/stage_outputs.py), then opens every sidecar with the reader ParaView picks for
.xdmf (OpenDataFile: the XDMF 3 reader) and with the legacy "XDMF Reader", and checks for the first,
a middle and the last frame: the time values, point and cell counts, cell types (vertex cells for
the grains, triangles for the membrane), the array names, and positions and velocities equal to the
HDF5 frame (read by h5py). Then renders a frame of the bending file with
analysis/python/render_frame.py (under xvfb-run) and checks its summary (frame, counts, the speed
range against the HDF5) and its PNG (size, whole, not one colour).
"""
import os
import re
import shutil
import subprocess
import sys
import time

import h5py
import numpy as np
from paraview import servermanager
from paraview.simple import Delete, OpenDataFile, XDMFReader
from vtkmodules.util.numpy_support import vtk_to_numpy

sys.dont_write_bytecode = True  # the helper below lives in the source tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
from png_file import png_chunks  # noqa: E402
from stage_outputs import TINY_BEAM_STAGES, run_commands, tiny_beam_commands  # noqa: E402

RENDER = re.compile(r"^render_frame: (?P<file>\S+): frame (?P<frame>\d+) of (?P<frames>\d+) "
                    r"\(t = (?P<time>\S+) s\), (?P<grains>\d+) grains, (?P<vertices>\d+) membrane "
                    r"vertices, speed (?P<vmin>\S+) \.\. (?P<vmax>\S+) m/s -> (?P<out>\S+)$")

VTK_VERTEX, VTK_POLY_VERTEX, VTK_TRIANGLE = 1, 2, 5
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def make_outputs(bin_dir, work, src):
    if os.path.isdir(work):
        shutil.rmtree(work)
    os.makedirs(work)
    run = os.path.join(bin_dir, "granbeam-run")
    scenes = os.path.join(src, "experiments", "validation")
    out = {k: os.path.join(work, k + ".h5") for k in ("run", "membrane") + TINY_BEAM_STAGES}
    run_commands([
        [run, "--config", os.path.join(scenes, "settling_column.toml"), "--out", out["run"],
         "--set", "run.duration=2e-4", "--set", "run.output_interval=5e-5",
         "--set", "run.output_forces=true"],
        [run, "--config", os.path.join(scenes, "membrane_jamming.toml"), "--out", out["membrane"],
         "--set", "run.duration=2e-4", "--set", "run.output_interval=1e-4"],
    ] + tiny_beam_commands(bin_dir, src, out))
    return out


def leaves(d):
    """The data sets of a reader's output in order (a multiblock's blocks, or the data set)."""
    if not d.IsA("vtkCompositeDataSet"):
        return [d]
    out = []
    it = d.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        out.append(it.GetCurrentDataObject())
        it.GoToNextItem()
    return out


def arrays(ds):
    pd = ds.GetPointData()
    return {pd.GetArrayName(i): vtk_to_numpy(pd.GetArray(i)) for i in range(pd.GetNumberOfArrays())}


def check_grid(tag, ds, n_points, n_cells, cell_types, names, frame):
    check(ds is not None, f"{tag}: block present")
    if ds is None:
        return
    check(ds.GetNumberOfPoints() == n_points, f"{tag}: {ds.GetNumberOfPoints()} points, want {n_points}")
    check(ds.GetNumberOfCells() == n_cells, f"{tag}: {ds.GetNumberOfCells()} cells, want {n_cells}")
    types = {ds.GetCellType(i) for i in range(ds.GetNumberOfCells())}
    check(types <= cell_types and types, f"{tag}: cell types {types}, want {cell_types}")
    if VTK_POLY_VERTEX in cell_types:
        sizes = {ds.GetCell(i).GetNumberOfPoints() for i in range(ds.GetNumberOfCells())}
        check(sizes == {1}, f"{tag}: points per vertex cell {sizes}, want 1")
    a = arrays(ds)
    check(set(names) <= set(a), f"{tag}: arrays {sorted(a)}, want {sorted(names)}")
    if ds.GetNumberOfPoints() == n_points:
        pos = vtk_to_numpy(ds.GetPoints().GetData())
        check(np.array_equal(pos, frame["position"]), f"{tag}: positions differ from the HDF5 frame")
        for k, v in frame.items():
            if k != "position" and k in a:
                check(np.array_equal(a[k].reshape(v.shape), v), f"{tag}: {k} differs from the HDF5")


def check_sidecar(h5):
    with h5py.File(h5, "r") as f:
        g = f["/particles/grains"]
        times = g["position/time"][()]
        n = g["id"].shape[0]
        forces = "force" in g
        names = ["radius", "velocity", "angular_velocity", "species", "id"] + (
            ["force", "torque"] if forces else [])
        membrane = "/particles/membrane" in f
        frames = sorted({0, len(times) // 2, len(times) - 1})
        grain_frames, membrane_frames = {}, {}
        for k in frames:
            gf = {"position": g["position/value"][k], "velocity": g["velocity/value"][k],
                  "angular_velocity": g["angular_velocity/value"][k], "id": g["id"][()],
                  "species": g["species"][()]}
            gf["radius"] = g["radius/value"][k] if "value" in g["radius"] else g["radius"][()]
            if forces:
                gf["force"] = g["force/value"][k]
            grain_frames[k] = gf
            if membrane:
                m = f["/particles/membrane"]
                membrane_frames[k] = {"position": m["position/value"][k],
                                      "velocity": m["velocity/value"][k]}
        nv = f["/particles/membrane/mass"].shape[0] if membrane else 0
        nt = f["/particles/membrane/triangles"].shape[0] if membrane else 0
    name = os.path.basename(h5)
    print(f"{name}: {n} grains, {len(times)} frames" +
          (f", membrane {nv} vertices {nt} triangles" if membrane else "") +
          (", forces" if forces else ""))
    for label, open_reader in (("default", OpenDataFile), ("legacy", None)):
        path = os.path.abspath(h5 + ".xdmf")
        r = OpenDataFile(path) if open_reader else XDMFReader(FileNames=[path])
        tag = f"{name} [{label} {r.GetXMLName()}]"
        if label == "default":
            check(r.GetXMLName() == "Xdmf3ReaderS", f"{tag}: default reader")
        tv = list(r.TimestepValues) if len(times) > 1 else [float(r.TimestepValues)]
        check(np.allclose(tv, times, rtol=1e-14, atol=0), f"{tag}: time values {tv}, want {list(times)}")
        for k in frames:
            r.UpdatePipeline(float(times[k]))
            blocks = leaves(servermanager.Fetch(r))
            check(len(blocks) == (2 if membrane else 1), f"{tag}: {len(blocks)} blocks")
            check_grid(f"{tag} frame {k} grains", blocks[0] if blocks else None, n, n,
                       {VTK_VERTEX, VTK_POLY_VERTEX}, names, grain_frames[k])
            if membrane:
                check_grid(f"{tag} frame {k} membrane", blocks[1] if len(blocks) > 1 else None,
                           nv, nt, {VTK_TRIANGLE}, ["velocity"], membrane_frames[k])
        Delete(r)


def check_render(src, h5, work):
    """render_frame.py on frame 10 of a bending file, as make render runs it."""
    xvfb, pvpython = shutil.which("xvfb-run"), shutil.which("pvpython")
    if xvfb is None or pvpython is None:
        check(False, "render_frame.py: needs xvfb-run and pvpython on PATH (make deps-viz)")
        return
    png, frame = os.path.join(work, "render.png"), 10
    script = os.path.join(src, "analysis", "python", "render_frame.py")
    cmd = [xvfb, "-a", "-s", "-screen 0 1280x1024x24 -noreset", pvpython,
           "--force-offscreen-rendering", script, "--in", h5, "--out", png, "--frame", str(frame),
           "--size", "800x450"]
    t0 = time.time()
    r = subprocess.run(cmd, capture_output=True, text=True)
    lines = r.stdout.strip().splitlines()
    m = RENDER.match(lines[-1]) if lines else None
    check(r.returncode == 0 and m is not None,
          f"render_frame.py: exit {r.returncode}, output {r.stdout.strip()!r} "
          f"{r.stderr.strip()[-300:]!r}")
    if m is None:
        return
    print(lines[-1], f"({time.time() - t0:.1f} s)")
    with h5py.File(h5, "r") as f:
        speed = np.linalg.norm(f["/particles/grains/velocity/value"][frame], axis=1)
        want = {"frame": frame, "frames": f["/particles/grains/position/step"].shape[0],
                "grains": f["/particles/grains/id"].shape[0],
                "vertices": f["/particles/membrane/mass"].shape[0]}
        t = float(f["/particles/grains/position/time"][frame])
    for key, value in want.items():
        check(int(m[key]) == value, f"render_frame.py: {key} {m[key]}, the file has {value}")
    # The summary prints the speeds with 6 significant digits and the time with 9.
    check(np.isclose(float(m["time"]), t, rtol=1e-8, atol=0),
          f"render_frame.py: time {m['time']}, want {t}")
    for key, value in (("vmin", speed.min()), ("vmax", speed.max())):
        check(np.isclose(float(m[key]), value, rtol=1e-5, atol=0),
              f"render_frame.py: {key} {m[key]}, |velocity| of the frame gives {value:.9g}")
    info = png_chunks(png)
    check(not isinstance(info, str) and info[:2] == (800, 450), f"render_frame.py: {png}: {info}")
    from vtkmodules.vtkIOImage import vtkPNGReader
    reader = vtkPNGReader()
    reader.SetFileName(png)
    reader.Update()
    image = reader.GetOutput()
    rgb = vtk_to_numpy(image.GetPointData().GetScalars())[:, :3]
    colours = len(np.unique(rgb, axis=0))
    drawn = float((rgb < 250).any(axis=1).mean())
    check(colours >= 64 and 0.1 < drawn < 0.95,
          f"render_frame.py: {colours} colours, {drawn:.3f} of the pixels not white")
    leftovers = [n for n in os.listdir(work) if ".tmp." in n]
    check(not leftovers, f"render_frame.py: temporary files left: {leftovers}")


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    bin_dir, work, src = (os.path.abspath(a) for a in sys.argv[1:])
    t0 = time.time()
    outputs = make_outputs(bin_dir, work, src)
    t1 = time.time()
    for h5 in outputs.values():
        check_sidecar(h5)
    print(f"outputs {t1 - t0:.1f} s, ParaView checks {time.time() - t1:.1f} s")
    check_render(src, outputs["bending"], work)
    if failures:
        sys.exit(f"{len(failures)} check(s) failed")
    print("all sidecars open in both readers; render_frame.py renders the bend")


if __name__ == "__main__":
    main()
