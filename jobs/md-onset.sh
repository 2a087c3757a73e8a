#!/usr/bin/env bash
# MD onset scan (seed paper Figs. 4-6; docs/md.md "Onset scan"): one shaker-md run per Gamma on the
# 42 x 42 box at f* = 0.4174 (scenes/paper-42-onset.yaml, 1 sigma bins as the SH fit needs), each
# resumable (re-running the script continues unfinished runs from their newest checkpoint and skips
# finished ones; a longer CYCLES extends finished runs from their last checkpoint), then shaker-fit
# fits the Swift-Hohenberg model to the curves (F, Gamma_c^MF, Gamma_c^LR).
#
#   GAMMAS="1.7 1.8 1.9 2.0 2.1 2.2 2.3" CYCLES="400 100" OUTDIR=runs/md-onset jobs/md-onset.sh
#   FIT=0 skips the fit; FIT_OPTS passes options to shaker-fit (e.g. "-fit_noise_count 7").
# MD runs one rank each (the engine is serial); on a cluster submit one job per Gamma instead
# (jobs/slurm-sweep.sbatch with PARAM=gamma) and run only the fit here afterwards.
set -euo pipefail
MODEL=md
SCENE="${SCENE:-$(dirname "$0")/../scenes/paper-42-onset.yaml}"
: "${OUTDIR:=runs/md-onset}"
NTASKS=1
source "$(dirname "$0")/common.sh"
GAMMAS="${GAMMAS:-1.70 1.80 1.90 1.95 2.00 2.05 2.10 2.15 2.20 2.30}"
read -r TRANSIENT AVERAGE <<<"${CYCLES:-400 100}"
for g in $GAMMAS; do
  dir="$OUTDIR/gamma-$g"
  mkdir -p "$dir"
  same_options "$dir" "${SCENE_OPT[@]}" -gamma "$g" ${OPTS:-} || exit 1
  if run_finished "$dir" "$AVERAGE" $((TRANSIENT + AVERAGE)); then continue; fi
  resume_from "$dir"
  echo "md onset: Gamma = $g -> $dir"
  launch "$EXE" "${SCENE_OPT[@]}" -gamma "$g" -transient_cycles "$TRANSIENT" -average_cycles "$AVERAGE" \
    -output "$dir" "${RESTART[@]}" -progress_interval 120 ${OPTS:-} -log_view ":$dir/log_view.txt" \
    >"$dir/log.txt" 2>&1 || { echo "  failed (see $dir/log.txt)"; }
done
"$SHAKER_PYTHON" "$SHAKER_ROOT/tools/md_onset.py" "$OUTDIR"
if [ "${FIT:-1}" = 1 ]; then
  mpiexec -n 2 --oversubscribe "$SHAKER_BUILD/bin/shaker-fit" -fit_data "$OUTDIR" -output "$OUTDIR/fit" ${FIT_OPTS:-}
  "$SHAKER_PYTHON" "$SHAKER_ROOT/tools/sh_fit_plot.py" "$OUTDIR/fit"
fi
