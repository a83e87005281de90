#!/bin/sh
# pipeline/gallery/check_findings.sh on synthetic results tables with known answers: every finding
# holds on tables built to the paper's statements (protocol B's Y_b on the paper's own Table I
# fit, our Table I equal to the paper's); each finding fails or is not resolved when its table is
# changed against it, with exit 0; a missing or garbled table exits 2.
# Usage: tests/pipeline/check_findings.sh [scratch folder] (from the repository root; ctest runs
# it as PipelineCheckFindings).
set -eu
tmp=${1:-$(mktemp -d)}
res="$tmp/results"
rm -rf "$res"
mkdir -p "$res"
script=pipeline/gallery/check_findings.sh
status=0
fail() { echo "FAIL $*"; status=1; }

# beam_properties_<P>.dat: E_p mu_init mu_p phi_init dp E_b E_b_err Y_b phi_bend z z_wo.
# A: E_b falls by half from mu_p = 0.3 to 1.2. B: E_b flat; Y_b the paper's Table I protocol B fit.
write_tables() {
  for ep in 10 100; do
    awk -v ep=$ep 'BEGIN { for (k = 0; k <= 4; k++) { m = 0.3 * k; eb = ep * 1e5 * (k == 0 ? 0.3 : 1 - 0.5 * (m - 0.3) / 0.9)
      print ep * 1e6, m, m, 0.5, 9e4, eb, eb / 50, 3e4, 0.64 - 0.01 * m, 5.5 - m, 5.4 - m } }'
  done > "$res/beam_properties_A.dat"
  for ep in 10 100; do
    awk -v ep=$ep 'BEGIN { if (ep == 10) { y0 = 40.63; yi = 49.31; a = 5.31 } else { y0 = 35.65; yi = 119.41; a = 2.85 }
      for (k = 1; k <= 4; k++) { m = 0.3 * k; y = ((y0 - yi) * exp(-a * m) + yi) * 1e3
        print ep * 1e6, 0.3, m, 0.5, 9e4, ep * 8e4, ep * 1e3, y, 0.65, 5.2, 5.1 } }'
  done > "$res/beam_properties_B.dat"
  # coordination_<sweep>_mui<m>.dat: key mu_init particles contacts z rattlers z_wo walls z_wall;
  # z falls by 1 from mu_init = 0 to 1.2 at every key value.
  for mu in 0 0.3 1.2; do
    awk -v mu=$mu 'BEGIN { for (k = 0; k < 3; k++) print 0.45 + 0.05 * k, mu, 500, 1400, 5.8 - 0.1 * k - mu / 1.2, 10, 5.9 - mu, 0, 0 }' \
      > "$res/coordination_phi_init_mui$mu.dat"
    awk -v mu=$mu 'BEGIN { for (k = 0; k < 3; k++) print 3e4 * (k + 1), mu, 500, 1400, 5.5 + 0.05 * k - mu / 1.2, 10, 5.6 - mu, 0, 0 }' \
      > "$res/coordination_dp_mui$mu.dat"
  done
  # displacement tables: only the header lines the findings read (the field rows are not read).
  for s in low:15e3:0.05 high:100e3:0.40; do
    n=${s%%:*}; r=${s#*:}; sig=${r%%:*}; xi=${r#*:}
    printf '# granbeam-analyze displacement (synthetic)\n# neutral_plane_xi = %s 1\n# neutral_plane_crossings = 1 sign changes\n# sigma = %s Pa\n# columns: 1:x[m]\n0 0 0 0 0 0 1\n' \
      "$xi" "$sig" > "$res/displacement_$n.dat"
  done
  # friction fits: the paper's Table I parameters with 5% standard errors; runs at mu_p 0.3 and
  # 1.2 with Y_b on the paper's fit.
  for row in "10 A 23.17 46.92 13.92" "10 B 40.63 49.31 5.31" "100 A 20.63 96.15 6.67" "100 B 35.65 119.41 2.85"; do
    set -- $row
    { printf '# label = %s\n# E_p = %g Pa\n# fit_status = ok\n# Y0 = %g Pa\n# Y0_stderr = %g Pa\n# Yinf = %g Pa\n# Yinf_stderr = %g Pa\n# a = %g 1\n# a_stderr = %g 1\n# a_lower_bound = NaN 1\n' \
      $2 $(($1 * 1000000)) $(awk -v v=$3 'BEGIN { print v * 1e3, v * 50 }') $(awk -v v=$4 'BEGIN { print v * 1e3, v * 50 }') $5 $(awk -v v=$5 'BEGIN { print v * 0.05 }')
      awk -v y0=$3 -v yi=$4 -v a=$5 'BEGIN { for (m = 0.3; m < 1.3; m += 0.9) printf "%g 1e6 %.6g %.6g\n", m, ((y0 - yi) * exp(-a * m) + yi) * 1e3, ((y0 - yi) * exp(-a * m) + yi) * 1e3 }'
    } > "$res/friction_fit_$2_E$1.dat"
    echo "0 1" > "$res/friction_fit_$2_E$1_curve.dat"
  done
}
verdict() { # output, finding number: its "=>" line
  echo "$1" | awk -v k="$2." 'index($0, k) == 1 { f = 1; next } /^[0-9]\./ { f = 0 } f && /=>/ { print; exit }'
}

