#!/usr/bin/env bash
# Dispersion scan (seed paper Fig. "dispersion"; docs/md.md "Dispersion"): one run per f* at Gamma = 2.2
# in the 168 x 10 box (scenes/paper-dispersion-168x10.yaml, stripes parallel to y), each resumable
# (re-running continues unfinished runs from their newest checkpoint and skips finished ones), then
# tools/dispersion.py collects the dominant x wavelength of each run's averaged cycles, with the
# quantisation interval lambda = 168/m, against the experimental fit lambda/H = 1 + 1.1 f*^-1.32.
#
#   FSTARS="0.15 0.2 0.25 0.3 0.35 0.4174 0.45" CYCLES="400 100" OUTDIR=runs/dispersion jobs/dispersion.sh
#   MODEL=continuum NTASKS=2 ... runs the continuum model on the same scene (its own run lengths apply);
#   COMPARE=runs/dispersion-md adds another scan's points to the plot (MD circles, continuum squares).
# MD runs one rank each (the engine is serial); on a cluster submit one job per f* instead
# (jobs/slurm-sweep.sbatch with PARAM=fstar) and run only the collection here afterwards.
set -euo pipefail
MODEL="${MODEL:-md}"
SCENE="${SCENE:-$(dirname "$0")/../scenes/paper-dispersion-168x10.yaml}"
: "${OUTDIR:=runs/dispersion}"
[ "$MODEL" = md ] && NTASKS=1
source "$(dirname "$0")/common.sh"
FSTARS="${FSTARS:-0.15 0.20 0.25 0.30 0.35 0.4174 0.45}"
read -r TRANSIENT AVERAGE <<<"${CYCLES:-400 100}"
for fs in $FSTARS; do
  dir="$OUTDIR/fstar-$fs"
  mkdir -p "$dir"
  same_options "$dir" "${SCENE_OPT[@]}" -fstar "$fs" ${OPTS:-} || exit 1
  if run_finished "$dir" "$AVERAGE" $((TRANSIENT + AVERAGE)); then continue; fi
  resume_from "$dir"
  echo "dispersion ($MODEL): f* = $fs -> $dir"
  launch "$EXE" "${SCENE_OPT[@]}" -fstar "$fs" -transient_cycles "$TRANSIENT" -average_cycles "$AVERAGE" \
    -output "$dir" "${RESTART[@]}" -progress_interval 120 ${OPTS:-} >"$dir/log.txt" 2>&1 ||
    { echo "  failed (see $dir/log.txt)"; }
done
"$SHAKER_PYTHON" "$SHAKER_ROOT/tools/dispersion.py" "$OUTDIR" ${COMPARE:-}
