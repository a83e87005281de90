#!/bin/sh
# pipeline/accuracy_aggregate.sh on synthetic per-case rows with known answers (docs/accuracy.md,
# "Error definition"): mean and sample sd over seeds, NaN values left out of a property's count,
# the deviation of the mean from the reference and its standard error, the resolved flag on both
# sides of |d| = 2 se, an exact zero left unresolved, a single seed (no sd) neither resolved nor
# unresolved, the default flag (all cases), cost means, and refusals of broken input.
# Usage: tests/pipeline/accuracy_aggregate.sh [scratch folder] (from the repository root).
set -eu
tmp=${1:-$(mktemp -d)}
rm -rf "$tmp" && mkdir -p "$tmp"
fail() { echo "FAIL: $*"; exit 1; }
agg=pipeline/accuracy_aggregate.sh

# row <case> <E_b> <Y_b> <phi> <z> <cpu>: a per-case row (wall = 2 cpu, particle_steps = 1000 wall)
row() {
  printf '# columns: 1:case ...\n%s %s %s %s %s 1.0e-05 %s %s 1000 %s %s 500 1 1.0e-06 0.002\n' \
    "$1" "$2" "$3" "$4" "$5" "$(awk -v c="$6" 'BEGIN {print 2 * c}')" "$6" \
    "$(awk -v c="$6" 'BEGIN {print 2000 * c}')" "$6" > "$tmp/accuracy_case_$1.dat"
}
# Reference: E_b 10, 11, 12 (mean 11, sd 1); Y_b 100, NaN, 120 (mean 110, n 2); phi 0.6 x3 (sd 0).
row k_r_n1 10 100 0.6 5 100
row k_r_n2 11 NaN 0.6 5 200
row k_r_n3 12 120 0.6 5 300
# Point a: E_b 13, 14, 15 (mean 14, sd 1): d = 3/11, se = sqrt(1/3 + 1/3)/11, |d| = 3.67 se: resolved.
#          Y_b 100, 110, 120 (mean 110): d = 0: unresolved. phi 0.6 x3: d = 0, se = 0: unresolved.
row k_a_n1 13 100 0.6 5 10
row k_a_n2 14 110 0.6 5 20
row k_a_n3 15 120 0.6 5 30
# Point b: E_b 12, 13, 14 (mean 13, sd 1): d = 2/11, |d| = 2.449 se: resolved; E_b 11.5, 12.5, 13.5
# would be |d| = 1.84 se: point c.
row k_b_n1 12 100 0.6 5 10
row k_b_n2 13 100 0.6 5 10
row k_b_n3 14 100 0.6 5 10
row k_c_n1 11.5 100 0.6 5 10
row k_c_n2 12.5 100 0.6 5 10
row k_c_n3 13.5 100 0.6 5 10
# Point d: one seed only.
row k_d_n1 20 100 0.6 5 10
{
  for s in 1 2 3; do echo "$tmp/accuracy_case_k_r_n$s.dat k k_r r $s k_r 0"; done
  for s in 1 2 3; do echo "$tmp/accuracy_case_k_a_n$s.dat k k_a a $s k_r 1"; done
  echo "$tmp/accuracy_case_k_b_n1.dat k k_b b 1 k_r 1"
  echo "$tmp/accuracy_case_k_b_n2.dat k k_b b 2 k_r 0"
  echo "$tmp/accuracy_case_k_b_n3.dat k k_b b 3 k_r 1"
  for s in 1 2 3; do echo "$tmp/accuracy_case_k_c_n$s.dat k k_c c $s k_r 0"; done
  echo "$tmp/accuracy_case_k_d_n1.dat k k_d d 1 k_r 0"
} > "$tmp/manifest"
sh "$agg" "$tmp/manifest" > "$tmp/out.dat" || fail "aggregation failed"
grep -q '^# columns: 1:knob .* 12:resolved_E_b\[0/1\] .* 43:seed_list$' "$tmp/out.dat" || fail "columns header"
[ "$(grep -vc '^#' "$tmp/out.dat")" -eq 5 ] || fail "expected 5 point rows: $(cat "$tmp/out.dat")"
# check <point> <column> <expected> [tolerance]
check() {
  got=$(awk -v p="$1" -v c="$2" '!/^#/ && $3 == p {print $c}' "$tmp/out.dat")
  awk -v g="$got" -v w="$3" -v t="${4:-1e-9}" 'BEGIN {
    if (w == "NaN" || g == "NaN" || w !~ /[0-9]/) exit !(g == w);
    d = g - w; if (d < 0) d = -d; s = w < 0 ? -w : w; exit !(d <= t * (s > 1 ? s : 1)) }' ||
    fail "point $1 column $2: $got, expected $3"
}
check k_r 4 1; check k_r 5 0; check k_r 6 3
check k_r 7 11; check k_r 8 1; check k_r 9 3; check k_r 10 0; check k_r 12 NaN
check k_r 13 110; check k_r 14 14.1421356 1e-6; check k_r 15 2
check k_r 19 0.6; check k_r 20 0
check k_r 34 200; check k_r 35 100; check k_r 32 400; check k_r 37 1000; check k_r 43 "1,2,3"
check k_a 4 0; check k_a 5 1
check k_a 10 0.272727273 1e-6; check k_a 11 0.0742307 1e-5; check k_a 12 1
check k_a 16 0; check k_a 18 0
check k_a 22 0; check k_a 23 0; check k_a 24 0
check k_b 5 0
check k_b 10 0.181818182 1e-6; check k_b 12 1
check k_c 10 0.136363636 1e-6; check k_c 12 0
check k_d 6 1; check k_d 7 20; check k_d 8 NaN; check k_d 12 NaN; check k_d 43 1

# Broken input: a row file without a data row, a manifest line short of fields, an unknown reference.
printf '# nothing\n' > "$tmp/accuracy_case_empty.dat"
echo "$tmp/accuracy_case_empty.dat k k_e e 1 k_e 0" > "$tmp/m1"
echo "$tmp/accuracy_case_k_a_n1.dat k k_a a 1" > "$tmp/m2"
echo "$tmp/accuracy_case_k_a_n1.dat k k_a a 1 k_x 0" > "$tmp/m3"
for m in m1 m2 m3; do
  if sh "$agg" "$tmp/$m" > "$tmp/$m.out" 2> "$tmp/$m.err"; then fail "$m: broken input accepted"; fi
  grep -q accuracy_aggregate "$tmp/$m.err" || fail "$m: no message naming the tool: $(cat "$tmp/$m.err")"
done
echo "accuracy aggregation: ok"
