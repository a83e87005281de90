#!/bin/sh
# One beam-properties table from archived cases' rows (make FROM_ARCHIVE=1, docs/pipeline.md
# "Archived cases"): the first file's header with every file's input lines, then every file's
# rows in the order given, so that heatmaps, fits and findings read it as the table
# `granbeam-analyze beam-properties` writes over the run files. Written to a temporary file and
# renamed.
#   archive_table.sh <out.dat> <case>/beam_properties.dat ...
set -eu
out=${1:?usage: archive_table.sh OUT ROWS...}; shift
[ $# -gt 0 ] || { echo "archive_table.sh: no archived rows for $out" >&2; exit 2; }
mkdir -p "$(dirname "$out")"
tmp="$out.tmp.$$"
trap 'rm -f "$tmp"' EXIT
{
  head -n 1 "$1"
  for f in "$@"; do grep '^# input = ' "$f"; done
  grep '^#' "$1" | tail -n +2 | grep -v '^# input = '
  for f in "$@"; do grep -v '^#' "$f" | grep -v '^$' || true; done
} > "$tmp"
mv -f "$tmp" "$out"
