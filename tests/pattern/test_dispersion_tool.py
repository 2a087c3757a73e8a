#!/usr/bin/python3
"""tools/dispersion.py on synthetic runs with known answers (ctest pattern.dispersion_tool).

Two fake results files of a 168 x 10 box on 2 sigma bins (84 x 5 z_cm fields, x fastest): 30 transient
samples dominated by m = 9 stripes, then 20 averaged samples with m = 7 (amplitude 1) over a weaker m = 9
(0.6) and noise; 15 of the averaged samples' own wavelength_x is 24. The tool must pick m = 7 from the
averaged window only (the transient's m = 9 carries more power in total: 30 x 1.5^2 > 20 x 1), give the
quantisation interval [168/7.5, 168/6.5], the share 0.75 and the fit lambda = H (1 + 1.1 f*^-1.32),
H = 6 (pi/6) / 0.58 = 5.4165 (exact up to print rounding: 1e-3 relative), and the mode share (the x power
in m = 7 and its harmonics) 1 / (1 + 0.6^2) = 0.735 less the noise's part.

The CSV summaries: the scan's dispersion.csv carries its model, Gamma and box in '# key = value' lines and
reads back (read_csv) as written; a summary without a mode share is decided by <psi^2> alone, a low share
is disorder; a CSV without its '# gamma = ...' line is an error naming it; the figure is drawn from CSVs
alone (as docs/img/dispersion.png is, from docs/data/).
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
sys.path.insert(0, os.path.dirname(TOOL))
import dispersion  # noqa: E402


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


def same(a, b):
    return all((x == y) or (isinstance(x, float) and math.isnan(x) and math.isnan(y)) for x, y in zip(a, b))


def check_csv_summaries(tmp):
    nan = float("nan")
    rows = [[0.25, 4, 42.0, 168 / 4.5, 48.0, 42.4259, 1.0, 4.04, 0.92, 250, 0.88],
            [0.45, 5, 33.6, 168 / 5.5, 168 / 4.5, 22.443, nan, 0.087, 0.46, 250, 0.28],
            [0.30, 6, 28.0, 168 / 6.5, 168 / 5.5, 34.5063, nan, 0.96, nan, 80, nan]]
    path = os.path.join(tmp, "scan.csv")
    dispersion.write_csv(path, "MD", (2.2, 168.0, 10.0), rows)
    model, back, box = dispersion.read_csv(path)
    assert model == "MD" and box == (2.2, 168.0, 10.0), (model, box)
    assert len(back) == 3 and all(same(a, b) for a, b in zip(back, sorted(rows))), back
    assert isinstance(back[0][1], int) and isinstance(back[0][9], int), back
    state = {r[0]: dispersion.patterned(r, 1e-3, 0.4) for r in back}
    # 0.25: stripes; 0.30: no share kept, <psi^2> decides (stripes); 0.45: share 0.28 < 0.4 (disorder).
    assert state == {0.25: True, 0.30: True, 0.45: False}, state
    flat = [0.45, nan, nan, nan, nan, 22.443, nan, 1.2e-8, nan, 80, nan]
    assert not dispersion.patterned(flat, 1e-3, 0.4), "a flat layer without a mode share counted as patterned"
    bad = os.path.join(tmp, "bad.csv")
    with open(path) as f, open(bad, "w") as g:
        g.writelines(line for line in f if not line.startswith("# gamma"))
    r = subprocess.run([sys.executable, TOOL, bad, "--no-plot"], capture_output=True, text=True)
    assert r.returncode != 0 and "gamma" in r.stderr, (r.returncode, r.stderr)
    png = os.path.join(tmp, "out.png")
    subprocess.run([sys.executable, TOOL, path, path, "--png", png], check=True, stdout=subprocess.PIPE)
    assert os.path.getsize(png) > 1000, "no figure from the CSVs"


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
        scan_csv = os.path.join(root, "dispersion.csv")
        with open(scan_csv) as f:
            rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
        model, back, box = dispersion.read_csv(scan_csv)
        assert box == (2.2, 168.0, 10.0), box
        assert [r[0] for r in back] == [0.25, 0.4174] and all(r[1] == 7 for r in back), back
        check_csv_summaries(root)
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
    print("dispersion tool: m = 7 from the averaged window, interval, share and fit as constructed; CSV summaries")


if __name__ == "__main__":
    main()
