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
  # Its own session: a Ctrl-C at the terminal reaches the script (which stops the ranks, below), not mpiexec.
  LAUNCH=(setsid mpiexec -n "$NTASKS" --oversubscribe)
fi
# launch ARGS...: runs ARGS under the launcher and waits. A SIGTERM or SIGINT to the job script is passed on
# as SIGTERM to the solver's processes themselves, which finish their cycle, write a checkpoint and stop
# (docs/io.md "io::SignalWatch"); the script then exits with status 143 instead of going on to a scan's next
# run, and the same command resumes. Signalled itself, mpiexec passes SIGTERM on but kills its ranks a
# second later (Open MPI's odls_base_sigkill_timeout), before a cycle of a large scene can end: signal the
# script, not mpiexec. Under SLURM srun is signalled (sbatch --signal) and forwards to the tasks itself.
# The script's own stderr, saved before any run's output is redirected into its log: a scan script's stop message
# goes there too, so that the user who pressed Ctrl-C sees it at the terminal, not only in the run's log.txt.
exec {SHAKER_SCRIPT_STDERR}>&2
launch() {
  "${LAUNCH[@]}" "$@" &
  local pid=$! rc=0
  SHAKER_STOPPING=
  trap '_shaker_stop_solver '"$pid" TERM INT
  while :; do
    wait "$pid" && rc=0 || rc=$?
    kill -0 "$pid" 2>/dev/null || break
  done
  trap - TERM INT
  if [ -n "$SHAKER_STOPPING" ]; then
    local msg="jobs: stopped by a signal (the solver wrote a checkpoint; the same command resumes)"
    echo "$msg" >&2
    [ "/proc/self/fd/2" -ef "/proc/self/fd/$SHAKER_SCRIPT_STDERR" ] || echo "$msg" >&"$SHAKER_SCRIPT_STDERR"
    exit 143
  fi
  return "$rc"
}
# The solver's processes (executables named shaker-*) among the descendants of PID get SIGTERM; where there
# are none (srun starts its tasks elsewhere), PID itself.
_shaker_stop_solver() {
  SHAKER_STOPPING=1
  local p found=
  for p in $(_shaker_descendants "$1"); do
    case "$(ps -o comm= -p "$p" 2>/dev/null)" in shaker-*) kill -TERM "$p" 2>/dev/null && found=1 ;; esac
  done
  [ -n "$found" ] || kill -TERM "$1" 2>/dev/null || true
}
_shaker_descendants() {
  local c
  for c in $(ps -o pid= --ppid "$1" 2>/dev/null); do
    echo "$c"
    _shaker_descendants "$c"
  done
}
SCENE_OPT=()
[ -n "${SCENE:-}" ] && SCENE_OPT=(-options_file_yaml "$SCENE")
mkdir -p "$OUTDIR"
# Resumable scans (one run directory per value): run_finished DIR [SAMPLES [CYCLES]] is true once
# DIR/results.h5 has its summary, averaged over at least SAMPLES samples and (where the summary says)
# run for at least CYCLES cycles, if given; a shorter finished run is not finished: resume_from then
# extends it from its last checkpoint (a later transient starts its averaging window afresh, docs/io.md).
# resume_from DIR sets RESTART to resume DIR from its newest checkpoint (empty without one).
run_finished() {
  [ -f "$1/results.h5" ] &&
    "$SHAKER_PYTHON" - "$1/results.h5" "${2:-}" "${3:-}" 2>/dev/null <<'PY'
import sys, h5py
f = h5py.File(sys.argv[1], "r")
if "summary" not in f:
    sys.exit(1)
s = f["summary"].attrs
for key, want in (("samples", sys.argv[2]), ("cycles", sys.argv[3])):
    if want and key in s and int(round(float(s[key]))) < int(want):
        sys.exit(1)
PY
}
# same_options DIR ARGS... fails, naming the option, when DIR/results.h5 holds a run whose stored
# configuration differs from one of the "-name value" pairs in ARGS (the solver options a scan is about to
# use there): a re-run with other options (OPTS="-cont_dx 1", another f*) into the same OUTDIR would
# otherwise skip or extend the old runs silently. Options the configuration does not store, and the run
# length (-transient_cycles, -average_cycles: a longer CYCLES extends a run on purpose), are not compared.
same_options() {
  [ -f "$1/results.h5" ] || return 0
  "$SHAKER_PYTHON" - "$@" <<'PY'
import sys, h5py
d, args = sys.argv[1], sys.argv[2:]
with h5py.File(d + "/results.h5", "r") as f:
    c = dict(f["config"].attrs) if "config" in f else {}
def number(s):
    try:
        return float(s)
    except ValueError:
        return None
skip = {"transient_cycles", "average_cycles", "output", "restart", "log_view", "progress_interval"}
bad = []
i = 0
while i < len(args):
    a = args[i]
    has_value = i + 1 < len(args) and (not args[i + 1].startswith("-") or number(args[i + 1]) is not None)
    name, value = a.lstrip("-"), args[i + 1] if has_value else None
    i += 2 if has_value else 1
    if not a.startswith("-") or value is None or name in skip or name not in c:
        continue
    stored = c[name]
    if isinstance(stored, bytes):
        stored = stored.decode()
    if hasattr(stored, "item"):
        stored = stored.item()
    if isinstance(stored, bool):
        same = stored == (value.lower() in ("1", "true", "yes", "on"))
    elif isinstance(stored, (int, float)) and number(value) is not None:
        same = abs(float(stored) - number(value)) <= 1e-12 * max(1.0, abs(float(stored)))
    else:
        same = str(stored) == value
    if not same:
        bad.append(f"-{name} {value} (the run there has {stored})")
if bad:
    print(f"jobs: {d} holds a run with other options: " + ", ".join(bad) +
          "; use another OUTDIR or remove the directory", file=sys.stderr)
    sys.exit(1)
PY
}
resume_from() {
  RESTART=()
  if ls "$1"/checkpoints/*.h5 >/dev/null 2>&1; then RESTART=(-restart latest); fi
}
