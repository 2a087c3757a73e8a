#!/usr/bin/python3
"""Growth rates of seeded lateral modes in continuum runs (docs/continuum.md "Growth rates of a seeded mode").

Each run directory holds a shaker-continuum results.h5 started from one lateral mode
(-cont_initial_mode m: cos(2 pi m x / L_x) in the column densities). For every run: the power of that
x-mode of z_cm(x, y) (averaged over y, from /fields/zcm, one sample per cycle) and its growth rate s per
cycle, fitted as log P = a + s * cycle over the samples with cycle >= --from (default 5: the first
cycles project the seed onto the Floquet modes and can change the power by decades); also the smallest
and largest one-cycle rate over the same samples (their spread says how steady the rate is) and the
power at the last sample (against the noise floor of the flow's round-off, ~1e-15 sigma^2 per mode).
Rows carry what a curve is drawn for (GROUP: the run's dense-transport cap, -cont_nu_transport, whose
default 1 is no cap; the restitution law; the lateral fourth-difference dissipation; the contact pressure -cont_contact_pressure
P_c and -cont_contact_nu nu_s, P_c = 0 none; the transport scale -cont_transport_scale; f*, Δz and Δx) and the
seed amplitude (-cont_initial_noise), sorted by those, Gamma and wavelength L_x / m; a growing mode has s > 0.

--neutral adds the neutral curve: for each GROUP and wavelength run at two or more Gammas, the Gamma
where the rate changes sign (linear interpolation between the two runs that bracket the first change
from decay to growth; "> max" or "< min" when there is none), and for each GROUP its lowest
point: the critical Gamma_c and wavelength of the onset among the wavelengths run (a bracket only as
fine as the wavelengths and Gammas sampled; flagged as an upper bound when some wavelength grows at every
Gamma run, from Gamma_c or below).

--plot F (with --neutral) draws the neutral curves, one per (cap, f*, dz): the interpolated neutral Gammas,
and for wavelengths without a sign change a triangle at the Gamma range's end (up: decays up to there,
the neutral Gamma is above; down: grows from there, it is below).

  tools/continuum_mode_rates.py runs/disp/L* [--from 5] [--csv F --note "..."] [--neutral [--neutral-csv F]
                                [--plot F.png]]
"""
import argparse
import csv
import os
import sys

import h5py
import numpy as np

import continuum_onset  # same directory: the mode power of /fields/zcm


def seeded_run(path, c):
    """A seeded-mode run's settings from its /config attributes: the seeded mode m, L_x, Gamma, the seed's
    amplitude and the GROUP keys (the defaults of older files that lack an option)."""
    m = int(c["cont_initial_mode"]) if "cont_initial_mode" in c else 0
    if m < 1:
        raise ValueError(f"{path}: not a seeded-mode run (-cont_initial_mode 0)")

    def real(key, default):
        return float(c[key]) if key in c else default

    return {"mode": m, "lx": float(c["lx"]), "gamma": real("gamma", float("nan")),
            "seed": real("cont_initial_noise", float("nan")),
            "nu_transport": real("cont_nu_transport", 1.0),  # >= 1: no cap (as specified)
            "law": str(c["cont_restitution_law"]) if "cont_restitution_law" in c else "constant",
            "lateral_dissipation": real("cont_lateral_dissipation", 1.0 / 32.0),
            "contact_pressure": real("cont_contact_pressure", 0.0),  # 0: none (older files)
            "contact_nu": real("cont_contact_nu", 0.5),
            "transport_scale": real("cont_transport_scale", 1.0),  # 1: the closures as specified
            "fstar": real("fstar", -1.0),  # -1: not in the file (groups and sorts)
            "dz": real("cont_dz", -1.0),
            "dx": real("cont_dx", 2.0)}  # the option's default (older files lack it)


def rate_of(path, first=5):
    """One run's row: gamma, lx, mode, wavelength, fitted rate, one-cycle rate range, last power."""
    with h5py.File(path, "r") as f:
        run = seeded_run(path, f["config"].attrs)
        lx, m = run["lx"], run["mode"]
        cyc, p = continuum_onset.mode_power(f, lx / m)  # the x-mode m, power of the unnormalised DFT
        nx = f["fields/zcm/" + next(iter(f["fields/zcm"]))].shape[1]
    p = p / float(nx) ** 2  # in sigma^2: the mean square of the mode's share of z_cm
    sel = cyc >= first
    if np.count_nonzero(sel) < 2:
        raise ValueError(f"{path}: fewer than 2 samples from cycle {first}")
    logp = np.log(np.maximum(p[sel], 1e-300))
    s = float(np.polyfit(cyc[sel], logp, 1)[0])
    steps = np.diff(logp) / np.diff(cyc[sel])
    return dict(run, wavelength=lx / m, rate=s, rate_min=float(steps.min()), rate_max=float(steps.max()),
                power_last=float(p[-1]), run=os.path.dirname(os.path.abspath(path)))


