#!/usr/bin/env bash
# Neutral curve of the continuum model (docs/continuum.md "Neutral curves"): the growth rate of one
# seeded lateral mode of wavelength L in a quasi-2-D box L x 6 (m = 1: cos(2 pi x / L) in the column
# densities), at each Gamma, for each L; then tools/continuum_mode_rates.py --neutral interpolates the
# Gamma where each wavelength's rate changes sign and reports the lowest one (Gamma_c and the critical
# wavelength). One continuum-onset.sh scan per L (resumable: re-running continues unfinished runs).
#
#   LS="28 32 36 40" GAMMAS="2.05 2.1 2.15" FSTAR=0.25 OUTDIR=runs/cont-neutral NTASKS=1 \
#     OPTS="-cont_restitution_law bizon_thermal" jobs/continuum-neutral.sh
#
#   LS        box lengths = wavelengths (even: Delta x = 2 sigma)
#   FSTAR     the dimensionless frequency (default: the scene's)
#   CYCLES    default "12 0": 12 cycles, rates fitted from cycle 5 (tools/continuum_mode_rates.py --from)
#   SEED_AMP  the seeded mode's amplitude (default 1e-2 of the column density)
#   HEIGHT    ceiling (default 40 sigma: the seeded layer stays below it up to Gamma ~ 3)
# Extra solver options go in OPTS; the scene defaults to the paper's f* = 0.25 one (any scene works: its
# box is replaced by L x 6). Where rates sit near zero at short wavelengths (lambda <~ 12 dx, e.g. the
# band's end at f* ~ 0.38-0.40 with the MD's law) the default dx = 2 damps them by up to 0.15 per cycle:
# add -cont_dx 1 to OPTS there (docs/continuum.md "Where the band ends, and the lateral resolution").
set -euo pipefail
here="$(dirname "$0")"
: "${OUTDIR:=runs/cont-neutral}"
: "${LS:?set LS, the box lengths (wavelengths) to run}"
: "${GAMMAS:?set GAMMAS}"
export SCENE="${SCENE:-$here/../scenes/paper-84-fstar0.25.yaml}"
export CYCLES="${CYCLES:-12 0}" LY=6 GAMMAS NTASKS="${NTASKS:-1}"
FSTAR_OPT=""
[ -n "${FSTAR:-}" ] && FSTAR_OPT="-fstar $FSTAR"
mkdir -p "$OUTDIR"
dirs=()
for L in $LS; do
  OUTDIR="$OUTDIR/L$L" OPTS="$FSTAR_OPT -lx $L -cont_height ${HEIGHT:-40} -cont_initial_mode 1 \
-cont_initial_noise ${SEED_AMP:-1e-2} ${OPTS:-}" "$here/continuum-onset.sh" >"$OUTDIR/L$L.log" 2>&1 ||
    echo "  L = $L: scan failed (see $OUTDIR/L$L.log)"
  dirs+=("$OUTDIR/L$L"/gamma-*)
done
source "$here/../scripts/env.sh"
"$SHAKER_PYTHON" "$here/../tools/continuum_mode_rates.py" "${dirs[@]}" --neutral \
  --csv "$OUTDIR/rates.csv" --neutral-csv "$OUTDIR/neutral.csv"
