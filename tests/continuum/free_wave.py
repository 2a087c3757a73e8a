#!/usr/bin/python3
"""The layer's surface gravity wave with a contact pressure, and its Faraday resonance (ctest label regression;
docs/continuum.md "Contact pressure", "The mechanism").

  free_wave.py <shaker-continuum> <outdir>

A 42 x 6 box at f* = 0.25 (ceiling 20 sigma), contact pressure P_c = 1e-6, one seeded lateral mode:
  * at Gamma = 0 the layer settles on the plate and the mode rings down (tools/continuum_free_wave.py fits
    a damped cosine from t = 30): for lambda = 42 sigma its frequency omega0 lies within 6 % of the inviscid
    surface gravity wave sqrt(g k tanh(k h)) of a layer of depth h = 2 <z_cm> (measured 0.302 against 0.310 at
    h = 5.08: compressibility, the diffuse surface and viscosity lower it by 2.5 %; a wrong lateral pressure
    gradient, gravity or mass would miss by more), and for lambda = 21 sigma within 15 % (measured 10 % low:
    k h = 1.5, where the layer's diffuse surface matters more);
  * its damping is viscous: beta grows by a factor 1.6-2.2 with the transport coefficients doubled
    (-cont_transport_scale 2; measured 1.9, the rest numerical and collisional-cooling damping) and by 2.5-4.5
    at half the wavelength (k^2 gives 4; measured 3.5);
  * driven at Gamma = 0.45 (below the Faraday threshold 0.68) and 0.75 (above it), the seeded lambda = 42 sigma
    mode's power changes at the rate of the damped Mathieu equation of that free wave, x'' + 2 beta x' + omega0^2
    (1 - Gamma sin(omega t)) x = 0 (its exact Floquet rate; tools/continuum_free_wave.py), fitted from cycle 3
    over 30 cycles, to 0.06 per cycle (measured differences 0.013 and 0.044: the Mathieu model's constant
    damping is an idealisation of the layer's, and the fit window holds a little of the settling).
"""
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
import continuum_free_wave as fw  # noqa: E402
import continuum_mode_rates as cmr  # noqa: E402

import h5py  # noqa: E402
import numpy as np  # noqa: E402

SCENE = os.path.join(HERE, "..", "..", "scenes", "paper-84-fstar0.25.yaml")
BASE = ["-options_file_yaml", SCENE, "-lx", "42", "-ly", "6", "-cont_height", "20", "-cont_initial_noise", "1e-4",
        "-cont_contact_pressure", "1e-6", "-average_cycles", "0", "-cont_profiles", "false", "-progress_interval", "600"]


def run(exe, out, opts):
    cmd = [exe] + BASE + opts + ["-output", out]
    print(" ".join(cmd), flush=True)
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(p.stdout.strip().splitlines()[-1] if p.stdout.strip() else "(no output)")
    if p.returncode != 0:
        print(p.stdout)
        raise SystemExit(f"run failed: {out}")
    return os.path.join(out, "results.h5")


def free(exe, out, mode, extra=()):
    """omega0, beta and the layer depth 2 <z_cm> of a free wave at Gamma = 0 (sampled every 0.93)."""
    path = run(exe, out, ["-gamma", "0", "-fstar", "2.5", "-transient_cycles", "120", "-cont_initial_mode", str(mode)]
               + list(extra))
    t, a, info = fw.signed_amplitude(path)
    r = fw.fit_free_wave(t[t >= 30], a[t >= 30])
    with h5py.File(path, "r") as f:
        depth = 2.0 * float(np.mean(f["series/mean"][-20:]))
    return r, depth, info


def main():
    exe, out = sys.argv[1:3]
    ok = True
    r42, h, info = free(exe, os.path.join(out, "free-42"), 1)
    r21, _, _ = free(exe, os.path.join(out, "free-21"), 2)
    r42v, _, _ = free(exe, os.path.join(out, "free-42-ts2"), 1, ["-cont_transport_scale", "2"])
    for lam, r, tol in ((42.0, r42, 0.06), (21.0, r21, 0.15)):
        k = 2 * math.pi / lam
        inviscid = math.sqrt(k * math.tanh(k * h))
        good = abs(r["omega0"] / inviscid - 1) < tol
        print(f"lambda {lam:g}: omega0 {r['omega0']:.4f}, inviscid {inviscid:.4f} (h = {h:.3f}), beta {r['beta']:.4f}: "
              f"{'ok' if good else 'WRONG'} (tolerance {tol:.0%})")
        ok &= good
    ratio_v, ratio_k = r42v["beta"] / r42["beta"], r21["beta"] / r42["beta"]
    good = 1.6 < ratio_v < 2.2 and 2.5 < ratio_k < 4.5
    print(f"damping: x{ratio_v:.2f} with the transport doubled, x{ratio_k:.2f} at half the wavelength: "
          f"{'ok' if good else 'WRONG'}")
    ok &= good
    omega = 2 * math.pi * 0.25 / math.sqrt(info["height"])
    for g in (0.45, 0.75):
        d = os.path.join(out, f"driven-{g}")
        run(exe, d, ["-gamma", str(g), "-transient_cycles", "30", "-cont_initial_mode", "1"])
        measured = cmr.rate_of(os.path.join(d, "results.h5"), 3)["rate"]
        predicted = fw.faraday(r42["omega0"], r42["beta"], omega, g)[2]
        good = abs(measured - predicted) < 0.06
        print(f"Gamma {g}: rate {measured:+.3f} per cycle, Mathieu (Floquet) {predicted:+.3f}: {'ok' if good else 'WRONG'}")
        ok &= good
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
