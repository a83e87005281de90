#!/bin/sh
# make ONLY=<filter>, a partial sweep (docs/pipeline.md, "Partial sweeps"), on the smoke profile
# in a scratch run root: plans only (make -n), no stage runs. ctest PipelineOnly.
# Usage: only_filter.sh <build dir with bin/granbeam-sweep> <scratch folder>
# Claims:
#   1. ONLY=B_E10 plans exactly the stages its cases need: protocol B's E_p = 10 MPa cases and
#      the reference case, with the shared packing, jammed state and mu_p = 0.3 bending that
#      protocol A's cases own (9 stage runs), and no other case's stage;
#   2. a term matches whole label components (E1 matches nothing, not E10 or E100; mu0.3 not
#      mu0.35), "_" joins components a case must all have, "," separates alternatives;
#   3. a filter matching no case fails with one line naming the filter and the components;
#   4. status and cost count only the kept cases' stages and say so;
#   5. a heatmap table built under ONLY has a row for every case of the sweep, NaN (empty) in
#      the measured columns of the cases left out, the E_p and mu_p of their configs;
#   6. outputs holding no kept case are dropped, the others depend on the filter's stamp;
#   7. without ONLY the plan names no stamp and no partial-sweep step;
#   8. status keeps the filter when the sweep binary is newer than the plan (a rebuild since).
set -u
build=$1 tmp=$2
rm -rf "$tmp" && mkdir -p "$tmp"
status=0
fail() { echo "FAIL $*"; status=1; }
bin="$build/bin"
# The build is taken as it is, never configured or rebuilt here (-o), also by the make that make
# cost runs (MAKE: -o does not reach a sub-make through MAKEFLAGS).
old="-o $build/CMakeCache.txt"
for e in granbeam-prepare granbeam-jam granbeam-bend granbeam-analyze granbeam-inspect granbeam-sweep granbeam-run; do
  old="$old -o $bin/$e"
done
# Runs, results, figures and tables in the scratch folder (what the source tree holds is not read).
mk() { make --no-print-directory BUILD_DIR="$build" $old MAKE="make $old" PROFILE=smoke RUNS_ROOT="$tmp/runs" \
  RESULTS="$tmp/results" FIGS="$tmp/figs" TABLES="$tmp/tables" "$@"; }
r="$tmp/runs/smoke" res="$tmp/results"

# 1. The plan of ONLY=B_E10's runs: exactly these stage outputs.
mk -n ONLY=B_E10 runs > "$tmp/plan_b_e10" 2> "$tmp/err" || fail "make -n ONLY=B_E10 runs: $(cat "$tmp/err")"
plan=$(awk '/run_stage\.sh/ { print $2, $5 }' "$tmp/plan_b_e10" | sed "s|$r/||; s|.*/granbeam-||" | sort)
want=$(printf '%s\n' "prepare A_E10_mu0/packing.h5" "prepare A_E100_mu0/packing.h5" \
  "jam A_E10_mu0.3/jammed.h5" "jam A_E100_mu0.3/jammed.h5" "bend A_E10_mu0.3/bending.h5" \
  "bend B_E10_mu0.6/bending.h5" "bend B_E10_mu0.9/bending.h5" "bend B_E10_mu1.2/bending.h5" \
  "bend A_E100_mu0.3/bending.h5" | sort)
[ "$plan" = "$want" ] || fail "ONLY=B_E10 plans
$plan
instead of
$want"
links=$(grep -c 'ln -sfn' "$tmp/plan_b_e10")
# B_E10_mu*: packing and jammed state each (8), mu0.3's bending (1); the shared mu0.3 case of A
# links its packing (1): 10 links; the reference case links its packing (1).
[ "$links" -eq 11 ] || fail "ONLY=B_E10 plans $links links, expected 11"
grep -q 'A_E10_mu0.6\|A_E10_mu1.2\|B_E100\|phi_init\|dp_mui\|cyclic' "$tmp/plan_b_e10" &&
  fail "ONLY=B_E10 plans a stage of another case: $(grep 'A_E10_mu0.6\|A_E10_mu1.2\|B_E100\|phi_init\|dp_mui\|cyclic' "$tmp/plan_b_e10" | head -3)"

