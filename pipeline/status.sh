#!/usr/bin/env bash
# make status: done / pending counts per stage, figure and table of a profile (docs/pipeline.md).
# Usage: status.sh <profile> <prepare files> <jam files> <bend files> <linked files> <figures> <tables>
#                  [<partial sweep: ONLY=... summary>]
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
