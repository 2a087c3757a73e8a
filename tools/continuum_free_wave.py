#!/usr/bin/python3
"""Free surface wave of a continuum layer, and the parametric (Faraday) resonance it predicts
(docs/continuum.md "Contact pressure", the mechanism of its instability).

A run at Gamma = 0 seeded with one lateral mode (-cont_initial_mode m) leaves the layer to settle on the
plate and the mode to oscillate freely: the mode's signed amplitude a(t) (the cos(2 pi m x / L_x) coefficient
of z_cm(x, y) at the column centres x, averaged over y, from /fields/zcm; the run's f* only sets how often it is
sampled) is fitted from --from-time on by a damped cosine a = A exp(-beta t) cos(omega0 t + phi) + c. Printed:
omega0, the amplitude damping rate beta, the quality omega0 / (2 beta), and, for each drive f* given with
--drive (time in sqrt(sigma / g); the frequency f = f* / sqrt(H) with the scene's length scale H taken from the
run itself, H = (f* T)^2 with T its sampling period, one plate cycle), the damped Mathieu equation
x'' + 2 beta x' + omega0^2 (1 - Gamma sin(omega t)) x = 0 (gravity modulated by the plate in its frame; a surface
wave's omega0^2 is proportional to g): the detuning delta = omega / 2 - omega0, its first tongue's threshold to
first order in Gamma, Gamma_th = (4 / omega0) sqrt(beta^2 + delta^2) (first-order rate 2 T (sqrt((Gamma omega0 /
4)^2 - delta^2) - beta)), and the growth rate of the mode's power per drive cycle at each --gamma from the exact
Floquet multiplier of the equation (its monodromy matrix over one drive period, integrated to 1e-11):
2 ln |mu_max|, with the Gamma where that rate turns positive. Above Gamma = 1 the modulated omega0^2 changes sign
for part of the cycle, where the real layer leaves the plate: the Mathieu model does not describe flight.

  tools/continuum_free_wave.py RUN_DIR ... [--from-time T0] [--drive FSTAR] [--gamma G ...] [--csv F]
  (--csv writes one row per run: P_c, transport scale, wavelength, omega0, beta, Q, and for each --drive the
  first-order Gamma_th and the exact Floquet threshold, where that rate turns positive; nan: not up to Gamma = 3)
  tools/continuum_free_wave.py RUN_DIR ... --drive FSTAR ... --rates MODE_RATES.csv ... [--plot F.png]
  (measured growth rates of driven runs, CSVs of tools/continuum_mode_rates.py, against the exact and first-order
  Mathieu rates of the free wave with the same P_c, nu_s, transport scale, wavelength, dz and dx, at each drive f*:
  a table, and the picture)
"""
import argparse
import csv
import math
import os
import sys

import h5py
import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, curve_fit

from continuum_mode_rates import seeded_run  # same directory: a seeded-mode run's settings


def signed_amplitude(path):
    """Times and the cos coefficient of the seeded x-mode of z_cm (sigma), averaged over y."""
    with h5py.File(path, "r") as f:
        run = seeded_run(path, f["config"].attrs)
        m, lx, fstar = run["mode"], run["lx"], run["fstar"]
        t, a = [], []
        for k in sorted(f["fields/zcm"].keys()):
            d = f["fields/zcm/" + k]
            z = d[:]
            nx = z.shape[1]
            basis = np.cos(2 * np.pi * m * (np.arange(nx) + 0.5) / nx)  # the seed's cos at the column centres
            a.append(float(np.mean((z - z.mean()) @ basis)) * 2.0 / nx)
            t.append(float(d.attrs["time"]))
        period = t[-1] / float(d.attrs["cycle"])  # one plate cycle: the sampling period
    return np.array(t), np.array(a), dict(run, wavelength=lx / m, height=(fstar * period) ** 2)


def damped_cosine(t, amp, beta, omega, phi, c):
    return amp * np.exp(-beta * t) * np.cos(omega * t + phi) + c


def fit_free_wave(t, a):
    """omega0 and beta (with their standard errors) of a damped cosine through the samples."""
    if len(t) < 8:
        raise ValueError("fewer than 8 samples to fit")
    dt = float(np.median(np.diff(t)))
    spec = np.abs(np.fft.rfft((a - a.mean()) * np.hanning(len(a))))
    freqs = np.fft.rfftfreq(len(a), dt)
    k = int(np.argmax(spec[1:])) + 1
    omega_guess = 2 * math.pi * freqs[k]
    t0 = t[0]
    best = None
    for phi in np.linspace(0, 2 * math.pi, 8, endpoint=False):
        try:
            p, cov = curve_fit(damped_cosine, t - t0, a, p0=[np.max(np.abs(a - a.mean())), 0.01, omega_guess, phi, a.mean()],
                               maxfev=20000)
        except RuntimeError:
            continue
        r = float(np.sum((damped_cosine(t - t0, *p) - a) ** 2))
        if best is None or r < best[0]:
            best = (r, p, cov)
    if best is None:
        raise ValueError("the damped-cosine fit did not converge")
    _, p, cov = best
    err = np.sqrt(np.maximum(np.diag(cov), 0.0))
    rms = math.sqrt(best[0] / len(t))
    return {"omega0": abs(float(p[2])), "omega0_err": float(err[2]), "beta": float(p[1]), "beta_err": float(err[1]),
            "amplitude": float(abs(p[0])), "residual_rms": rms}


