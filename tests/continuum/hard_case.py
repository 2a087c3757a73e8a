#!/usr/bin/python3
"""Continuum hard case (ctest label validation): a long run must finish without a NaN, a negative
density or temperature, or a collapse of the time step.

  hard_case.py <shaker-continuum> <outdir> <gamma> <fstar> <cycles> [extra solver options...]

Runs the laterally uniform column (scenes/paper-uniform-profiles.yaml, the scene's own grid) unless the
extra options say otherwise, then checks the results file:
  * the run reached <cycles> cycles (a collapse below -cont_dt_floor = 1e-7 stops it with an error);
  * every series value is finite (psi2, mean, dt_min, nu_max, mass_drift);
  * the state never holds n < 0 or T < 0 (the floors reset such cells after every step), and the scheme
    produced them rarely: negative_cells (raw n <= 0 anywhere, or T < 0 at n >= 10 n_floor, before the
    floors) at most 1e-8 per cell update; vacuum_negative_cells (T < 0 in the near-vacuum n < 10 n_floor,
    where the cold atmosphere falls with ~500 times more kinetic than internal energy and the total-energy
    update's truncation error in E - kinetic exceeds 1.5 n T_floor) at most 1e-5 per cell update (the
    largest measured, Gamma = 2.2, f* = 0.4174: 2.4e-6; docs/continuum.md "Hard cases");
  * the smallest physical step stayed above 1e-6, ten times the stated floor;
  * |mass_drift| < 1e-9 with the conservative floor (-cont_floor_conserve, the default: the mass the
    density floor adds is taken back from the layer at every cycle's end, so the drift is the integer
    mass count's rounding, ~1e-10), < 1e-3 without it (what the floor may add over 500 cycles; measured
    up to 1.04e-3 at Gamma = 2.2, f* = 0.25); the floor's mass is reported either way;
  * the layer stays on the plate side: 0 < z_cm < 40 sigma at every sample.
"""
import os
import subprocess
import sys

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "..", "..", "scenes", "paper-uniform-profiles.yaml")


def main():
    exe, out, gamma, fstar, cycles = sys.argv[1:6]
    extra = sys.argv[6:]
    cmd = [exe, "-options_file_yaml", SCENE, "-gamma", gamma, "-fstar", fstar, "-transient_cycles", cycles,
           "-average_cycles", "0", "-output", out, "-progress_interval", "60", "-cont_profiles", "false"] + extra
    print(" ".join(cmd), flush=True)
    if not os.environ.get("HARD_CASE_CHECK_ONLY"):  # set: check an existing <outdir> without running
        p = subprocess.run(cmd)
        if p.returncode != 0:
            print("run failed")
            return 1
    ok = True
    with h5py.File(os.path.join(out, "results.h5"), "r") as f:
        s = {k: f["series/" + k][:] for k in f["series"]}
        c = f["config"].attrs
        cells = round(float(c["cont_height"]) / float(c["cont_dz"]))
        lateral = c["cont_lateral"].decode() if isinstance(c["cont_lateral"], bytes) else str(c["cont_lateral"])
        if lateral == "resolved":
            cells *= round(float(c["lx"]) / float(c["cont_dx"])) * round(float(c["ly"]) / float(c["cont_dx"]))
        conserve = "true" in str(c.get("cont_floor_conserve", "false")).lower()
    n = len(s["cycle"])
    steps = float(np.sum(s["steps"]))
    vac = float(s["vacuum_negative_cells"][-1]) if "vacuum_negative_cells" in s else 0.0
    removed = float(s["floor_mass_removed"][-1]) if "floor_mass_removed" in s else 0.0
    drift_bound = 1e-9 if conserve else 1e-3
    checks = [
        ("cycles completed", n == int(cycles), n),
        ("finite series", all(np.all(np.isfinite(s[k])) for k in ("psi2", "mean", "dt_min", "nu_max", "mass_drift")), ""),
        ("raw negative n or T <= 1e-8 per cell update", s["negative_cells"][-1] <= 1e-8 * steps * cells,
         f"{s['negative_cells'][-1]:.0f} in {steps:.3g} steps x {cells} cells"),
        ("raw T < 0 in the near-vacuum <= 1e-5 per cell update", vac <= 1e-5 * steps * cells,
         f"{vac:.0f} ({vac / (steps * cells):.2g} per cell update)"),
        ("dt_min > 1e-6", s["dt_min"].min() > 1e-6, s["dt_min"].min()),
        (f"|mass drift| < {drift_bound:g}", float(np.abs(s["mass_drift"]).max()) < drift_bound,
         f"{float(np.abs(s['mass_drift']).max()):.3g} (floor added {s['floor_mass'][-1]:.3g}, removed {removed:.3g})"),
        ("0 < z_cm < 40", bool(np.all((s["mean"] > 0) & (s["mean"] < 40))), (s["mean"].min(), s["mean"].max())),
    ]
    for name, good, value in checks:
        ok &= bool(good)
        print(f"{name}: {'ok' if good else 'FAIL'} ({value})")
    rejected = int(s["rejected_steps"][-1]) if "rejected_steps" in s else 0
    print(f"max nu {s['nu_max'].max():.4f}, min dt {s['dt_min'].min():.3e}, z_cm {s['mean'][-1]:.4f}, "
          f"steps rejected and redone smaller {rejected}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
