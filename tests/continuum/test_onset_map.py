#!/usr/bin/python3
"""tools/onset_map.py on synthetic CSVs with known answers: an MD scan's bracket is the neighbouring pair
with the largest <psi^2> jump (not the first or the last pair), a scan without a jump of --jump is no
onset (disordered or patterned by its smallest <psi^2>), and per f* the continuum's Gamma_c is the lowest
bracketed zero over the wavelengths of the chosen Delta z (unbracketed rows and other Delta z ignored),
or none up to the largest Gamma run; rows of another Delta x are left out."""
import contextlib
import io
import os
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
import onset_map as tool  # noqa: E402

ok = True


def check(cond, what):
    global ok
    if not cond:
        ok = False
        print("FAIL:", what)


with tempfile.TemporaryDirectory() as d:
    scan = os.path.join(d, "md.csv")
    with open(scan, "w") as f:
        f.write("# synthetic\ngamma,psi2,pmax\n1.9,0.05,0.1\n2.0,0.08,0.1\n2.1,0.9,0.9\n2.2,1.5,0.9\n")
    flat = os.path.join(d, "flat.csv")
    with open(flat, "w") as f:
        f.write("gamma,psi2,pmax\n1.6,0.03,0.1\n1.7,0.04,0.1\n")
    high = os.path.join(d, "high.csv")
    with open(high, "w") as f:
        f.write("gamma,psi2,pmax\n2.3,0.9,0.9\n2.4,1.2,0.9\n")
    rows = tool.read_csv(scan)[1]
    b = tool.md_bracket(rows, 2.0, 0.3)
    check(b[:2] == (2.0, 2.1) and abs(b[2] - 0.9 / 0.08) < 1e-12, f"bracket {b}")
    b = tool.md_bracket(tool.read_csv(flat)[1], 2.0, 0.3)
    check(b[0] is None and b[2] == "disordered" and b[3:] == (1.6, 1.7), f"flat scan {b}")
    b = tool.md_bracket(tool.read_csv(high)[1], 2.0, 0.3)
    check(b[0] is None and b[2] == "patterned", f"patterned scan {b}")
    # A jump below the threshold is not an onset.
    check(tool.md_bracket(rows, 20.0, 0.3)[0] is None, "threshold")

    neutral = os.path.join(d, "neutral.csv")
    with open(neutral, "w") as f:
        f.write("# synthetic\nnu_transport,fstar,dz,wavelength,gamma_n,below,above,bracketed\n"
                "1.0,0.25,0.25,28.0,2.13,2.1,2.15,True\n"
                "1.0,0.25,0.25,32.0,2.11,2.1,2.15,True\n"
                "1.0,0.25,0.25,20.0,,2.05,2.15,False\n"
                "1.0,0.25,0.125,32.0,2.05,2.0,2.1,True\n"
                "1.0,0.4,0.25,20.0,,2.2,3.0,False\n"
                "1.0,0.4,0.25,24.0,,2.2,3.4,False\n")
    m = tool.neutral_minima(tool.read_neutral(neutral), 0.25)
    check(m[0.25] == (2.11, 32.0, 2.1, 2.15), f"minimum {m[0.25]}")
    check(m[0.4] == (None, None, None, 3.4), f"none {m[0.4]}")
    check(tool.neutral_minima(tool.read_neutral(neutral), 0.125)[0.25][0] == 2.05, "dz selection")
    # A CSV with a dx column: only the chosen dx's rows count.
    with_dx = os.path.join(d, "neutral_dx.csv")
    with open(with_dx, "w") as f:
        f.write("nu_transport,law,lateral_dissipation,fstar,dz,dx,wavelength,gamma_n,below,above,bracketed\n"
                "1.0,bizon_thermal,0.03125,0.38,0.25,2.0,20.0,2.77,2.6,3.0,True\n"
                "1.0,bizon_thermal,0.03125,0.38,0.25,1.0,20.0,2.28,2.2,2.3,True\n"
                "1.0,bizon_thermal,0.0,0.38,0.25,2.0,20.0,2.5,2.4,2.6,True\n"
                "1.0,constant,0.03125,0.38,0.25,2.0,20.0,2.0,1.9,2.1,True\n")
    check(tool.neutral_minima(tool.read_neutral(with_dx), 0.25, law="bizon_thermal")[0.38][0] == 2.77, "dx 2 default")
    check(tool.neutral_minima(tool.read_neutral(with_dx), 0.25, eps4=0.0)[0.38][0] == 2.5, "eps4 selection")
    check(tool.neutral_minima(tool.read_neutral(with_dx), 0.25, law="constant")[0.38][0] == 2.0, "law selection")
    check(tool.neutral_minima(tool.read_neutral(with_dx), 0.25, 1.0)[0.38][0] == 2.28, "dx 1 selection")

    out = io.StringIO()
    png = os.path.join(d, "map.png")
    with contextlib.redirect_stdout(out):
        rc = tool.main(["--md", f"0.3={scan}", "--md", f"0.2={flat}", "--neutral", neutral, "--ref",
                        "paper=0.25:1.84:0.01", "-o", png])
    text = out.getvalue()
    check(rc == 0 and os.path.getsize(png) > 0, "picture")
    check("| MD | 0.3 | 2.050 | [2, 2.1] |" in text, "MD row:\n" + text)
    check("| MD | 0.2 | | none in [1.6, 1.7] | disordered throughout |" in text, "MD none row:\n" + text)
    check("| continuum, dx 2 | 0.4 | | none up to 3.4 |" in text, "continuum none row:\n" + text)
    check("| paper | 0.25 | 1.84 | +- 0.01 | reference |" in text, "reference row:\n" + text)

    # Two Delta x at once: one table block (and curve) each, from two files taken together.
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        rc = tool.main(["--neutral", neutral, "--neutral", with_dx, "--law", "bizon_thermal", "--dx", "2", "--dx", "1"])
    text = out.getvalue()
    check(rc == 0 and "| continuum, dx 2 | 0.38 | 2.770 |" in text and "| continuum, dx 1 | 0.38 | 2.280 |" in text
          and "| continuum, dx 2 | 0.25 | 2.110 |" in text, "two dx:\n" + text)

print("ok" if ok else "FAILED")
sys.exit(0 if ok else 1)
