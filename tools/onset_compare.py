#!/usr/bin/python3
"""MD and continuum onset curves side by side (the paper's Fig. 4 with both models), from the kept CSV
summaries in docs/data/ (so the picture can be redrawn after the run directories are gone).

  --md FILE            an MD onset summary (tools/md_onset.py --csv, or a transcription with the same
                       header: gamma, psi2, psi2_sem, pmax, pmax_sem, ...)
  --cont LABEL=FILE[@G][#N]  a continuum series CSV of one run at one Gamma (cycle, psi2, pmax, ...;
                       the run's Gamma G read from its '# ... -gamma G ...' comment line unless given,
                       averaged over its last N cycles unless --last), repeatable; runs with the same
                       LABEL form one curve
  --last N             average psi2 and P_max over the last N cycles of each continuum series (default
                       100: the paper's averaging window)
  --floor F            continuum values below F (sigma^2) are drawn at F with a downward marker, and their
                       P_max (the spectrum of the last bits) not at all: a layer decayed to round-off
                       (default 1e-8)

  tools/onset_compare.py --md docs/data/md-onset-f0.4174-seed1.csv \\
      --cont "continuum (as specified)=docs/data/continuum-protocol-42x42-dz0.25-gamma2.2-spec.csv" ... -o onset.png
"""
import argparse
import csv
import re
import sys

import numpy as np


def cell(v):
    """A CSV cell: a float, NaN when empty, or the (stripped) text where it is not a number."""
    v = v.strip()
    if not v:
        return float("nan")
    try:
        return float(v)
    except ValueError:
        return v


def read_csv(path):
    """Comment lines (#) and the rows of the first table, as a list of dicts (cells as by cell())."""
    comments, rows, header = [], [], None
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                comments.append(line[1:].strip())
                continue
            if not line.strip():
                continue
            cells = next(csv.reader([line]))
            if header is None:
                header = [c.strip() for c in cells]
                continue
            rows.append({k: cell(v) for k, v in zip(header, cells)})
    return comments, rows


def gamma_of(comments, path):
    for c in comments:
        m = re.search(r"-gamma\s+([0-9.]+)", c)
        if m:
            return float(m.group(1))
        m = re.search(r"paper-42-gamma([0-9.]+)\.yaml", c)
        if m:
            return float(m.group(1).rstrip("."))
    raise SystemExit(f"{path}: no '-gamma G' in its comment lines; name the Gamma as LABEL=FILE@G")


def continuum_point(spec, last):
    label, _, rest = spec.rpartition("=")
    rest, _, n_last = rest.partition("#")
    path, _, g = rest.partition("@")
    last = int(n_last) if n_last else last
    comments, rows = read_csv(path)
    if not rows:
        raise SystemExit(f"{path}: no rows")
    gamma = float(g) if g else gamma_of(comments, path)
    tail = rows[-last:]
    psi2 = float(np.mean([r["psi2"] for r in tail]))
    pmax = float(np.mean([r["pmax"] for r in tail]))
    return label, gamma, psi2, pmax, len(tail)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--md", required=True)
    ap.add_argument("--md-label", default="MD (1σ bins)")
    ap.add_argument("--cont", action="append", default=[])
    ap.add_argument("--last", type=int, default=100)
    ap.add_argument("--floor", type=float, default=1e-8)
    ap.add_argument("--title", default="")
    ap.add_argument("-o", "--output", required=True)
    a = ap.parse_args(argv)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    _, md = read_csv(a.md)
    curves = {}
    for spec in a.cont:
        label, gamma, psi2, pmax, n = continuum_point(spec, a.last)
        curves.setdefault(label, []).append((gamma, psi2, pmax))
        print(f"{label}: Gamma {gamma:g}: <psi^2> {psi2:.4g}, P_max {pmax:.4g} (last {n} cycles)")

    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(6.4, 7.2), sharex=True)
    g = np.array([r["gamma"] for r in md])
    ax1.errorbar(g, [r["psi2"] for r in md], yerr=[r.get("psi2_sem", 0) for r in md], fmt="o-", color="k",
                 label=a.md_label)
    ax2.errorbar(g, [r["pmax"] for r in md], yerr=[r.get("pmax_sem", 0) for r in md], fmt="o-", color="k",
                 label=a.md_label)
    markers = iter(["s", "^", "D", "v", "P", "X"])
    for label, pts in curves.items():
        pts.sort()
        gg = np.array([p[0] for p in pts])
        ps = np.array([p[1] for p in pts])
        pm = np.array([p[2] for p in pts])
        mk = next(markers, "o")
        low = ps < a.floor
        line = ax1.plot(gg, np.maximum(ps, a.floor), mk + "--", label=label)[0]
        if low.any():
            ax1.plot(gg[low], np.full(low.sum(), a.floor), "v", color=line.get_color(), markersize=10)
        # P_max of a layer decayed to round-off is the spectrum of its last bits: not drawn.
        if (~low).any():
            ax2.plot(gg[~low], pm[~low], mk + "--", color=line.get_color(), label=label)
    ax1.set_yscale("log")
    ax1.set_ylabel("⟨ψ²⟩ [σ²]")
    ax1.axhline(a.floor, color="0.8", lw=0.8)
    ax1.text(g.min(), a.floor * 1.5, f"below {a.floor:g}: flat (drawn at {a.floor:g})", fontsize=7, color="0.4")
    ax2.set_ylabel("P_max")
    ax2.set_xlabel("Γ")
    ax1.legend(fontsize=8)
    if a.title:
        ax1.set_title(a.title, fontsize=9)
    fig.tight_layout()
    fig.savefig(a.output, dpi=120)
    print(f"wrote {a.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
