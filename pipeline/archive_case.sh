#!/usr/bin/env bash
# The small results of one finished case, kept in the repository (docs/pipeline.md, "Archived
# cases"): a long sweep commits them as each case completes, so that a replaced machine loses at
# most the case in flight, and the tables and heatmaps can be rebuilt from them alone.
#   archive_case.sh <granbeam-analyze> <runs dir> <case> <archive dir>
# writes <archive dir>/<case>/:
#   beam_properties.dat      the case's row of the beam-properties table (E_p, mu_init, mu_p,
#                            phi_init, dp, E_b, its error, Y_b, phi_bend, z, z without rattlers)
#   stress_strain.dat        sigma(epsilon) and the E_b fit and Y_b (stress-strain, --summary
#   stress_strain_summary.dat  beside it)
#   provenance.dat           config hashes, git versions, wall and CPU time of its run files
# into a temporary folder renamed over the old one: an interrupted archive leaves the previous
# one whole. A case without a finished bending.h5 is an error (exit 2).
set -euo pipefail
analyze=${1:?usage: archive_case.sh ANALYZE RUNS CASE ARCHIVE}
runs=${2:?} case=${3:?} archive=${4:?}
bend="$runs/$case/bending.h5"
[ -f "$bend" ] || { echo "archive_case.sh: $bend: no finished bend for case $case" >&2; exit 2; }
out="$archive/$case"
tmp="$archive/.tmp.$case.$$"
trap 'rm -rf "$tmp"' EXIT
rm -rf "$tmp" && mkdir -p "$tmp"
$analyze beam-properties --in "$bend" --out "$tmp/beam_properties.dat"
$analyze stress-strain --in "$bend" --out "$tmp/stress_strain.dat" --summary "$tmp/stress_strain_summary.dat"
files=()
for s in packing jammed bending; do [ -e "$runs/$case/$s.h5" ] && files+=("$runs/$case/$s.h5"); done
$analyze provenance --in "${files[@]}" --out "$tmp/provenance.dat"
rm -rf "$out.old" && { [ ! -e "$out" ] || mv "$out" "$out.old"; } && mv "$tmp" "$out" && rm -rf "$out.old"
echo "archived $case -> $out"
