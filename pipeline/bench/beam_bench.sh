#!/usr/bin/env bash
# Beam-stage benchmark: the jam hold and the bend stage of a profile's reference case, or of the
# case BENCH_CASE names (a label of the profile's sweep, e.g. A_E5_mu0.3: another E_p or mu_p)
# (its jammed state, made once by the pipeline itself: `make PROFILE=<profile> runs/<profile>/<case>/jammed.h5`,
# cached there with its own provenance), STEPS steps of each phase: jam (the hold: the mold and
# the membrane at dp after the pressure ramp; resumed from a jam checkpoint stopped by --until at
# 1.05 ramp times after the packing, made once from the case's packing and jam config with one
# output frame, cached as runs/<profile>/bench/<reference>_<jam config>_hold.h5 with its own
# provenance),
# bend.relax (the jammed beam held by dp on its supports, no rods) and bend (loading, rods at full
# speed from the first step, no loading ramp: rates, not physics). Each run is cut by --until after 2 STEPS
# time steps; bend.max_relax_time = STEPS time steps; run.output_interval = the relaxation's
# duration (one frame in it; the loading writes its frames by strain as configured). Times every phase at 1 and 2 threads,
# REPEATS times; with BASE_BIN_DIR, the other build too, alternately with this one in every
# repeat (same machine state for both), and the ratios this / base.
# Reports per phase ms per step, grain-steps/s and membrane-vertex-steps/s (wall time of the phase
# as the stage logs it, output frames included), medians over the repeats; where the time goes
# (perf, when installed and allowed, one 1-thread run of this build: the top functions).
# Writes results/bench/beam_<profile>.{md,json}, beam_<profile>_<case>.{md,json} for a BENCH_CASE.
# Usage: beam_bench.sh BIN_DIR REPEATS PROFILE [BASE_BIN_DIR]
#   (env BENCH_BEAM_STEPS, default 2000; BENCH_CASE, default the reference case)
set -euo pipefail
bin=$(cd "${1:?bin dir}" && pwd); repeats=${2:-3}; profile=${3:-quick}
base=${4:+$(cd "$4" && pwd)}
steps=${BENCH_BEAM_STEPS:-2000}
root=$(cd "$(dirname "$0")/../.." && pwd)
out="$root/results/bench"; mkdir -p "$out"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
. "$root/pipeline/bench/round_trip.sh"
# json_number JSON KEY: the first "KEY": value of granbeam-inspect --json output ("" if none).
json_number() { printf '%s' "$1" | { grep -o "\"$2\":[^,]*" || true; } | head -1 | cut -d: -f2; }
# set_output_interval TOML SECONDS: [run] output_interval = SECONDS, in place of any other.
set_output_interval() {
  sed -i '/^output_interval *=/d' "$1"
  grep -q '^\[run\]' "$1" || printf '\n[run]\n' >> "$1"
  sed -i "/^\[run\]/a output_interval = $2" "$1"
}
cd "$root"
if [ -n "${BENCH_CASE:-}" ]; then
  ref=$BENCH_CASE
  make -s --no-print-directory PROFILE="$profile" "runs/$profile/cases.mk" > /dev/null
  grep -q "^runs/$profile/$ref/bending.h5:" "runs/$profile/cases.mk" ||
    { echo "beam_bench: BENCH_CASE=$ref is no bending case of profile $profile (runs/$profile/cases.mk)" >&2; exit 2; }
  name="beam_${profile}_$ref"
else
  ref=$(make -s --no-print-directory print-ROLE_reference PROFILE="$profile" | tail -1)
  [ -n "$ref" ] || { echo "beam_bench: profile $profile has no reference case" >&2; exit 2; }
  name="beam_$profile"
fi
jammed="runs/$profile/$ref/jammed.h5"
if [ ! -f "$jammed" ]; then
  echo "beam_bench: making the case's jammed state $jammed (once; the pipeline keeps it)"
  make --no-print-directory PROFILE="$profile" "$jammed"
fi
# The case's own bend config, as the pipeline runs it (cases.mk: its first prerequisite), shortened.
cfg=$(awk -v t="runs/$profile/$ref/bending.h5:" '$1 == t {print $2; exit}' "runs/$profile/cases.mk")
[ -f "$cfg" ] || make --no-print-directory PROFILE="$profile" "$cfg"
# The jam hold's start, made once (see above) and again when the case's jam config or packing
# is newer; its name carries the jam config's name (the config's hash).
jam_cfg=$(awk -v t="$jammed:" '$1 == t {print $2; exit}' "runs/$profile/cases.mk")
packing=$(awk -v t="$jammed:" '$1 == t {print $3; exit}' "runs/$profile/cases.mk")
[ -n "$jam_cfg" ] && [ -n "$packing" ] ||
  { echo "beam_bench: runs/$profile/cases.mk has no rule for $jammed" >&2; exit 2; }
