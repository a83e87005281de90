#!/usr/bin/python3
"""Plots a granbeam-bend output: sigma(epsilon) and a side view (x-z) of one frame.

    /usr/bin/python3 analysis/python/plot_bending.py --in bending.h5 --out fig.png [--frame N]

The side view draws every grain as a circle of its radius coloured by its speed, the membrane's
vertices (fixed ones, the supports, in black) and the rods at that frame; the stress-strain panel
marks the frame. --frame counts from 0 (negative: from the end, -1 the last frame, the default).
Prints one line: the file's frame and grain counts, its largest epsilon and sigma, and the frame's
step, time, epsilon, sigma and largest grain speed. The PNG is written to <out>.tmp.<pid> and
renamed.
Exit codes: 0 done, 1 a missing Python package or a failed write, 2 bad input (a missing file, a
file without /observables/sigma, a frame out of range, an unusable --out); errors are one line.

Needs h5py, numpy and matplotlib (Debian: python3-h5py python3-numpy python3-matplotlib, which
make deps installs). How the file is laid out: docs/outputs.md.
"""
import argparse
import importlib.util
import os
import sys

PROG = "plot_bending"


class BadInput(Exception):
    """Bad input: exit 2 with the message."""


def text(value):
    """A string attribute or dataset element as str: h5py returns fixed-length strings (the text
    datasets, and the attributes of files written before they became variable-length) as bytes,
    variable-length ones as str."""
    return value.decode() if isinstance(value, bytes) else str(value)


def check_output(path_in, path_out):
    folder = os.path.dirname(path_out) or "."
    if not path_out or os.path.basename(path_out) == "":
        raise BadInput(f"--out '{path_out}': not a file name")
    if not os.path.isdir(folder):
        raise BadInput(f"--out {path_out}: output folder '{folder}' does not exist")
    if not os.access(folder, os.W_OK):
        raise BadInput(f"--out {path_out}: output folder '{folder}' is not writable")
    if os.path.exists(path_out) and not os.path.isfile(path_out):
        raise BadInput(f"--out {path_out}: exists and is not a regular file")
    if os.path.exists(path_in) and os.path.realpath(path_in) == os.path.realpath(path_out):
        raise BadInput(f"--out {path_out}: is the input file")


def read_frame(path, frame):
    """The stress-strain curve and what the side view of one frame needs, as numpy arrays."""
    import h5py
    import numpy as np

    if not os.path.exists(path):
        raise BadInput(f"{path}: no such file")
    if not os.path.isfile(path):
        raise BadInput(f"{path}: not a regular file")
    if not h5py.is_hdf5(path):
        raise BadInput(f"{path}: not an HDF5 file")
    name = ""
    try:
        with h5py.File(path, "r") as f:
            for name in ("/observables/sigma", "/observables/epsilon",
                         "/particles/grains/position"):
                if name not in f:
                    raise BadInput(f"{path}: no {name} (not a granbeam-bend output)")
            name = "/particles/grains/position/step"
            steps = f[name][()]
            n_frames = len(steps)
            if n_frames == 0:
                raise BadInput(f"{path}: no frames in /particles/grains/position")
            if not -n_frames <= frame < n_frames:
                raise BadInput(f"--frame {frame}: {path} has frames 0 .. {n_frames - 1}")
            k = frame % n_frames
            d = {"frames": n_frames, "frame": k, "step": int(steps[k])}
            name = "/particles/grains/position/time"
            d["time"] = float(f[name][k])
            curve = {}
            for q in ("sigma", "epsilon", "loading_direction"):
                name = f"/observables/{q}"
                if name in f:
                    curve[q] = (f[name + "/step"][()], f[name + "/value"][()])
            if not np.array_equal(curve["sigma"][0], curve["epsilon"][0]):
                raise BadInput(f"{path}: /observables/sigma and /observables/epsilon have "
                               "different steps")
            d["obs_step"] = curve["sigma"][0]
            d["sigma"], d["epsilon"] = curve["sigma"][1], curve["epsilon"][1]
            if len(d["sigma"]) == 0:
                raise BadInput(f"{path}: /observables/sigma is empty")
            direction = curve.get("loading_direction")
            d["unloading"] = (direction[1] < 0 if direction is not None and
                              np.array_equal(direction[0], d["obs_step"]) else
                              np.zeros(len(d["sigma"]), dtype=bool))
            g = f["/particles/grains"]
            name = "/particles/grains/position/value"
            d["position"] = g["position/value"][k]
            name = "/particles/grains/velocity/value"
            d["velocity"] = g["velocity/value"][k]
            name = "/particles/grains/radius"
            # Static [N], or per frame {step, time, value [F][N]} while radii change (growth).
            per_frame = isinstance(g["radius"], h5py.Group)
            d["radius"] = g["radius/value"][k] if per_frame else g["radius"][()]
            d["membrane"] = d["fixed"] = None
            if "/particles/membrane" in f:
                name = "/particles/membrane/position/value"
                d["membrane"] = f[name][k]
                name = "/particles/membrane/fixed"
                d["fixed"] = f[name][()].astype(bool)
            name = "/parameters/config_toml"
            d["rods"] = rods(f, d["step"])
    except BadInput:
        raise
    except (OSError, KeyError, ValueError, IndexError) as e:
        raise BadInput(f"{path}: cannot read {name or 'the file'}: {e}")
    return d


