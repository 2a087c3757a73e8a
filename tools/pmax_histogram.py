#!/usr/bin/python3
"""The distribution of the stripes' order P_max over a run's samples (/series/pmax of any shaker results file:
SH, MD or continuum), to tell a layer that switches between two states (stripes and disorder: two peaks, a
bimodality coefficient above 5/9) from one that wanders about a single state (one peak).

For each results.h5 given: the samples from --skip on (SH: rows of sample_every steps; MD, continuum: cycles),
their mean and standard deviation, the histogram in --bins bins on [0, 1], Sarle's bimodality coefficient
b = (g^2 + 1) / (k + 3 (n - 1)^2 / ((n - 2)(n - 3))) with g the sample skewness and k the sample excess kurtosis
(b = 1/3 for a Gaussian, 5/9 for a uniform distribution, -> 1 for two separated peaks), the two levels of a
two-means split of the samples, and the switches between them (a crossing of the middle third between the two
levels, so that noise about one level is not counted) with the mean residence between switches in samples: a few
samples (the trace's own correlation time) for a single wandering state, many for two metastable ones.

  tools/pmax_histogram.py runs/sh-eps0.13/results.h5 runs/md-quench/q-2.05/results.h5 [--skip 100] [--csv F]
"""
import argparse

import h5py
import numpy as np


def bimodality(x):
    n = len(x)
    if n < 4 or np.std(x) == 0:
        return float("nan")
    d = x - x.mean()
    m2, m3, m4 = np.mean(d**2), np.mean(d**3), np.mean(d**4)
    g = m3 / m2**1.5 * np.sqrt(n * (n - 1)) / (n - 2)  # adjusted sample skewness
    k = ((n + 1) * (m4 / m2**2 - 3) + 6) * (n - 1) / ((n - 2) * (n - 3))  # adjusted sample excess kurtosis
    return float((g**2 + 1) / (k + 3 * (n - 1) ** 2 / ((n - 2) * (n - 3))))


def two_means(x, iters=50):
    """Split the samples into a low and a high cluster (1-D k-means, k = 2); returns the two means."""
    lo, hi = np.percentile(x, 10), np.percentile(x, 90)
    for _ in range(iters):
        cut = 0.5 * (lo + hi)
        a, b = x[x <= cut], x[x > cut]
        if len(a) == 0 or len(b) == 0:
            break
        lo, hi = a.mean(), b.mean()
    return float(lo), float(hi)


def switches(x, lo, hi):
    """Crossings between the low and the high state: the trace must go from below lo + (hi - lo)/3 to above
    hi - (hi - lo)/3 (or back) to count, so that noise about either level is not a switch."""
    a, b = lo + (hi - lo) / 3, hi - (hi - lo) / 3
    state, n = None, 0
    for v in x:
        s = 0 if v < a else 1 if v > b else state
        if state is not None and s != state:
            n += 1
        state = s
    return n


def analyse(path, skip, bins):
    with h5py.File(path, "r") as f:
        pm = f["series/pmax"][:]
        c = f["config"].attrs
        keys = ("sh_eps", "sh_noise") if "sh_eps" in c else ("gamma", "fstar")  # SH: its scene's Gamma is unused
        label = {k: c[k] for k in keys if k in c}
    text = " ".join(f"{k}={float(v):g}" for k, v in label.items())
    x = pm[skip:]
    if len(x) < 4:
        raise SystemExit(f"pmax_histogram: {path} has {len(pm)} samples; --skip {skip} leaves {len(x)} (4 needed)")
    h, _ = np.histogram(x, bins=bins, range=(0.0, 1.0))
    lo, hi = two_means(x)
    return dict(path=path, label=label, text=text, n=len(x), mean=float(x.mean()), std=float(x.std()), hist=h / len(x),
                b=bimodality(x), lo=lo, hi=hi, switches=switches(x, lo, hi))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results", nargs="+")
    ap.add_argument("--skip", type=int, default=0, help="samples left out at the start (default 0)")
    ap.add_argument("--bins", type=int, default=10)
    ap.add_argument("--csv")
    ap.add_argument("--note", default="", help="comment lines at the head of the CSV")
    a = ap.parse_args(argv)
    rows = [analyse(p, a.skip, a.bins) for p in a.results]
    for r in rows:
        print(f"{r['path']}  {r['text']}")
        print(f"  {r['n']} samples: P_max {r['mean']:.3f} +- {r['std']:.3f}; bimodality {r['b']:.3f} "
              f"(5/9 = 0.556); two means {r['lo']:.3f} / {r['hi']:.3f}, switches {r['switches']} "
              f"(mean residence {r['n'] / (r['switches'] + 1):.1f} samples)")
        print("  histogram: " + " ".join(f"{v:.2f}" for v in r["hist"]))
    if a.csv:
        with open(a.csv, "w") as o:
            for line in a.note.splitlines():
                o.write("# " + line + "\n")
            o.write("path,label,samples,mean,std,bimodality,low,high,switches," +
                    ",".join(f"h{i}" for i in range(a.bins)) + "\n")
            for r in rows:
                o.write(f"{r['path']},{r['text']},{r['n']},{r['mean']:.6g},{r['std']:.6g},{r['b']:.6g},{r['lo']:.6g},"
                        f"{r['hi']:.6g},{r['switches']}," + ",".join(f"{v:.6g}" for v in r["hist"]) + "\n")
        print("wrote", a.csv)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