def faraday_first_order(omega0, beta, omega_drive, gamma):
    """First tongue of the damped Mathieu equation to first order in Gamma: detuning, threshold, power growth
    rate per drive cycle."""
    delta = omega_drive / 2 - omega0
    gth = 4.0 / omega0 * math.sqrt(beta * beta + delta * delta)
    x = (gamma * omega0 / 4.0) ** 2 - delta * delta
    s = (math.sqrt(x) if x > 0 else 0.0) - beta
    period = 2 * math.pi / omega_drive
    return delta, gth, 2.0 * s * period


def floquet_rate(omega0, beta, omega_drive, gamma):
    """Power growth per drive cycle of x'' + 2 beta x' + omega0^2 (1 - Gamma sin(omega t)) x = 0: 2 ln |mu| of
    the larger Floquet multiplier (the monodromy matrix from two solutions over one period)."""
    period = 2 * math.pi / omega_drive

    def rhs(t, y):
        return [y[1], -2 * beta * y[1] - omega0 ** 2 * (1 - gamma * math.sin(omega_drive * t)) * y[0]]

    cols = [solve_ivp(rhs, (0, period), y0, rtol=1e-11, atol=1e-14).y[:, -1] for y0 in ([1.0, 0.0], [0.0, 1.0])]
    mu = np.linalg.eigvals(np.array(cols).T)
    return 2.0 * math.log(float(np.max(np.abs(mu))))


def floquet_threshold(omega0, beta, omega_drive, gamma_max=3.0):
    """The smallest Gamma (to 1e-4) at which the exact Floquet rate turns positive, searched on a 0.05 grid up
    to gamma_max and refined by bisection; nan when it stays negative."""
    grid = np.arange(0.0, gamma_max + 1e-12, 0.05)
    prev = floquet_rate(omega0, beta, omega_drive, grid[0])
    for g0, g1 in zip(grid[:-1], grid[1:]):
        cur = floquet_rate(omega0, beta, omega_drive, g1)
        if prev < 0 <= cur:
            return float(brentq(lambda g: floquet_rate(omega0, beta, omega_drive, g), g0, g1, xtol=1e-4))
        prev = cur
    return float("nan")


def faraday(omega0, beta, omega_drive, gamma):
    """Detuning and first-order threshold of the first tongue, and the exact Floquet power growth per cycle."""
    delta, gth, _ = faraday_first_order(omega0, beta, omega_drive, gamma)
    return delta, gth, floquet_rate(omega0, beta, omega_drive, gamma)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", help="run directories (results.h5) at Gamma = 0 with a seeded mode")
    ap.add_argument("--from-time", type=float, default=30.0, help="fit from this time on (settling before it)")
    ap.add_argument("--drive", type=float, action="append", default=[], help="drive f* for the Faraday tongue")
    ap.add_argument("--gamma", type=float, action="append", default=[], help="Gamma for the predicted growth rate")
    ap.add_argument("--csv", help="write one row per run to this CSV file")
    ap.add_argument("--rates", action="append", default=[], help="measured mode rates (continuum_mode_rates.py CSV)")
    ap.add_argument("--plot", help="with --rates: draw measured against predicted rates to this PNG")
    a = ap.parse_args(argv)
    rows = []
    for run in a.runs:
        rows.append(one_run(run, a))
    if a.rates:
        compare(rows, a)
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            w.writerows(rows)
    return 0


def read_rates(paths):
    """Rows of mode-rate CSVs (comment lines skipped; a missing transport_scale column is 1)."""
    out = []
    for p in paths:
        with open(p) as f:
            for r in csv.DictReader(line for line in f if not line.startswith("#")):
                if r.get("law", "constant") != "constant":
                    continue
                out.append({"contact_pressure": float(r["contact_pressure"]),
                            "transport_scale": float(r.get("transport_scale") or 1.0),
                            "wavelength": float(r["wavelength"]), "fstar": float(r["fstar"]),
                            "gamma": float(r["gamma"]), "rate": float(r["rate"]), "dz": float(r["dz"]),
                            "dx": float(r["dx"]), "contact_nu": float(r["contact_nu"])})
    return out


