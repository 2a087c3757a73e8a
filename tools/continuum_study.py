#!/usr/bin/python3
"""Parameter studies of the continuum model on the laterally uniform layer (docs/continuum.md).

Runs shaker-continuum on scenes/paper-uniform-profiles.yaml (a 1-D column) once per variant, reads the
cycle-averaged z_cm at P phases (/profiles/zcm, lab frame) and the cost, and prints a markdown table of
each variant's error against a reference variant:
    err_zcm = max over phases |z_cm - z_cm_ref|   (sigma)
    rms_n   = rms over phases and bins of the density profile difference (1/sigma^3)
together with wall seconds per cycle and steps per cycle.

  tools/continuum_study.py --study dz         # vertical resolution (convergence study)
  tools/continuum_study.py --study scheme     # time schemes and CFL (work-precision)
  tools/continuum_study.py --study dilute     # density floor, diffusivity cap, temperature ceiling
  tools/continuum_study.py --study bc         # boundary-condition candidates (against MD: compare_profiles.py)
  tools/continuum_study.py --study custom --variants "a:-cont_dz 1" "b:-cont_dz 0.5" --reference b
  tools/continuum_study.py --study scheme_psi # time schemes on a growing stripe pattern (<psi^2> column)
  tools/continuum_study.py --study scheme_psi_law  # the same on the MD-law pattern at f* = 0.25

--study scheme_psi instead runs the quasi-2-D box of the onset scan (scenes/paper-42-onset.yaml, -ly 6,
ceiling 40 sigma, dz = 0.5, the pattern-forming sensitivity setting -cont_nu_transport 0.60, seed 1,
Gamma = 1.9, --cycles 26 0: the lambda = 21 sigma mode grows from the 1 % initial noise by ~4 orders of
magnitude in <psi^2>; before -cont_lateral_shock the step collapsed at cycle ~28, when the stripes were large) from the same initial
condition for every variant, and reports against the reference variant, from /series and /fields/zcm:
    err_psi (growth)  = max over cycles >= --psi_from of |<psi^2>/<psi^2>_ref - 1|
    err_psi (last)    = |<psi^2>/<psi^2>_ref - 1| at the last cycle
    rate              = growth rate of log <psi^2> per cycle, fitted over the last 10 cycles
    err z_cm(x, y)    = max over cycles and columns of |z_cm - z_cm,ref| (sigma, at the sample phase)
    err <z_cm>        = max over cycles of |mean z_cm - ref| (sigma)
with wall seconds, steps and RHS evaluations (steps x stages) per cycle, and the raw positivity failures
(n <= 0 or E < kinetic energy before the floors reset the cell) per cell update.

--study scheme_psi_law does the same on the pattern that the closures as specified form with the MD's
restitution law: scenes/paper-84-fstar0.25.yaml, -ly 6 (84 x 6), ceiling 40, dz = 0.25, -cont_restitution_law
bizon_thermal, the lambda = 42 sigma mode seeded at 1e-2, Gamma = 2.2, --cycles 20 0: growth (x1e4 in
<psi^2> by cycle ~13) and saturation (<psi^2> ~1.36).

    err_psi (mean of last 5) = |mean of the last 5 <psi^2> / the reference's - 1| (the saturated value
                               when the run reaches saturation)
--variants "label:options" ... replaces a psi study's variant list (reference: --reference, else the last).

Options: --exe (default build/release/bin/shaker-continuum), --out (scratch dir), --cycles T A
(transient, averaged), --phases P, --gamma, --extra "options for every run", --keep (reuse results).
"""
import argparse
import os
import shlex
import subprocess
import sys
import time

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

