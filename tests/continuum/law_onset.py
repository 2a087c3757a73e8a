#!/usr/bin/python3
"""Regression (ctest continuum.law_onset, label regression): with the MD's restitution law in the closures
(-cont_restitution_law bizon_thermal) the flat layer at f* = 0.25 is unstable above Gamma_c ~ 2.12 and
stable below (docs/continuum.md "Neutral curves with the MD's law").

  law_onset.py <shaker-continuum> <outdir>

One seeded mode, lambda = 32 sigma (m = 1 in a 32 x 6 box, near the critical wavelength 32-36 sigma),
Delta z = 0.25, ceiling 40 sigma, 12 cycles, rate of the mode's power fitted over cycles 5-12
(tools/continuum_mode_rates.py). Measured 2026-12-24: -0.928 per cycle at Gamma = 2.05, +0.356 at 2.15
(zero at 2.119). Checked: the rate at 2.05 < -0.4 and at 2.15 > +0.15 (the margins are half the measured
rates, far beyond the bits-level changes a correct code change could make, and far inside what a wrong
law, closure or boundary condition does: the paper's constant e gives -1.42 at Gamma = 2.2 for 42 sigma);
no negative cell was left (every series value finite) and the runs finished.
"""
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
import continuum_mode_rates  # noqa: E402

SCENE = os.path.join(HERE, "..", "..", "scenes", "paper-84-fstar0.25.yaml")


def run(exe, out, gamma):
    cmd = [exe, "-options_file_yaml", SCENE, "-lx", "32", "-ly", "6", "-gamma", str(gamma), "-cont_height", "40",
           "-cont_initial_mode", "1", "-cont_initial_noise", "1e-2", "-cont_restitution_law", "bizon_thermal",
           "-transient_cycles", "12", "-average_cycles", "0", "-output", out, "-progress_interval", "60"]
    print(" ".join(cmd), flush=True)
    if subprocess.run(cmd).returncode != 0:
        return None
    return continuum_mode_rates.rate_of(os.path.join(out, "results.h5"))


def main():
    exe, out = sys.argv[1:3]
    below = run(exe, os.path.join(out, "gamma-2.05"), 2.05)
    above = run(exe, os.path.join(out, "gamma-2.15"), 2.15)
    checks = [("both runs finished", below is not None and above is not None)]
    if below is not None and above is not None:
        checks += [("f* = 0.25: %g" % below["fstar"], abs(below["fstar"] - 0.25) < 1e-12),
                   ("rate at Gamma 2.05 < -0.4: %+.3f" % below["rate"], below["rate"] < -0.4),
                   ("rate at Gamma 2.15 > +0.15: %+.3f" % above["rate"], above["rate"] > 0.15)]
    ok = True
    for name, good in checks:
        print(("ok   " if good else "FAIL ") + name)
        ok &= bool(good)
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
