#!/usr/bin/env bash
# Continuum hysteresis (docs/continuum.md "Finite-amplitude patterns: hysteresis"): grow a pattern at one
# Gamma (GROW, from a seeded lateral mode or the scene's perturbation), then continue its end state at each
# Gamma of GAMMAS (-cont_initial_state: t = 0, the same box and grid, the options of OPTS and CONT_OPTS),
# and list what each continuation holds after its cycles (tools/continuum_hysteresis.py: <psi^2> at the
# first, tenth and last cycle, its rate over the last ten, the largest solid fraction, the wavelength).
#
#   GROW=2.3 GAMMAS="2.1 2.0 1.9" CYCLES=40 OUTDIR=runs/cont-hyst \
#     OPTS="-fstar 0.25 -lx 32 -ly 6 -cont_height 40 -cont_restitution_law bizon_thermal" \
#     GROW_OPTS="-cont_initial_mode 1 -cont_initial_noise 1e-2" jobs/continuum-hysteresis.sh
#   CONT_OPTS="-cont_nu_transport 1" continues with other solver options than the growth run (e.g. a pattern
#   grown with a sensitivity setting, continued with the model as specified); GROW_CYCLES (default CYCLES).
# Resumable: finished runs are skipped, each run is checked against the options it was made with
# (same_options). One run at a time with NTASKS ranks (default 1).
set -euo pipefail
MODEL=continuum
SCENE="${SCENE:-$(dirname "$0")/../scenes/paper-42-onset.yaml}"
: "${OUTDIR:=runs/cont-hyst}"
NTASKS="${NTASKS:-1}"
source "$(dirname "$0")/common.sh"
: "${GROW:?set GROW (the Gamma at which the pattern is grown)}"
: "${GAMMAS:?set GAMMAS (the Gammas to continue it at)}"
CYCLES="${CYCLES:-40}"
GROW_CYCLES="${GROW_CYCLES:-$CYCLES}"
grow="$OUTDIR/grow-$GROW"
mkdir -p "$grow"
same_options "$grow" "${SCENE_OPT[@]}" -gamma "$GROW" ${OPTS:-} ${GROW_OPTS:-} || exit 1
from=$(printf '%s/checkpoints/continuum-%09d.h5' "$grow" "$GROW_CYCLES")
if [ ! -f "$from" ]; then
  echo "continuum hysteresis: growing at Gamma = $GROW -> $grow"
  resume_from "$grow"
  launch "$EXE" "${SCENE_OPT[@]}" -gamma "$GROW" -transient_cycles "$GROW_CYCLES" -average_cycles 0 \
    -output "$grow" "${RESTART[@]}" ${OPTS:-} ${GROW_OPTS:-} >"$grow/log.txt" 2>&1 ||
    { echo "  failed (see $grow/log.txt)"; exit 1; }
fi
for g in $GAMMAS; do
  dir="$OUTDIR/from-$GROW-gamma-$g"
  mkdir -p "$dir"
  same_options "$dir" "${SCENE_OPT[@]}" -gamma "$g" ${OPTS:-} ${CONT_OPTS:-} || exit 1
  [ -f "$dir/results.h5" ] && continue
  echo "continuum hysteresis: Gamma = $g from $from -> $dir"
  launch "$EXE" "${SCENE_OPT[@]}" -gamma "$g" -transient_cycles "$CYCLES" -average_cycles 0 \
    -output "$dir" -cont_initial_state "$from" ${OPTS:-} ${CONT_OPTS:-} >"$dir/log.txt" 2>&1 ||
    { echo "  failed (see $dir/log.txt)"; }
done
"$SHAKER_PYTHON" "$(dirname "$0")/../tools/continuum_hysteresis.py" "$grow" "$OUTDIR"/from-"$GROW"-gamma-*
