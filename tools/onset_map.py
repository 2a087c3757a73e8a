#!/usr/bin/python3
"""The onset against the driving frequency: Gamma_c(f*) of MD scans and of the continuum's neutral
curves side by side, with reference values, from the kept CSV summaries in docs/data/ (docs/continuum.md
"Where the band ends, and the lateral resolution"; docs/md.md "Onset at f* = 0.30, 0.38 and 0.40").

  --md FSTAR=FILE      an MD onset scan at that f* (a tools/md_onset.py summary or a transcription:
                       columns gamma, psi2, ...), repeatable. Its onset bracket is the pair of neighbouring
                       Gamma values across which <psi^2> jumps most, if that jump is at least --jump;
                       otherwise the scan has no onset inside it (all disordered or all patterned, told
                       apart by --psi2-pattern)
  --neutral FILE       a continuum neutral-curve CSV (tools/continuum_mode_rates.py --neutral-csv; repeatable,
                       the files' rows taken together): per f*,
                       Gamma_c = the lowest interpolated zero over the wavelengths, with its bracket;
                       an f* where no wavelength changes sign is drawn as "none up to the largest Gamma run"
  --dz DZ, --dx DX     the continuum rows of this Delta z and Delta x only (default 0.25, 2); --dx
                       repeatable: one curve per Delta x
  --law L, --eps4 E    where the rows name them, only those of this restitution law (default: any) and
                       lateral fourth-difference dissipation (default 1/32, the option's default)
  --neutral-label L    the continuum curve's legend
  --ref LABEL=F:G[:E]  a reference point (e.g. the paper's), f* F, Gamma G, error E; repeatable
  --jump R             smallest <psi^2> ratio that counts as the onset (default 2)
  --psi2-pattern P     a scan without a jump is "patterned" if its smallest <psi^2> exceeds P (default 0.3)
  -o PNG               the picture (optional); the table is printed either way

  tools/onset_map.py --md 0.25=docs/data/md-onset-f0.25-2026-12-18.csv ... \\
      --neutral docs/data/continuum-neutral-bizon-thermal.csv --ref "paper, continuum=0.4174:1.955:0.005" -o map.png
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from onset_compare import read_csv  # noqa: E402


def md_bracket(rows, jump, psi2_pattern):
    """(below, above, ratio, first Gamma, last Gamma) with the largest <psi^2> jump between neighbouring
    Gamma values, or (None, None, state, first, last) with state 'disordered' / 'patterned' when no jump
    reaches `jump`."""
    pts = sorted((r["gamma"], r["psi2"]) for r in rows if not math.isnan(r["psi2"]))
    if len(pts) < 1:
        raise ValueError("an MD scan without points")
    best = (None, None, 1.0)
    for (g0, p0), (g1, p1) in zip(pts, pts[1:]):
        ratio = p1 / p0 if p0 > 0 else math.inf
        if ratio > best[2]:
            best = (g0, g1, ratio)
    if best[0] is not None and best[2] >= jump:
        return best + (pts[0][0], pts[-1][0])
    state = "patterned" if min(p for _, p in pts) > psi2_pattern else "disordered"
    return None, None, state, pts[0][0], pts[-1][0]


def neutral_minima(rows, dz, dx=2.0, law=None, eps4=1.0 / 32.0):
    """{f*: (gamma_c, wavelength, below, above) or (None, None, None, largest Gamma run)} of the rows of
    this dz and dx, and of this restitution law and lateral dissipation where the rows name them (a CSV
    without a dx column: dx = 2, the option's default; law None: any)."""
    by_f = {}
    for r in rows:
        if abs(r["dz"] - dz) > 1e-9 or abs(r.get("dx", 2.0) - dx) > 1e-9:
            continue
        if law is not None and r.get("law", law) != law:
            continue
        if abs(r.get("lateral_dissipation", eps4) - eps4) > 1e-12:
            continue
        by_f.setdefault(r["fstar"], []).append(r)
    out = {}
    for f, rs in sorted(by_f.items()):
        ok = [r for r in rs if not math.isnan(r["gamma_n"]) and r["bracketed"] == 1.0]
        if ok:
            r = min(ok, key=lambda r: r["gamma_n"])
            out[f] = (r["gamma_n"], r["wavelength"], r["below"], r["above"])
        else:
            out[f] = (None, None, None, max(r["above"] for r in rs))
    return out


def read_neutral(path):
    """The neutral CSV's rows (onset_compare.read_csv), its True/False column as 1/0."""
    rows = read_csv(path)[1]
    for r in rows:
        for k, v in r.items():
            if v in ("True", "False"):
                r[k] = 1.0 if v == "True" else 0.0
    return rows


def parse_ref(spec):
    label, _, rest = spec.rpartition("=")
    parts = [float(x) for x in rest.split(":")]
    if not label or len(parts) not in (2, 3):
        raise SystemExit(f"--ref '{spec}': expected LABEL=F:G[:E]")
    return label, parts[0], parts[1], parts[2] if len(parts) == 3 else 0.0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--md", action="append", default=[])
    ap.add_argument("--neutral", action="append", default=[])
    ap.add_argument("--law", default=None)
    ap.add_argument("--eps4", type=float, default=1.0 / 32.0)
    ap.add_argument("--dz", type=float, default=0.25)
    ap.add_argument("--dx", type=float, action="append", default=[])
    ap.add_argument("--neutral-label", default="continuum, neutral-curve minimum")
    ap.add_argument("--ref", action="append", default=[])
    ap.add_argument("--jump", type=float, default=2.0)
    ap.add_argument("--psi2-pattern", type=float, default=0.3)
    ap.add_argument("-o", "--output")
    a = ap.parse_args(argv)

    md = []
    for spec in a.md:
        f, _, path = spec.partition("=")
        if not path:
            raise SystemExit(f"--md '{spec}': expected FSTAR=FILE")
        md.append((float(f), md_bracket(read_csv(path)[1], a.jump, a.psi2_pattern)))
    neutral_rows = [r for path in a.neutral for r in read_neutral(path)]
    dxs = a.dx or [2.0]
    neutral = {dx: neutral_minima(neutral_rows, a.dz, dx, a.law, a.eps4) for dx in dxs} if neutral_rows else {}
    refs = [parse_ref(s) for s in a.ref]

    print("| model | f* | Gamma_c | bracket | note |")
    print("|---|---|---|---|---|")
    for f, b in sorted(md):
        if b[0] is not None:
            print(f"| MD | {f:g} | {0.5 * (b[0] + b[1]):.3f} | [{b[0]:g}, {b[1]:g}] | <psi^2> x{b[2]:.1f} |")
        else:
            print(f"| MD | {f:g} | | none in [{b[3]:g}, {b[4]:g}] | {b[2]} throughout |")
    for dx, curve in neutral.items():
        for f, (g, lam, lo, hi) in curve.items():
            if g is not None:
                print(f"| continuum, dx {dx:g} | {f:g} | {g:.3f} | [{lo:g}, {hi:g}] | lambda_c {lam:g} sigma |")
            else:
                print(f"| continuum, dx {dx:g} | {f:g} | | none up to {hi:g} | every wavelength run decays |")
    for label, f, g, e in refs:
        print(f"| {label} | {f:g} | {g:g} | +- {e:g} | reference |")

    if a.output:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6.0, 4.2))
        mx = [(f, b) for f, b in md if b[0] is not None]
        if mx:
            fs = [f for f, _ in mx]
            mid = [0.5 * (b[0] + b[1]) for _, b in mx]
            err = [0.5 * (b[1] - b[0]) for _, b in mx]
            ax.errorbar(fs, mid, yerr=err, fmt="o", color="C0", capsize=3, label="MD (bracket)")
        for f, b in md:
            if b[0] is None:
                ax.annotate("", xy=(f, b[4] + 0.08), xytext=(f, b[4]),
                            arrowprops={"arrowstyle": "->", "color": "C0"})
        styles = ["s-", "s--", "s:"]
        for i, (dx, curve) in enumerate(neutral.items()):
            cx = [(f, v) for f, v in curve.items() if v[0] is not None]
            if cx:
                ax.plot([f for f, _ in cx], [v[0] for _, v in cx], styles[i % 3], color="C1",
                        markerfacecolor="C1" if i == 0 else "none",
                        label=f"{a.neutral_label} (dz {a.dz:g}, dx {dx:g})")
        labels = list(dict.fromkeys(label for label, _, _, _ in refs))  # one colour and legend entry per label
        for label, f, g, e in refs:
            i = labels.index(label)
            first = all(r[0] != label for r in refs[: refs.index((label, f, g, e))])
            ax.errorbar([f], [g], yerr=[e], fmt="D", color=f"C{2 + i}", capsize=3, label=label if first else None)
        # An f* without a continuum onset: an open triangle at the top edge (the largest Gamma run is named).
        lo, hi = ax.get_ylim()
        top = hi + 0.1 * (hi - lo)
        ax.set_ylim(lo, top + 0.05 * (hi - lo))
        nones = {}
        for dx, curve in neutral.items():
            for f, v in curve.items():
                if v[0] is None:
                    nones.setdefault(f, []).append(f"{v[3]:g} (dx {dx:g})")
        for f in nones:
            ax.plot([f], [top], "^", color="C1", markerfacecolor="none")
        if nones:
            text = "continuum, no onset (open triangles): " + "; ".join(
                f"f* {f:g} up to " + ", ".join(what) for f, what in sorted(nones.items()))
            ax.text(0.99, 0.02, text, transform=ax.transAxes, ha="right", va="bottom", fontsize=7, color="C1",
                    wrap=True)
        ax.set_xlabel("f*")
        ax.set_ylabel("Gamma_c")
        ax.legend(fontsize=7, loc="upper left")
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(a.output, dpi=120)
        print(f"wrote {a.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
