#!/usr/bin/env bash
# One run, on a workstation or inside any batch job:
#   MODEL=md SCENE=scenes/paper-42-gamma2.2.yaml OUTDIR=runs/md-42 NTASKS=2 jobs/run.sh [extra options]
# Resumes from the newest checkpoint in OUTDIR when there is one (so the same command continues a run
# that was stopped), writes -log_view into OUTDIR/log_view.txt.
set -euo pipefail
source "$(dirname "$0")/common.sh"
RESTART=()
if ls "$OUTDIR"/checkpoints/*.h5 >/dev/null 2>&1; then RESTART=(-restart latest); fi
launch "$EXE" "${SCENE_OPT[@]}" -output "$OUTDIR" "${RESTART[@]}" ${OPTS:-} "$@" \
  -log_view ":$OUTDIR/log_view.txt"
