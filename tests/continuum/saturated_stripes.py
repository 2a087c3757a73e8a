#!/usr/bin/python3
"""Regression (ctest continuum.saturated_stripes): stripes grown to saturation must not collapse the step.

  saturated_stripes.py <shaker-continuum> <outdir>

The quasi-2-D 42 x 6 box (21 x 3 columns of 2 sigma, dz = 0.5, ceiling 40), Gamma = 2.1, with the dense
transport capped at nu_t = 0.60 (the sensitivity setting under which the layer forms stripes: growth
0.58 per cycle of the lambda = 21 mode). With a purely central lateral flux (-cont_lateral_shock 0) the
step collapsed at cycle 22 (t = 126.8: dt = 1.8e-9, advective rate 4.4e8) once the stripes were large:
at a stripe's flank the density falls laterally from ~0.2 to the floor within one column, the central
flux is not positive there, and the floor cells took speeds of 1e8. The default sensor-switched second
difference (-cont_lateral_shock 0.5) makes the flux Rusanov at such flanks only. Checked, 40 cycles:
  * the run finishes (a collapse below -cont_dt_floor stops it with an error) and every series value is finite;
  * the pattern saturates: the power of the lambda = 21 sigma x mode of z_cm (2 sigma columns, averaged
    over y) over the last 4 cycles varies by < 2% (measured 0.0526-0.0527 sigma^2 from cycle 34 on) and
    is > 1e4 times its value at cycle 3 (measured 1.8e5: growth to saturation, not a flat layer);
  * the stripes are two wavelengths of 21 sigma (P_max > 0.9, measured 1.0), and <psi^2> > 0.05 sigma^2
    (measured 0.107).
"""
import os
import subprocess
import sys

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "..", "..", "scenes", "paper-42-onset.yaml")


def mode_power(z, lx):
    psi = z - z.mean()
    a = np.fft.rfft(psi, axis=1) / psi.shape[1]
    m = int(round(lx / 21.0))
    return float(np.mean(np.abs(a[:, m]) ** 2))


def main():
    exe, out = sys.argv[1:3]
    cmd = [exe, "-options_file_yaml", SCENE, "-ly", "6", "-cont_height", "40", "-cont_dz", "0.5",
           "-cont_nu_transport", "0.60", "-gamma", "2.1", "-transient_cycles", "40", "-average_cycles", "0",
           "-output", out, "-progress_interval", "60"]
    print(" ".join(cmd), flush=True)
    if subprocess.run(cmd).returncode != 0:
        print("run failed (collapse?)")
        return 1
    with h5py.File(os.path.join(out, "results.h5"), "r") as f:
        s = {k: f["series/" + k][:] for k in f["series"]}
        keys = sorted(f["fields/zcm"].keys())
        power = [mode_power(f["fields/zcm/" + k][()], 42.0) for k in keys]
    last = np.array(power[-4:])
    checks = [
        ("40 cycles", len(s["cycle"]) == 40),
        ("finite series", all(np.all(np.isfinite(v)) for v in s.values())),
        ("saturated (last 4 cycles within 2%%): %s" % last, last.max() / last.min() < 1.02),
        ("grown > 1e4 x since cycle 3: %.3g / %.3g" % (power[-1], power[2]), power[-1] > 1e4 * power[2]),
        ("P_max > 0.9: %.3f" % s["pmax"][-1], s["pmax"][-1] > 0.9),
        ("<psi^2> > 0.05: %.4f" % s["psi2"][-1], s["psi2"][-1] > 0.05),
    ]
    ok = True
    for what, good in checks:
        print(("ok    " if good else "FAIL  ") + what)
        ok = ok and good
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
