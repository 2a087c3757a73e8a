#!/usr/bin/env bash
# shaker-fit end to end on CSV input (no SH runs): analytic SH-like curves whose shape depends on F are
# written as an SH sweep CSV for F in {0.005, 0.007, 0.01, 0.014, 0.02}; the "measured" curves are the
# F = 0.01 ones mapped with Gamma_c^MF = 1.965 and scaled by 2. The fit must return F = 0.01 (a node,
# R^2 = 0 there), Gamma_c^MF = 1.965 and scale 2, and write fit.h5 and fit.csv. The data CSV starts with
# comment lines.
#   usage: fit_cli.sh <shaker-fit> <scratch dir>
set -euo pipefail
exe=$1
dir=$2
rm -rf "$dir"
mkdir -p "$dir"
/usr/bin/python3 - "$dir" <<'PY'
import sys
import numpy as np
d = sys.argv[1]
def curves(F, eps):
    shift = 1.8 * F ** (2 / 3)
    psi2 = F * np.exp(3 * eps / F ** (2 / 3) * 0.05)
    pmax = 0.3 + 0.65 / (1 + np.exp(-(eps - shift) / 0.02))
    return psi2, pmax
eps = np.round(np.arange(-0.2, 0.2001, 0.01), 10)
with open(f"{d}/sweep.csv", "w") as f:
    f.write("eps,noise,psi2_mean,psi2_sem,pmax_mean,pmax_sem\n")
    for F in [0.005, 0.007, 0.01, 0.014, 0.02]:
        p, q = curves(F, eps)
        for e, a, b in zip(eps, p, q):
            f.write(f"{e:.10g},{F},{a:.17g},{1e-4 * a:.17g},{b:.17g},0.001\n")
g = np.arange(1.7, 2.3001, 0.025)
e = (g - 1.965) / 1.965
p, q = curves(0.01, e)
with open(f"{d}/data.csv", "w") as f:
    # comment lines before the header are skipped (a bug once took the first line for the header)
    f.write("# synthetic measured curves\n#\ngamma,psi2,pmax,psi2_sem,pmax_sem\n")
    for a, b, c in zip(g, p, q):
        f.write(f"{a:.17g},{2 * b:.17g},{c:.17g},{2e-4 * b:.17g},0.001\n")
PY
"$exe" -fit_data "$dir/data.csv" -fit_sh_sweep "$dir/sweep.csv" -output "$dir/fit"
/usr/bin/python3 - "$dir/fit" <<'PY'
import sys
import h5py
f = h5py.File(sys.argv[1] + "/fit.h5", "r")
a = f["fit"].attrs
print({k: a[k] for k in ("noise", "noise_lo", "noise_hi", "gamma_mf", "gamma_lr", "scale", "delta_eps")})
ok = abs(a["noise"] / 0.01 - 1) < 0.05 and abs(a["gamma_mf"] - 1.965) < 0.005 and abs(a["scale"] / 2 - 1) < 0.05
ok &= a["noise_lo"] <= 0.01 <= a["noise_hi"] and len(f["r2/noise"]) == 5 and "provenance" in f
open(sys.argv[1] + "/fit.csv").readline()
sys.exit(0 if ok else 1)
PY