[ -f "$jam_cfg" ] || make --no-print-directory PROFILE="$profile" "$jam_cfg"
[ -f "$packing" ] || make --no-print-directory PROFILE="$profile" "$packing"
hold="runs/$profile/bench/${ref}_$(basename "$jam_cfg" .toml)_hold.h5"
if [ ! -f "$hold" ] || [ "$jam_cfg" -nt "$hold" ] || [ "$packing" -nt "$hold" ]; then
  ramp=$(h5dump -d /parameters/config_effective "$jammed" |
    { grep -o 'membrane\.pressure\.ramp_time = [0-9.eE+-]*' || true; } | head -1 | awk '{print $3}')
  [ -n "$ramp" ] || { echo "beam_bench: $jammed: no membrane.pressure.ramp_time in its config" >&2; exit 2; }
  tp=$(json_number "$("$bin/granbeam-inspect" --json "$packing")" time)
  [ -n "$tp" ] || { echo "beam_bench: $packing: no time in its summary" >&2; exit 2; }
  t_hold=$(awk -v t="$tp" -v r="$ramp" 'BEGIN {printf "%.17g", t + 1.05 * r}')
  cp "$jam_cfg" "$work/jam.toml"
  set_output_interval "$work/jam.toml" 1.0
  echo "beam_bench: making the jam hold's start $hold (the jam to t = $t_hold s, 1.05 ramp times)"
  mkdir -p "runs/$profile/bench"
  rc=0
  "$bin/granbeam-jam" --config "$work/jam.toml" --in "$packing" --out "$work/hold.h5" \
    --until "$t_hold" --checkpoint-minutes 0 --log-level warn || rc=$?
  [ $rc = 0 ] || { echo "beam_bench: the jam to t = $t_hold s failed (exit $rc)" >&2; exit 1; }
  # A --until stop exits 0 with status "interrupted"; a jam that met its end criterion before the
  # hold's start is "complete" and cannot be resumed.
  "$bin/granbeam-inspect" --json "$work/hold.h5" | grep -q '"status":"interrupted"' ||
    { echo "beam_bench: the jam ended before t = $t_hold s: no hold to time" >&2; exit 1; }
  mv "$work/hold.h5" "$hold.tmp.$$"
  mv "$hold.tmp.$$" "$hold"
fi
hold_info=$("$bin/granbeam-inspect" --json "$hold")
hold_t=$(json_number "$hold_info" time)
hold_dt=$(json_number "$hold_info" dt)
hold_until=$(awk -v t="$hold_t" -v n="$steps" -v dt="$hold_dt" 'BEGIN {printf "%.17g", t + (n - 0.5) * dt}')
info=$("$bin/granbeam-inspect" --json "$jammed")
t0=$(json_number "$info" time)
dt=$(json_number "$info" dt)
relax=$(awk -v n="$steps" -v dt="$dt" 'BEGIN {printf "%.6g", n * dt}')
until=$(awk -v t="$t0" -v n="$steps" -v dt="$dt" 'BEGIN {printf "%.17g", t + 2.0 * n * dt}')
sed -e 's/^\(loading_ramp_time *=\).*/\1 0.0/' -e '/^max_relax_time *=/d' \
  -e "/^\[bend\]/a max_relax_time = $relax" "$cfg" > "$work/beam.toml"
grep -q '^\[bend\]' "$work/beam.toml" || printf '[bend]\nmax_relax_time = %s\n' "$relax" >> "$work/beam.toml"
grep -q "^loading_ramp_time = 0.0" "$work/beam.toml" ||
  sed -i "/^\[bend\]/a loading_ramp_time = 0.0" "$work/beam.toml"
# One output frame per phase (the relaxation writes a frame every 1/100 of its duration, which in
# a 2000-step relaxation would be timed instead of the steps).
set_output_interval "$work/beam.toml" "$relax"

