#!/usr/bin/env python3
"""Fraction of grain contacts at >= 0.95 of their Coulomb limit in each contact snapshot of a
bending file (complete or a periodic checkpoint): the contacts a bend at mu_p = mu_init starts
with sliding. Usage: coulomb_at_start.py bending[.interrupted].h5 ... (h5py, numpy)."""
import sys

import h5py
import numpy as np

for path in sys.argv[1:]:
    with h5py.File(path, "r") as f:
        g = f["/contacts/grains"]
        offset, ratio = g["offset"][:], g["coulomb_ratio"][:]
        for k in range(len(offset) - 1):
            r = ratio[offset[k]:offset[k + 1]]
            print(f"{path}: epsilon {g['epsilon'][k]:.5f} sigma {g['sigma'][k] / 1e3:.1f} kPa: "
                  f"{len(r)} contacts, {np.mean(r >= 0.95):.4f} at >= 0.95 of the limit")
