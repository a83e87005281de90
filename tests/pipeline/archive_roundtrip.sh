#!/bin/sh
# The archived cases rebuild what they should (docs/pipeline.md, "Archived cases"): on a profile
# whose runs exist (CI: the smoke profile after its make), `make archive-cases` into a scratch
# archive, then `make FROM_ARCHIVE=1 archive-tables` from that archive alone into scratch folders;
# the protocol tables must equal the ones made from the run files byte for byte (but for the
# version line), the friction
# fits agree to 1e-6 (their inputs are the archived rows' 10 significant digits), and the
# per-run comparison with the paper is the same table; the archive's gallery page names every
# archived case and counts each run file's cost once.
# Usage: tests/pipeline/archive_roundtrip.sh <profile> [scratch folder] (from the repository root)
set -eu
profile=${1:?usage: archive_roundtrip.sh PROFILE [SCRATCH]}
tmp=${2:-$(mktemp -d)}
rm -rf "$tmp" && mkdir -p "$tmp"
status=0
fail() { echo "FAIL $*"; status=1; }
res=results/$profile
make -s PROFILE=$profile ARCHIVE_DIR="$tmp/cases" archive-cases > "$tmp/archive.log"
n=$(ls "$tmp/cases" | wc -l)
[ "$n" -gt 0 ] || fail "archive-cases archived nothing (are the $profile runs made?)"
for f in beam_properties.dat stress_strain.dat stress_strain_summary.dat provenance.dat; do
  for c in "$tmp"/cases/*/; do [ -s "$c$f" ] || fail "archive of $(basename "$c") lacks $f"; done
done
make -s PROFILE=$profile FROM_ARCHIVE=1 ARCHIVE_DIR="$tmp/cases" RESULTS="$tmp/results" \
  FIGS="$tmp/figs" TABLES="$tmp/tables" archive-tables > "$tmp/tables.log" 2>&1 ||
  { fail "make FROM_ARCHIVE=1 archive-tables:"; tail -20 "$tmp/tables.log"; }
# A complete profile: every bend archived, so the rebuilt tables hold every case.
for p in A B; do
  # Line 1 names the binary's version (the run-file table may be older than the archive).
  tail -n +2 "$tmp/results/beam_properties_$p.dat" > "$tmp/a"; tail -n +2 "$res/beam_properties_$p.dat" > "$tmp/b"
  cmp -s "$tmp/a" "$tmp/b" || fail "beam_properties_$p.dat from the archive differs from the one of the run files"
done
for f in "$res"/friction_fit_*.dat; do
  g=$(basename "$f")
  # Without the version line, the input lines (the same files, in the rows' order) and the note
  # naming the rows: the numbers, in order.
  strip() { tail -n +2 "$1" | grep -v '^# input = \|^# runs_from = ' | tr ' ' '\n' | grep -v '^$'; }
  strip "$f" > "$tmp/a"; strip "$tmp/results/$g" > "$tmp/b" 2>/dev/null || { fail "no $g from the archive"; continue; }
  paste "$tmp/a" "$tmp/b" | awk -v g="$g" '
    { if ($1 == $2) next
      if ($1 + 0 == $1 && $2 + 0 == $2) { d = $1 - $2; s = ($1 < 0 ? -$1 : $1); if ((d < 0 ? -d : d) <= 1e-6 * s) next }
      printf "%s: %s vs %s\n", g, $1, $2; bad = 1; exit }
    END { exit bad }' || fail "$g from the archive differs beyond 1e-6"
done
body() { grep -v '^<!--\|^ *input \|^ *partial sweep\|^-->\|^Provenance\|^Partial sweep\|^$' "$1"; }
body tables/$profile/strength_per_run_vs_paper.md > "$tmp/a"
body "$tmp/tables/strength_per_run_vs_paper.md" > "$tmp/b"
cmp -s "$tmp/a" "$tmp/b" || { fail "strength_per_run_vs_paper.md from the archive differs:"; diff "$tmp/a" "$tmp/b" | head; }
# The archive's own gallery page (make FROM_ARCHIVE=1 publish-gallery), into a scratch folder: it
# names every archived case, and its cost counts each run file once, as granbeam-analyze
# provenance does over the same cases' run files (shared stages are links to one file).
make -s PROFILE=$profile FROM_ARCHIVE=1 ARCHIVE_DIR="$tmp/cases" RESULTS="$tmp/results" \
  FIGS="$tmp/figs" TABLES="$tmp/tables" GALLERY_COPY="$tmp/gallery" publish-gallery > "$tmp/gallery.log" 2>&1 ||
  { fail "make FROM_ARCHIVE=1 publish-gallery:"; tail -20 "$tmp/gallery.log"; }
page="$tmp/gallery/index.html"
named=" $(sed -n 's|.*Cases: <code>\([^<]*\)</code>.*|\1|p' "$page" 2>/dev/null) "
for c in "$tmp"/cases/*/; do
  c=$(basename "$c")
  case "$named" in *" $c "*) ;; *) fail "the archive's gallery page does not name case $c" ;; esac
done
files=$(for c in "$tmp"/cases/*/; do for s in packing jammed bending; do
  f=runs/$profile/$(basename "$c")/$s.h5; [ -e "$f" ] && echo "$f"; done; done)
build/bin/granbeam-analyze provenance --in $files --out "$tmp/run_provenance.dat" > /dev/null
for k in total_wall_time total_cpu_time; do
  a=$(awk -v k=$k '$2 == k {print $4}' "$tmp/results/provenance.dat")
  b=$(awk -v k=$k '$2 == k {print $4}' "$tmp/run_provenance.dat")
  awk -v a="$a" -v b="$b" 'BEGIN { d = a - b; exit !(a != "" && (d < 0 ? -d : d) <= 1e-9 * b) }' ||
    fail "archive provenance $k = $a s, the run files' $b s"
done
[ "$(grep -c '^# input = ' "$tmp/results/provenance.dat")" = "$(grep -c '^# input = ' "$tmp/run_provenance.dat")" ] ||
  fail "the archive's provenance lists another number of run files than the run files' own"
rc=0; python3 tests/browser/check_gallery.py "$page" > "$tmp/browser.log" 2>&1 || rc=$?
case $rc in 0) ;; 77) echo "skip the archive's gallery page in Chromium (no chromium: make deps-viz)" ;;
  *) fail "the archive's gallery page in Chromium:"; tail -5 "$tmp/browser.log" ;; esac
# `make archives` on a machine whose run files are gone (an empty runs folder) plans no stage:
# every archived case is kept as archived and named, none is rerun from its packing.
make -n PROFILE=$profile RUNS_ROOT="$tmp/runs" ARCHIVE_DIR="$tmp/cases" archives > "$tmp/archives.log" 2>&1 ||
  { fail "make -n archives without run files:"; tail -5 "$tmp/archives.log"; }
grep -q 'run_stage.sh\|archive_case.sh' "$tmp/archives.log" &&
  fail "make archives without run files would rerun archived cases: $(grep -m1 'run_stage.sh\|archive_case.sh' "$tmp/archives.log")"
for c in "$tmp"/cases/*/; do
  c=$(basename "$c")
  grep -q "archives: $c kept as archived" "$tmp/archives.log" || fail "make archives without run files does not name $c as kept"
done
[ $status -eq 0 ] && echo "ok   archive round trip ($n cases)"
exit $status