# "<phase> <grains> <vertices> <steps> <wall s>" for every phase a stage log reports.
phases() {
  awk '/: [0-9]+ grains, [0-9]+ membrane vertices, effects:/ {
         cur = $2; sub(/:$/, "", cur); g = $3; v = $5 }
       /wrote .* frames, [0-9]+ steps, / {
         match($0, /[0-9]+ steps, [0-9.e+]+ s wall/); split(substr($0, RSTART, RLENGTH), a, " ")
         print cur, g, v, a[1], a[3] }' "$1"
}
# run_timed STAGE BIN_DIR THREADS LOG STEM ARGS...: one run of granbeam-STAGE, output under
# $work/STEM (removed after), stopped by the --until in ARGS (exit 0 or 3, as asked); any build
# may resume the cached jam hold.
run_timed() {
  local stage=$1 d=$2 t=$3 log=$4 o=$5 rc=0
  shift 5
  GRANBEAM_RESUME_ANY_BUILD=1 "$d/granbeam-$stage" "$@" --out "$work/$o.h5" --threads "$t" \
    --checkpoint-minutes 0 --log-level info > "$log" 2>&1 || rc=$?
  rm -f "$work/$o".h5 "$work/$o".interrupted.h5 "$work/$o".*.xdmf "$work/$o".h5.*
  [ $rc = 0 ] || [ $rc = 3 ] || { echo "beam_bench: $d/granbeam-$stage failed:" >&2; tail -5 "$log" >&2; exit 1; }
}
run_bend() {  # bin dir, threads, log[, output stem]
  run_timed bend "$1" "$2" "$3" "${4:-b}" --config "$work/beam.toml" --in "$root/$jammed" --until "$until"
}
run_jam() {  # bin dir, threads, log: STEPS steps of the jam hold
  run_timed jam "$1" "$2" "$3" j --resume "$root/$hold" --until "$hold_until"
}

builds="this"; [ -n "$base" ] && builds="this base"
: > "$work/rates"
echo "beam_bench: $profile case $ref, $steps steps per phase (dt = $dt s), $repeats repeats"
for rep in $(seq "$repeats"); do
  for th in 1 2; do
    for b in $builds; do
      d=$bin; [ $b = base ] && d=$base
      run_jam "$d" "$th" "$work/log"
      phases "$work/log" | sed "s/^/$b $th $rep /" >> "$work/rates"
      run_bend "$d" "$th" "$work/log"
      phases "$work/log" | sed "s/^/$b $th $rep /" >> "$work/rates"
    done
  done
  # The machine's parallel capacity: two 1-thread runs of this build side by side.
  run_bend "$bin" 1 "$work/log_a" a & pa=$!
  run_bend "$bin" 1 "$work/log_b" c & pb=$!
  wait $pa; wait $pb
  for l in log_a log_b; do phases "$work/$l" | sed "s/^/pair 1 $rep /" >> "$work/rates"; done
  round_trip "$work" >> "$work/round_trips"
  awk -v r="$rep" '$3 == r {printf "repeat %s: %-4s %s thread(s) %-10s %6d steps %7.2f s  %.3f ms/step\n",
       r, $1, $2, $4, $7, $8, 1000 * $8 / $7}' "$work/rates"
done

