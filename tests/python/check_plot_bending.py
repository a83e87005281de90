"""analysis/python/plot_bending.py on a real bending file (ctest label "python").

    /usr/bin/python3 tests/python/check_plot_bending.py <bin dir> <scratch dir> <source dir>

Makes the tiny beam's prepare, jam and bend outputs (tests/python/stage_outputs.py), runs the script
on the bending file for the last and the first frame and checks: exit 0, a PNG that decodes
(signature, chunk CRCs, IHDR size equal to the figure's 9 x 6.5 in at 110 dpi, IEND), pixels that
are not one colour, no temporary file left, and the summary's numbers against the file read here
with h5py (frame and grain counts, largest epsilon and sigma, the frame's step, time, epsilon, sigma
and largest grain speed). Then the errors: a missing file, a file without /observables/sigma (the
jammed state), a frame out of range and a missing output folder each exit 2 with one line naming
the file (or option) and leave no PNG. Exits 77 (skipped) when this Python lacks h5py, numpy or
matplotlib.
"""
import os
import re
import shutil
import subprocess
import sys

try:
    import h5py
    import matplotlib
    import numpy as np
except ImportError as e:
    print(f"PythonPlotBending skipped: {sys.executable} lacks {e.name} "
          "(make deps installs python3-h5py python3-numpy python3-matplotlib)")
    sys.exit(77)
matplotlib.use("Agg")
from matplotlib import image as mpimg  # noqa: E402

sys.dont_write_bytecode = True  # the helper below lives in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from png_file import png_chunks  # noqa: E402
from stage_outputs import TINY_BEAM_STAGES, run_commands, tiny_beam_commands  # noqa: E402

FIG_PIXELS = (round(9.0 * 110), round(6.5 * 110))  # plot_bending.py: figsize (9, 6.5) in, 110 dpi
# The summary prints 9 significant digits: a relative error of at most 5e-9 from rounding.
RTOL = 1e-8
EPSILON_MAX = 0.002  # tests/fuzz/tiny_beam.toml, bend.epsilon_max
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


SUMMARY = re.compile(
    r"^plot_bending: (?P<file>\S+): (?P<frames>\d+) frames, (?P<grains>\d+) grains, "
    r"epsilon max (?P<eps_max>\S+), sigma max (?P<sigma_max>\S+) Pa; frame (?P<frame>\d+) "
    r"\(step (?P<step>\d+), t = (?P<time>\S+) s\): epsilon = (?P<eps>\S+), "
    r"sigma = (?P<sigma>\S+) Pa, max grain speed (?P<vmax>\S+) m/s -> (?P<out>\S+)$")


def expected(h5, frame):
    with h5py.File(h5, "r") as f:
        g = f["/particles/grains"]
        steps = g["position/step"][()]
        k = frame % len(steps)
        obs_steps = f["/observables/sigma/step"][()]
        row = int(np.nonzero(obs_steps == steps[k])[0][0])
        return {"frames": len(steps), "grains": g["id"].shape[0],
                "eps_max": float(f["/observables/epsilon/value"][()].max()),
                "sigma_max": float(f["/observables/sigma/value"][()].max()),
                "frame": k, "step": int(steps[k]), "time": float(g["position/time"][k]),
                "eps": float(f["/observables/epsilon/value"][row]),
                "sigma": float(f["/observables/sigma/value"][row]),
                "vmax": float(np.linalg.norm(g["velocity/value"][k], axis=1).max())}


def run_script(script, args):
    r = subprocess.run([sys.executable, script] + args, capture_output=True, text=True)
    return r.returncode, r.stdout, r.stderr


