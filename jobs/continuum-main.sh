#!/usr/bin/env bash
# A short continuum run of the paper's 42 x 42 layer at Gamma = 2.2, f* = 0.4174 (scenes/paper-42-gamma2.2.yaml),
# beside the MD one (jobs/md-main.sh): 20 cycles on 2 ranks on the scene's own grid (dz = 0.25, ceiling
# 80 sigma; with the active height ~2-4 s per cycle here), then the same z_cm picture of the last two
# cycles and the <psi^2> series.
#   jobs/continuum-main.sh OUTDIR [CYCLES [extra shaker-continuum options...]]
# Writes OUTDIR/results.h5, OUTDIR/zcm.png, OUTDIR/psi2.png. A finished run is kept; an interrupted one
# resumes from its newest checkpoint.
set -euo pipefail
[ $# -ge 1 ] || { sed -n '2,8p' "$0"; exit 2; }
OUT=$1
CYCLES=${2:-20}
shift $(($# < 2 ? $# : 2))
export MODEL=continuum OUTDIR="$OUT" NTASKS="${NTASKS:-2}"
export SCENE="$(dirname "$0")/../scenes/paper-42-gamma2.2.yaml"
source "$(dirname "$0")/common.sh"
done_already() { "$SHAKER_PYTHON" -c "import h5py,sys; sys.exit(0 if 'summary' in h5py.File(sys.argv[1],'r') else 1)" "$1" 2>/dev/null; }
if [ -f "$OUTDIR/results.h5" ] && done_already "$OUTDIR/results.h5"; then
  echo "continuum-main: done already ($OUTDIR)"
else
  restart=()
  if ls "$OUTDIR"/checkpoints/continuum-*.h5 >/dev/null 2>&1; then restart=(-restart latest); fi
  launch "$EXE" "${SCENE_OPT[@]}" -output "$OUTDIR" -transient_cycles "$CYCLES" -average_cycles 0 \
    -cont_checkpoint_every 10 -progress_interval 30 "${restart[@]}" "$@"
fi
"$SHAKER_PYTHON" "$SHAKER_ROOT/tools/plot_zcm.py" "$OUTDIR/results.h5" --field zcm --last 2 --psi -o "$OUTDIR/zcm.png"
"$SHAKER_PYTHON" - "$OUTDIR/results.h5" "$OUTDIR/psi2.png" <<'PY'
import sys, h5py, matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
with h5py.File(sys.argv[1], "r") as f:
    c, p = f["series/cycle"][:], f["series/psi2"][:]
plt.figure(figsize=(5, 3.2))
plt.semilogy(c, p, "o-", ms=3)
plt.xlabel("cycle")
plt.ylabel("<psi^2> (sigma^2)")
plt.title("continuum, 42 x 42, Gamma = 2.2")
plt.tight_layout()
plt.savefig(sys.argv[2], dpi=110)
PY