GROUP = ("nu_transport", "law", "lateral_dissipation", "contact_pressure", "contact_nu", "transport_scale", "fstar", "dz", "dx")


def group(r):
    """What a neutral curve is drawn for: the runs' dense-transport cap, restitution law, lateral
    fourth-difference dissipation, contact pressure (P_c and nu_s), transport scale, f*, dz and dx."""
    return tuple(r[k] for k in GROUP)


def neutral_curve(rows):
    """Neutral Gamma of each GROUP and wavelength, and the lowest one of each GROUP.

    Returns (curve, critical): curve rows {GROUP's keys, wavelength, gamma_n, below, above}
    with gamma_n the interpolated zero of the rate (None when the runs do not bracket it; below/above the
    bracketing Gammas, or the range run), critical rows the same for the lowest gamma_n of each group."""
    groups = {}
    for r in rows:
        key = group(r) + (round(r["wavelength"], 9),)
        groups.setdefault(key, []).append(r)
    curve = []
    for key, rs in sorted(groups.items()):
        rs = sorted(rs, key=lambda r: r["gamma"])
        g = [r["gamma"] for r in rs]
        s = [r["rate"] for r in rs]
        row = dict(zip(GROUP, key[:-1]), wavelength=key[-1], gamma_n=None, below=g[0], above=g[-1], bracketed=False)
        for i in range(len(rs) - 1):
            if s[i] < 0 <= s[i + 1]:
                row.update(gamma_n=g[i] + (0 - s[i]) * (g[i + 1] - g[i]) / (s[i + 1] - s[i]), below=g[i],
                           above=g[i + 1], bracketed=True)
                break
        if not row["bracketed"]:
            row["kind"] = "all growing" if all(x >= 0 for x in s) else "all decaying" if all(x < 0 for x in s) else "no rise"
        curve.append(row)
    critical = {}
    for row in curve:
        if row["gamma_n"] is None:
            continue
        key = group(row)
        if key not in critical or row["gamma_n"] < critical[key]["gamma_n"]:
            critical[key] = row
    # A wavelength that grows at every Gamma run from at or below Gamma_c has its neutral Gamma lower
    # still, unmeasured: then Gamma_c is an upper bound only.
    for key, c in critical.items():
        c["unbracketed_growing"] = [r["wavelength"] for r in curve
                                    if group(r) == key and not r["bracketed"]
                                    and r["kind"] == "all growing" and r["below"] <= c["gamma_n"]]
    return curve, [critical[k] for k in sorted(critical)]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="run directories (each with results.h5)")
    ap.add_argument("--from", dest="first", type=float, default=5, help="first cycle of the fit (default 5)")
    ap.add_argument("--csv", help="write the table as CSV")
    ap.add_argument("--note", action="append", default=[], help="comment line(s) at the top of the CSV(s)")
    ap.add_argument("--neutral", action="store_true", help="also the neutral curve and its lowest point")
    ap.add_argument("--neutral-csv", help="write the neutral curve as CSV (with --neutral)")
    ap.add_argument("--plot", help="draw the neutral curves into this PNG (with --neutral)")
    a = ap.parse_args(argv)
    rows = []
    for d in a.runs:
        path = os.path.join(d, "results.h5")
        if not os.path.exists(path):
            print(f"skipped {d}: no results.h5", file=sys.stderr)
            continue
        rows.append(rate_of(path, a.first))
    rows.sort(key=lambda r: group(r) + (r["gamma"], r["wavelength"]))
    print("| nu_t | law | eps4 | P_c | nu_s | s_tr | f* | dz | dx | Gamma | seed | L_x | mode | wavelength (sigma) | rate /cycle | "
          "one-cycle rates | power (last) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['nu_transport']:g} | {r['law']} | {r['lateral_dissipation']:g} | {r['contact_pressure']:g} | "
              f"{r['contact_nu']:g} | {r['transport_scale']:g} | {r['fstar']:g} | {r['dz']:g} | {r['dx']:g} | {r['gamma']:.3f} | {r['seed']:g} | "
              f"{r['lx']:g} | {r['mode']} | "
              f"{r['wavelength']:.2f} | {r['rate']:+.3f} | "
              f"{r['rate_min']:+.2f} … {r['rate_max']:+.2f} | {r['power_last']:.2e} |")
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            for n in a.note:
                f.write(f"# {n}\n")
            w = csv.DictWriter(f, fieldnames=list(GROUP) + ["gamma", "seed", "lx", "mode", "wavelength",
                                              "rate", "rate_min", "rate_max", "power_last"])
            w.writeheader()
            for r in rows:
                w.writerow({k: r[k] for k in w.fieldnames})
    if a.neutral:
        curve, critical = neutral_curve(rows)
        print("\nNeutral curve (zero of the rate in Gamma, linear between the bracketing runs):\n")
        print("| nu_t | law | eps4 | P_c | nu_s | s_tr | f* | dz | dx | wavelength (sigma) | neutral Gamma | bracket |")
        print("|---|---|---|---|---|---|---|---|---|---|---|---|")
        for c in curve:
            gn = f"{c['gamma_n']:.3f}" if c["bracketed"] else f"({c['kind']})"
            print(f"| {c['nu_transport']:g} | {c['law']} | {c['lateral_dissipation']:g} | {c['contact_pressure']:g} | "
                  f"{c['contact_nu']:g} | {c['transport_scale']:g} | {c['fstar']:g} | {c['dz']:g} | {c['dx']:g} | {c['wavelength']:.2f} | {gn} | "
                  f"[{c['below']:.3f}, {c['above']:.3f}] |")
        print("\nLowest point (onset among the wavelengths run):\n")
        for c in critical:
            print(f"  nu_t {c['nu_transport']:g}, {c['law']}, eps4 {c['lateral_dissipation']:g}, P_c {c['contact_pressure']:g}, "
                  f"nu_s {c['contact_nu']:g}, s_tr {c['transport_scale']:g}, f* {c['fstar']:g}, dz {c['dz']:g}, dx {c['dx']:g}: Gamma_c = {c['gamma_n']:.3f} "
                  f"at wavelength {c['wavelength']:.2f} (bracket [{c['below']:.3f}, {c['above']:.3f}])")
            if c["unbracketed_growing"]:
                print("    an upper bound only: growing at every Gamma run, from below it: wavelength(s) "
                      + ", ".join(f"{w:.2f}" for w in c["unbracketed_growing"]))
        if a.neutral_csv:
            with open(a.neutral_csv, "w", newline="") as f:
                for n in a.note:
                    f.write(f"# {n}\n")
                w = csv.DictWriter(f, fieldnames=list(GROUP) + ["wavelength", "gamma_n", "below",
                                                  "above", "bracketed"])
                w.writeheader()
                for c in curve:
                    w.writerow({k: ("" if c[k] is None else c[k]) for k in w.fieldnames})
        if a.plot:
            plot_neutral(curve, a.plot)
    return 0


