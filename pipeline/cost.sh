#!/usr/bin/env bash
# make cost: wall and CPU time of every stage of a profile, read from the provenance of its
# checkpoints (/parameters/provenance), and the total behind every figure (the stage outputs it
# depends on, found by walking make's own dependency database; shared stages counted once per
# figure). Usage: cost.sh <profile> <granbeam-inspect> <make> <stage outputs> <figures>
# [<partial sweep: ONLY=... summary>] (make's ONLY reaches the make -pq below through MAKEFLAGS).
set -uo pipefail
profile=$1 inspect=$2 make=$3 files=$4 figures=$5 only=${6:-}
[ -n "$only" ] && echo "profile $profile, $only (the stages they need, shared ones of other cases included)"
declare -A wall cpu
field() { sed -n "s/.*\"$1\":\([-0-9.eE+]*\).*/\1/p" <<< "$2"; }
total_w=0 total_c=0 n=0 missing=0
printf '%-58s %10s %10s %12s\n' "stage output (profile $profile)" "wall [s]" "CPU [s]" "steps"
for f in $files; do
  if [ ! -e "$f" ]; then missing=$((missing + 1)); continue; fi
  j=$("$inspect" --json "$f" 2>/dev/null) || { echo "cost: $f: unreadable checkpoint" >&2; continue; }
  w=$(field wall_time "$j"); c=$(field cpu_time "$j"); s=$(field steps "$j")
  real=$(readlink -f "$f"); wall[$real]=$w; cpu[$real]=$c
  printf '%-58s %10.1f %10.1f %12s\n' "$f" "$w" "$c" "$s"
  total_w=$(awk -v a="$total_w" -v b="$w" 'BEGIN { print a + b }')
  total_c=$(awk -v a="$total_c" -v b="$c" 'BEGIN { print a + b }')
  n=$((n + 1))
done
printf '%-58s %10.1f %10.1f\n' "total ($n stages, $missing not run yet)" "$total_w" "$total_c"
[ -z "$figures" ] && exit 0
echo
printf '%-58s %10s %10s %8s\n' "figure" "wall [s]" "CPU [s]" "stages"
# Make's database: "target: prerequisites" lines of the rules it read (no recipe is run: -q;
# its exit status says whether something is out of date, which does not matter here).
{ $make -pq --no-print-directory PROFILE="$profile" DAG_READ_ONLY=1 runs 2>/dev/null || true; } | awk -v figs="$figures" '
  # Explicit rules ("# Files") and pattern rules ("# Implicit Rules"): target: prerequisites.
  /^# Implicit Rules/ { sect = "implicit" }
  /^# Files/ { sect = "files" }
  sect != "" && /^[^#\t .][^=]*:([^=]|$)/ {
    t = $0; sub(/:.*/, "", t); p = $0; sub(/^[^:]*:+/, "", p); sub(/\|/, " ", p)
    n = split(t, T, " ")
    for (i = 1; i <= n; i++) {
      if (sect == "implicit" && T[i] ~ /%/) { np++; pat[np] = T[i]; pdeps[np] = p }
      else deps[T[i]] = deps[T[i]] " " p
    } }
  # Prerequisites of a file made by a pattern rule: the rule whose pattern matches, stem substituted.
  function pattern_deps(t,   k, pre, suf, stem, d) {
    for (k = 1; k <= np; k++) {
      pre = pat[k]; sub(/%.*/, "", pre); suf = pat[k]; sub(/.*%/, "", suf)
      if (length(t) > length(pre) + length(suf) && substr(t, 1, length(pre)) == pre &&
          substr(t, length(t) - length(suf) + 1) == suf) {
        stem = substr(t, length(pre) + 1, length(t) - length(pre) - length(suf))
        d = pdeps[k]; gsub(/%/, stem, d); return d } }
    return "" }
  # Depth first with a stack of its own: awk recursion overflows mawk'"'"'s evaluation stack on
  # the quick profile'"'"'s graph.
  function walk(f,   sp, st, t, n, a, i, d) {
    sp = 1; st[1] = f
    while (sp > 0) {
      t = st[sp--]; if (seen[f, t]++) continue; if (t ~ /\.h5$/) print f, t
      d = deps[t]; if (d !~ /[^ ]/) d = pattern_deps(t)
      n = split(d, a, " "); for (i = 1; i <= n; i++) st[++sp] = a[i] } }
  END { n = split(figs, F, " "); for (i = 1; i <= n; i++) walk(F[i]) }' |
while read -r fig h5; do
  if [ -e "$h5" ]; then echo "$fig $(readlink -f "$h5")"; fi
done | sort -u | {
  declare -A fw fc fn
  order=()
  while read -r fig real; do
    [ -n "${wall[$real]:-}" ] || continue
    [ -z "${fn[$fig]:-}" ] && order+=("$fig")
    fw[$fig]=$(awk -v a="${fw[$fig]:-0}" -v b="${wall[$real]}" 'BEGIN { print a + b }')
    fc[$fig]=$(awk -v a="${fc[$fig]:-0}" -v b="${cpu[$real]}" 'BEGIN { print a + b }')
    fn[$fig]=$(( ${fn[$fig]:-0} + 1 ))
  done
  for fig in "${order[@]}"; do printf '%-58s %10.1f %10.1f %8d\n' "$fig" "${fw[$fig]}" "${fc[$fig]}" "${fn[$fig]}"; done
}
