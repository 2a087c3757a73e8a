#!/usr/bin/python3
"""tools/continuum_free_wave.py on a synthetic run with a known free wave: the seeded mode's signed amplitude
a(t) = A exp(-beta t) cos(omega0 t + phi) (with a second, undamped mode m + 1 in z_cm that the projection must
ignore) gives omega0 and beta back (to 1e-6 relative: the data are exact, so only the fit's tolerance is
left), and the Faraday tongue of the damped Mathieu equation has its closed-form limits: at exact resonance
(delta = 0) the threshold is 4 beta / omega0 and the power grows at 2 T (Gamma omega0 / 4 - beta) per cycle;
without damping the threshold is 4 |delta| / omega0 and a Gamma inside it gives no growth; the exact Floquet
rate is the damping alone without drive, the first-order rate at small Gamma, neutral outside the tongue."""
import math
import os
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
import continuum_free_wave as tool  # noqa: E402

OMEGA0, BETA, AMP, PHI = 0.31, 0.012, 3e-3, 0.7
FSTAR, H = 2.5, 5.4
PERIOD = math.sqrt(H) / FSTAR
ok = True
with tempfile.TemporaryDirectory() as root:
    lx, m, ny = 84.0, 2, 3
    nx = int(lx / 2)
    x = (np.arange(nx) + 0.5) * 2.0
    with h5py.File(os.path.join(root, "results.h5"), "w") as f:
        f.create_group("config").attrs.update({"lx": lx, "fstar": FSTAR, "cont_initial_mode": m, "gamma": 0.0})
        for c in range(1, 201):
            t = c * PERIOD
            a = AMP * math.exp(-BETA * t) * math.cos(OMEGA0 * t + PHI)
            z = 4.0 + a * np.cos(2 * np.pi * m * x / lx) + 1e-3 * np.cos(2 * np.pi * (m + 1) * x / lx + 0.3 * c)
            d = f.create_dataset(f"fields/zcm/{c:09d}", data=np.tile(z, (ny, 1)))
            d.attrs.update({"cycle": float(c), "time": t, "sample": c})
    t, a, info = tool.signed_amplitude(os.path.join(root, "results.h5"))
    good = abs(info["height"] - H) < 1e-9 and info["wavelength"] == 42.0
    good &= abs(a[0] - AMP * math.exp(-BETA * t[0]) * math.cos(OMEGA0 * t[0] + PHI)) < 1e-12
    r = tool.fit_free_wave(t[t >= 30], a[t >= 30])
    good &= abs(r["omega0"] / OMEGA0 - 1) < 1e-6 and abs(r["beta"] / BETA - 1) < 1e-6
    print("fit", r, "ok" if good else "WRONG")
    ok &= good
    out = os.path.join(root, "free.csv")
    ok &= tool.main([root, "--drive", "0.25", "--gamma", "1.0", "--csv", out]) == 0
    with open(out) as f:
        lines = f.read().splitlines()
    good = len(lines) == 2 and lines[0].split(",")[-2] == "gamma_th_fstar0.25"
    good &= abs(float(lines[1].split(",")[-2]) - 4 / OMEGA0 * math.hypot(BETA, math.pi * 0.25 / math.sqrt(H) - OMEGA0)) < 1e-6
    print("csv", lines, "ok" if good else "WRONG")
    ok &= good
# Tongue limits (first order in Gamma).
omega = 2 * OMEGA0  # exact resonance
delta, gth, rate = tool.faraday_first_order(OMEGA0, BETA, omega, 0.5)
T = 2 * math.pi / omega
good = abs(delta) < 1e-15 and abs(gth - 4 * BETA / OMEGA0) < 1e-12 and abs(rate - 2 * T * (0.5 * OMEGA0 / 4 - BETA)) < 1e-12
delta, gth, rate = tool.faraday_first_order(OMEGA0, 0.0, 2 * (OMEGA0 + 0.02), 0.2)
good &= abs(gth - 4 * 0.02 / OMEGA0) < 1e-12 and rate == 0.0  # 0.2 < 4 * 0.02 / 0.31 = 0.258: inside no growth
print("tongue", "ok" if good else "WRONG")
ok &= good
# The exact Floquet rate: without drive the damping alone, -2 beta T per cycle (to the integrator's 1e-9); at
# resonance and small Gamma the first-order rate (the next order is O(Gamma^2): at Gamma = 0.02, 2 T Gamma omega0
# / 4 = 0.063 and the difference must be below 1 % of it); outside the tongue, undamped, neutral (|mu| = 1).
good = abs(tool.floquet_rate(OMEGA0, BETA, omega, 0.0) + 2 * BETA * T) < 1e-9
small = tool.faraday_first_order(OMEGA0, 0.0, omega, 0.02)[2]
good &= abs(tool.floquet_rate(OMEGA0, 0.0, omega, 0.02) - small) < 0.01 * small
good &= abs(tool.floquet_rate(OMEGA0, 0.0, 2 * (OMEGA0 + 0.02), 0.2)) < 1e-8
good &= tool.faraday(OMEGA0, BETA, omega, 0.5)[2] == tool.floquet_rate(OMEGA0, BETA, omega, 0.5)
# The Floquet threshold against the first-order one where they must agree: weak damping and small detuning.
th = tool.floquet_threshold(OMEGA0, 0.002, 2 * (OMEGA0 + 0.002))
good &= abs(th - tool.faraday_first_order(OMEGA0, 0.002, 2 * (OMEGA0 + 0.002), 0.0)[1]) < 0.02 * th
print("floquet", th, "ok" if good else "WRONG")
ok &= good
print("PASS" if ok else "FAIL")
sys.exit(0 if ok else 1)
