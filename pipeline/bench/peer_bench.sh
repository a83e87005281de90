#!/usr/bin/env bash
# Side-by-side benchmark on the peer scene (experiments/bench/, described there):
# granbeam-run at 1 and 2 threads and, when the Debian `lammps` package is installed, LAMMPS at
# 1 and 2 MPI ranks, alternating, REPEATS times, and two concurrent one-thread granbeam runs
# (the machine's parallel capacity, against which the 2-thread ratio is judged). Writes
# results/bench/peer.json (medians, ratios) and results/bench/peer.md. Usage: peer_bench.sh BIN_DIR TIMED_STEPS REPEATS
set -euo pipefail
bin=${1:?bin dir}; steps=${2:-20000}; repeats=${3:-3}
root=$(cd "$(dirname "$0")/../.." && pwd)
out="$root/results/bench"; mkdir -p "$out"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
. "$root/pipeline/bench/round_trip.sh"
scene="$root/experiments/bench/dense_packing_10k.toml"
data="$root/experiments/bench/dense_packing_10k.data"
lmp_in="$root/experiments/bench/lammps_bench.in"
n=10000

granbeam() {  # threads [tag] -> "rate peak_rss_kB"
  local t=$1 tag=${2:-$1}; local log="$work/gb_$tag.log"
  /usr/bin/time -f 'RSS %M' "$bin/granbeam-run" --config "$scene" --out "$work/gb_$tag.h5" \
    --threads "$t" --set "bench.timed_steps=$steps" --log-level warn > "$log" 2>&1
  echo "$(awk '/particle-steps\/s:/ {print $2}' "$log") $(awk '/^RSS/ {print $2}' "$log")"
}
lammps() {  # ranks -> "rate peak_rss_kB" (RSS of the largest rank)
  local r=$1 log="$work/lmp_$1.log"
  local cmd=(lmp -in "$lmp_in" -var data "$data" -var E 1.0e8 -var dt 3.53e-6 -var nsteps "$steps")
  if [ "$r" -gt 1 ]; then cmd=(mpirun --allow-run-as-root --oversubscribe -np "$r" "${cmd[@]}"); fi
  (cd "$work" && /usr/bin/time -f 'RSS %M' "${cmd[@]}" > "$log" 2>&1)
  local loop; loop=$(awk '/^Loop time of/ {t=$4} END {print t}' "$log")
  echo "$(awk -v n=$n -v s="$steps" -v t="$loop" 'BEGIN {printf "%.6g", n*s/t}') $(awk '/^RSS/ {print $2}' "$log")"
}
median() { sort -g | awk '{a[NR]=$1} END {print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }

have_lammps=0; command -v lmp > /dev/null && have_lammps=1
: > "$work/rates"
for rep in $(seq "$repeats"); do
  for t in 1 2; do
    read -r rate rss < <(granbeam "$t"); echo "granbeam $t $rate $rss" >> "$work/rates"
    echo "repeat $rep: granbeam $t thread(s): $rate particle-steps/s, peak RSS $rss kB"
    if [ $have_lammps = 1 ]; then
      read -r rate rss < <(lammps "$t"); echo "lammps $t $rate $rss" >> "$work/rates"
      echo "repeat $rep: LAMMPS $t rank(s):    $rate particle-steps/s, peak RSS $rss kB"
    fi
  done
  # The machine's parallel capacity: two one-thread runs side by side, their rates summed.
  granbeam 1 pa > "$work/pa" & pa=$!
  granbeam 1 pb > "$work/pb" & pb=$!
  wait $pa; wait $pb
  pair=$(awk '{s += $1} END {printf "%.6g", s}' "$work/pa" "$work/pb")
  echo "pair 1 $pair 0" >> "$work/rates"
  echo "repeat $rep: two concurrent granbeam 1-thread runs: $pair particle-steps/s together"
  round_trip "$work" >> "$work/round_trips"
  echo "repeat $rep: core-to-core round trip (CPU 0 <-> CPU 1): $(tail -1 "$work/round_trips") ns"
done
med() { awk -v e="$1" -v t="$2" '$1==e && $2==t {print $'"$3"'}' "$work/rates" | median; }
g1=$(med granbeam 1 3); g2=$(med granbeam 2 3); gp=$(med pair 1 3); gm1=$(med granbeam 1 4); gm2=$(med granbeam 2 4)
if [ $have_lammps = 1 ]; then
  l1=$(med lammps 1 3); l2=$(med lammps 2 3); lm1=$(med lammps 1 4); lm2=$(med lammps 2 4)
else l1=null; l2=null; lm1=null; lm2=null; fi
ratio() { if [ "$2" = null ]; then echo null; else awk -v a="$1" -v b="$2" 'BEGIN {printf "%.3f", a/b}'; fi; }
cpu=$(lscpu | awk -F: '/Model name/ {gsub(/^ +/, "", $2); print $2; exit}')
# The build measured, from the provenance of one of its outputs (not the tree's commit: BIN may
# hold another build).
commit=$("$bin/granbeam-inspect" --json "$work/gb_1.h5" 2>/dev/null | grep -o '"git_describe":"[^"]*"' |
  head -1 | cut -d'"' -f4)
[ -n "$commit" ] || commit=unknown
date=$(date -u +%Y-%m-%dT%H:%M:%SZ)
cat > "$out/peer.json.tmp" <<JSON
{"scene": "experiments/bench/dense_packing_10k.toml", "particles": $n, "timed_steps": $steps,
 "repeats": $repeats, "machine": "$cpu, $(nproc) cores", "date": "$date", "commit": "$commit",
 "granbeam": {"1": $g1, "2": $g2}, "lammps": {"1": $l1, "2": $l2},
 "peak_rss_kB": {"granbeam_1": $gm1, "granbeam_2": $gm2, "lammps_1": $lm1, "lammps_2": $lm2},
 "ratio_vs_lammps_1thread": $(ratio "$g1" "$l1"), "ratio_vs_lammps_2": $(ratio "$g2" "$l2"),
 "scaling_2_vs_1_thread": $(ratio "$g2" "$g1"),
 "two_concurrent_1thread_runs_vs_one": $(ratio "$gp" "$g1"),
 "core_round_trip_ns": "$(range "$work/round_trips")"}
JSON
mv "$out/peer.json.tmp" "$out/peer.json"
cat > "$out/peer.md.tmp" <<MD
| engine | 1 thread / rank | 2 threads / ranks | peak RSS (1) |
|---|---|---|---|
| granbeam ($commit) | $g1 | $g2 | $gm1 kB |
| LAMMPS (Debian 12 package) | $l1 | $l2 | $lm1 kB |
| ratio granbeam / LAMMPS | $(ratio "$g1" "$l1") | $(ratio "$g2" "$l2") | |

Particle-steps per second, medians of $repeats alternating repeats of $steps timed steps on
$cpu ($(nproc) cores), $date. granbeam 2 threads / 1 thread: $(ratio "$g2" "$g1"); the
machine's parallel capacity, two concurrent 1-thread runs together / one run: $(ratio "$gp" "$g1")
(2 for two real cores); core-to-core round trip (a cache line bounced between CPU 0 and CPU 1,
median (range) over the repeats): $(range "$work/round_trips") ns.
MD
mv "$out/peer.md.tmp" "$out/peer.md"
cat "$out/peer.md"