median() { sort -g | awk '{a[NR]=$1} END {print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
# The builds measured: this tree's version, and the base as the Makefile names it.
this_desc=${BENCH_THIS:-$(git -C "$root" describe --always --dirty 2>/dev/null || echo unknown)}
base_desc=""; [ -n "$base" ] && base_desc=${BENCH_BASE:-$base}
cpu=$(lscpu | awk -F: '/Model name/ {gsub(/^ +/, "", $2); print $2; exit}')
date=$(date -u +%Y-%m-%dT%H:%M:%SZ)
md="$out/$name.md.tmp"
{
  echo "| build | phase | threads | grains | membrane vertices | steps | wall s (median) | ms per step | grain-steps/s | membrane-vertex-steps/s |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
} > "$md"
json="{\"profile\": \"$profile\", \"case\": \"$ref\", \"steps_per_phase\": $steps, \"repeats\": $repeats,"
json="$json \"machine\": \"$cpu, $(nproc) cores\", \"date\": \"$date\", \"this\": \"$this_desc\", \"base\": \"$base_desc\", \"rows\": ["
sep=""
declare -A ms
for b in $builds; do
  for ph in jam bend.relax bend; do
    for th in 1 2; do
      awk -v b="$b" -v p="$ph" -v t="$th" '$1 == b && $4 == p && $2 == t' "$work/rates" > "$work/rows"
      [ -s "$work/rows" ] || continue
      g=$(awk 'NR==1 {print $5}' "$work/rows"); v=$(awk 'NR==1 {print $6}' "$work/rows")
      n=$(awk '{print $7}' "$work/rows" | median)
      w=$(awk '{print $8}' "$work/rows" | median)
      m=$(awk '{print 1000 * $8 / $7}' "$work/rows" | median)
      ms[$b,$ph,$th]=$m
      gs=$(awk -v g="$g" -v m="$m" 'BEGIN {printf "%.4g", g * 1000 / m}')
      vs=$(awk -v g="$v" -v m="$m" 'BEGIN {printf "%.4g", g * 1000 / m}')
      label=$this_desc; [ $b = base ] && label="base $base_desc"
      echo "| $label | $ph | $th | $g | $v | $n | $w | $(printf %.3f "$m") | $gs | $vs |" >> "$md"
      json="$json$sep {\"build\": \"$b\", \"phase\": \"$ph\", \"threads\": $th, \"grains\": $g, \"membrane_vertices\": $v, \"steps\": $n, \"ms_per_step\": $m}"
      sep=","
    done
  done
done
# Two concurrent 1-thread runs against one run alone: 2 where the two cores are real, 1 where
# they share one.
pair=$(awk '$1 == "pair" && $4 == "bend" {print 1000 * $8 / $7}' "$work/rates" | median)
capacity=$(awk -v p="$pair" -v s="${ms[this,bend,1]:-}" 'BEGIN {if (p == "" || s == "") print "-"; else printf "%.2f", 2 * s / p}')
{
  echo
  echo "Ratios (steps per second, medians of the ms per step):"
  echo
  echo "The machine's parallel capacity (bend loading: two concurrent 1-thread runs of this build,"
  echo "their combined steps per second over one run alone; 2.00 for two real cores): **$capacity**."
  echo "Core-to-core round trip (a cache line bounced between CPU 0 and CPU 1, after each repeat's"
  echo "capacity runs; median (range) over the repeats, ns): $(range "$work/round_trips")."
  echo
  echo "| phase | 2 threads / 1 thread | this / base, 1 thread | this / base, 2 threads | this 2 threads / base 1 thread |"
  echo "|---|---|---|---|---|"
} >> "$md"
ratio() { awk -v a="${1:-}" -v b="${2:-}" 'BEGIN {if (a == "" || b == "") print "-"; else printf "%.2f", b / a}'; }
for ph in jam bend.relax bend; do
  echo "| $ph | $(ratio "${ms[this,$ph,2]:-}" "${ms[this,$ph,1]:-}") | $(ratio "${ms[this,$ph,1]:-}" "${ms[base,$ph,1]:-}") | $(ratio "${ms[this,$ph,2]:-}" "${ms[base,$ph,2]:-}") | $(ratio "${ms[this,$ph,2]:-}" "${ms[base,$ph,1]:-}") |" >> "$md"
done
{
  echo
  echo "$profile profile, case $ref (\`$jammed\`; jam: the hold resumed from \`$hold\` at t = $hold_t s),"
  echo "$steps steps per phase, medians of $repeats alternating"
  echo "repeats, on $cpu ($(nproc) cores), $date. Builds: this = $this_desc${base:+, base = $base_desc}."
} >> "$md"
if command -v perf > /dev/null && perf record -q -o "$work/perf.data" -F 499 -- \
    "$bin/granbeam-bend" --config "$work/beam.toml" --in "$root/$jammed" --out "$work/p.h5" \
    --threads 1 --until "$until" --checkpoint-minutes 0 --log-level warn > /dev/null 2>&1; then
  {
    echo
    echo "Where the time goes (perf, one 1-thread run of this build, bend.relax and bend, self time):"
    echo
    echo "| share | function |"
    echo "|---|---|"
    perf report -q -i "$work/perf.data" --no-children --sort symbol 2>/dev/null |
      awk '$1 ~ /%$/ && $1 + 0 >= 1.0 {s = $1; $1 = ""; $2 = ""; sub(/^ +/, ""); sub(/ +- +-$/, "");
             gsub(/\|/, "\\|"); print "| " s " | `" $0 "` |"}' | head -15
  } >> "$md"
fi
rm -f "$work"/p.h5 "$work"/p.interrupted.h5
echo "$json], \"parallel_capacity\": \"$capacity\", \"core_round_trip_ns\": \"$(range "$work/round_trips")\"}" > "$out/$name.json"
mv "$md" "$out/$name.md"
cat "$out/$name.md"