def compare(rows, a):
    """Measured rates against the Mathieu rates of the matching free wave; optionally the picture."""
    measured = read_rates(a.rates)
    curves = []
    print("\n| P_c | transport scale | wavelength | f* | Gamma | measured rate | Mathieu (Floquet) | difference | "
          "first order |")
    print("|---|---|---|---|---|---|---|---|---|")
    for row in rows:
        for fstar in a.drive:
            pts = sorted((m for m in measured if m["contact_pressure"] == row["contact_pressure"]
                          and m["transport_scale"] == row["transport_scale"]
                          and abs(m["wavelength"] - row["wavelength"]) < 1e-9 and abs(m["fstar"] - fstar) < 1e-9
                          and all(m[k] == row[k] for k in ("dz", "dx", "contact_nu"))),
                         key=lambda m: m["gamma"])
            if not pts:
                continue
            omega = 2 * math.pi * fstar / math.sqrt(row["height"])
            for m in pts:
                pred = floquet_rate(row["omega0"], row["beta"], omega, m["gamma"])
                first = faraday_first_order(row["omega0"], row["beta"], omega, m["gamma"])[2]
                print(f"| {row['contact_pressure']:g} | {row['transport_scale']:g} | {row['wavelength']:g} | {fstar:g} | "
                      f"{m['gamma']:g} | {m['rate']:+.3f} | {pred:+.3f} | {m['rate'] - pred:+.3f} | {first:+.3f} |")
            curves.append((row, fstar, omega, pts))
    if a.plot and curves:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(7, 4.5))
        g = np.linspace(0, 2.7, 109)
        for i, (row, fstar, omega, pts) in enumerate(curves):
            col = f"C{i}"
            label = (f"f* {fstar:g}, λ {row['wavelength']:g}σ, P_c {row['contact_pressure']:g}"
                     + (f", transport ×{row['transport_scale']:g}" if row["transport_scale"] != 1 else ""))
            ax.plot(g, [floquet_rate(row["omega0"], row["beta"], omega, x) for x in g], "-", color=col, lw=1.2,
                    label=label + f" (ω₀ {row['omega0']:.3f}, β {row['beta']:.3f})")
            ax.plot(g, [faraday_first_order(row["omega0"], row["beta"], omega, x)[2] for x in g], "--", color=col,
                    lw=0.7)
            ax.plot([m["gamma"] for m in pts], [m["rate"] for m in pts], "o", color=col, ms=4)
        ax.axhline(0, color="k", lw=0.6)
        ax.axvline(1, color="0.5", lw=0.6, ls=":")
        ax.set_xlabel("Γ")
        ax.set_ylabel("growth rate of the mode's power per cycle")
        ax.set_title("Seeded-mode rates (dots) against the free wave's damped Mathieu equation\n"
                     "(lines: exact Floquet rate; dashed: first order in Γ; Γ > 1: the layer flies)", fontsize=9)
        ax.legend(fontsize=6.5, loc="lower right")
        fig.tight_layout()
        fig.savefig(a.plot, dpi=130)
        print(f"wrote {a.plot}")


def one_run(run, a):
    """Fit one run, print it and its Mathieu rates and thresholds; the CSV row."""
    t, amp, info = signed_amplitude(os.path.join(run, "results.h5"))
    sel = t >= a.from_time
    r = fit_free_wave(t[sel], amp[sel])
    q = r["omega0"] / (2 * r["beta"]) if r["beta"] > 0 else float("inf")
    print(f"{run}: mode {info['mode']} (wavelength {info['wavelength']:g} sigma), {np.count_nonzero(sel)} samples "
          f"from t = {a.from_time:g}: omega0 = {r['omega0']:.4f} +- {r['omega0_err']:.4f}, beta = {r['beta']:.5f} +- "
          f"{r['beta_err']:.5f} (amplitude rate), Q = {q:.1f}, residual rms {r['residual_rms']:.2e} sigma")
    row = {"run": run, "contact_pressure": info["contact_pressure"], "transport_scale": info["transport_scale"],
           "wavelength": info["wavelength"], "omega0": r["omega0"], "beta": r["beta"], "Q": q, "height": info["height"],
           "dz": info["dz"], "dx": info["dx"], "contact_nu": info["contact_nu"]}
    for fstar in a.drive:
        omega = 2 * math.pi * fstar / math.sqrt(info["height"])
        for g in a.gamma or [1.0]:
            delta, gth, rate = faraday(r["omega0"], r["beta"], omega, g)
            print(f"  drive f* = {fstar:g} (omega/2 = {omega / 2:.4f}): detuning {delta:+.4f}, Gamma_th = {gth:.3f} "
                  f"(first order); Gamma = {g:g}: power growth {rate:+.3f} per cycle (Floquet)")
        row[f"gamma_th_fstar{fstar:g}"] = gth
        row[f"gamma_floquet_fstar{fstar:g}"] = floquet_threshold(r["omega0"], r["beta"], omega)
        print(f"  drive f* = {fstar:g}: the exact Floquet rate turns positive at Gamma = "
              f"{row[f'gamma_floquet_fstar{fstar:g}']:.3f}")
    return row


if __name__ == "__main__":
    sys.exit(main())
