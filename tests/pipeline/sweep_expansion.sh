#!/bin/sh
# granbeam-sweep (docs/pipeline.md) on the shipped profiles and on broken ones. ctest
# PipelineSweep. Usage: sweep_expansion.sh <granbeam-sweep> <scratch folder>
# Claims: the smoke profile expands to 27 cases whose identical stage configs are shared (4
# packings, 14 jammed states, 15 bending runs are computed; protocol B's jammed states are A's
# mu = 0.3 states); expansion is deterministic; a resolved config keeps its name when the profile
# is only touched; bad profiles fail with exit 2 and one line naming file and key.
set -u
sweep=$1 tmp=$2
rm -rf "$tmp" && mkdir -p "$tmp"
status=0
fail() { echo "FAIL $*"; status=1; }

"$sweep" --profile experiments/smoke --runs "$tmp/runs/smoke" --makefile "$tmp/a.mk" --list > "$tmp/list1" || fail "smoke expansion"
cases=$(cut -d' ' -f1 "$tmp/list1" | sort -u | wc -l)
[ "$cases" -eq 27 ] || fail "smoke: $cases cases, expected 27"
for s in prepare:4 jam:14 bend:15; do
  n=$(awk -v s="${s%%:*}" '$2 == s && $1 == $3' "$tmp/list1" | wc -l)
  [ "$n" -eq "${s#*:}" ] || fail "smoke: $n owned ${s%%:*} outputs, expected ${s#*:}"
done
owner=$(awk '$1 == "B_E10_mu0.9" && $2 == "jam" { print $3 }' "$tmp/list1")
[ "$owner" = "A_E10_mu0.3" ] || fail "protocol B's jammed state is owned by '$owner', expected A_E10_mu0.3"
touch experiments/smoke/*.toml
"$sweep" --profile experiments/smoke --runs "$tmp/runs/smoke" --makefile "$tmp/b.mk" --list > "$tmp/list2"
cmp -s "$tmp/list1" "$tmp/list2" || fail "expansion changed after touching the profile"
cmp -s "$tmp/a.mk" "$tmp/b.mk" || fail "cases.mk changed after touching the profile"
grep -q '^ROLE_reference := A_E100_mu0.3$' "$tmp/a.mk" || fail "cases.mk lacks ROLE_reference"

for p in quick paper accuracy; do
  "$sweep" --profile "experiments/$p" --runs "$tmp/runs/$p" --list > /dev/null || fail "profile $p does not expand"
done

# Broken profiles: each must fail with exit 2 and a message naming the culprit.
bad() {  # <name> <expected text> <sweep.toml text>
  mkdir -p "$tmp/$1"
  cp experiments/smoke/beam.toml "$tmp/$1/beam.toml"
  printf '%s\n' "$3" > "$tmp/$1/sweep.toml"
  out=$("$sweep" --profile "$tmp/$1" --runs "$tmp/runs/$1" 2>&1); rc=$?
  [ $rc -eq 2 ] || fail "$1: exit $rc, expected 2 ($out)"
  [ "$(printf '%s\n' "$out" | wc -l)" -eq 1 ] || fail "$1: more than one line: $out"
  case "$out" in *"$2"*) ;; *) fail "$1: '$out' does not name '$2'" ;; esac
  case "$out" in *"$tmp/$1/"*) ;; *) fail "$1: '$out' does not name the file" ;; esac
}
bad unknown_key "'bases'" 'bases = "beam.toml"'
bad bad_table "'grain.mu_p'" 'base = "beam.toml"
[[sweep]]
name = "A"
[[sweep.axis]]
key = "grain.mu_p"
label = "mu"
values = [0.1]'
bad no_role "'reference'" 'base = "beam.toml"
[[sweep]]
name = "A"
[roles]
reference = "B"'
bad twice "'A'" 'base = "beam.toml"
[[sweep]]
name = "A"
[[sweep]]
name = "A"'
bad bad_stage "'mold'" 'base = "beam.toml"
[[sweep]]
name = "A"
last_stage = "mold"'
bad syntax "sweep.toml:2" 'base = "beam.toml"
[[sweep'
[ $status -eq 0 ] && echo "ok   granbeam-sweep: smoke sharing, determinism, 6 broken profiles refused"
exit $status