def plot_neutral(curve, path):
    """The neutral curves (Gamma_n against wavelength), one colour per (cap, f*, dz)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    keys = sorted({group(c) for c in curve})
    for i, key in enumerate(keys):
        col = f"C{i}"
        rs = sorted((c for c in curve if group(c) == key), key=lambda c: c["wavelength"])
        lam = [c["wavelength"] for c in rs if c["bracketed"]]
        gn = [c["gamma_n"] for c in rs if c["bracketed"]]
        cap = "" if key[0] >= 1 else f", nu_t {key[0]:g}"
        c0 = rs[0]
        extra = "" if c0["law"] == "bizon_thermal" else f", {c0['law']}"
        ax.plot(lam, gn, "o-", color=col, label=f"f* = {c0['fstar']:g}, dz = {c0['dz']:g}, dx = {c0['dx']:g}{cap}{extra}")
        for c in rs:
            if not c["bracketed"] and c["kind"] == "all decaying":
                ax.plot(c["wavelength"], c["above"], "^", color=col, mfc="none")
            elif not c["bracketed"] and c["kind"] == "all growing":
                ax.plot(c["wavelength"], c["below"], "v", color=col, mfc="none")
    ax.set_xlabel("wavelength (sigma)")
    ax.set_ylabel("neutral Gamma")
    ax.set_title("neutral curves (open triangles: neutral Gamma above / below)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


if __name__ == "__main__":
    sys.exit(main())