def rods(f, step):
    """(label, x, z, radius) of every cylinder wall at the frame's step: the position observable of
    its label and the radius from the stored scene (/parameters/config_toml)."""
    try:
        import tomllib
    except ImportError:  # Python < 3.11: draw no rods
        return []
    if "/observables/walls" not in f or "/parameters/config_toml" not in f:
        return []
    scene = tomllib.loads(text(f["/parameters/config_toml"][0]))
    out = []
    for wall in scene.get("walls", {}).get("cylinder", []):
        label = wall.get("label", "")
        obs = f"/observables/walls/{label}/position"
        if label and obs in f:
            rows = (f[obs + "/step"][()] == step).nonzero()[0]
            if len(rows):
                p = f[obs + "/value"][rows[0]]
                out.append((label, float(p[0]), float(p[2]), float(wall["radius"])))
    return out


def plot(d, path_in, path_out):
    import matplotlib
    matplotlib.use("Agg")
    import numpy as np
    from matplotlib.collections import EllipseCollection
    from matplotlib.figure import Figure
    from matplotlib.patches import Circle

    row = np.nonzero(d["obs_step"] == d["step"])[0]
    frame_eps, frame_sigma = float("nan"), float("nan")
    if len(row):
        frame_eps, frame_sigma = float(d["epsilon"][row[0]]), float(d["sigma"][row[0]])
    speed = np.linalg.norm(d["velocity"], axis=1)

    fig = Figure(figsize=(9.0, 6.5), dpi=110, layout="constrained")
    side, curve = fig.subplots(2, 1, gridspec_kw={"height_ratios": [1.0, 1.3]})

    mm = 1e3
    x, z, r = d["position"][:, 0] * mm, d["position"][:, 2] * mm, d["radius"] * mm
    grains = EllipseCollection(2 * r, 2 * r, np.zeros_like(r), units="xy",
                               offsets=np.column_stack([x, z]), offset_transform=side.transData,
                               cmap="viridis", edgecolors="none", zorder=2)
    grains.set_array(speed * mm)
    side.add_collection(grains)
    fig.colorbar(grains, ax=side, label="grain speed (mm/s)", shrink=0.9)
    lo, hi = [x.min() - r.max(), z.min() - r.max()], [x.max() + r.max(), z.max() + r.max()]
    if d["membrane"] is not None:
        m, fixed = d["membrane"] * mm, d["fixed"]
        # Beneath the grains: the membrane's side faces project onto them in this view.
        side.plot(m[~fixed, 0], m[~fixed, 2], ",", color="0.6", zorder=1)
        if fixed.any():
            side.plot(m[fixed, 0], m[fixed, 2], ".", color="black", markersize=2, zorder=3)
        lo, hi = np.minimum(lo, m[:, [0, 2]].min(axis=0)), np.maximum(hi, m[:, [0, 2]].max(axis=0))
    for _, rx, rz, rr in d["rods"]:
        side.add_patch(Circle((rx * mm, rz * mm), rr * mm, facecolor="0.85", edgecolor="0.3",
                              zorder=3))
        lo = np.minimum(lo, [rx * mm - rr * mm, rz * mm - rr * mm])
        hi = np.maximum(hi, [rx * mm + rr * mm, rz * mm + rr * mm])
    pad = 0.02 * (hi[0] - lo[0])
    side.set_xlim(lo[0] - pad, hi[0] + pad)
    side.set_ylim(lo[1] - pad, hi[1] + pad)
    side.set_aspect("equal")
    side.set_xlabel("x (mm)")
    side.set_ylabel("z (mm)")
    fig.suptitle(path_in, fontsize=9)
    side.set_title(f"side view (x-z): frame {d['frame']} of {d['frames']}, step {d['step']}, "
                   f"t = {d['time']:.6g} s; grey: membrane, black: fixed vertices, rods",
                   fontsize=8)

    eps, sig, unload = d["epsilon"], d["sigma"] / 1e3, d["unloading"]
    curve.plot(eps, sig, "-", color="tab:blue", lw=1.2, label="sigma(epsilon)")
    if unload.any():
        curve.plot(np.where(unload, eps, np.nan), np.where(unload, sig, np.nan), "-",
                   color="tab:orange", lw=1.2, label="unloading")
    curve.plot([frame_eps], [frame_sigma / 1e3], "o", color="tab:red", label=f"frame {d['frame']}")
    curve.set_xlabel("epsilon")
    curve.set_ylabel("sigma (kPa)")
    curve.grid(alpha=0.3)
    curve.legend(fontsize=8, loc="upper left")

    tmp = f"{path_out}.tmp.{os.getpid()}"
    try:
        fig.savefig(tmp, format="png")
        os.replace(tmp, path_out)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise
    return frame_eps, frame_sigma, float(speed.max())


