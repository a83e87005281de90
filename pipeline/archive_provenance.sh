#!/bin/sh
# The provenance of a set of archived cases (docs/pipeline.md, "Archived cases"), in the format of
# `granbeam-analyze provenance`: one "# input = <file> config_sha256=... git_describe=..." line and
# one row (wall s, CPU s, steps, threads) per run file, and the totals. Cases share run files (a
# packing, a jammed state, a bend that two protocols' labels name): a file that several archives
# list, under whatever path, has the same config hash, version and row in each, and is counted
# once, under the path of its first listing. Written to a temporary file and renamed.
#   archive_provenance.sh OUT CASE_PROVENANCE.dat...
set -eu
out=${1:?usage: archive_provenance.sh OUT CASE_PROVENANCE.dat...}
shift
[ $# -gt 0 ] || { echo "archive_provenance.sh: no archived provenance given" >&2; exit 2; }
for f in "$@"; do
  [ -s "$f" ] || { echo "archive_provenance.sh: $f: missing or empty" >&2; exit 2; }
done
tmp="$out.tmp.$$"
trap 'rm -f "$tmp"' EXIT
awk -v ncases=$# '
  FNR == 1 { n = 0; r = 0 }
  /^# input = / { n++; path[n] = $4; key[n] = $5 " " $6; next }
  /^#/ || !NF { next }
  { r++
    if (r > n) { printf "archive_provenance.sh: %s: more rows than input lines\n", FILENAME > "/dev/stderr"; bad = 1; exit 2 }
    id = key[r] " " $0
    if (id in seen) { dup++; next }
    seen[id] = 1; m++
    line[m] = "# input = " path[r] " " key[r]; row[m] = $0; wall += $1; cpu += $2 }
  END {
    if (bad) exit 2
    print "# archived provenance (pipeline/archive_provenance.sh) of " ncases " archived cases"
    for (k = 1; k <= m; k++) print line[k]
    printf "# duplicates_skipped = %d (the same run file listed by several cases)\n", dup
    printf "# total_wall_time = %.10g s\n# total_cpu_time = %.10g s\n", wall, cpu
    print "# columns: 1:wall_time[s] 2:cpu_time[s] 3:steps[1] 4:threads[1]"
    for (k = 1; k <= m; k++) print row[k] }' "$@" > "$tmp"
mv "$tmp" "$out"
trap - EXIT