write_tables
out=$(SCATTER_Y=0.01 sh $script "$res" 2>&1) || { fail "exit $? on complete tables:"; echo "$out"; }
for k in 1 2 3 4 5 6 7; do
  verdict "$out" $k | grep -q "=> HOLDS" || { fail "finding $k does not hold on tables built to it:"; echo "$out"; }
done
# Finding 3 against the paper: at E_p = 100 MPa the paper's fit rises by 39% from mu_p 0.3 to
# 1.2 (at 10 MPa by 4%, resolved here with a 1% scatter); the synthetic Y_b lie on the fits.
echo "$out" | grep "E_p = 100 MPa: 4 runs with Y_b" | grep -q "paper +39% (83.8 -> 116.7 kPa)" ||
  { fail "finding 3 does not print the paper's rise at 100 MPa:"; echo "$out"; }
echo "$out" | grep -A8 '^6\.' | grep -E '^ +100 +B ' | grep -q "35.65+-1.8 | 35.65 | 1.00" ||
  { fail "Table I row 100 B lacks ours | paper | ratio:"; echo "$out"; }
# With the default Y_b scatter (20%) four runs do not resolve a 39% rise.
out=$(sh $script "$res" 2>&1)
verdict "$out" 3 | grep -q "NOT RESOLVED" || { fail "a 39% rise of 4 runs resolved at 20% scatter:"; echo "$out"; }

# Changed against each finding: the verdict follows, the exit code stays 0.
cp "$res/beam_properties_A.dat" "$tmp/A"; cp "$res/beam_properties_B.dat" "$tmp/B"
awk '{ $6 = $6 * (1 + 0.6 * ($3 - 0.3) / 0.9) } { print }' "$tmp/B" > "$res/beam_properties_B.dat"
out=$(sh $script "$res" 2>&1) || fail "exit $? when protocol B's E_b rises"
verdict "$out" 2 | grep -q "=> FAILS" || { fail "a 60% rise of B's E_b passes as flat:"; echo "$out"; }
cp "$tmp/B" "$res/beam_properties_B.dat"
awk '{ if ($3 >= 0.3) $6 = $6 * (1 + 2 * ($3 - 0.3) / 0.9) } { print }' "$tmp/A" > "$res/beam_properties_A.dat"
out=$(sh $script "$res" 2>&1)
verdict "$out" 1 | grep -q "=> FAILS" || { fail "a rising E_b of protocol A passes:"; echo "$out"; }
cp "$tmp/A" "$res/beam_properties_A.dat"
sed -i 's/^# neutral_plane_xi = .*/# neutral_plane_xi = -0.3 1/' "$res/displacement_high.dat"
out=$(sh $script "$res" 2>&1)
verdict "$out" 5 | grep -q "=> FAILS" || { fail "a neutral plane moving down passes:"; echo "$out"; }
sed -i 's/^# neutral_plane_xi = .*/# neutral_plane_xi = NaN 1/' "$res/displacement_high.dat"
out=$(sh $script "$res" 2>&1)
verdict "$out" 5 | grep -q "=> NOT RESOLVED" || { fail "a missing neutral plane is not 'not resolved':"; echo "$out"; }
sed -i 's/^# Yinf = .*/# Yinf = 59705 Pa/' "$res/friction_fit_B_E100.dat"
out=$(sh $script "$res" 2>&1)
verdict "$out" 6 | grep -q "=> FAILS" || { fail "Yinf at half the paper's passes:"; echo "$out"; }
echo "$out" | grep -E '^ +100 +B ' | grep -q "59.7+-6 | 119.41 | 0.50" || { fail "Table I ratio 0.50 not printed:"; echo "$out"; }