STUDIES = {
    # name: (variants [(label, options)], reference label)
    "dz": ([("dz=1", "-cont_dz 1"), ("dz=0.5", "-cont_dz 0.5"), ("dz=0.25", "-cont_dz 0.25"),
            ("dz=0.125", "-cont_dz 0.125")], "dz=0.125"),
    "scheme": ([("euler C=0.8", "-cont_scheme euler -cont_cfl 0.8"),
                ("euler C=0.4", "-cont_scheme euler -cont_cfl 0.4"),
                ("euler C=0.2", "-cont_scheme euler -cont_cfl 0.2"),
                ("ssp2 C=0.9", "-cont_scheme ssp2 -cont_cfl 0.9"),
                ("ssp2 C=0.8 f=0.2", "-cont_scheme ssp2 -cont_cfl 0.8 -cont_cooling_fraction 0.2"),
                ("ssp2 C=0.8", "-cont_scheme ssp2 -cont_cfl 0.8"),
                ("ssp2 C=0.4", "-cont_scheme ssp2 -cont_cfl 0.4"),
                ("ssp2 C=0.4 f=0.2", "-cont_scheme ssp2 -cont_cfl 0.4 -cont_cooling_fraction 0.2"),
                ("ssp3 C=1.6", "-cont_scheme ssp3 -cont_stages 4 -cont_cfl 1.6"),
                ("ssp3 C=1.0", "-cont_scheme ssp3 -cont_stages 4 -cont_cfl 1.0"),
                ("ssp3 C=0.5", "-cont_scheme ssp3 -cont_stages 4 -cont_cfl 0.5"),
                ("ssp3(9) C=4.8 (default)", "-cont_scheme ssp3 -cont_stages 9 -cont_cfl 4.8"),
                ("ref ssp3 C=0.1 f=0.01", "-cont_scheme ssp3 -cont_stages 4 -cont_cfl 0.1 -cont_cooling_fraction 0.01")],
               "ref ssp3 C=0.1 f=0.01"),
    "dilute": ([("default", ""),
                ("floor 1e-5", "-cont_density_floor 1e-5"),
                ("floor 1e-7", "-cont_density_floor 1e-7"),
                ("Dmax 1", "-cont_diffusivity_max 1"),
                ("Dmax 3", "-cont_diffusivity_max 3"),
                ("Dmax 30", "-cont_diffusivity_max 30"),
                ("Dmax 100", "-cont_diffusivity_max 100"),
                ("Tmax 20", "-cont_temperature_max 20"),
                ("Tmax 200", "-cont_temperature_max 200"),
                ("nu_max 0.62", "-cont_nu_max 0.62"),
                ("nu_max 0.635", "-cont_nu_max 0.635"),
                ("rusanov", "-cont_flux rusanov"),
                ("minmod", "-cont_limiter minmod"),
                ("height 40", "-cont_height 40"),
                ("height 160", "-cont_height 160")], "default"),
    # The laterally uniform column has no tangential flow: free slip and no slip coincide there, so the
    # column study compares the energy conditions.
    "bc": ([("adiabatic", "-cont_bc_plate adiabatic -cont_bc_ceiling adiabatic"),
            ("inelastic", "-cont_bc_plate inelastic -cont_bc_ceiling inelastic"),
            ("thermal T=0.5", "-cont_bc_plate thermal -cont_wall_temperature 0.5"),
            ("thermal T=2", "-cont_bc_plate thermal -cont_wall_temperature 2")], "adiabatic"),
}


