#!/usr/bin/env bash
# Runs one pipeline stage (docs/pipeline.md). Usage:
#   run_stage.sh <stage executable> <resolved config> <input checkpoint | -> <output> <log> <threads>
# The stage writes <output> through a temporary file and rename, so a failed or interrupted run
# never leaves a partial <output>. On SIGINT/SIGTERM/SIGUSR1 (SLURM's --signal=USR1@120 before
# the time limit) the stage writes <output minus .h5>.interrupted.h5 and exits 3; the next run of this
# script with the same config and the same input resumes from it (bit-identical to an
# uninterrupted run). An interrupted checkpoint made from another config or input is discarded;
# one made by another build of the stage executable is kept and the stage refuses to start (exit
# 2, saying so) until GRANBEAM_RESUME_ANY_BUILD=1 resumes it (for a rebuild known to leave the
# bits unchanged, e.g. a faster kernel checked with h5diff: the log says that the build changed,
# and the stage's provenance records each segment) or the user removes it.
# The stage also writes that checkpoint every GRANBEAM_CHECKPOINT_MINUTES minutes of wall time
# (default 30; 0: only on signals), so a SIGKILL, an OOM kill or a node failure loses at most that.
set -uo pipefail
# Forward the signals SLURM or the user send to this wrapper to the stage (it checkpoints); a
# signal that arrives before the stage started is delivered to it once it runs.
pid="" pending=""
for s in USR1 TERM INT; do
  trap "if [ -n \"\$pid\" ]; then kill -$s \$pid 2>/dev/null; else pending=$s; fi" $s
done
if [ $# -ne 6 ]; then echo "usage: $0 EXE CONFIG INPUT|- OUT LOG THREADS" >&2; exit 2; fi
exe=$1 cfg=$2 in=$3 out=$4 log=$5 threads=$6
stage=$(basename "$exe"); stage=${stage#granbeam-}
for f in "$exe" "$cfg"; do [ -e "$f" ] || { echo "run_stage: $f: no such file" >&2; exit 2; }; done
if [ "$in" != - ] && [ ! -e "$in" ]; then echo "run_stage: input $in: no such file" >&2; exit 2; fi
mkdir -p "$(dirname "$out")" "$(dirname "$log")"
# One run per output at a time: a second make (or job) of the same output, started while the
# first still runs, stops here instead of racing it for the checkpoint and the output. The lock
# (<out>.lock, flock) is held by this wrapper and the stage it starts, and released when they end.
exec 9> "$out.lock"
if ! flock -n 9; then
  echo "run_stage: $out is being computed by another run (its lock $out.lock is held): not started" >&2
  exit 2
fi

# What the interrupted checkpoint must match: the config's content, the input's identity and the
# executable (a checkpoint of another build may not resume bit-identically, or at all).
# Key: "<config sha256> <exe size> <exe mtime> [<input size> <input mtime>]".
key="$(sha256sum < "$cfg" | cut -d' ' -f1) $(stat -L -c '%s %Y' "$exe")"
[ "$in" != - ] && key="$key $(stat -L -c '%s %Y' "$in")"
resume="${out%.h5}.interrupted.h5" keyfile="$out.resume-key"
stored=""; [ -f "$keyfile" ] && stored=$(cat "$keyfile")
without_exe() { echo "$1" | awk '{$2 = ""; $3 = ""; print}'; }
other_build=0
if [ -f "$resume" ] && [ -n "$stored" ] && [ "$stored" != "$key" ] &&
   [ "${GRANBEAM_RESUME_ANY_BUILD:-0}" = 1 ] && [ "$(without_exe "$stored")" = "$(without_exe "$key")" ]; then
  other_build=1
fi
if [ -f "$resume" ] && { [ "$stored" = "$key" ] || [ $other_build = 1 ]; }; then
  args=(--resume "$resume")
  if [ $other_build = 1 ]; then
    echo "$key" > "$keyfile"
    echo "[$(date -u +%FT%TZ)] $stage $out: resuming from $resume with another build of $exe (GRANBEAM_RESUME_ANY_BUILD=1)" | tee -a "$log"
  else
    echo "[$(date -u +%FT%TZ)] $stage $out: resuming from $resume" | tee -a "$log"
  fi
else
  # A checkpoint of the same config and input made by another build is hours of work, perhaps:
  # never discarded here. The stage refuses to start over until the user resumes it (the rebuild
  # leaves the bits unchanged) or removes it.
  if [ -f "$resume" ] && [ -n "$stored" ] && [ "$(without_exe "$stored")" = "$(without_exe "$key")" ]; then
    echo "run_stage: $resume was made by another build of $exe: kept; rerun with GRANBEAM_RESUME_ANY_BUILD=1 to resume it, or remove it to start over" >&2
    exit 2
  fi
  rm -f "$resume"
  echo "$key" > "$keyfile"
  args=(--config "$cfg")
  [ "$in" != - ] && args+=(--in "$in")
  echo "[$(date -u +%FT%TZ)] $stage $out" > "$log"
  echo "[$(date -u +%FT%TZ)] $stage $out"
fi
"$exe" "${args[@]}" --out "$out" --threads "$threads" \
  --checkpoint-minutes "${GRANBEAM_CHECKPOINT_MINUTES:-30}" --log-level info >> "$log" 2>&1 &
pid=$!
[ -n "$pending" ] && kill -"$pending" $pid 2>/dev/null
while true; do
  wait $pid; rc=$?
  # wait returns early (rc > 128) when a trapped signal arrives; wait again for the stage's exit.
  if [ $rc -gt 128 ] && kill -0 $pid 2>/dev/null; then continue; fi
  break
done
case $rc in
  0) rm -f "$keyfile" "$resume" ;;
  3) echo "run_stage: $out interrupted; checkpoint $resume kept, rerun make to resume" >&2 ;;
  *) echo "run_stage: $stage failed (exit $rc) for $out; last lines of $log:" >&2; tail -n 5 "$log" >&2
     # Killed (137: SIGKILL, OOM) or crashed after a periodic checkpoint: the next make resumes it.
     [ -f "$resume" ] && echo "run_stage: periodic checkpoint $resume kept, rerun make to resume" >&2 ;;
esac
exit $rc
