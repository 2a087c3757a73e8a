#!/usr/bin/python3
"""tools/md_quench.py on synthetic results files: z_cm fields holding a lattice of peaks in the (2, 0) and
(1, 2) modes of an 84^2 box (lambda = 42 and 37.6 sigma) whose power decays at a known rate onto a floor of
white noise, beside a lambda = 21 sigma mode (outside the band) that must not count. The fitted rate is the
set one to 0.01 per cycle (the floor is taken off before the log, and P stays above 5x the floor in the
fitted range, so the noise's scatter about its mean, ~0.4 of the floor for 12 modes, moves a point's log by
less than 0.1 and the slope over 10-35 points by less than 0.01), the floor is the noise's band power to 30 % (a median of 5 samples of a sum of 12 squared
Gaussians), a run still far above its floor at the end is fitted to its end and reported as such, and one that grows
from the noise to saturation (a tanh-like amplitude) is fitted over its exponential part only."""
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
sys.path.insert(0, os.path.join(ROOT, "tests", "support"))
from checks import expect, finish  # noqa: E402


def write(path, gamma, rate, cycles, noise, rng, saturate=None, a0=2.0):
    n, L = 42, 84.0
    x = (np.arange(n) + 0.5) * L / n
    X, Y = np.meshgrid(x, x)
    with h5py.File(path, "w") as f:
        f.create_group("config").attrs.update({"lx": L, "ly": L, "gamma": gamma})
        psi2 = []
        for c in range(1, cycles + 1):
            a = a0 * np.exp(0.5 * rate * c) * (-1) ** c  # power ~ a^2: rate per cycle in log P
            if saturate:
                a = a / np.sqrt(1 + (a / saturate) ** 2)
            z = a * (np.cos(2 * np.pi * 2 * X / L) + np.cos(2 * np.pi * (X + 2 * Y) / L)) + 0.3 * np.cos(
                2 * np.pi * 4 * X / L) + noise * rng.standard_normal((n, n)) + 5.0
            d = f.create_dataset(f"fields/zcm/{c:09d}", data=z)
            d.attrs["cycle"] = c
            psi2.append(float(np.mean((z - z.mean()) ** 2)))
        f.create_dataset("series/cycle", data=np.arange(1, cycles + 1, dtype=float))
        f.create_dataset("series/psi2", data=np.array(psi2))
        f.create_dataset("series/pmax", data=np.full(len(psi2), 0.42))  # passed through as the last cycles' mean


