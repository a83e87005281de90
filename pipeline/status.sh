#!/usr/bin/env bash
# make status: done / pending counts per stage, figure and table of a profile (docs/pipeline.md).
# Usage: status.sh <profile> <prepare files> <jam files> <bend files> <linked files> <figures> <tables>
#                  [<partial sweep: ONLY=... summary>]
# Environment: INSPECT (granbeam-inspect, for the interrupted checkpoints' step and time), LOGS
# (the profile's log folder, for the running stages' last progress line).
# Below the counts, one line per stage in flight: running (its <out>.tmp.<pid> is written by a
# live process: the last line of its log) or interrupted (its <out stem>.interrupted.h5: the
# checkpoint's time, step and note).
set -uo pipefail
profile=$1 only=${8:-}
count() { local done=0 total=0 f; for f in $1; do total=$((total + 1)); [ -e "$f" ] && done=$((done + 1)); done
  local interrupted=0; for f in $1; do [ -e "${f%.h5}.interrupted.h5" ] && interrupted=$((interrupted + 1)); done
  printf '  %-10s %4d done %4d pending' "$2" "$done" "$((total - done))"
  [ "$interrupted" -gt 0 ] && printf ' (%d interrupted, will resume)' "$interrupted"
  printf '\n'; }
echo "profile $profile${only:+, $only} (shared stage outputs counted once)"
count "$2" prepare
count "$3" jam
count "$4" bend
count "$5" "shared links"
count "$6" figures
count "$7" tables

stage_of() { case "$1" in */packing.h5) echo prepare ;; */jammed.h5) echo jam ;; *) echo bend ;; esac; }
shown=0
for f in $2 $3 $4; do
  [ -e "$f" ] && continue
  line=""
  for tmp in "$f".tmp.*; do
    pid=${tmp##*.tmp.}
    [ -e "$tmp" ] && kill -0 "$pid" 2>/dev/null || continue
    case_dir=$(basename "$(dirname "$f")")
    log="${LOGS:-logs/$profile}/$case_dir/$(stage_of "$f").log"
    last=$([ -f "$log" ] && tail -n 1 "$log" | sed 's/^\[[^]]*\] *//')
    line="running (pid $pid)${last:+: $last}"
  done
  ck="${f%.h5}.interrupted.h5"
  if [ -z "$line" ] && [ -e "$ck" ]; then
    info=""
    if [ -x "${INSPECT:-}" ]; then
      info=$("$INSPECT" "$ck" 2>/dev/null | awk '/^  time \/ step/ { print "t = " $4 " s, step " $7; exit }')
    fi
    line="interrupted, resumes from $ck${info:+ ($info)}"
  fi
  [ -n "$line" ] || continue
  [ $shown -eq 0 ] && echo "  in flight:"
  shown=1
  echo "    $f: $line"
done
