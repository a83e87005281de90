#!/usr/bin/env bash
# Beam benchmark (issue 9): the quick profile's beam (experiments/quick/beam.toml: 564 grains in a
# membrane of 2942 vertices) through granbeam-prepare, then the jam and bend stages on a shortened
# copy of the config (jam.ramp_time = jam.max_hold_time = 5 ms, bend.max_relax_time = 5 ms,
# bend.epsilon_max = 0.002, no loading ramp: rates, not physics), REPEATS times on 1 thread. Reports grain-steps/s and
# membrane-vertex-steps/s (grains or vertices x steps / wall time of the stage phase, output
# frames included) per phase: jam, bend.relax (relaxation on the supports) and bend (loading).
# Writes results/bench/beam.json and results/bench/beam.md. Usage: beam_bench.sh BIN_DIR REPEATS
set -euo pipefail
bin=$(cd "${1:?bin dir}" && pwd); repeats=${2:-3}
root=$(cd "$(dirname "$0")/../.." && pwd)
out="$root/results/bench"; mkdir -p "$out"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
sed -e 's/^\(ramp_time *=\).*/\1 0.005/' -e 's/^\(max_hold_time *=\).*/\1 0.005/' \
  -e 's/^\(epsilon_max *=\).*/\1 0.002/' -e 's/^\(loading_ramp_time *=\).*/\1 0.0/' \
  -e '/^\[bend\]/a max_relax_time = 0.005' \
  "$root/experiments/quick/beam.toml" > "$work/beam.toml"
for key in 'ramp_time = 0.005' 'max_hold_time = 0.005' 'epsilon_max = 0.002' 'max_relax_time = 0.005' \
  'loading_ramp_time = 0.0'; do
  grep -q "^$key" "$work/beam.toml" || { echo "beam_bench: could not set $key in beam.toml" >&2; exit 1; }
done

# "<phase> <grains> <vertices> <steps> <wall s>" for every phase a stage log reports.
phases() {
  awk '/: [0-9]+ grains, [0-9]+ membrane vertices, effects:/ {
         cur = $2; sub(/:$/, "", cur); g = $3; v = $5 }
       /wrote .* frames, [0-9]+ steps, / {
         match($0, /[0-9]+ steps, [0-9.e+]+ s wall/); split(substr($0, RSTART, RLENGTH), a, " ")
         print cur, g, v, a[1], a[3] }' "$1"
}
run_stage() {  # exe, log, args...
  local exe=$1 log=$2; shift 2
  "$bin/$exe" "$@" --threads 1 --log-level info > "$log" 2>&1 || {
    echo "beam_bench: $exe failed:" >&2; tail -5 "$log" >&2; exit 1; }
}

cd "$work"
echo "beam_bench: granbeam-prepare (the input of the jam; not repeated)"
run_stage granbeam-prepare prepare.log --config beam.toml --out packing.h5
phases prepare.log | sed 's/^/1 /' > rates
for rep in $(seq "$repeats"); do
  run_stage granbeam-jam "jam_$rep.log" --config beam.toml --in packing.h5 --out "jam_$rep.h5"
  run_stage granbeam-bend "bend_$rep.log" --config beam.toml --in jam_1.h5 --out "bend_$rep.h5"
  phases "jam_$rep.log" | sed "s/^/$rep /" >> rates
  phases "bend_$rep.log" | sed "s/^/$rep /" >> rates
  awk -v r="$rep" '$1 == r {printf "repeat %s: %-12s %8d steps %7.2f s  %.3g grain-steps/s  %.3g vertex-steps/s\n",
       r, $2, $5, $6, $3 * $5 / $6, $4 * $5 / $6}' rates
done

median() { sort -g | awk '{a[NR]=$1} END {print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
# The build measured, from the provenance of one of its outputs (not the tree's commit: BIN may
# hold another build).
commit=$("$bin/granbeam-inspect" --json "$work/jam_1.h5" 2>/dev/null | grep -o '"git_describe":"[^"]*"' |
  head -1 | cut -d'"' -f4)
[ -n "$commit" ] || commit=unknown
cpu=$(lscpu | awk -F: '/Model name/ {gsub(/^ +/, "", $2); print $2; exit}')
date=$(date -u +%Y-%m-%dT%H:%M:%SZ)
{
  echo "| phase | grains | membrane vertices | steps | wall s | grain-steps/s | membrane-vertex-steps/s | ms per step |"
  echo "|---|---|---|---|---|---|---|---|"
} > "$out/beam.md.tmp"
json="{\"config\": \"experiments/quick/beam.toml (shortened)\", \"repeats\": $repeats, \"threads\": 1,"
json="$json \"machine\": \"$cpu, $(nproc) cores\", \"date\": \"$date\", \"commit\": \"$commit\", \"phases\": {"
sep=""
for ph in prepare.grow prepare jam bend.relax bend; do
  awk -v p="$ph" '$2 == p' rates > "$ph.rows"
  [ -s "$ph.rows" ] || continue
  g=$(awk 'NR==1 {print $3}' "$ph.rows"); v=$(awk 'NR==1 {print $4}' "$ph.rows")
  steps=$(awk 'NR==1 {print $5}' "$ph.rows")
  wall=$(awk '{print $6}' "$ph.rows" | median)
  gs=$(awk -v g="$g" -v s="$steps" -v w="$wall" 'BEGIN {printf "%.4g", g * s / w}')
  vs=$(awk -v g="$v" -v s="$steps" -v w="$wall" 'BEGIN {printf "%.4g", g * s / w}')
  ms=$(awk -v s="$steps" -v w="$wall" 'BEGIN {printf "%.3f", 1000 * w / s}')
  echo "| $ph | $g | $v | $steps | $wall | $gs | $vs | $ms |" >> "$out/beam.md.tmp"
  json="$json$sep \"$ph\": {\"grains\": $g, \"membrane_vertices\": $v, \"steps\": $steps, \"wall_s\": $wall, \"grain_steps_per_s\": $gs, \"membrane_vertex_steps_per_s\": $vs}"
  sep=","
done
echo "$json}}" > "$out/beam.json"
{
  echo
  echo "1 thread, medians of $repeats repeats of jam and bend (prepare once) on $cpu ($(nproc) cores), $date,"
  echo "commit $commit. Wall time of each phase includes its output frames."
} >> "$out/beam.md.tmp"
mv "$out/beam.md.tmp" "$out/beam.md"
cat "$out/beam.md"