def main(argv=None):
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    ap.add_argument("--in", dest="path_in", required=True, metavar="BENDING.h5",
                    help="a granbeam-bend output")
    ap.add_argument("--out", dest="path_out", required=True, metavar="FIG.png",
                    help="the PNG to write")
    ap.add_argument("--frame", type=int, default=-1,
                    help="frame of the side view, from 0 (negative: from the end; default -1, "
                    "the last)")
    a = ap.parse_args(argv)
    missing = [m for m in ("h5py", "numpy", "matplotlib") if importlib.util.find_spec(m) is None]
    if missing:
        print(f"{PROG}: {sys.executable} lacks {' and '.join(missing)} (Debian: apt-get install "
              "python3-h5py python3-numpy python3-matplotlib, or make deps)", file=sys.stderr)
        return 1
    try:
        check_output(a.path_in, a.path_out)
        d = read_frame(a.path_in, a.frame)
    except BadInput as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 2
    try:
        eps, sigma, vmax = plot(d, a.path_in, a.path_out)
    except OSError as e:
        print(f"{PROG}: cannot write {a.path_out}: {e.strerror or e}", file=sys.stderr)
        return 1
    print(f"{PROG}: {a.path_in}: {d['frames']} frames, {len(d['radius'])} grains, "
          f"epsilon max {float(d['epsilon'].max()):.9g}, "
          f"sigma max {float(d['sigma'].max()):.9g} Pa; "
          f"frame {d['frame']} (step {d['step']}, t = {d['time']:.9g} s): epsilon = {eps:.9g}, "
          f"sigma = {sigma:.9g} Pa, max grain speed {vmax:.9g} m/s -> {a.path_out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