# 2. Whole components, conjunction and alternatives.
cases_of() { mk -s ONLY="$1" print-CASES 2> "$tmp/err" || echo "ERROR $(cat "$tmp/err")"; }
check_cases() { # filter expected cases
  got=$(cases_of "$1")
  [ "$got" = "$2" ] || fail "ONLY=$1 keeps '$got', expected '$2'"
}
check_cases B_E10 "A_E100_mu0.3 B_E10_mu0.3 B_E10_mu0.6 B_E10_mu0.9 B_E10_mu1.2"
check_cases E10_mu0.6 "A_E10_mu0.6 A_E100_mu0.3 B_E10_mu0.6"
check_cases "mu0.9,cyclic" "A_E100_mu0.3 B_E10_mu0.9 B_E100_mu0.9 cyclic"
check_cases "A_E100_mu0.3" "A_E100_mu0.3"
check_cases "mui0.3_phi0.5 dp90" "A_E100_mu0.3 phi_init_mui0.3_phi0.5 dp_mui0_dp90 dp_mui0.3_dp90"
[ "$(mk -s ONLY=mu0.9 print-ROLE_cyclic)" = "" ] || fail "ONLY=mu0.9 keeps the cyclic role"
[ "$(mk -s ONLY=E10 print-GROUPS_A)" = "E10 E100" ] || fail "ONLY=E10: GROUPS_A = '$(mk -s ONLY=E10 print-GROUPS_A)', expected 'E10 E100' (the reference case's group)"
[ "$(mk -s ONLY=E10 print-SWEEP_B_E100)" = "" ] || fail "ONLY=E10 keeps protocol B's E100 group"

# 3. No match: one line, the filter and the components; exit status non-zero.
for f in E1 mu0.35 A_E1000 "E100,E7"; do
  out=$(mk -n ONLY="$f" 2>&1); rc=$?
  [ $rc -ne 0 ] || fail "ONLY=$f: exit 0"
  [ "$(printf '%s\n' "$out" | wc -l)" -eq 1 ] || fail "ONLY=$f: more than one line: $out"
  case "$out" in *"ONLY=$f:"*"matches no case of profile smoke"*"components: A (E10 E100; mu0 mu0.3 mu0.6 mu1.2)"*) ;;
    *) fail "ONLY=$f: '$out' does not name the filter, the profile and the components" ;; esac
done
out=$(mk -n "ONLY=E10'x" 2>&1) && fail "ONLY with a quote accepted"
case "$out" in *"a term holds only letters, digits"*) ;; *) fail "ONLY with a quote: $out" ;; esac

# 4. status and cost.
st=$(mk ONLY=B_E10 status 2>&1) || fail "make status ONLY=B_E10: $st"
echo "$st" | grep -q '^profile smoke, ONLY=B_E10: 5 of 27 cases; the reference case A_E100_mu0.3 is kept for its figures' ||
  fail "status does not name the filter: $(echo "$st" | head -1)"
# tables: strength_fit_parameters, table_I_comparison, strength_per_run_vs_paper, beam_properties.
for l in "prepare 0 2" "jam 0 2" "bend 0 5" "figures 0 13" "tables 0 4"; do
  set -- $l
  echo "$st" | grep -Eq "^  $1 +$2 done +$3 pending" || fail "status under ONLY=B_E10: no '$1 $2 done $3 pending' in
$st"
done
co=$(mk ONLY=B_E10 cost 2>&1) || fail "make cost ONLY=B_E10: $co"
echo "$co" | grep -q '^profile smoke, ONLY=B_E10: 5 of 27 cases' || fail "cost does not name the filter: $(echo "$co" | head -1)"
echo "$co" | grep -q 'total (0 stages, 9 not run yet)' || fail "cost under ONLY=B_E10 counts other stages: $(echo "$co" | grep total)"

# 5. The heatmap table: every case of protocol B, NaN where left out.
bash pipeline/only.sh select "$r/cases.mk" smoke B_E10 A_E100_mu0.3 | grep -q 'ONLY_CASES := A_E100_mu0.3 B_E10_mu0.3' ||
  fail "only.sh select: $(bash pipeline/only.sh select "$r/cases.mk" smoke B_E10 A_E100_mu0.3)"
props="$tmp/beam_properties_B.dat"
printf '%s\n' '# granbeam-analyze beam-properties (test)' \
  "# input = $r/B_E10_mu0.3/bending.h5 config_sha256=a git_describe=t" \
  "# input = $r/B_E10_mu0.9/bending.h5 config_sha256=b git_describe=t" \
  '# columns: 1:E_p[Pa] 2:mu_init[1] 3:mu_p[1] 4:phi_init[1] 5:dp[Pa] 6:E_b[Pa] 7:E_b_stderr[Pa] 8:Y_b[Pa] 9:phi_bend[1] 10:z[1] 11:z_without_rattlers[1]' \
  '1e+07 0.3 0.3 0.5 90000 1.5e+06 1e+04 NaN 0.64 5.1 5' '1e+07 0.3 0.9 0.5 90000 1.2e+06 1e+04 NaN 0.64 4.9 4.8' > "$props"