def check_plot(script, h5, png, frame):
    tag = f"--frame {frame}"
    frame_args = ["--frame", str(frame)] if frame != -1 else []  # -1: the default
    code, out, err = run_script(script, ["--in", h5, "--out", png] + frame_args)
    check(code == 0, f"{tag}: exit {code}: {err.strip()}")
    print(out.strip())
    if code != 0:
        return
    lines = out.strip().splitlines()
    check(len(lines) == 1, f"{tag}: {len(lines)} lines of output, want 1")
    m = SUMMARY.match(lines[-1])
    check(m is not None, f"{tag}: summary not in the documented form: {lines[-1]}")
    if m is None:
        return
    want = expected(h5, frame)
    for key in ("frames", "grains", "frame", "step"):
        check(int(m[key]) == want[key], f"{tag}: {key} {m[key]}, the file has {want[key]}")
    for key in ("eps_max", "sigma_max", "time", "eps", "sigma", "vmax"):
        got = float(m[key])
        check(np.isclose(got, want[key], rtol=RTOL, atol=0),
              f"{tag}: {key} {got!r}, the file has {want[key]!r}")
    check(m["out"] == png, f"{tag}: summary names {m['out']}, want {png}")
    info = png_chunks(png)
    check(not isinstance(info, str), f"{tag}: {png}: {info}")
    if isinstance(info, str):
        return
    w, h, chunks = info
    check((w, h) == FIG_PIXELS, f"{tag}: {png} is {w} x {h} pixels, want {FIG_PIXELS}")
    check("IDAT" in chunks, f"{tag}: {png} has no image data")
    pixels = mpimg.imread(png)
    check(pixels.shape[:2] == (h, w), f"{tag}: decoded shape {pixels.shape}")
    # A drawn figure: many colours (the viridis speed scale, the curve) and a white background
    # that does not cover everything.
    rgb = (pixels[..., :3] * 255).round().astype(np.uint8).reshape(-1, 3)
    colours = len(np.unique(rgb, axis=0))
    non_white = float((rgb < 250).any(axis=1).mean())
    check(colours >= 64, f"{tag}: {png} has {colours} colours")
    check(0.05 < non_white < 0.9, f"{tag}: {png} has {non_white:.3f} of its pixels not white")
    print(f"{tag}: {w} x {h} pixels, {os.path.getsize(png)} bytes, {colours} colours, "
          f"{non_white:.2f} not white")
    return want


def check_error(script, tag, args, names, png):
    if os.path.exists(png):
        os.remove(png)
    code, out, err = run_script(script, args)
    lines = err.strip().splitlines()
    check(code == 2, f"{tag}: exit {code}, want 2 ({err.strip()})")
    check(len(lines) == 1 and lines[0].startswith("plot_bending: ") and names in lines[0],
          f"{tag}: error {lines}, want one line naming {names}")
    check(out == "", f"{tag}: printed {out!r}")
    check(not os.path.exists(png), f"{tag}: left {png}")
    print(f"{tag}: exit {code}: {lines[0] if lines else ''}")


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    bin_dir, work, src = (os.path.abspath(a) for a in sys.argv[1:])
    script = os.path.join(src, "analysis", "python", "plot_bending.py")
    if os.path.isdir(work):
        shutil.rmtree(work)
    os.makedirs(work)
    out = {k: os.path.join(work, k + ".h5") for k in TINY_BEAM_STAGES}
    run_commands(tiny_beam_commands(bin_dir, src, out))
    h5, png = out["bending"], os.path.join(work, "bending.png")

    last = check_plot(script, h5, png, -1)
    first = check_plot(script, h5, png, 0)
    if last and first:
        check(last["frames"] >= 3, f"{last['frames']} frames, want a curve")
        # The bend stops at epsilon >= bend.epsilon_max (0.002 in tiny_beam.toml); its first frame
        # has epsilon = 0 to round-off (docs/stages.md).
        check(last["eps"] >= EPSILON_MAX, f"last frame epsilon {last['eps']} < {EPSILON_MAX}")
        check(abs(first["eps"]) < 1e-6 * EPSILON_MAX, f"first frame epsilon {first['eps']}, want 0")
        check(first["step"] < last["step"], "frame 0 precedes the last frame")
    leftovers = [n for n in os.listdir(work) if ".tmp." in n]
    check(not leftovers, f"temporary files left: {leftovers}")

    bad = os.path.join(work, "bad.png")
    missing = os.path.join(work, "missing.h5")
    check_error(script, "missing file", ["--in", missing, "--out", bad], missing, bad)
    check_error(script, "no /observables/sigma", ["--in", out["jammed"], "--out", bad],
                out["jammed"] + ": no /observables/sigma", bad)
    n = last["frames"] if last else 0
    check_error(script, "frame out of range", ["--in", h5, "--out", bad, "--frame", str(n)],
                f"--frame {n}: {h5} has frames 0 .. {n - 1}", bad)
    nodir = os.path.join(work, "no-such-folder", "x.png")
    check_error(script, "missing output folder", ["--in", h5, "--out", nodir], nodir, nodir)
    if failures:
        sys.exit(f"{len(failures)} check(s) failed")
    print("plot_bending.py: figure and summary match the file; errors are one line")


if __name__ == "__main__":
    main()
