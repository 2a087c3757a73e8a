#!/usr/bin/python3
"""tools/continuum_hysteresis.py on synthetic runs with known answers: a saturated pattern (constant
<psi^2>) is a pattern with rate 0, a decaying one (exp(-0.3 c)) decays at -0.3 per cycle (to 1e-12), one decayed
below 1e-20 is flat, a slowly decaying one (-0.01 per cycle) above the pattern threshold still counts as a
pattern, a constant residue below it is "small", one that decayed by decades to a repeating round-off level
"decayed"; the start is the checkpoint's run directory, "md:" and the MD run's for -cont_initial_md, a seeded mode or the slab; the setting names the law
and the transport cap; the CSV holds every row."""
import csv
import os
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
import continuum_hysteresis as tool  # noqa: E402


def write_run(d, gamma, psi2, attrs):
    os.makedirs(d)
    with h5py.File(os.path.join(d, "results.h5"), "w") as f:
        f.create_group("config").attrs.update({"gamma": gamma, "fstar": 0.25, "lx": 32.0, "ly": 6.0, "cont_dz": 0.25})
        f["config"].attrs.update(attrs)
        g = f.create_group("series")
        g["psi2"] = np.asarray(psi2, dtype=float)
        g["nu_max"] = np.full(len(psi2), 0.63)
        g["wavelength_x"] = np.full(len(psi2), 32.0)


ok = True
c = np.arange(1, 41)
with tempfile.TemporaryDirectory() as root:
    law = {"cont_restitution_law": "bizon_thermal"}
    grow = os.path.join(root, "grow-2.3")
    write_run(grow, 2.3, 0.8 * (1 - np.exp(-0.3 * c)) + 1e-6, {**law, "cont_initial_mode": 1})
    ckpt = os.path.join(grow, "checkpoints", "continuum-000000040.h5")
    from_grow = {**law, "cont_initial_state": ckpt}
    write_run(os.path.join(root, "sat"), 2.0, np.full(40, 0.8), from_grow)
    write_run(os.path.join(root, "dec"), 1.8, 0.5 * np.exp(-0.3 * c), from_grow)
    write_run(os.path.join(root, "gone"), 1.7, 0.5 * np.exp(-1.5 * c), from_grow)
    write_run(os.path.join(root, "slow"), 1.9, 0.5 * np.exp(-0.01 * c), from_grow)
    write_run(os.path.join(root, "cap"), 2.0, np.full(40, 1e-8), {"cont_nu_transport": 0.6})
    write_run(os.path.join(root, "frommd"), 2.2, 0.1 * np.exp(-1.0 * c),
              {"cont_initial_md": os.path.join(root, "md42", "checkpoints", "md-000000200.h5")})
    write_run(os.path.join(root, "rep"), 1.8, np.r_[0.4 * np.exp(-1.2 * c[:30]), np.full(10, 1e-17)], from_grow)
    want = {"grow-2.3": ("pattern", "mode 1", "law"), "sat": ("pattern", "grow-2.3", "law"),
            "dec": ("decays", "grow-2.3", "law"), "gone": ("flat", "grow-2.3", "law"),
            "slow": ("pattern", "grow-2.3", "law"), "cap": ("small", "slab", "constant e nu_t=0.6"),
            "rep": ("decayed", "grow-2.3", "law"), "frommd": ("decayed", "md:md42", "constant e")}
    for name, (verdict, start, setting) in want.items():
        r = tool.summarise(os.path.join(root, name))
        good = (r["verdict"], r["start"], r["setting"]) == (verdict, start, setting)
        print(name, r["verdict"], r["start"], r["setting"], r["rate_last10"], "ok" if good else "WRONG")
        ok &= good
    ok &= abs(tool.summarise(os.path.join(root, "dec"))["rate_last10"] + 0.3) < 1e-12
    ok &= abs(tool.summarise(os.path.join(root, "sat"))["rate_last10"]) < 1e-12
    out = os.path.join(root, "h.csv")
    ok &= tool.main([os.path.join(root, n) for n in want] + ["--csv", out, "--note", "synthetic"]) == 0
    with open(out) as f:
        lines = f.read().splitlines()
    ok &= lines[0] == "# synthetic"
    rows = list(csv.DictReader(lines[1:]))
    ok &= len(rows) == len(want) and {r["run"] for r in rows} == set(want)
    ok &= tool.main([os.path.join(root, "none")]) == 1  # no finished run: an error, not an empty table
print("PASS" if ok else "FAIL")
sys.exit(0 if ok else 1)