# Time schemes on a growing stripe pattern: the pattern-forming sensitivity setting nu_t = 0.60 (docs/continuum.md
# "Onset"), where the lambda = 21 sigma mode grows at Gamma = 1.9. Cooling fraction f = 0.2 is the default; the
# "f/2" variants also halve the cooling limit, which decides most steps in this box, so that all step limits halve.
PSI_STUDIES = {
    # name: (variants, reference label, scene, options of every run, Gamma, (transient, averaged) cycles)
    "scheme_psi": ([("euler C=0.8", "-cont_scheme euler -cont_cfl 0.8"),
                    ("euler C=0.4", "-cont_scheme euler -cont_cfl 0.4"),
                    ("euler C=0.4 f=0.1", "-cont_scheme euler -cont_cfl 0.4 -cont_cooling_fraction 0.1"),
                    ("euler C=0.2 f=0.05", "-cont_scheme euler -cont_cfl 0.2 -cont_cooling_fraction 0.05"),
                    ("euler C=0.1 f=0.025", "-cont_scheme euler -cont_cfl 0.1 -cont_cooling_fraction 0.025"),
                    ("ssp2 C=0.9", "-cont_scheme ssp2 -cont_cfl 0.9"),
                    ("ssp2 C=0.8", "-cont_scheme ssp2 -cont_cfl 0.8"),
                    ("ssp2 C=0.8 f=0.1", "-cont_scheme ssp2 -cont_cfl 0.8 -cont_cooling_fraction 0.1"),
                    ("ssp2 C=0.4", "-cont_scheme ssp2 -cont_cfl 0.4"),
                    ("ssp2 C=0.4 f=0.1", "-cont_scheme ssp2 -cont_cfl 0.4 -cont_cooling_fraction 0.1"),
                    ("ssp3 C=1.6", "-cont_scheme ssp3 -cont_stages 4 -cont_cfl 1.6"),
                    ("ssp3 C=1.0", "-cont_scheme ssp3 -cont_stages 4 -cont_cfl 1.0"),
                    ("ssp3 C=1.6 f=0.1", "-cont_scheme ssp3 -cont_stages 4 -cont_cfl 1.6 -cont_cooling_fraction 0.1"),
                    ("ssp3 C=1.0 f=0.1", "-cont_scheme ssp3 -cont_stages 4 -cont_cfl 1.0 -cont_cooling_fraction 0.1"),
                    ("ssp3 C=0.2 f=0.02", "-cont_scheme ssp3 -cont_stages 4 -cont_cfl 0.2 -cont_cooling_fraction 0.02"),
                    ("ssp3(9) C=4.8 (default)", "-cont_scheme ssp3 -cont_stages 9 -cont_cfl 4.8"),
                    ("ssp3(9) C=4.8 f=0.1", "-cont_scheme ssp3 -cont_stages 9 -cont_cfl 4.8 -cont_cooling_fraction 0.1"),
                    ("ref ssp3 C=0.1 f=0.01", "-cont_scheme ssp3 -cont_stages 4 -cont_cfl 0.1 -cont_cooling_fraction 0.01")],
                   "ref ssp3 C=0.1 f=0.01", "scenes/paper-42-onset.yaml",
                   "-ly 6 -cont_height 40 -cont_dz 0.5 -cont_nu_transport 0.60 -seed 1", 1.9, (26, 0)),
    # The same on a pattern of the closures as specified with the MD's restitution law (docs/continuum.md
    # "Restitution law"): f* = 0.25, 84 x 6, the seeded lambda = 42 sigma mode grows at Gamma = 2.2 and saturates.
    "scheme_psi_law": ([("euler C=0.4", "-cont_scheme euler -cont_cfl 0.4"),
                        ("euler C=0.1 f=0.05", "-cont_scheme euler -cont_cfl 0.1 -cont_cooling_fraction 0.05"),
                        ("ssp2 C=0.8", "-cont_scheme ssp2 -cont_cfl 0.8"),
                        ("ssp2 C=0.4 f=0.1", "-cont_scheme ssp2 -cont_cfl 0.4 -cont_cooling_fraction 0.1"),
                        ("ssp3 C=1.6", "-cont_scheme ssp3 -cont_stages 4 -cont_cfl 1.6"),
                        ("ssp3(9) C=4.8 (default)", "-cont_scheme ssp3 -cont_stages 9 -cont_cfl 4.8"),
                        ("ssp3(9) C=4.8 f=0.1", "-cont_scheme ssp3 -cont_stages 9 -cont_cfl 4.8 -cont_cooling_fraction 0.1"),
                        ("ssp3(9) C=2.4 f=0.1", "-cont_scheme ssp3 -cont_stages 9 -cont_cfl 2.4 -cont_cooling_fraction 0.1"),
                        ("ref ssp3(9) C=0.6 f=0.025",
                         "-cont_scheme ssp3 -cont_stages 9 -cont_cfl 0.6 -cont_cooling_fraction 0.025")],
                       "ref ssp3(9) C=0.6 f=0.025", "scenes/paper-84-fstar0.25.yaml",
                       "-ly 6 -cont_height 40 -cont_dz 0.25 -cont_restitution_law bizon_thermal -cont_initial_mode 2 "
                       "-cont_initial_noise 1e-2 -seed 1", 2.2, (20, 0)),
}
STAGES = {"euler": 1, "ssp2": 2, "ssp3": 9}  # without -cont_stages (ssp3 had 4 before 2026-12-23)


def run(exe, scene, out, opts, cycles, phases, gamma, extra, keep, reader=None):
    reader = reader or read
    res = os.path.join(out, "results.h5")
    if keep and os.path.exists(res):
        with h5py.File(res, "r") as f:
            return reader(f)
    cmd = [exe, "-options_file_yaml", scene, "-output", out, "-transient_cycles", str(cycles[0]),
           "-average_cycles", str(cycles[1]), "-cont_profile_phases", str(phases), "-gamma", str(gamma),
           "-progress_interval", "1e9", "-cont_checkpoint_every", "0"] + shlex.split(extra) + shlex.split(opts)
    os.makedirs(out, exist_ok=True)
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.time() - t0
    with open(os.path.join(out, "log.txt"), "w") as log:
        log.write(" ".join(cmd) + "\n" + p.stdout + p.stderr)
    if p.returncode != 0:
        print("FAILED:", " ".join(cmd), "\n", p.stdout[-2000:], p.stderr[-2000:], file=sys.stderr)
        return None
    with h5py.File(res, "a") as f:
        f.require_group("study").attrs["wall"] = wall
        return reader(f)


