#!/usr/bin/python3
"""tools/pmax_histogram.py on synthetic P_max series with known answers: a telegraph signal between 0.1 and 0.7
(residence 50 samples, Gaussian noise 0.02 about each level) is bimodal (coefficient above 5/9; two separated
delta-like peaks of weights w and 1 - w give b -> 1), its two means are the levels to 0.005 (the noise's
mean over ~2000 samples per level is ~5e-4) and its switches are exactly the telegraph's flips (the noise,
0.02, never crosses the band between the levels' third points, 0.2 away); Gaussian noise about 0.5 (sd 0.1,
4000 samples) is unimodal, b = 1/3 to 0.03 (the coefficient's sampling spread at n = 4000 is ~0.01), with a
mean residence of a few samples."""
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
sys.path.insert(0, os.path.join(ROOT, "tests", "support"))
sys.path.insert(0, os.path.join(ROOT, "tools"))
from checks import expect, finish  # noqa: E402
import pmax_histogram as tool  # noqa: E402


def write(path, pmax, attrs):
    with h5py.File(path, "w") as f:
        f.create_group("config").attrs.update(attrs)
        f["series/pmax"] = pmax


rng = np.random.default_rng(3)
n = 4000
flips = np.zeros(n, dtype=int)
state, level = 0, np.empty(n)
for i in range(n):
    if i > 0 and i % 50 == 0 and rng.random() < 0.7:
        state ^= 1
        flips[i] = 1
    level[i] = 0.7 if state else 0.1
telegraph = level + rng.normal(0, 0.02, n)
gauss = 0.5 + rng.normal(0, 0.1, n)
with tempfile.TemporaryDirectory() as d:
    tp, gp = os.path.join(d, "t.h5"), os.path.join(d, "g.h5")
    write(tp, telegraph, {"gamma": 2.1, "fstar": 0.4174})
    write(gp, gauss, {"sh_eps": 0.13, "sh_noise": 0.034, "gamma": 2.2})
    t = tool.analyse(tp, 0, 10)
    g = tool.analyse(gp, 0, 10)
    print(t["b"], t["lo"], t["hi"], t["switches"], flips.sum(), g["b"], g["switches"])
    expect(t["b"] > 5 / 9, f"telegraph: bimodal ({t['b']:.3f})")
    expect(abs(t["lo"] - 0.1) < 0.005 and abs(t["hi"] - 0.7) < 0.005, f"telegraph levels {t['lo']}, {t['hi']}")
    expect(t["switches"] == int(flips.sum()), f"telegraph switches {t['switches']} against {flips.sum()}")
    expect(abs(g["b"] - 1 / 3) < 0.03, f"Gaussian: b = {g['b']:.3f}, 1/3 expected")
    expect(n / (g["switches"] + 1) < 10, f"Gaussian: mean residence {n / (g['switches'] + 1):.1f} samples")
    expect(g["label"] == {"sh_eps": 0.13, "sh_noise": 0.034}, f"an SH run is labelled by eps and F: {g['label']}")
    csv = os.path.join(d, "h.csv")
    out = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "pmax_histogram.py"), tp, gp, "--csv", csv,
                          "--note", "synthetic"],
                         capture_output=True, text=True)
    expect(out.returncode == 0, f"the tool runs: {out.stderr}")
    lines = open(csv).read().splitlines()
    expect(len(lines) == 4 and lines[0] == "# synthetic" and lines[1].startswith("path,label,samples"),
           "the CSV has its note and a row per run")
finish()
