#!/usr/bin/python3
"""What continued patterns hold (docs/continuum.md "Finite-amplitude patterns: hysteresis"; jobs/continuum-hysteresis.sh).

Each argument is a shaker-continuum run directory (results.h5): the growth run and the runs started from its
end state (-cont_initial_state). Per run: the setting (the restitution law, the dense-transport cap
-cont_nu_transport when set), f*, the box, Δx, Δz, Gamma, where it started (the directory of the checkpoint it was
continued from, "md:" and the MD run's directory for -cont_initial_md, a seeded mode, or the slab), <psi^2> at the first, tenth and last sample, the rate of
<psi^2> per cycle over the last ten samples (log ratio / 10: ~0 for a saturated pattern, < 0 while it decays),
the largest solid fraction at the last sample, the x wavelength there, and the verdict: "pattern" when the
last <psi^2> is above --pattern (default 1e-3 sigma^2, the saturated patterns of this model being 0.01–1)
and its rate above --decay (default -0.05 per cycle: slower than that it would take > 100 cycles to lose a
decade); "decays" when the rate is below --decay, "flat" once <psi^2> is below 1e-20 (the flow's round-off),
"decayed" when it has lost six decades from its largest sample and no longer changes (a repeating state at
round-off level), "small" for a residue below --pattern that does not decay.

  tools/continuum_hysteresis.py runs/cont-hyst/grow-2.3 runs/cont-hyst/from-2.3-gamma-* [--csv F --note "..."]
"""
import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import shakerio  # noqa: E402

COLUMNS = ["run", "setting", "fstar", "lx", "ly", "dx", "dz", "gamma", "start", "psi2_first", "psi2_10", "psi2_last",
           "cycles", "rate_last10", "nu_max_last", "wavelength_x_last", "verdict"]


def summarise(path, pattern=1e-3, decay=-0.05):
    """One row (a dict with COLUMNS) for the run directory `path`."""
    results = os.path.join(path, "results.h5")
    cfg = shakerio.load_config(results)
    s = shakerio.load_series(results)
    p = s["psi2"]
    n = len(p)
    if n == 0:
        raise ValueError(f"{path}: no samples")
    setting = "law" if str(cfg.get("cont_restitution_law", "constant")) == "bizon_thermal" else "constant e"
    cap = float(cfg.get("cont_nu_transport", 1.0))
    if cap < 1.0:
        setting += f" nu_t={cap:g}"
    state = str(cfg.get("cont_initial_state", ""))
    md = str(cfg.get("cont_initial_md", ""))
    if state:
        start = os.path.basename(os.path.dirname(os.path.dirname(os.path.abspath(state))))
    elif md:  # the grains of an MD checkpoint: "md:" and the MD run's directory
        start = "md:" + os.path.basename(os.path.dirname(os.path.dirname(os.path.abspath(md))))
    elif int(cfg.get("cont_initial_mode", 0)) > 0:
        start = f"mode {int(cfg['cont_initial_mode'])}"
    else:
        start = "slab"
    rate = float("nan")
    if n > 10 and p[-1] > 0 and p[-11] > 0:
        rate = math.log(p[-1] / p[-11]) / 10.0
    if p[-1] < 1e-20:
        verdict = "flat"
    elif p[-1] < 1e-6 * max(p):
        verdict = "decayed"
    elif rate < decay:
        verdict = "decays"
    elif p[-1] > pattern:
        verdict = "pattern"
    else:
        verdict = "small"
    return {"run": os.path.basename(os.path.normpath(path)), "setting": setting, "fstar": cfg.get("fstar"),
            "lx": cfg.get("lx"), "ly": cfg.get("ly"), "dx": cfg.get("cont_dx"), "dz": cfg.get("cont_dz"),
            "gamma": cfg.get("gamma"),
            "start": start, "psi2_first": p[0], "psi2_10": p[min(9, n - 1)], "psi2_last": p[-1], "cycles": n,
            "rate_last10": rate, "nu_max_last": s["nu_max"][-1] if "nu_max" in s else float("nan"),
            "wavelength_x_last": s["wavelength_x"][-1] if "wavelength_x" in s else float("nan"), "verdict": verdict}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--pattern", type=float, default=1e-3)
    ap.add_argument("--decay", type=float, default=-0.05)
    ap.add_argument("--csv")
    ap.add_argument("--note", default="")
    a = ap.parse_args(argv)
    rows = [summarise(r, a.pattern, a.decay) for r in a.runs if os.path.isfile(os.path.join(r, "results.h5"))]
    if not rows:
        print("continuum_hysteresis: no finished run among the arguments", file=sys.stderr)
        return 1
    rows.sort(key=lambda r: (r["setting"], float(r["fstar"] or 0), r["start"] != "slab" and not
                             r["start"].startswith("mode"), -float(r["gamma"])))
    fmt = "{:<24} {:<20} {:>6} {:>6} {:<18} {:>10} {:>10} {:>10} {:>8} {:>7} {:>6}  {}"
    print(fmt.format("run", "setting", "f*", "Gamma", "start", "psi2[1]", "psi2[10]", "psi2[last]", "rate", "nu_max",
                     "lam_x", "verdict"))
    for r in rows:
        print(fmt.format(r["run"], r["setting"], f"{float(r['fstar']):g}", f"{float(r['gamma']):g}", r["start"],
                         f"{r['psi2_first']:.3g}", f"{r['psi2_10']:.3g}", f"{r['psi2_last']:.3g}",
                         f"{r['rate_last10']:.3f}", f"{r['nu_max_last']:.3f}", f"{r['wavelength_x_last']:.1f}",
                         r["verdict"]))
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            if a.note:
                f.write(f"# {a.note}\n")
            w = csv.DictWriter(f, fieldnames=COLUMNS)
            w.writeheader()
            for r in rows:
                w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    return 0


if __name__ == "__main__":
    sys.exit(main())
