#!/usr/bin/python3
"""Collect a dispersion scan (jobs/dispersion.sh): one row per <dir>/fstar-<f>/results.h5 with a summary.

The dominant x wavelength of a run is the paper's measure: the k_x of maximum power, here of the power
spectrum of psi = z_cm - <z_cm> along x summed over the rows (= S(k_x, k_y) summed over k_y), averaged
over the run's averaged samples (its last `average_cycles` z_cm fields). In a periodic box lambda =
L_x / m; the interval quoted is the quantisation one, [L_x / (m + 1/2), L_x / (m - 1/2)] (the paper's
error bars come from this alone). Also: the share of the averaged samples whose own strongest k_x is m
(series column wavelength_x), <psi^2>, P_max, and the experimental fit lambda/H = 1 + 1.1 f*^-1.32
(Umbanhowar & Swinney, quoted by the seed paper) with H = areal_density (pi/6) / pour_fraction.
A run counts as without pattern (listed, not plotted) if <psi^2> < --flat_psi2 (1e-3 sigma^2, a flat
layer) or the dominant mode and its harmonics hold less than --min_share (0.4) of the x power
("mode share"; disorder). Writes <dir>/dispersion.csv for each scan and <first dir>/dispersion.png with every scan's points
(e.g. MD and continuum, as in the paper's figure).

A scan may also be given as such a CSV file (the model, Gamma and box in its '# key = value' comment
lines), so that a figure can be redrawn from kept summaries (docs/data/) after the runs are gone; the PNG
then goes next to the first CSV, or to --png. An empty mode share (a summary that did not keep it) leaves
the pattern decision to <psi^2> alone.

  tools/dispersion.py runs/dispersion [runs/dispersion-cont ...] [--field zcm] [--no-plot] [--png FILE]
  tools/dispersion.py docs/data/dispersion-md-2026-12-13.csv docs/data/dispersion-continuum-nut0.60.csv \
      --png docs/img/dispersion.png
"""
import argparse
import glob
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import shakerio  # noqa: E402

COLUMNS = ["fstar", "m", "lambda", "lambda_lo", "lambda_hi", "lambda_fit", "share", "psi2", "pmax", "cycles",
           "mode_share"]


def fit_wavelength(fstar, depth, exponent=1.32):
    return depth * (1.0 + 1.1 * fstar ** (-exponent))


def dominant_m(path, field, samples):
    """Mode number m (lambda = L_x / m) of maximum mean x power over the last `samples` fields."""
    indices = shakerio.list_fields(path, field)[-samples:]
    power = None
    for i in indices:
        z = shakerio.load_field(path, field, i)
        psi = z - z.mean()
        p = (np.abs(np.fft.rfft(psi, axis=1)) ** 2).sum(axis=0)
        power = p if power is None else power + p
    power[0] = 0.0
    return int(np.argmax(power)), power / len(indices)


def collect(root, field):
    """Rows (COLUMNS) sorted by f*, and (Gamma, L_x, L_y) of the last run read."""
    rows = []
    box = (0.0, 0.0, 0.0)
    for path, s in shakerio.finished_runs(root, "fstar"):
        cfg = shakerio.load_config(path)
        lx, fstar = float(cfg["lx"]), float(cfg["fstar"])
        depth = float(cfg["areal_density"]) * (math.pi / 6) / float(cfg["pour_fraction"])
        n_avg = int(cfg["average_cycles"])
        box = (float(cfg["gamma"]), lx, float(cfg["ly"]))
        m, power = dominant_m(path, field, n_avg)
        # Stripes put most of the x power into their mode and its harmonics (peaked heaps); a disordered
        # layer spreads it (measured: stripes 0.54-1.0, MD's disorder at f* = 0.45 0.28).
        mode_share = float(sum(power[k] for k in range(m, len(power), m)) / power.sum()) if m > 0 else 0.0
        series = shakerio.load_series(path)
        # MD's summary has the cycle count; the continuum's does not: its series has one row per cycle.
        cycles = int(s["cycles"]) if "cycles" in s else len(series["wavelength_x"])
        wx = series["wavelength_x"][-n_avg:]
        share = float(np.mean(np.isclose(wx, lx / m))) if m > 0 else float("nan")
        rows.append([fstar, m, lx / m, lx / (m + 0.5), lx / (m - 0.5) if m > 1 else float("inf"),
                     fit_wavelength(fstar, depth), share, s["psi2_mean"], s["pmax_mean"], cycles, mode_share])
    return sorted(rows), box


def patterned(r, flat_psi2, min_share):
    """A run has stripes unless its <psi^2> is below flat_psi2 (the continuum's flat layer: ~1e-8) or
    its dominant mode and harmonics hold less than min_share of the x power (MD's disorder; a NaN share,
    not kept in a summary, does not decide)."""
    return r[7] >= flat_psi2 and not r[10] < min_share


def write_csv(path, model, box, rows):
    """The scan's rows with its model, Gamma and box as '# key = value' lines (read_csv reads them back)."""
    with open(path, "w") as f:
        f.write(f"# model = {model}\n# gamma = {box[0]!r}\n# lx = {box[1]!r}\n# ly = {box[2]!r}\n")
        f.write(",".join(COLUMNS) + "\n")
        for r in rows:
            f.write(",".join(repr(x) for x in r) + "\n")


