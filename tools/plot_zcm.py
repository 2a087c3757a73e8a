#!/usr/bin/env python3
"""Picture of z_cm(x, y) (or psi = z_cm - <z_cm>) from any shaker results file.

Reads /fields/<name>/<index> (docs/formats.md: a [ny, nx] field, x fastest, bins centred at
((i + 1/2) dx, (j + 1/2) dy)) and writes a PNG. Works for every model that writes z_cm fields (MD:
zcm, zcm2; continuum: zcm). The box size comes from /config (lx, ly) when present.

  /usr/bin/python3 tools/plot_zcm.py runs/md-42/results.h5 -o runs/md-42/zcm.png
  /usr/bin/python3 tools/plot_zcm.py results.h5 --field zcm2 --index 400 --psi -o psi.png
  /usr/bin/python3 tools/plot_zcm.py results.h5 --last 4 -o last4.png     # the last 4 samples side by side
"""
import argparse
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def box(f, field):
    lx = ly = None
    if "config" in f:
        a = f["config"].attrs
        lx = float(a["lx"]) if "lx" in a else None
        ly = float(a["ly"]) if "ly" in a else None
    if lx is None or ly is None:
        ny, nx = field.shape
        lx, ly = float(nx), float(ny)
    return lx, ly


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("results", help="results.h5 of a run")
    p.add_argument("--field", default="zcm", help="field name under /fields (default zcm)")
    p.add_argument("--index", type=int, default=None, help="sample index (default: the last one)")
    p.add_argument("--last", type=int, default=1, help="plot the last N samples side by side")
    p.add_argument("--psi", action="store_true", help="plot psi = z_cm - <z_cm> with a symmetric colour scale")
    p.add_argument("-o", "--output", default="zcm.png", help="PNG file to write")
    a = p.parse_args(argv)

    with h5py.File(a.results, "r") as f:
        group = f"/fields/{a.field}"
        if group not in f:
            sys.exit(f"plot_zcm: {a.results} has no {group}")
        names = sorted(f[group].keys())
        if not names:
            sys.exit(f"plot_zcm: {group} is empty")
        if a.index is not None:
            pick = [f"{a.index:09d}"]
            if pick[0] not in f[group]:
                sys.exit(f"plot_zcm: no sample {a.index} in {group} (have {names[0]} .. {names[-1]})")
        else:
            pick = names[-max(1, a.last):]
        fields = [np.asarray(f[f"{group}/{n}"][...]) for n in pick]
        meta = [dict(f[f"{group}/{n}"].attrs) for n in pick]
        lx, ly = box(f, fields[0])
        model = f["provenance"].attrs.get("model", "") if "provenance" in f else ""
        if isinstance(model, bytes):
            model = model.decode()

    data = [z - z.mean() if a.psi else z for z in fields]
    if a.psi:
        m = max(np.abs(d).max() for d in data) or 1.0
        vmin, vmax, cmap = -m, m, "RdBu_r"
    else:
        vmin, vmax, cmap = min(d.min() for d in data), max(d.max() for d in data), "viridis"
    n = len(data)
    thin = lx > 4 * ly  # e.g. the 168 x 10 dispersion box: wider panels and the y-averaged profile below
    if thin:
        w = 9.0
        fig, axes = plt.subplots(2, n, figsize=(w * n + 0.8, w * ly / lx + 2.6), squeeze=False,
                                 gridspec_kw={"height_ratios": [max(w * ly / lx, 0.4), 1.6]})
    else:
        fig, axes = plt.subplots(1, n, figsize=(4.2 * n + 0.8, 4.0 * ly / lx + 0.6), squeeze=False)
    for k, (ax, d, name, m) in enumerate(zip(axes[0], data, pick, meta)):
        im = ax.imshow(d, origin="lower", extent=(0, lx, 0, ly), vmin=vmin, vmax=vmax, cmap=cmap,
                       interpolation="nearest", aspect="auto" if thin else "equal")
        label = f"cycle {int(m['cycle'])}" if "cycle" in m else f"sample {int(name)}"
        if "time" in m:
            label += f", t = {float(m['time']):.4g}"
        ax.set_title(label, fontsize=9)
        ax.set_ylabel("y / sigma")
        if thin:
            x = (np.arange(d.shape[1]) + 0.5) * lx / d.shape[1]
            axes[1][k].plot(x, d.mean(axis=0), "-")
            axes[1][k].set_xlim(0, lx)
            axes[1][k].set_xlabel("x / sigma")
            axes[1][k].set_ylabel(("psi" if a.psi else "z_cm") + ", mean over y")
        else:
            ax.set_xlabel("x / sigma")
    cb = fig.colorbar(im, ax=axes[0].tolist(), shrink=0.85)
    cb.set_label(("psi" if a.psi else "z_cm") + " / sigma")
    fig.suptitle(f"{model} {a.field}: {a.results}", fontsize=8)
    fig.savefig(a.output, dpi=110, bbox_inches="tight")
    print(f"plot_zcm: wrote {a.output} ({a.field} {', '.join(pick)})")


if __name__ == "__main__":
    main()