B=$(mk -s print-SWEEP_B)
if bash pipeline/only.sh cells "$r/cases.mk" "$props" 'cases: ONLY=B_E10, 2 of 8' "$tmp/cells.dat" $B; then
  rows=$(awk '!/^#/ && NF' "$tmp/cells.dat")
  [ "$(echo "$rows" | wc -l)" -eq 8 ] || fail "heatmap cells: $(echo "$rows" | wc -l) rows, expected 8"
  echo "$rows" | awk '$12 == "B_E10_mu0.9" && $6 == "1.2e+06" && $13 == 1 { ok = 1 } END { exit !ok }' ||
    fail "heatmap cells: B_E10_mu0.9 lost its row: $rows"
  echo "$rows" | awk '$12 == "B_E100_mu0.6" && $1 == 100000000 && $3 == 0.6 && $13 == 0 { for (k = 6; k <= 11; k++) if ($k != "NaN") exit 1; ok = 1 }
    END { exit !ok }' || fail "heatmap cells: B_E100_mu0.6 (left out) is not E_p 1e8, mu_p 0.6 with NaN values: $rows"
  [ "$(echo "$rows" | awk '$13 == 0' | wc -l)" -eq 6 ] || fail "heatmap cells: not 6 empty cells"
  grep -q '^# cases = cases: ONLY=B_E10, 2 of 8$' "$tmp/cells.dat" || fail "heatmap cells: no note of the filter"
else
  fail "only.sh cells failed"
fi
mk -n ONLY=B_E10 "$tmp/figs/heatmap_protocol_B.pdf" > "$tmp/plan_heat" 2>&1 || fail "plan of the heatmap: $(tail -3 "$tmp/plan_heat")"
grep -q "only.sh cells $r/cases.mk $res/beam_properties_B.dat 'cases: ONLY=B_E10, 4 of 8' $res/heatmap_cells_B.dat $B\$" "$tmp/plan_heat" ||
  fail "the heatmap of ONLY=B_E10 is not built from every case of B: $(grep 'only.sh cells' "$tmp/plan_heat")"
grep -q "CELLS='$res/heatmap_cells_B.dat'; ONLY_NOTE='cases: ONLY=B_E10, 4 of 8';" "$tmp/plan_heat" ||
  fail "the heatmap figure of ONLY=B_E10 gets no cells table or note"

# 6. Outputs without a kept case are dropped; the rest depend on the stamp.
[ "$(mk -s ONLY=B_E10 print-FIGURE_NAMES)" = "$(mk -s print-FIGURE_NAMES | sed 's/^packing_coordination //')" ] ||
  fail "ONLY=B_E10 figures: $(mk -s ONLY=B_E10 print-FIGURE_NAMES)"
case " $(mk -s ONLY=A print-FIGURE_NAMES) " in *" heatmap_protocol_B "*) fail "ONLY=A makes protocol B's heatmap" ;; esac
grep -q "printf .* > $res/only_cases.txt.tmp" "$tmp/plan_heat" || fail "ONLY=B_E10 writes no stamp"
grep -q "'skipped packing_coordination ONLY=B_E10 keeps none of its 10 cases'" "$tmp/plan_heat" ||
  fail "the stamp does not say why packing_coordination is not made"

# 7. Without ONLY: no stamp, no partial-sweep step, the same runs as the full sweep's.
mk -n all > "$tmp/plan_full" 2>&1 || fail "make -n all: $(tail -3 "$tmp/plan_full")"
grep -q 'only_cases\|only.sh\|ONLY_NOTE\|heatmap_cells' "$tmp/plan_full" && fail "the complete plan has a partial-sweep step: $(grep 'only' "$tmp/plan_full" | head -2)"
[ "$(grep -c 'run_stage.sh' "$tmp/plan_full")" -eq 33 ] || fail "the complete plan has $(grep -c 'run_stage.sh' "$tmp/plan_full") stage runs, expected 33"

# 8. A sweep binary newer than cases.mk (a rebuild since the plan was written) leaves the filter on
#    for status, which never remakes cases.mk for a binary: a copy of the profile older than
#    cases.mk, and cases.mk older than the binary.
cp -r "$(pwd)/experiments/smoke" "$tmp/profile" && touch -d 2000-01-01 "$tmp/profile"/*.toml &&
  touch -d 2000-01-02 "$r/cases.mk"
st=$(mk PROFILE_DIR="$tmp/profile" ONLY=B_E10 status 2>&1) || fail "make status after a rebuild: $st"
echo "$st" | grep -q '^profile smoke, ONLY=B_E10: 5 of 27 cases' ||
  fail "status with a sweep binary newer than cases.mk ignores ONLY: $(echo "$st" | head -1)"

[ $status -eq 0 ] && echo "ok   make ONLY=: exact partial plans, whole-component filter, one-line errors, status/cost (also after a rebuild), empty heatmap cells, no trace without ONLY"
exit $status
