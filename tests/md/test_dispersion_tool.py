#!/usr/bin/python3
"""tools/dispersion.py's CSV summaries: what write_csv writes, read_csv gives back (rows, model, Gamma and
box); a summary without a mode share is decided by <psi^2> alone, a low share is disorder; a CSV
without its '# gamma = ...' line is an error naming it; and the figure is drawn from CSVs alone (as
docs/img/dispersion.png is, from docs/data/)."""
import math
import os
import subprocess
import sys
import tempfile

TOOLS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools")
sys.path.insert(0, TOOLS)
import dispersion  # noqa: E402

nan = float("nan")


def same(a, b):
    return all((x == y) or (isinstance(x, float) and math.isnan(x) and math.isnan(y)) for x, y in zip(a, b))


def main():
    rows = [[0.25, 4, 42.0, 168 / 4.5, 48.0, 42.4259, 1.0, 4.04, 0.92, 250, 0.88],
            [0.45, 5, 33.6, 168 / 5.5, 168 / 4.5, 22.443, nan, 0.087, 0.46, 250, 0.28],
            [0.30, 6, 28.0, 168 / 6.5, 168 / 5.5, 34.5063, nan, 0.96, nan, 80, nan]]
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "scan.csv")
        dispersion.write_csv(path, "MD", (2.2, 168.0, 10.0), rows)
        model, back, box = dispersion.read_csv(path)
        if model != "MD" or box != (2.2, 168.0, 10.0):
            failures.append(f"metadata read back as {model!r}, {box}")
        expect = sorted(rows)
        if len(back) != len(expect) or not all(same(a, b) for a, b in zip(back, expect)):
            failures.append(f"rows read back differ: {back}")
        if not isinstance(back[0][1], int) or not isinstance(back[0][9], int):
            failures.append("m and cycles are not read back as integers")
        state = {r[0]: dispersion.patterned(r, 1e-3, 0.4) for r in back}
        # 0.25: stripes; 0.30: no share kept, <psi^2> decides (stripes); 0.45: share 0.28 < 0.4 (disorder).
        if state != {0.25: True, 0.30: True, 0.45: False}:
            failures.append(f"pattern decisions {state}")
        flat = [0.45, nan, nan, nan, nan, 22.443, nan, 1.2e-8, nan, 80, nan]
        if dispersion.patterned(flat, 1e-3, 0.4):
            failures.append("a flat layer without a mode share counted as patterned")

        bad = os.path.join(tmp, "bad.csv")
        with open(path) as f, open(bad, "w") as g:
            g.writelines(line for line in f if not line.startswith("# gamma"))
        r = subprocess.run([sys.executable, os.path.join(TOOLS, "dispersion.py"), bad, "--no-plot"],
                           capture_output=True, text=True)
        if r.returncode == 0 or "gamma" not in r.stderr:
            failures.append(f"a CSV without its gamma line: rc {r.returncode}, stderr {r.stderr!r}")

        png = os.path.join(tmp, "out.png")
        r = subprocess.run([sys.executable, os.path.join(TOOLS, "dispersion.py"), path, path, "--png", png],
                           capture_output=True, text=True)
        if r.returncode != 0 or not os.path.getsize(png) > 1000:
            failures.append(f"figure from CSVs: rc {r.returncode}, {r.stderr}")
    for f in failures:
        print("FAIL:", f)
    print("dispersion tool:", "FAILED" if failures else "ok")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