rng = np.random.default_rng(7)
with tempfile.TemporaryDirectory() as d:
    files = []
    for gamma, rate, cycles in ((1.6, -0.8, 30), (1.8, -0.3, 60), (2.0, +0.2, 10)):
        p = os.path.join(d, f"q{gamma}.h5")
        write(p, gamma, rate, cycles, 0.05, rng)
        files.append(p)
    p = os.path.join(d, "grow.h5")
    write(p, 2.2, 1.2, 25, 0.01, rng, saturate=0.3, a0=1e-3)  # saturates from cycle ~10, the noise 1e-3 below
    files.append(p)
    csv = os.path.join(d, "q.csv")
    out = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "md_quench.py"), *files, "--csv", csv,
                          "--note", "synthetic"], capture_output=True, text=True)
    print(out.stdout, out.stderr)
    expect(out.returncode == 0, "the tool runs")
    rows = {}
    for line in out.stdout.splitlines():
        w = line.split()
        if w and w[0] in ("1.6", "1.8", "2", "2.2"):
            rows[float(w[0])] = (float(w[2]), float(w[3]), " ".join(w[7:]), float(w[6]))
    # Band power of the white noise: 12 modes ((+-2, 0), (0, +-2), (+-1, +-2), (+-2, +-1)) of noise^2 / (n n) each.
    floor = 12 * 0.05 ** 2 / 42 ** 2
    for g, rate in ((1.6, -0.8), (1.8, -0.3)):
        expect(g in rows and abs(rows[g][1] - rate) < 0.01, f"Gamma {g}: rate {rows.get(g)} against {rate}")
        expect(g in rows and abs(rows[g][0] / floor - 1) < 0.3, f"Gamma {g}: floor {rows.get(g)} against {floor:.3g}")
        expect(g in rows and rows[g][2] == "yes", f"Gamma {g}: decayed to its floor")
    expect(2.0 in rows and abs(rows[2.0][1] - 0.2) < 0.01 and rows[2.0][2].startswith("no"),
           f"Gamma 2: growing, fitted to the end: {rows.get(2.0)}")
    # Saturation slows the growth by (1 + (a/a_s)^2)^-1 at amplitude a: below 0.3 of the maximum power the
    # fitted rate is within 0.1 of the set one.
    expect(2.2 in rows and abs(rows[2.2][1] - 1.2) < 0.1 and rows[2.2][2].startswith("grew"),
           f"Gamma 2.2: growth before saturation: {rows.get(2.2)}")
    expect(all(r[3] == 0.42 for r in rows.values()), f"P_max of the last cycles: {rows}")
    lines = open(csv).read().splitlines()
    expect(lines[0] == "# synthetic" and lines[1] == "gamma,cycle,psi2,band_power,pmax" and len(lines) == 2 + 125,
           "the CSV holds every sample")
    # A floor given (--floor, e.g. a disorder-started run's band power): a run cut short before its tail levels off
    # (the Gamma 1.8 decay, its first 37 cycles only: it reaches 5x the floor at cycle 35) is fitted down to 5x that
    # floor and counted as decayed.
    short = os.path.join(d, "short.h5")
    write(short, 1.8, -0.3, 37, 0.05, np.random.default_rng(7))
    out = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "md_quench.py"), short, "--floor", f"{floor:.6g}"],
                         capture_output=True, text=True)
    w = [line.split() for line in out.stdout.splitlines() if line.startswith("1.8")]
    expect(out.returncode == 0 and len(w) == 1 and abs(float(w[0][3]) + 0.3) < 0.01 and w[0][7] == "yes",
           f"with --floor: {out.stdout} {out.stderr}")
    # One floor per run ("tail": the run's own), and a count that matches neither one nor the runs refused.
    out = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "md_quench.py"), files[1], short, "--floor", "tail",
                          f"{floor:.6g}"], capture_output=True, text=True)
    w = [line.split() for line in out.stdout.splitlines() if line.startswith("1.8")]
    expect(out.returncode == 0 and len(w) == 2 and all(abs(float(x[3]) + 0.3) < 0.01 and x[7] == "yes" for x in w),
           f"per-run floors: {out.stdout} {out.stderr}")
    out = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "md_quench.py"), files[1], short, files[0],
                          "--floor", "tail", "1e-5"], capture_output=True, text=True)
    expect(out.returncode != 0 and "--floor" in out.stderr, f"two floors for three runs refused: {out.stderr}")
    # A fast decay, within 5x the floor by cycle 4 (rate -3: two fitted cycles, 2 and 3, the pattern still
    # 1e2-1e4 x the floor there, so the two-point slope is the set rate to 0.05), and one gone before the
    # first fitted cycle (rate -8: at cycle 2 already below the floor): no rate, said so.
    fast, gone = os.path.join(d, "fast.h5"), os.path.join(d, "gone.h5")
    write(fast, 1.7, -3.0, 30, 0.05, np.random.default_rng(11))
    write(gone, 1.6, -8.0, 30, 0.05, np.random.default_rng(12))
    out = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "md_quench.py"), fast, gone],
                         capture_output=True, text=True)
    w = {line.split()[0]: line.split() for line in out.stdout.splitlines() if line[:3] in ("1.7", "1.6")}
    expect("1.7" in w and abs(float(w["1.7"][3]) + 3.0) < 0.05 and w["1.7"][4] == "2-3" and w["1.7"][7] == "yes",
           f"a fast decay fitted over two cycles: {w.get('1.7')}")
    expect("1.6" in w and np.isnan(float(w["1.6"][3])) and " ".join(w["1.6"][7:]) == "before cycle 2 (no rate)",
           f"a pattern gone before the first fitted cycle: {w.get('1.6')}")
finish()
