#!/usr/bin/python3
"""tools/continuum_mode_rates.py on synthetic runs with known answers: the seeded mode's power grows or
decays at the rate put in (to 1e-9, from the fit over cycles >= 5, whatever the first cycles do and
whatever another mode does), the wavelength is L_x / m from the run's configuration, the one-cycle
rates bracket the fit, and a run without a seeded mode is refused; the neutral curve recovers the Gamma
where a rate linear in Gamma vanishes (to 1e-9), per wavelength and f*, and its lowest point."""
import os
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
import continuum_mode_rates as tool  # noqa: E402

NY = 3


def write_run(d, lx, m, gamma, rate, wobble=0.0, fstar=None, dx=None, attrs=None):
    """z_cm = 4 + A(c) cos(2 pi m x / lx) + a disturbing mode m + 1; the power of mode m grows as exp(rate c)
    from cycle 5 on, after two cycles that change it by decades."""
    os.makedirs(d)
    nx = int(lx / 2)
    x = (np.arange(nx) + 0.5) * 2.0
    with h5py.File(os.path.join(d, "results.h5"), "w") as f:
        f.create_group("config").attrs.update({"lx": lx, "gamma": gamma, "cont_initial_mode": m})
        if fstar is not None:
            f["config"].attrs.update({"fstar": fstar, "cont_dz": 0.25})
        if dx is not None:
            f["config"].attrs["cont_dx"] = dx
        f["config"].attrs.update(attrs or {})
        for c in range(1, 13):
            amp = 1e-3 * np.exp(0.5 * rate * c) * (1e2 if c < 3 else 1.0) * (1 + wobble * (c % 2) * (c < 5))
            z = 4.0 + amp * np.cos(2 * np.pi * m * x / lx) + 1e-2 * np.cos(2 * np.pi * (m + 1) * x / lx)
            f.create_dataset(f"fields/zcm/{c:09d}", data=np.tile(z, (NY, 1))).attrs["cycle"] = float(c)