awk '!/^#/ && $1 == 1.2 { $3 = 1.6 * $3 } { print }' "$res/friction_fit_A_E100.dat" > "$tmp/f" && cp "$tmp/f" "$res/friction_fit_A_E100.dat"
out=$(sh $script "$res" 2>&1)
verdict "$out" 7 | grep -q "=> FAILS (1 runs outside 1.5x)" || { fail "a run at 1.6x the paper's fit passes:"; echo "$out"; }
echo "$out" | grep -q "E_p = 100 MPa, A, mu_p 1.2: Y_b 153.8 kPa, paper's fit 96.1 kPa, ratio 1.60 (outside)" ||
  { fail "the run at 1.6x is not printed with its ratio:"; echo "$out"; }

# A partial sweep (PARTIAL=1) without protocol B and the packing studies: those findings are not
# resolved, the others are judged, exit 0; the same tables in a complete sweep exit 2.
write_tables
rm "$res/beam_properties_B.dat" "$res"/coordination_*.dat "$res"/friction_fit_B_*
rc=0; out=$(PARTIAL=1 SCATTER_Y=0.01 sh $script "$res" 2>&1) || rc=$?
[ $rc -eq 0 ] || { fail "partial sweep: exit $rc"; echo "$out"; }
for k in 2 3 4; do
  verdict "$out" $k | grep -q "NOT RESOLVED (not in this partial sweep" || { fail "partial sweep: finding $k:"; echo "$out"; }
done
for k in 1 5 6 7; do
  verdict "$out" $k | grep -q "=> HOLDS" || { fail "partial sweep: finding $k does not hold:"; echo "$out"; }
done
rc=0; sh $script "$res" > /dev/null 2>&1 || rc=$?
[ $rc -eq 2 ] || fail "complete sweep without beam_properties_B.dat: exit $rc, expected 2"

# Broken analyses exit 2: a missing table, a row with a column missing, a field that is no number.
write_tables
rm "$res/displacement_high.dat"
rc=0; sh $script "$res" > /dev/null 2>&1 || rc=$?
[ $rc -eq 2 ] || fail "missing displacement_high.dat: exit $rc, expected 2"
write_tables
echo "1e8 0.3 0.3 0.5 9e4 1e7 1e5 3e4 0.64 5" >> "$res/beam_properties_A.dat"
rc=0; msg=$(sh $script "$res" 2>&1) || rc=$?
[ $rc -eq 2 ] && echo "$msg" | grep -q "has 10 columns, expected 11" || fail "a short row: exit $rc, $msg"
write_tables
sed -i '1s/^[^ ]*/1e8x/' "$res/beam_properties_B.dat"
rc=0; msg=$(sh $script "$res" 2>&1) || rc=$?
[ $rc -eq 2 ] && echo "$msg" | grep -q "is not a number: 1e8x" || fail "a garbled field: exit $rc, $msg"
write_tables
sed -i '/^# Yinf = /d' "$res/friction_fit_A_E10.dat"
rc=0; msg=$(sh $script "$res" 2>&1) || rc=$?
[ $rc -eq 2 ] && echo "$msg" | grep -q "no header line 'Yinf = ...'" || fail "a fit without Yinf: exit $rc, $msg"

[ $status -eq 0 ] && echo "ok   check-findings"
exit $status
