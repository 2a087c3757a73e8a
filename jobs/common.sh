# Shared by the job scripts: environment, launcher and the solver's executable.
#   MODEL    sh | md | continuum  (executable shaker-$MODEL; shaker-fit for MODEL=fit)
#   SCENE    scene file (YAML), passed as -options_file_yaml
#   OUTDIR   directory for results, checkpoints and logs
#   NTASKS   ranks (default: $SLURM_NTASKS or 2)
#   OPTS     extra options for the solver
# Outside SLURM (no srun) the launcher is mpiexec, so every script also runs on a workstation.
source "$(dirname "${BASH_SOURCE[0]}")/../scripts/env.sh"
: "${MODEL:?set MODEL=sh|md|continuum}"
: "${OUTDIR:?set OUTDIR}"
NTASKS="${NTASKS:-${SLURM_NTASKS:-2}}"
EXE="${EXE:-$SHAKER_BUILD/bin/shaker-$MODEL}"
[ -x "$EXE" ] || { echo "jobs: $EXE not built (scripts/build.sh)" >&2; exit 2; }
if command -v srun >/dev/null 2>&1 && [ -n "${SLURM_JOB_ID:-}" ]; then
  LAUNCH=(srun --ntasks="$NTASKS")
else
  LAUNCH=(mpiexec -n "$NTASKS" --oversubscribe)
fi
SCENE_OPT=()
[ -n "${SCENE:-}" ] && SCENE_OPT=(-options_file_yaml "$SCENE")
mkdir -p "$OUTDIR"
# Resumable scans (one run directory per value): run_finished DIR is true once DIR/results.h5 has its
# summary; resume_from DIR sets RESTART to resume DIR from its newest checkpoint (empty without one).
run_finished() {
  [ -f "$1/results.h5" ] &&
    "$SHAKER_PYTHON" -c "import h5py,sys; sys.exit(0 if 'summary' in h5py.File(sys.argv[1],'r') else 1)" \
      "$1/results.h5" 2>/dev/null
}
resume_from() {
  RESTART=()
  if ls "$1"/checkpoints/*.h5 >/dev/null 2>&1; then RESTART=(-restart latest); fi
}
