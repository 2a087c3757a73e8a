#!/usr/bin/python3
"""Collect a continuum onset scan (jobs/continuum-onset.sh) and bracket Gamma_c.

For every <dir>/gamma-<G>/results.h5: <psi^2> and P_max averaged over the averaging cycles (/summary),
and the growth rate s per cycle of the power in the critical mode -- the Fourier mode of z_cm(x, y)
with wavelength --wavelength (default 21 sigma, the paper's) along x, averaged over y, from
/fields/zcm -- fitted as log P = a + s * cycle over the last --window cycles (a growing pattern has
s > 0, a decaying one s < 0; a saturated one s ~ 0 with a large <psi^2>). The mode, not <psi^2>, decides:
with central lateral fluxes, decaying grid-scale noise can dominate <psi^2> of a stable layer. A Gamma is
"patterned" if <psi^2> at the end exceeds --threshold (sigma^2) or s > 0, unless <psi^2> at the end is below
--roundoff (default 1e-20 sigma^2, i.e. z_cm uniform to ~1e-10 sigma: the layer has decayed to round-off,
where the mode's rate is the noise of the last bits, not growth); Gamma_c is bracketed by the
largest flat and the smallest patterned Gamma, and estimated by interpolating s to zero when the
bracket's ends have opposite signs.

--csv FILE keeps the table as a CSV summary (the run's options in '# ' comment lines from --note), so that
a scan can be quoted after its run directories are gone (docs/data/).

  tools/continuum_onset.py runs/cont-onset [--window 20] [--threshold 1e-3] [--plot onset.png] [--csv F --note "..."]
"""
import argparse
import glob
import os
import re

import h5py
import numpy as np


def mode_power(f, wavelength):
    """Per sample: the power of the x-mode nearest to `wavelength`, averaged over y (from /fields/zcm)."""
    if "fields/zcm" not in f:
        return None, None
    lx = float(f["config"].attrs["lx"]) if "config" in f and "lx" in f["config"].attrs else None
    keys = sorted(f["fields/zcm"].keys())
    cyc, power = [], []
    for k in keys:
        z = f["fields/zcm/" + k][:]
        z = z - z.mean()
        m = int(round((lx or z.shape[1]) / wavelength))
        F = np.fft.rfft(z, axis=1)
        power.append(float(np.mean(np.abs(F[:, m]) ** 2)))
        cyc.append(float(f["fields/zcm/" + k].attrs.get("cycle", int(k))))
    return np.array(cyc), np.array(power)


def collect(root, window, wavelength=21.0):
    rows = []
    for d in sorted(glob.glob(os.path.join(root, "gamma-*"))):
        m = re.search(r"gamma-([0-9.]+)$", d)
        path = os.path.join(d, "results.h5")
        if not m or not os.path.exists(path):
            continue
        with h5py.File(path, "r") as f:
            cyc = f["series/cycle"][:]
            psi2 = f["series/psi2"][:]
            pmax = f["series/pmax"][:]
            summ = dict(f["summary"].attrs) if "summary" in f else {}
            mc, mp = mode_power(f, wavelength)
        if mc is not None and len(mc) > 2:
            sel = slice(max(0, len(mc) - window), len(mc))
            s = np.polyfit(mc[sel], np.log(np.maximum(mp[sel], 1e-300)), 1)[0]
        else:
            sel = slice(max(0, len(cyc) - window), len(cyc))
            y = np.log(np.maximum(psi2[sel], 1e-300))
            s = np.polyfit(cyc[sel], y, 1)[0] if len(y) > 2 else np.nan
        rows.append({"gamma": float(m.group(1)), "cycles": len(cyc), "psi2_end": float(psi2[-1]),
                     "psi2": float(summ.get("psi2_mean", np.nan)), "psi2_sem": float(summ.get("psi2_sem", np.nan)),
                     "pmax": float(summ.get("pmax_mean", np.nan)), "rate": float(s),
                     "pmax_end": float(pmax[-1]), "wavelength": float(f_last(path, "wavelength"))})
    return sorted(rows, key=lambda r: r["gamma"])