def read_psi(f):
    """Per cycle: <psi^2>, mean z_cm, z_cm(x, y) at the sample phase; cost per cycle."""
    s = f["series"]
    cyc = s["cycle"][:]
    g = f["fields/zcm"]
    zcm = {int(round(float(g[k].attrs.get("cycle", int(k))))): g[k][:] for k in g}
    n = float(len(cyc))
    c = f["config"].attrs
    cells = (c["lx"] / c["cont_dx"]) * (c["ly"] / c["cont_dx"]) * (c["cont_height"] / c["cont_dz"])
    steps = float(f["summary"].attrs.get("steps", np.nan))
    return {"cycle": cyc, "psi2": s["psi2"][:], "mean": s["mean"][:], "zcm": zcm,
            "negative": float(s["negative_cells"][-1]) / (steps * cells),  # the series column is a running total
            "steps": steps / n,
            "wall": float(f["study"].attrs["wall"]) / n if "study" in f else np.nan}


def run_variants(a, variants, scene, cycles, gamma, extra, reader=None):
    """Runs every (label, options) variant of a study in its own directory under a.out/a.study."""
    results = {}
    for label, opts in variants:
        d = os.path.join(a.out, a.study, "".join(c if c.isalnum() else "_" for c in label))
        results[label] = run(a.exe, scene, d, opts, cycles, a.phases, gamma, extra, a.keep, reader)
    return results


