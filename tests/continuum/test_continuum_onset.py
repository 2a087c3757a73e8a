#!/usr/bin/python3
"""tools/continuum_onset.py on synthetic scans with known answers: a growing lambda = 21 sigma mode is a
pattern, a decaying one is flat, and a layer decayed to round-off (<psi^2> ~ 1e-29) is flat even when
the last bits of its mode grow (the rate of noise at round-off once made it a "pattern"); the
--csv summary holds the same states and rates."""
import csv
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
import continuum_onset  # noqa: E402

NX, NY, LX = 21, 3, 42.0


def write_run(root, gamma, amplitude):
    """A run whose z_cm is a lambda = 21 sigma wave of amplitude amplitude(cycle) over 30 cycles."""
    d = os.path.join(root, f"gamma-{gamma}")
    os.makedirs(d)
    cycles = np.arange(1, 31, dtype=float)
    x = (np.arange(NX) + 0.5) * LX / NX
    with h5py.File(os.path.join(d, "results.h5"), "w") as f:
        f.create_group("config").attrs["lx"] = LX
        psi2 = []
        for c in cycles:
            z = 4.0 + amplitude(c) * np.cos(2 * np.pi * x / 21.0)[None, :] * np.ones((NY, 1))
            psi2.append(float(np.mean((z - z.mean()) ** 2)))
            f.create_dataset(f"fields/zcm/{int(c):09d}", data=z).attrs["cycle"] = c
        s = f.create_group("series")
        s["cycle"], s["psi2"] = cycles, np.array(psi2)
        s["pmax"], s["wavelength"] = np.ones_like(cycles), np.full_like(cycles, 21.0)
        f.create_group("summary").attrs.update({"psi2_mean": psi2[-1], "psi2_sem": 0.0, "pmax_mean": 1.0})


with tempfile.TemporaryDirectory() as root:
    write_run(root, 2.0, lambda c: 1e-4 * np.exp(0.1 * c))           # growing: +0.2 per cycle in power
    write_run(root, 1.8, lambda c: 1e-4 * np.exp(-0.1 * c))          # decaying
    # at round-off (psi^2 ~ 1e-30) with the last bits growing: no physical growth
    write_run(root, 1.9, lambda c: 1e-15 * (1 + 0.5 * (c % 2)) * np.exp(0.02 * c))
    rows = {r["gamma"]: r for r in continuum_onset.collect(root, 20)}
    states = {g: continuum_onset.state(r) for g, r in rows.items()}
    print(states, {g: round(r["rate"], 3) for g, r in rows.items()})
    ok = states == {1.8: "flat", 1.9: "flat (round-off)", 2.0: "pattern"}
    ok &= abs(rows[2.0]["rate"] - 0.2) < 1e-6 and abs(rows[1.8]["rate"] + 0.2) < 1e-6 and rows[1.9]["rate"] > 0
    # The CSV summary (--csv, with --note comment lines) holds the same states and rates.
    out = os.path.join(root, "onset.csv")
    tool = os.path.join(os.path.dirname(os.path.abspath(continuum_onset.__file__)), "continuum_onset.py")
    r = subprocess.run([sys.executable, tool, root, "--csv", out, "--note", "synthetic scan"],
                       capture_output=True, text=True)
    with open(out) as f:
        lines = f.read().splitlines()
    kept = list(csv.DictReader(line for line in lines if not line.startswith("#")))
    print(lines[0], [(k["gamma"], k["state"], k["rate"]) for k in kept])
    ok &= r.returncode == 0 and lines[0] == "# synthetic scan"
    ok &= {float(k["gamma"]): k["state"] for k in kept} == states
    ok &= all(abs(float(k["rate"]) - rows[float(k["gamma"])]["rate"]) < 1e-5 for k in kept)
    sys.exit(0 if ok else 1)
