#!/usr/bin/env bash
# Continuum onset scan (seed paper Fig. 4; docs/continuum.md "Onset"): one shaker-continuum run per Gamma
# on the 42 x 42 box at f* = 0.4174 (scenes/paper-42-onset.yaml), each resumable (re-running the script
# continues unfinished runs from their newest checkpoint), then tools/continuum_onset.py collects
# <psi^2>(Gamma), P_max(Gamma) and the growth rate of <psi^2>, and brackets Gamma_c.
#
#   GAMMAS="1.90 1.94 1.96 2.00 2.10" CYCLES="60 20" OUTDIR=runs/cont-onset NTASKS=2 jobs/continuum-onset.sh
#   LY=6 ...   a quasi-2-D 42 x 6 box (stripes along y, 21 x 3 columns): 7x cheaper, same lambda = 21
#   PARALLEL=1 runs the Gammas one after another with NTASKS ranks each (default); on a cluster, submit
#   one job per Gamma instead (jobs/slurm-sweep.sbatch with the same options).
# Extra solver options go in OPTS (e.g. OPTS="-cont_height 40 -cont_dz 0.5").
set -euo pipefail
MODEL=continuum
SCENE="${SCENE:-$(dirname "$0")/../scenes/paper-42-onset.yaml}"
: "${OUTDIR:=runs/cont-onset}"
source "$(dirname "$0")/common.sh"
GAMMAS="${GAMMAS:-1.85 1.90 1.94 1.96 1.98 2.00 2.05 2.10 2.20}"
read -r TRANSIENT AVERAGE <<<"${CYCLES:-400 100}"
LY_OPT=()
[ -n "${LY:-}" ] && LY_OPT=(-ly "$LY")
for g in $GAMMAS; do
  dir="$OUTDIR/gamma-$g"
  mkdir -p "$dir"
  same_options "$dir" "${SCENE_OPT[@]}" -gamma "$g" "${LY_OPT[@]}" ${OPTS:-} || exit 1
  if [ -f "$dir/results.h5" ] && ! ls "$dir"/checkpoints/*.h5 >/dev/null 2>&1; then continue; fi
  RESTART=()
  if ls "$dir"/checkpoints/*.h5 >/dev/null 2>&1; then
    # Finished runs end with a checkpoint at the last cycle: skip them.
    last=$(ls "$dir"/checkpoints/continuum-*.h5 | tail -1 | sed 's/.*continuum-0*\([0-9]*\)\.h5/\1/')
    [ "${last:-0}" -ge $((TRANSIENT + AVERAGE)) ] && continue
    RESTART=(-restart latest)
  fi
  echo "continuum onset: Gamma = $g -> $dir"
  launch "$EXE" "${SCENE_OPT[@]}" -gamma "$g" "${LY_OPT[@]}" -transient_cycles "$TRANSIENT" \
    -average_cycles "$AVERAGE" -output "$dir" "${RESTART[@]}" ${OPTS:-} -log_view ":$dir/log_view.txt" \
    >"$dir/log.txt" 2>&1 || { echo "  failed (see $dir/log.txt)"; }
done
"$SHAKER_PYTHON" "$(dirname "$0")/../tools/continuum_onset.py" "$OUTDIR"
