#!/usr/bin/python3
"""The seed paper's Fig. 9: the growth of <psi^2> normalised by the mean layer height squared,
sigma^2 <psi^2> / <h>^2, against Gamma, for MD onset scans at different frequencies (jobs/md-onset.sh).

Each scan is ROOT[:LABEL]; its runs are ROOT/gamma-<G>/results.h5 with a summary (tools/md_onset.py
collects them). <psi^2> is taken on each scan's primary bins (the scene's bin_size: 1 sigma in the 42^2
box, 2 sigma in the 84^2 box, i.e. 42 x 42 bins over a box of two wavelengths in both), and <h> is the
mean height of the layer's centre of mass above the plate at the sampling phase (layer_height_mean).
Runs at the same Gamma in several scans of one label (seeds) are averaged. A ROOT ending in .csv is a
table of summaries instead (columns gamma, psi2, height and optionally psi2_sem; '#' lines are comments;
rows without a height are skipped), e.g. the transcribed scans in docs/data/ or a scan's onset.csv.
Prints the table and writes OUT (default md_noise_frequencies.png).

  tools/md_noise_frequencies.py runs/md-onset:"f* = 0.4174" runs/md-onset-f025:"f* = 0.25" -o fig9.png
  tools/md_noise_frequencies.py docs/data/md-onset-f0.4174-seed1.csv:"f* = 0.4174" \
      docs/data/md-onset-f0.25-2026-12-14.csv:"f* = 0.25" runs/md-onset-f025:"f* = 0.25"
"""
import argparse
import csv
import math
import os
import sys
from collections import defaultdict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import md_onset  # noqa: E402


def read_csv(path):
    """(gamma, psi2, psi2_sem, height) of each row of a summary CSV that has a height."""
    def num(row, key, default=math.nan):
        v = (row.get(key) or "").strip()
        return float(v) if v else default
    with open(path) as f:
        rows = csv.DictReader(line for line in f if not line.startswith("#"))
        for need in ("gamma", "psi2", "height"):
            if need not in (rows.fieldnames or []):
                sys.exit(f"md_noise_frequencies: {path} has no column '{need}'")
        out = [(num(r, "gamma"), num(r, "psi2"), num(r, "psi2_sem", 0.0), num(r, "height")) for r in rows]
    return [r for r in out if not math.isnan(r[3])]


def runs(root):
    """(gamma, psi2, psi2_sem, height) of each finished run of a scan root, or of each row of a CSV."""
    if root.endswith(".csv"):
        return read_csv(root)
    return [(r[0], r[1], r[2], r[7]) for r in md_onset.collect(root)]


def normalised(roots):
    """{Gamma: (mean of psi2/h^2, standard error, runs)} over the runs of the given scan roots."""
    by_g = defaultdict(list)
    for root in roots:
        for g, psi2, sem, h in runs(root):
            by_g[round(g, 6)].append((psi2 / h**2, sem / h**2))
    out = {}
    for g, v in sorted(by_g.items()):
        vals = [a for a, _ in v]
        mean = sum(vals) / len(vals)
        prop = (sum(e * e for _, e in v)) ** 0.5 / len(v)
        scat = (sum((a - mean) ** 2 for a in vals) / (len(vals) - 1) / len(vals)) ** 0.5 if len(vals) > 1 else 0.0
        out[g] = (mean, max(prop, scat), len(v))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scans", nargs="+", help="ROOT[:LABEL]; roots with the same label are merged (seeds)")
    ap.add_argument("-o", "--output", default="md_noise_frequencies.png")
    a = ap.parse_args()
    groups = defaultdict(list)
    for s in a.scans:
        root, _, label = s.partition(":")
        groups[label or root].append(root)
    curves = {label: normalised(roots) for label, roots in groups.items()}
    for label, c in curves.items():
        if not c:
            sys.exit(f"md_noise_frequencies: no finished runs for {label}")
        print(f"{label}:")
        print("| Gamma | sigma^2 <psi^2>/<h>^2 | runs |")
        print("|---|---|---|")
        for g, (m, e, k) in c.items():
            print(f"| {g:g} | {m:.3e} ± {e:.1e} | {k} |")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5, 4))
    for (label, c), marker in zip(curves.items(), "s^ovD"):
        g = list(c)
        ax.errorbar(g, [c[x][0] for x in g], [c[x][1] for x in g], fmt=marker + "-", ms=5, label=label)
    ax.set_yscale("log")
    ax.set_xlabel("Γ")
    ax.set_ylabel("σ²⟨ψ²⟩ / ⟨h⟩²")
    ax.legend()
    ax.set_title("MD: normalised growth of ⟨ψ²⟩ (paper Fig. 9)")
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)
    print("wrote", a.output)


if __name__ == "__main__":
    main()
