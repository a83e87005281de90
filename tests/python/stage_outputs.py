"""Small granbeam outputs for the tests that open them with other tools (ctest labels paraview
and python): the fuzz suite's tiny beam (tests/fuzz/tiny_beam.toml, 36 grains) through prepare,
jam and bend takes a few CPU seconds, so these tests make their own files instead of waiting for a
larger beam.

    commands = tiny_beam_commands(bin_dir, src, outputs)   # outputs: {"packing": path, ...}
    run_commands(commands)                                  # exits naming the failed command
"""
import os
import subprocess
import sys
import time

TINY_BEAM_STAGES = ("packing", "jammed", "bending")


def tiny_beam_commands(bin_dir, src, out):
    """prepare -> out["packing"], jam -> out["jammed"], bend -> out["bending"] on the tiny beam."""
    beam = os.path.join(src, "tests", "fuzz", "tiny_beam.toml")
    return [
        [os.path.join(bin_dir, "granbeam-prepare"), "--config", beam, "--out", out["packing"]],
        [os.path.join(bin_dir, "granbeam-jam"), "--config", beam, "--in", out["packing"],
         "--out", out["jammed"]],
        [os.path.join(bin_dir, "granbeam-bend"), "--config", beam, "--in", out["jammed"],
         "--out", out["bending"]],
    ]


def run_commands(commands):
    """Runs granbeam commands in order on one thread, printing each one's wall time; exits with the
    command and its output when one fails."""
    env = dict(os.environ, OMP_NUM_THREADS="1")
    for c in commands:
        t0 = time.time()
        r = subprocess.run(c + ["--log-level", "warn"], env=env, capture_output=True, text=True)
        print(f"{os.path.basename(c[0])} -> {os.path.basename(c[c.index('--out') + 1])}: "
              f"{time.time() - t0:.1f} s", flush=True)
        if r.returncode != 0:
            sys.exit(f"{' '.join(c)} failed ({r.returncode}):\n{r.stdout}{r.stderr}")