def read_csv(path):
    """(model, rows, (Gamma, L_x, L_y)) of a CSV written by write_csv or kept in docs/data: comment lines
    '# key = value' (other comments ignored), then the COLUMNS header (any order), then one row per run;
    an empty field is NaN."""
    meta, header, rows = {}, None, []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            if line.startswith("#"):
                key, eq, value = line[1:].partition("=")
                if eq:
                    meta[key.strip()] = value.strip()
                continue
            fields = [x.strip() for x in line.split(",")]
            if header is None:
                missing = [c for c in COLUMNS if c not in fields]
                if missing:
                    sys.exit(f"dispersion: {path}: header lacks {', '.join(missing)}")
                header = fields
                continue
            if len(fields) != len(header):
                sys.exit(f"dispersion: {path}: a row has {len(fields)} fields, the header {len(header)}")
            value = dict(zip(header, fields))
            row = [float(value[c]) if value[c] else float("nan") for c in COLUMNS]
            for k in (1, 9):  # m and cycles are counts (NaN where a flat run has no mode)
                row[k] = int(row[k]) if row[k] == row[k] else row[k]
            rows.append(row)
    for key in ("model", "gamma", "lx", "ly"):
        if key not in meta:
            sys.exit(f"dispersion: {path}: no '# {key} = ...' line")
    if not rows:
        sys.exit(f"dispersion: {path}: no rows")
    return meta["model"], sorted(rows), (float(meta["gamma"]), float(meta["lx"]), float(meta["ly"]))


def print_table(rows, flat_psi2, min_share):
    print("| f* | m | λ (σ) | quantisation interval | fit λ (σ) | λ / fit | share of samples | ⟨ψ²⟩ | P_max | cycles | "
          "mode share | state |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        state = "stripes" if patterned(r, flat_psi2, min_share) else "no pattern"
        print(f"| {r[0]:.4g} | {r[1]} | {r[2]:.1f} | [{r[3]:.1f}, {r[4]:.1f}] | {r[5]:.1f} | {r[2] / r[5]:.2f} | "
              f"{r[6]:.2f} | {r[7]:.3g} | {r[8]:.3f} | {r[9]} | {r[10]:.2f} | {state} |")


def model_of(root):
    for d in sorted(glob.glob(os.path.join(root, "fstar-*", "results.h5"))):
        return str(shakerio.load_provenance(d).get("model", os.path.basename(root.rstrip("/"))))
    return os.path.basename(root.rstrip("/"))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("roots", nargs="+", help="scan directories or their CSV summaries (several: e.g. an MD and "
                    "a continuum scan, plotted together; a directory gets its CSV, the PNG goes into the first)")
    ap.add_argument("--field", default="zcm", help="z_cm field to analyse (default zcm, the 2 sigma bins)")
    ap.add_argument("--flat_psi2", type=float, default=1e-3, help="no pattern below this <psi^2> (sigma^2)")
    ap.add_argument("--min_share", type=float, default=0.4,
                    help="no pattern if the dominant x mode and its harmonics hold less of the x power")
    ap.add_argument("--no-plot", action="store_true")
    ap.add_argument("--png", help="where the picture goes (default: dispersion.png in the first scan's directory)")
    a = ap.parse_args()
    scans = []
    for root in a.roots:
        if os.path.isfile(root):
            model, rows, box = read_csv(root)
        else:
            rows, box = collect(root, a.field)
            if not rows:
                sys.exit("dispersion: no finished runs under " + root)
            model = model_of(root)
            write_csv(os.path.join(root, "dispersion.csv"), model, box, rows)
        print(f"\n{model}: {root}\n")
        print_table(rows, a.flat_psi2, a.min_share)
        scans.append((model, rows, box))
    if a.no_plot:
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows0 = scans[0][1]
    depth = rows0[0][5] / (1.0 + 1.1 * rows0[0][0] ** -1.32)
    x = np.linspace(0.13, 0.5, 200)
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    ax.fill_between(x, fit_wavelength(x, depth, 1.29), fit_wavelength(x, depth, 1.35), color="0.85")
    ax.plot(x, fit_wavelength(x, depth), "k-", label="λ/H = 1 + 1.1 f*$^{-1.32}$ (experiment)")
    for k, (model, rows, _) in enumerate(scans):
        flat = [r[0] for r in rows if not patterned(r, a.flat_psi2, a.min_share)]
        rows = [r for r in rows if patterned(r, a.flat_psi2, a.min_share)]
        if flat:
            model += ", no pattern at f* = " + ", ".join("%g" % f for f in flat)
        if not rows:
            ax.plot([], [], "os^v"[k % 4], label=model)
            continue
        fs = np.array([r[0] for r in rows])
        lam = np.array([r[2] for r in rows])
        lo = lam - np.array([r[3] for r in rows])
        hi = np.array([r[4] for r in rows]) - lam
        shift = 0.004 * (k - 0.5 * (len(scans) - 1))  # side by side where the models agree
        ax.errorbar(fs + shift, lam, [lo, hi], fmt="os^v"[k % 4], capsize=3, mfc="none" if k else None,
                    label=model)
    ax.set_xlabel("f*")
    ax.set_ylabel("λ (σ); bars: quantisation interval L$_x$/(m ± 1/2)")
    ax.set_ylim(top=1.45 * ax.get_ylim()[1])  # room for the legend above the points
    ax.set_title("Dispersion, Γ = %g, %g × %g box" % scans[0][2])
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    first = a.roots[0]
    png = a.png or os.path.join(os.path.dirname(first) if os.path.isfile(first) else first, "dispersion.png")
    fig.savefig(png, dpi=110)


if __name__ == "__main__":
    main()
