#!/usr/bin/env bash
# make check-dag (run by .ci/run after `make PROFILE=smoke`): checks the DAG's contract on a
# profile whose make has completed (docs/pipeline.md):
#   1. every expected figure (PDF and PNG), table (Markdown and LaTeX) and the gallery exist;
#   2. a second make has nothing to do (make -q);
#   3. touching the profile's TOML files (timestamps only) leaves nothing to do;
#   4. a dry run (make -n) builds nothing, even with the sweep binary older than its sources;
#   5. editing one value of one sweep (smoke: protocol B's mu_p = 0.9 -> 0.8, on a hard-linked
#      copy of the runs) plans exactly the bending runs of the two new cases and no other stage.
# Under make ONLY=<filter> (a partial sweep, passed in ONLY) checks 1-4 hold for its outputs; 5
# is a check of the complete sweep and is left out.
set -euo pipefail
cd "$(dirname "$0")/.."
profile=${1:-smoke}
MAKE=${MAKE:-make}
mk() { "$MAKE" --no-print-directory PROFILE="$profile" "$@"; }
fail() { echo "check-dag: FAIL: $*"; exit 1; }

missing=0
for f in $(mk -s print-EXPECTED_OUTPUTS); do
  if [ ! -s "$f" ]; then echo "check-dag: missing $f"; missing=$((missing + 1)); fi
done
[ $missing -eq 0 ] || fail "$missing expected outputs missing"
echo "check-dag: ok: $(mk -s print-EXPECTED_OUTPUTS | wc -w) expected outputs present"

mk -q all || fail "a second make has work to do: $(mk -n all | grep -v '^make' | head -5)"
echo "check-dag: ok: a second make has nothing to do"

touch "experiments/$profile"/*.toml
mk -q all || fail "touching the profile's TOML files made work: $(mk -n all | head -5)"
echo "check-dag: ok: touching the profile's files reruns nothing"

# 4. A dry run builds nothing: with the sweep binary older than every source (cases.mk depends
# on it in a real make), make -n leaves the pipeline's executables as they were.
sweep=build/bin/granbeam-sweep
if [ -x "$sweep" ]; then
  stamp=$(mktemp /tmp/granbeam-dag-stamp.XXXXXX)
  touch -r "$sweep" "$stamp"
  trap 'touch -r "$stamp" "$sweep"; rm -f "$stamp"' EXIT
  touch -d '2000-01-01' "$sweep"
  before=$(ls -l --time-style=full-iso build/bin/ | sha256sum)
  mk -n all > /dev/null
  after=$(ls -l --time-style=full-iso build/bin/ | sha256sum)
  touch -r "$stamp" "$sweep"; rm -f "$stamp"; trap - EXIT
  [ "$before" = "$after" ] || fail "make -n with an old sweep binary changed build/bin"
  echo "check-dag: ok: a dry run builds nothing"
fi

[ "$profile" = smoke ] || exit 0
if [ -n "${ONLY:-}" ]; then echo "check-dag: ONLY=$ONLY: the sweep-edit check is one of the complete sweep, left out"; exit 0; fi
tmp=$(mktemp -d /tmp/granbeam-dag.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/profile" "$tmp/runs"
cp experiments/smoke/*.toml "$tmp/profile/"
cp -al "runs/smoke" "$tmp/runs/smoke"   # hard links: every write of the pipeline is tmp + rename
grep -q '^values = \[0.3, 0.6, 0.9, 1.2\]$' "$tmp/profile/sweep.toml" || fail "smoke sweep B changed: update check_dag.sh"
sed -i 's/^values = \[0.3, 0.6, 0.9, 1.2\]$/values = [0.3, 0.6, 0.8, 1.2]/' "$tmp/profile/sweep.toml"
plan=$(mk -n PROFILE_DIR="$tmp/profile" RUNS_ROOT="$tmp/runs" all | grep 'run_stage.sh' | awk '{print $2, $5}' | sed "s|$tmp/runs/||" | sort)
want=$(printf '%s\n' "build/bin/granbeam-bend smoke/B_E10_mu0.8/bending.h5" "build/bin/granbeam-bend smoke/B_E100_mu0.8/bending.h5" | sort)
[ "$plan" = "$want" ] || fail "editing B's mu_p 0.9 -> 0.8 plans
$plan
instead of
$want"
echo "check-dag: ok: editing one sweep value plans exactly the two new bending runs"
