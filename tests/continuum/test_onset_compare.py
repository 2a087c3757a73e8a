#!/usr/bin/python3
"""tools/onset_compare.py on synthetic CSVs with known answers: the continuum points are the means of
the last N cycles (the default window and a per-file one), the Gamma is read from the series' command
line or given after '@', a label may contain '=', several runs with one label form one curve, and the
picture is written."""
import contextlib
import io
import os
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
import onset_compare  # noqa: E402


def write(path, lines):
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def main():
    with tempfile.TemporaryDirectory() as d:
        md = os.path.join(d, "md.csv")
        write(md, ["# synthetic MD scan", "gamma,psi2,psi2_sem,pmax,pmax_sem,height",
                   "1.9,0.1,0.01,0.1,0.01,2.5", "2.2,0.7,0.01,0.73,0.01,3.0"])
        a = os.path.join(d, "a.csv")  # 200 cycles: psi2 = cycle, pmax 0.5; Gamma from the command line
        write(a, ["# shaker-continuum -options_file_yaml s.yaml -gamma 2.05 -transient_cycles 200", "cycle,psi2,pmax"]
              + [f"{c},{c:.1f},0.5" for c in range(1, 201)])
        b = os.path.join(d, "b.csv")  # no Gamma in its comments: given after '@'
        write(b, ["# a run", "cycle,psi2,pmax"] + [f"{c},1e-28,0.3" for c in range(1, 61)])
        out = os.path.join(d, "o.png")
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            rc = onset_compare.main(["--md", md, "--cont", f"nu_t = 0.61={a}", "--cont", f"nu_t = 0.61={a}#10",
                                     "--cont", f"flat={b}@1.95", "-o", out])
        text = buf.getvalue()
        print(text)
        ok = rc == 0 and os.path.getsize(out) > 1000
        # Last 100 of cycles 1..200: mean 150.5; last 10: 195.5.
        ok &= "nu_t = 0.61: Gamma 2.05: <psi^2> 150.5, P_max 0.5 (last 100 cycles)" in text
        ok &= "nu_t = 0.61: Gamma 2.05: <psi^2> 195.5, P_max 0.5 (last 10 cycles)" in text
        ok &= "flat: Gamma 1.95: <psi^2> 1e-28, P_max 0.3 (last 60 cycles)" in text
        print("ok" if ok else "FAIL")
        return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
