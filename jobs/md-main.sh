#!/usr/bin/env bash
# A short MD run of the paper's 42 x 42 layer at Gamma = 2.2, f* = 0.4174 (scenes/paper-42-gamma2.2.yaml):
# 60 transient + 20 averaged cycles (the subharmonic stripes, two wavelengths across the box, form
# within ~60 cycles; the paper's 400 + 100 is the full scene), one rank, ~3-4 CPU minutes, then the
# z_cm picture of the last two cycles (psi on 2 sigma bins: peaks and valleys swap every cycle).
#   jobs/md-main.sh OUTDIR [TRANSIENT AVERAGE [extra shaker-md options...]]
# Writes OUTDIR/results.h5, OUTDIR/zcm.png (and OUTDIR/checkpoints). A finished run is kept; an
# interrupted one resumes from its newest checkpoint.
set -euo pipefail
[ $# -ge 1 ] || { sed -n '2,8p' "$0"; exit 2; }
OUT=$1
TRANSIENT=${2:-60}
AVERAGE=${3:-20}
shift $(($# < 3 ? $# : 3))
export MODEL=md OUTDIR="$OUT" NTASKS=1
export SCENE="$(dirname "$0")/../scenes/paper-42-gamma2.2.yaml"
source "$(dirname "$0")/common.sh"
done_already() { "$SHAKER_PYTHON" -c "import h5py,sys; sys.exit(0 if 'summary' in h5py.File(sys.argv[1],'r') else 1)" "$1" 2>/dev/null; }
if [ -f "$OUTDIR/results.h5" ] && done_already "$OUTDIR/results.h5"; then
  echo "md-main: done already ($OUTDIR)"
else
  restart=()
  if ls "$OUTDIR"/checkpoints/md-*.h5 >/dev/null 2>&1; then restart=(-restart latest); fi
  launch "$EXE" "${SCENE_OPT[@]}" -output "$OUTDIR" -transient_cycles "$TRANSIENT" -average_cycles "$AVERAGE" \
    -progress_interval 30 "${restart[@]}" "$@"
fi
"$SHAKER_PYTHON" "$SHAKER_ROOT/tools/plot_zcm.py" "$OUTDIR/results.h5" --field zcm2 --last 2 --psi -o "$OUTDIR/zcm.png"