ok = True
with tempfile.TemporaryDirectory() as root:
    write_run(os.path.join(root, "a"), 84.0, 4, 2.2, 0.56, wobble=0.5)
    write_run(os.path.join(root, "b"), 24.0, 1, 2.2, -1.6)
    write_run(os.path.join(root, "c"), 42.0, 2, 3.0, -0.345)
    rows = {os.path.basename(r["run"]): r for r in (tool.rate_of(os.path.join(root, n, "results.h5")) for n in "abc")}
    for n, want, lam in (("a", 0.56, 21.0), ("b", -1.6, 24.0), ("c", -0.345, 21.0)):
        r = rows[n]
        good = abs(r["rate"] - want) < 1e-9 and abs(r["wavelength"] - lam) < 1e-12
        good &= r["rate_min"] - 1e-9 <= r["rate"] <= r["rate_max"] + 1e-9
        print(n, r["rate"], r["wavelength"], r["rate_min"], r["rate_max"], "ok" if good else "WRONG")
        ok &= good
    # The command line: a table and a CSV with the comment line.
    out = os.path.join(root, "rates.csv")
    ok &= tool.main([os.path.join(root, n) for n in "abc"] + ["--csv", out, "--note", "synthetic"]) == 0
    with open(out) as f:
        lines = f.read().splitlines()
    ok &= lines[0] == "# synthetic" and len(lines) == 5
    # The contact pressure is read from the run's configuration (0 and nu_s 0.5 when the file has none) and
    # separates groups: the same Gamma and wavelength with P_c = 1e-4 is another curve.
    d = os.path.join(root, "contact")
    write_run(d, 42.0, 2, 2.2, 0.3, attrs={"cont_contact_pressure": 1e-4, "cont_contact_nu": 0.55})
    rc = tool.rate_of(os.path.join(d, "results.h5"))
    good = rc["contact_pressure"] == 1e-4 and rc["contact_nu"] == 0.55 and rows["c"]["contact_pressure"] == 0.0
    good &= tool.group(rc) != tool.group(rows["c"])
    print("contact pressure column", "ok" if good else "WRONG")
    ok &= good
    # The transport scale (-cont_transport_scale, 1 when the file has none) separates groups too.
    d = os.path.join(root, "scaled")
    write_run(d, 42.0, 2, 2.2, 0.3, attrs={"cont_transport_scale": 4.0})
    rs = tool.rate_of(os.path.join(d, "results.h5"))
    good = rs["transport_scale"] == 4.0 and rows["c"]["transport_scale"] == 1.0 and tool.group(rs) != tool.group(rows["c"])
    print("transport scale column", "ok" if good else "WRONG")
    ok &= good
    # A run without a seeded mode is refused.
    d = os.path.join(root, "random")
    write_run(d, 42.0, 2, 2.2, 0.1)
    with h5py.File(os.path.join(d, "results.h5"), "a") as f:
        f["config"].attrs["cont_initial_mode"] = 0
    try:
        tool.rate_of(os.path.join(d, "results.h5"))
        ok = False
        print("a random-seed run was accepted")
    except ValueError as e:
        print("refused:", e)
    # The neutral curve: rate = a (Gamma - Gamma_n(lambda)), Gamma_n = 2.13 (28 sigma), 2.11 (32), none
    # in range (20: all decaying); at another f* 2.25 (28). Lowest point at f* 0.25: 2.11 at 32 sigma.
    want = {(0.25, 28.0): 2.13, (0.25, 32.0): 2.11, (0.30, 28.0): 2.25}
    runs = []
    for (fs, lam), gn in list(want.items()) + [((0.25, 20.0), 2.5)]:
        for g in (2.05, 2.1, 2.15, 2.2, 2.3):
            d = os.path.join(root, f"n{fs}-{lam}-{g}")
            write_run(d, lam, 1, g, 1.7 * (g - gn), fstar=fs)
            runs.append(tool.rate_of(os.path.join(d, "results.h5")))
    # At f* 0.30 a wavelength that grows at every Gamma run from 2.2 <= 2.25: Gamma_c is an upper bound.
    for g in (2.2, 2.3):
        d = os.path.join(root, f"grow-{g}")
        write_run(d, 24.0, 1, g, 0.4, fstar=0.30)
        runs.append(tool.rate_of(os.path.join(d, "results.h5")))
    # The same f* and wavelength at dx = 1 is a curve of its own (zero at 2.07), not mixed into dx = 2's.
    for g in (2.05, 2.1):
        d = os.path.join(root, f"dx1-{g}")
        write_run(d, 28.0, 1, g, 1.7 * (g - 2.07), fstar=0.25, dx=1.0)
        runs.append(tool.rate_of(os.path.join(d, "results.h5")))
    # Runs of another restitution law or lateral dissipation are curves of their own as well (they were
    # mixed into one before the law and eps4 joined the grouping).
    for g in (2.05, 2.1):
        for n, attrs in (("law", {"cont_restitution_law": "bizon_thermal"}), ("eps4", {"cont_lateral_dissipation": 0.0})):
            d = os.path.join(root, f"{n}-{g}")
            write_run(d, 28.0, 1, g, 1.7 * (g - 2.06), fstar=0.25, attrs=attrs)
            runs.append(tool.rate_of(os.path.join(d, "results.h5")))
    curve, critical = tool.neutral_curve(runs)
    other = [c for c in curve if c["law"] == "bizon_thermal" or c["lateral_dissipation"] == 0.0]
    good = len(other) == 2 and all(abs(c["gamma_n"] - 2.06) < 1e-9 for c in other)
    print("law / eps4 curves", [(c["law"], c["lateral_dissipation"], c["gamma_n"]) for c in other],
          "ok" if good else "WRONG")
    ok &= good
    curve = [c for c in curve if c not in other]
    critical = [c for c in critical if c["law"] == "constant" and c["lateral_dissipation"] != 0.0]
    fine = [c for c in curve if c["dx"] == 1.0]
    good = len(fine) == 1 and abs(fine[0]["gamma_n"] - 2.07) < 1e-9
    print("dx = 1 curve", [(c["wavelength"], c["gamma_n"]) for c in fine], "ok" if good else "WRONG")
    ok &= good
    low1 = [c for c in critical if c["dx"] == 1.0]
    ok &= len(low1) == 1 and abs(low1[0]["gamma_n"] - 2.07) < 1e-9
    curve = [c for c in curve if c["dx"] == 2.0]
    critical = [c for c in critical if c["dx"] == 2.0]
    for c in curve:
        key = (c["fstar"], c["wavelength"])
        if key in want:
            good = abs(c["gamma_n"] - want[key]) < 1e-9
        else:
            good = c["gamma_n"] is None and c["kind"] == ("all growing" if key == (0.30, 24.0) else "all decaying")
        print("neutral", key, c["gamma_n"], c.get("kind"), [c["below"], c["above"]], "ok" if good else "WRONG")
        ok &= good
    low = {c["fstar"]: (c["gamma_n"], c["wavelength"]) for c in critical}
    good = abs(low[0.25][0] - 2.11) < 1e-9 and low[0.25][1] == 32.0 and abs(low[0.30][0] - 2.25) < 1e-9
    flags = {c["fstar"]: c["unbracketed_growing"] for c in critical}
    good &= flags[0.25] == [] and flags[0.30] == [24.0]
    print("lowest", low, "ok" if good else "WRONG")
    ok &= good
print("PASS" if ok else "FAIL")
sys.exit(0 if ok else 1)
