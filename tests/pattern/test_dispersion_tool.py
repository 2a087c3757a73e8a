#!/usr/bin/python3
"""tools/dispersion.py on synthetic runs with known answers (ctest pattern.dispersion_tool).

Two fake results files of a 168 x 10 box on 2 sigma bins (84 x 5 z_cm fields, x fastest): 30 transient
samples dominated by m = 9 stripes, then 20 averaged samples with m = 7 (amplitude 1) over a weaker m = 9
(0.6) and noise; 15 of the averaged samples' own wavelength_x is 24. The tool must pick m = 7 from the
averaged window only (the transient's m = 9 carries more power in total: 30 x 1.5^2 > 20 x 1), give the
quantisation interval [168/7.5, 168/6.5], the share 0.75 and the fit lambda = H (1 + 1.1 f*^-1.32),
H = 6 (pi/6) / 0.58 = 5.4165 (exact up to print rounding: 1e-3 relative), and the mode share (the x power
in m = 7 and its harmonics) 1 / (1 + 0.6^2) = 0.735 less the noise's part.
"""
import csv
import math
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
TOOL = os.path.join(HERE, "..", "..", "tools", "dispersion.py")


def write(path, fstar, rng, with_cycles):
    lx, ly, nx, ny, n_tr, n_avg = 168.0, 10.0, 84, 5, 30, 20
    x = (np.arange(nx) + 0.5) * lx / nx
    with h5py.File(path, "w") as f:
        c = f.create_group("config").attrs
        for k, v in dict(lx=lx, ly=ly, fstar=fstar, gamma=2.2, areal_density=6.0, pour_fraction=0.58,
                         average_cycles=n_avg, transient_cycles=n_tr).items():
            c[k] = v
        wx = np.concatenate([np.full(n_tr, lx / 9), np.full(15, lx / 7), np.full(5, lx / 9)])
        f["series/wavelength_x"] = wx
        for i in range(n_tr + n_avg):
            if i < n_tr:
                row = 1.5 * np.cos(2 * math.pi * 9 * x / lx)
            else:
                row = np.cos(2 * math.pi * 7 * x / lx + 0.3 * i) + 0.6 * np.cos(2 * math.pi * 9 * x / lx)
            z = 4.0 + np.tile(row, (ny, 1)) + 0.1 * rng.standard_normal((ny, nx))
            f["fields/zcm/%09d" % (i + 1)] = z
        s = f.create_group("summary").attrs
        s["psi2_mean"], s["pmax_mean"] = 0.5, 0.9
        if with_cycles:  # MD's summary has it; the continuum's does not (the series' length is used)
            s["cycles"] = float(n_tr + n_avg)


def main():
    rng = np.random.default_rng(3)
    with tempfile.TemporaryDirectory() as root:
        for fs in ("0.25", "0.4174"):
            os.makedirs(os.path.join(root, "fstar-" + fs))
            write(os.path.join(root, "fstar-" + fs, "results.h5"), float(fs), rng, fs == "0.25")
        os.makedirs(os.path.join(root, "fstar-0.3"))  # an unfinished run (no results file) is skipped
        subprocess.run([sys.executable, TOOL, root, "--flat_psi2", "0.6"], check=True, stdout=subprocess.PIPE)
        out = subprocess.run([sys.executable, TOOL, root, "--flat_psi2", "0.6", "--no-plot"], check=True,
                             stdout=subprocess.PIPE, text=True).stdout
        assert out.count("no pattern") == 2 and "stripes" not in out, out  # <psi^2> = 0.5 < 0.6: both flat
        subprocess.run([sys.executable, TOOL, root, "--no-plot"], check=True)
        with open(os.path.join(root, "dispersion.csv")) as f:
            rows = list(csv.DictReader(f))
    assert [float(r["fstar"]) for r in rows] == [0.25, 0.4174], rows
    depth = 6 * (math.pi / 6) / 0.58
    for r in rows:
        fs = float(r["fstar"])
        assert int(r["m"]) == 7, r
        assert abs(float(r["lambda"]) - 24.0) < 1e-12, r
        assert abs(float(r["lambda_lo"]) - 168 / 7.5) < 1e-12 and abs(float(r["lambda_hi"]) - 168 / 6.5) < 1e-12, r
        assert abs(float(r["share"]) - 0.75) < 1e-12, r
        fit = depth * (1 + 1.1 * fs ** -1.32)
        assert abs(float(r["lambda_fit"]) / fit - 1) < 1e-3, (r, fit)
        assert int(r["cycles"]) == 50, r
        # x power of the averaged window: m = 7 (amplitude 1) against m = 9 (0.6) and the noise: 1/1.36
        assert 0.65 < float(r["mode_share"]) < 0.74, r
    print("dispersion tool: m = 7 from the averaged window, interval, share and fit as constructed")


if __name__ == "__main__":
    main()