def state(row, threshold=1e-3, roundoff=1e-20):
    """'pattern', 'flat' or 'flat (round-off)' for one collected run (see the module's docstring)."""
    if row["psi2_end"] < roundoff:
        return "flat (round-off)"
    return "pattern" if row["psi2_end"] > threshold or row["rate"] > 0 else "flat"


def f_last(path, col):
    with h5py.File(path, "r") as f:
        return f["series/" + col][-1]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("root")
    ap.add_argument("--window", type=int, default=20)
    ap.add_argument("--threshold", type=float, default=1e-3)
    ap.add_argument("--roundoff", type=float, default=1e-20)
    ap.add_argument("--wavelength", type=float, default=21.0)
    ap.add_argument("--plot", default=None)
    ap.add_argument("--csv", default=None, help="write the table to this CSV file")
    ap.add_argument("--note", action="append", default=[], help="a comment line for the CSV (repeatable)")
    a = ap.parse_args()
    rows = collect(a.root, a.window, a.wavelength)
    print("| Gamma | cycles | <psi^2> (avg) | <psi^2> (last) | growth rate of the lambda mode /cycle | P_max (avg) | lambda (last) | state |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        st = state(r, a.threshold, a.roundoff)
        r["patterned"] = st == "pattern"
        print(f"| {r['gamma']:.3f} | {r['cycles']} | {r['psi2']:.3e} | {r['psi2_end']:.3e} | {r['rate']:+.4f} | "
              f"{r['pmax']:.3f} | {r['wavelength']:.1f} | {st} |")
    if a.csv:
        with open(a.csv, "w") as f:
            for line in a.note:
                f.write(f"# {line}\n")
            f.write(f"# tools/continuum_onset.py --window {a.window} --wavelength {a.wavelength} "
                    f"--threshold {a.threshold} --roundoff {a.roundoff}\n")
            f.write("gamma,cycles,psi2_avg,psi2_last,rate,pmax_avg,lambda_last,state\n")
            for r in rows:
                f.write(f"{r['gamma']!r},{r['cycles']},{r['psi2']:.6g},{r['psi2_end']:.6g},{r['rate']:.6g},"
                        f"{r['pmax']:.6g},{r['wavelength']:.6g},{state(r, a.threshold, a.roundoff)}\n")
    flat = [r for r in rows if not r["patterned"]]
    pat = [r for r in rows if r["patterned"]]
    hi = min(pat, key=lambda r: r["gamma"]) if pat else None
    below = [r for r in flat if hi is not None and r["gamma"] < hi["gamma"]]
    above = [r["gamma"] for r in flat if hi is not None and r["gamma"] > hi["gamma"]]
    if above:
        print(f"\nnote: flat again at Gamma = {', '.join(f'{g:.3f}' for g in above)} (a window of instability)")
    if below and hi is not None:
        lo = max(below, key=lambda r: r["gamma"])
        est = ""
        if lo["gamma"] < hi["gamma"] and lo["rate"] < 0 < hi["rate"]:
            g = lo["gamma"] + (hi["gamma"] - lo["gamma"]) * (-lo["rate"]) / (hi["rate"] - lo["rate"])
            est = f", zero growth rate interpolated at {g:.3f}"
        print(f"\nGamma_c in [{lo['gamma']:.3f}, {hi['gamma']:.3f}]{est} (paper: 1.955 +- 0.005)")
    else:
        print("\nno bracket yet (all runs flat or all patterned)")
    if a.plot and rows:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(1, 2, figsize=(9, 3.5))
        g = [r["gamma"] for r in rows]
        ax[0].semilogy(g, [r["psi2_end"] for r in rows], "o-")
        ax[0].set_xlabel("Gamma")
        ax[0].set_ylabel("<psi^2> (last sample)")
        ax[1].plot(g, [r["rate"] for r in rows], "o-")
        ax[1].axhline(0, color="k", lw=0.5)
        ax[1].set_xlabel("Gamma")
        ax[1].set_ylabel("growth rate of <psi^2> per cycle")
        fig.tight_layout()
        fig.savefig(a.plot, dpi=110)


if __name__ == "__main__":
    main()
