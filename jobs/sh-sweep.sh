#!/usr/bin/env bash
# An SH epsilon sweep: one shaker-sh run per value (each on NTASKS ranks, default 2), then
# tools/sh_sweep.py collects the summaries into OUTDIR/sweep.h5 + sweep.csv and plots OUTDIR/sweep.png
# (<psi^2> and P_max against epsilon, with the discrete linear theory below onset).
#   jobs/sh-sweep.sh OUTDIR "EPS LIST" [SCENE [extra shaker-sh options...]]
#   jobs/sh-sweep.sh runs/sh-sweep "-0.2 -0.15 -0.1 -0.05 0 0.05 0.1 0.15 0.2" scenes/sh-demo.yaml
# Each value runs in OUTDIR/eps<value>. A finished run (results with a summary) is kept; an interrupted
# one resumes from its newest checkpoint; so rerunning the same command completes a sweep. The runs are
# independent processes, one after the other here (each one's output in OUTDIR/eps<value>/log.txt); on a
# cluster use jobs/slurm-sweep.sbatch with MODEL=sh PARAM=sh_eps, then `tools/sh_sweep.py OUTDIR` to collect.
set -euo pipefail
[ $# -ge 2 ] || { sed -n '2,10p' "$0"; exit 2; }
OUT=$1
EPS_LIST=$2
SCENE_FILE=${3:-}
shift $(($# < 3 ? $# : 3))
export MODEL=sh OUTDIR="$OUT"
[ -n "$SCENE_FILE" ] && export SCENE="$SCENE_FILE"
source "$(dirname "$0")/common.sh"
for eps in $EPS_LIST; do
  dir="$OUTDIR/eps$eps"
  same_options "$dir" "${SCENE_OPT[@]}" -sh_eps "$eps" "$@" || exit 1
  if [ -f "$dir/results.h5" ] && "$SHAKER_PYTHON" -c "import h5py,sys; sys.exit(0 if 'summary' in h5py.File(sys.argv[1],'r') else 1)" "$dir/results.h5" 2>/dev/null; then
    echo "sh-sweep: eps = $eps done already ($dir)"
    continue
  fi
  restart=()
  if ls "$dir"/checkpoints/sh-*.h5 >/dev/null 2>&1; then restart=(-restart latest); fi
  echo "sh-sweep: eps = $eps -> $dir"
  mkdir -p "$dir"
  launch "$EXE" "${SCENE_OPT[@]}" -sh_eps "$eps" -output "$dir" "${restart[@]}" "$@" >"$dir/log.txt" 2>&1 ||
    { tail -n 5 "$dir/log.txt"; exit 1; }
  tail -n 1 "$dir/log.txt"
done
"$SHAKER_PYTHON" "$SHAKER_ROOT/tools/sh_sweep.py" "$OUTDIR"