def psi_study(a):
    variants, ref, scene, base, gamma, cycles = PSI_STUDIES[a.study]
    if a.variants:  # --variants "label:options" ... replace the study's list (--reference, else the last)
        variants = [tuple(v.split(":", 1)) for v in a.variants]
        ref = a.reference or variants[-1][0]
    scene = a.scene or os.path.join(ROOT, scene)
    gamma = a.gamma if a.gamma is not None else gamma
    cycles = a.cycles or cycles
    extra = (base + " " + a.extra).strip()
    results = run_variants(a, variants, scene, cycles, gamma, extra, read_psi)
    r0 = results.get(ref)
    print(f"\nstudy {a.study}: {os.path.relpath(scene, ROOT)} `{extra}`, Gamma = {gamma}, {cycles[0]} cycles, "
          f"reference '{ref}'; <psi^2> errors over cycles >= {a.psi_from}\n")
    print("| variant | options | max rel err <psi^2> (growth) | rel err <psi^2> (last cycle) | growth rate of "
          "<psi^2> /cycle (last 10) | rel err <psi^2> (mean of last 5 cycles) | max abs err z_cm(x, y) (sigma) | max abs err <z_cm> (sigma) | s / cycle | "
          "steps / cycle | RHS evals / cycle | raw negatives / cell update |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for label, opts in variants:
        r = results[label]
        if r is None:
            print(f"| {label} | `{opts}` | failed | | | | | | | | | |")
            continue
        words = shlex.split(opts)
        scheme = words[words.index("-cont_scheme") + 1] if "-cont_scheme" in words else "ssp3"  # the default
        stages = int(words[words.index("-cont_stages") + 1]) if "-cont_stages" in words else 0
        stages = stages or STAGES[scheme]  # -cont_stages 0: the scheme's own
        last = r["cycle"][-10:]
        rate = np.polyfit(last, np.log(np.maximum(r["psi2"][-10:], 1e-300)), 1)[0]
        if r0 is not None and label != ref:
            n = min(len(r["cycle"]), len(r0["cycle"]))
            sel = r["cycle"][:n] >= a.psi_from
            rel = np.abs(r["psi2"][:n] / r0["psi2"][:n] - 1)
            ep, el = f"{np.max(rel[sel]):.2e}", f"{rel[n - 1]:.2e}"
            e5 = f"{abs(np.mean(r['psi2'][n - 5:n]) / np.mean(r0['psi2'][n - 5:n]) - 1):.2e}"
            em = f"{np.max(np.abs(r['mean'][:n] - r0['mean'][:n])):.2e}"
            common = sorted(set(r["zcm"]) & set(r0["zcm"]))
            ez = f"{max(np.max(np.abs(r['zcm'][c] - r0['zcm'][c])) for c in common):.2e}" if common else "n/a"
        else:
            ep = el = em = ez = e5 = "(ref)"
        print(f"| {label} | `{opts}` | {ep} | {el} | {rate:+.4f} | {e5} | {ez} | {em} | {r['wall']:.3g} | "
              f"{r['steps']:.0f} | {r['steps'] * stages:.0f} | {r['negative']:.1e} |")
    if r0 is not None:
        print("\nreference <psi^2> per cycle:", " ".join(f"{int(c)}:{p:.3e}" for c, p in zip(r0["cycle"], r0["psi2"])))


def read(f):
    p = f["profiles"]
    cyc = float(len(f["series/cycle"]))
    return {"zcm": p["zcm"][:], "density": p["density"][:], "temperature": p["temperature"][:],
            "z": p["z"][:], "steps": float(f["summary"].attrs.get("steps", np.nan)) / cyc,
            "wall": float(f["study"].attrs["wall"]) / cyc if "study" in f else np.nan,
            "floor": float(f["summary"].attrs.get("floor_mass", np.nan))}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--study", default="dz", choices=list(STUDIES) + list(PSI_STUDIES) + ["custom"])
    ap.add_argument("--variants", nargs="*", default=[])
    ap.add_argument("--reference", default=None)
    ap.add_argument("--exe", default=os.path.join(ROOT, "build/release/bin/shaker-continuum"))
    ap.add_argument("--scene", default=None, help="default scenes/paper-uniform-profiles.yaml (scheme_psi: its own)")
    ap.add_argument("--out", default="/tmp/continuum-study")
    ap.add_argument("--cycles", nargs=2, type=int, default=None, help="default 15 5 (scheme_psi: 26 0)")
    ap.add_argument("--phases", type=int, default=32)
    ap.add_argument("--gamma", type=float, default=None, help="default 2.2 (scheme_psi: 1.9)")
    ap.add_argument("--psi_from", type=int, default=6, help="scheme_psi: first cycle of the <psi^2> error "
                    "(after the decay of the initial grid-scale noise)")
    ap.add_argument("--extra", default="")
    ap.add_argument("--keep", action="store_true")
    a = ap.parse_args()
    if a.study in PSI_STUDIES:
        psi_study(a)
        return
    a.scene = a.scene or os.path.join(ROOT, "scenes/paper-uniform-profiles.yaml")
    a.cycles = a.cycles or [15, 5]
    a.gamma = 2.2 if a.gamma is None else a.gamma
    if a.study == "custom":
        variants = [tuple(v.split(":", 1)) for v in a.variants]
        ref = a.reference or variants[-1][0]
    else:
        variants, ref = STUDIES[a.study]
    results = run_variants(a, variants, a.scene, a.cycles, a.gamma, a.extra)
    r0 = results.get(ref)
    print(f"\nstudy {a.study}: Gamma = {a.gamma}, cycles {a.cycles[0]} + {a.cycles[1]}, {a.phases} phases, "
          f"reference '{ref}'\n")
    print("| variant | options | max abs err z_cm (sigma) | rms err n(z) | s / cycle | steps / cycle | floor mass |")
    print("|---|---|---|---|---|---|---|")
    for label, opts in variants:
        r = results[label]
        if r is None:
            print(f"| {label} | `{opts}` | failed | | | | |")
            continue
        if r0 is not None:
            ez = np.max(np.abs(r["zcm"] - r0["zcm"]))
            nb = min(r["density"].shape[1], r0["density"].shape[1])
            en = np.sqrt(np.mean((r["density"][:, :nb] - r0["density"][:, :nb]) ** 2))
        else:
            ez = en = np.nan
        print(f"| {label} | `{opts}` | {ez:.2e} | {en:.2e} | {r['wall']:.3g} | {r['steps']:.0f} | {r['floor']:.1e} |")
    if r0 is not None:
        print("\nreference z_cm over the cycle (phase: z_cm):",
              " ".join(f"{i / len(r0['zcm']):.3f}:{z:.4f}" for i, z in enumerate(r0["zcm"])))


if __name__ == "__main__":
    main()
