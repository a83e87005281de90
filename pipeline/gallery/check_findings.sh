#!/bin/sh
# make check-findings: the paper's findings as quantitative statements, checked on a profile's
# results tables (docs/analysis.md, "Findings"). Every finding prints its numbers and HOLDS, FAILS
# or NOT RESOLVED (with why); our Table I is printed next to the paper's with the ratio of every
# fit parameter. Exit 0 whatever the physics says; exit 2 when an input table is missing or
# garbled (a broken analysis).
# Usage: check_findings.sh RESULTS_DIR
# Environment (relative standard deviation of one run between placement seeds; a trend across a
# sweep is resolved when the least-squares change over the swept range exceeds twice what that
# scatter alone gives it, never with fewer than 2 runs; docs/accuracy.md):
#   SCATTER_E (0.10: E_b, seeds 2 and 3 of the quick reference case gave +9% and +13%)
#   SCATTER_Y (0.20: Y_b, 18% between two seeds of the smoke beam)
#   SCATTER_Z (0.02: z, +1% on the quick beam, 2.8% on the smoke beam)
#   NEUTRAL_TOL (0.1: half a height bin of the neutral-plane profile, in h / half thickness)
#   AGREE_FACTOR (1.5: a run's Y_b agrees with the paper's fit within this factor either way)
#   PARTIAL (0; 1: a partial sweep, make ONLY=..., whose absent tables leave findings NOT RESOLVED)
#   PAPER_TABLE_FILE (experiments/paper_table_I.dat: the paper's Table I, read from the repository root)
set -eu
res=${1:?usage: check_findings.sh RESULTS_DIR}
se=${SCATTER_E:-0.10}
sy=${SCATTER_Y:-0.20}
sz=${SCATTER_Z:-0.02}
ntol=${NEUTRAL_TOL:-0.1}
factor=${AGREE_FACTOR:-1.5}

broken() { echo "check-findings: $*" >&2; exit 2; }

# Rows of a table with exactly $2 numeric (or NaN) fields, else broken.
check_table() { # file columns
  [ -f "$1" ] || broken "missing $1 (make it first)"
  awk -v n=$2 -v f="$1" '!/^#/ && NF {
      if (NF != n) { printf "%s: line %d has %d columns, expected %d\n", f, NR, NF, n; bad = 1; exit }
      for (k = 1; k <= NF; k++) if ($k != "NaN" && $k !~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/) {
        printf "%s: line %d field %d is not a number: %s\n", f, NR, k, $k; bad = 1; exit } rows++ }
    END { if (bad) exit 1; if (!rows) { printf "%s: no data rows\n", f; exit 1 } }' "$1" >&2 || exit 2
}
# The value of a "# key = value unit" header line; broken when absent.
note() { # file key
  v=$(awk -v k="$2" '/^#/ { line = $0; sub(/^# */, "", line); n = index(line, " = ")
      if (n && substr(line, 1, n - 1) == k) { split(substr(line, n + 3), w, " "); print w[1]; exit } }' "$1")
  [ -n "$v" ] || broken "$1: no header line '$2 = ...'"
  echo "$v"
}

# A partial sweep (PARTIAL=1: make ONLY=...) makes only some tables: a finding whose tables it does
# not make is NOT RESOLVED and says so; in a complete sweep a missing table is a broken analysis.
partial=${PARTIAL:-0}
have() { # file: 0 when present, 1 when absent in a partial sweep, else broken
  [ -f "$1" ] && return 0
  [ "$partial" = 1 ] || broken "missing $1 (make it first)"
  return 1
}
not_here() { echo "    => NOT RESOLVED (not in this partial sweep: $1)"; }
for p in A B; do if have "$res/beam_properties_$p.dat"; then check_table "$res/beam_properties_$p.dat" 11; fi; done
coord=$(ls "$res"/coordination_*.dat 2>/dev/null || true)
[ -n "$coord" ] || [ "$partial" = 1 ] || broken "no $res/coordination_*.dat (make it first)"
for f in $coord; do check_table "$f" 9; done
fits=$(ls "$res"/friction_fit_*.dat 2>/dev/null | grep -v '_curve\.dat$' || true)
[ -n "$fits" ] || [ "$partial" = 1 ] || broken "no $res/friction_fit_<protocol>_<group>.dat (make it first)"
disp=1
for s in low high; do have "$res/displacement_$s.dat" || disp=0; done
# Every header line read below, checked here (a failure inside a later pipeline would be lost).
for f in $fits; do
  for k in E_p label Y0 Y0_stderr Yinf Yinf_stderr a a_stderr a_lower_bound; do note "$f" $k > /dev/null; done
done
if [ $disp = 1 ]; then
  for s in low high; do
    for k in neutral_plane_xi neutral_plane_crossings sigma; do note "$res/displacement_$s.dat" $k > /dev/null; done
  done
fi

# Trend of column y against column x per value of column g, rows with x >= xmin and finite values:
# prints "g n xmin xmax mean change sigma line(xmin) spread", change = LS slope x (xmax - xmin),
# sigma = the change's standard deviation for independent points of relative scatter s
# (s mean sqrt(1 / sum (x - xbar)^2) (xmax - xmin)), spread = (max - min) / mean.
trend() { # file g x y xmin s
  awk -v g=$2 -v x=$3 -v y=$4 -v xmin=$5 -v s=$6 '
    !/^#/ && NF && $x != "NaN" && $y != "NaN" && $x + 0 >= xmin {
      k = $g; n[k]++; X[k, n[k]] = $x; Y[k, n[k]] = $y }
    !/^#/ && NF && $x + 0 >= xmin && ($x == "NaN" || $y == "NaN") { skipped[$g]++ }
    END { for (k in n) { m = n[k]; sx = sy = 0; lo = hi = X[k, 1]; mn = mx = Y[k, 1]
        for (i = 1; i <= m; i++) { sx += X[k, i]; sy += Y[k, i]
          if (X[k, i] < lo) lo = X[k, i]; if (X[k, i] > hi) hi = X[k, i]
          if (Y[k, i] < mn) mn = Y[k, i]; if (Y[k, i] > mx) mx = Y[k, i] }
        xb = sx / m; yb = sy / m; sxx = sxy = 0
        for (i = 1; i <= m; i++) { sxx += (X[k, i] - xb)^2; sxy += (X[k, i] - xb) * (Y[k, i] - yb) }
        if (m >= 2 && sxx > 0) { b = sxy / sxx; ch = b * (hi - lo); sg = s * (yb < 0 ? -yb : yb) * (hi - lo) / sqrt(sxx)
          l0 = yb + b * (lo - xb) } else { ch = sg = l0 = "nan" }
        printf "%s %d %g %g %.6g %s %s %s %.4f %d\n", k, m, lo, hi, yb, ch, sg, l0, (yb != 0 ? (mx - mn) / (yb < 0 ? -yb : yb) : 0), skipped[k] + 0 } }' "$1" | sort -g
}
# Verdict of one trend line ($6 change, $7 sigma) for test rise | fall | flat.
verdict_of() { # test change sigma n
  awk -v t=$1 -v c=$2 -v s=$3 -v n=$4 'BEGIN {
    if (c == "nan" || n < 2) { print "NOT RESOLVED (fewer than 2 runs)"; exit }
    r = (c > 2 * s) ? 1 : (c < -2 * s) ? -1 : 0
    if (t == "flat") print (r == 0 ? "HOLDS" : "FAILS (a resolved trend)")
    else if (r == 0) print "NOT RESOLVED (change within twice the seed scatter)"
    else if ((t == "rise") == (r > 0)) print "HOLDS"
    else print "FAILS (resolved, opposite sign)" }'
}
# Overall verdict from per-group verdict lines on stdin.
overall() {
  awk '{ n++; if ($1 == "HOLDS") h++; else if ($1 == "FAILS") f++ }
    END { if (!n) print "NOT RESOLVED (no group)"
          else if (f) printf "FAILS (%d of %d groups fail, %d hold)\n", f, n, h + 0
          else if (h == n) printf "HOLDS (%d of %d groups)\n", h, n
          else printf "NOT RESOLVED (%d of %d groups hold, the others are not resolved)\n", h + 0, n }'
}
# A trend finding: title, file, x column, y column, xmin, scatter, test, scale, unit, name.
finding() {
  echo "$1"
  lines=$(trend "$2" 1 $3 $4 $5 $6)
  echo "$lines" | while read -r g n lo hi m ch sg l0 sp sk; do
    [ -n "$g" ] || continue
    vd=$(verdict_of $7 $ch $sg $n)
    awk -v g=$g -v n=$n -v lo=$lo -v hi=$hi -v m=$m -v ch=$ch -v sg=$sg -v sp=$sp -v sk=$sk -v sc=$8 -v u="$9" -v q="${10}" -v vd="$vd" 'BEGIN {
      printf "    E_p = %g MPa: %d runs (mu_p %g..%g%s), mean %s %.4g %s, change over the range %s (%s of the mean; 2 sigma of the seed scatter %s), spread (max-min)/mean %.0f%% => %s\n",
        g / 1e6, n, lo, hi, (sk ? ", " sk " without a value left out" : ""), q, m / sc, u,
        (ch == "nan" ? "n/a" : sprintf("%+.4g %s", ch / sc, u)), (ch == "nan" ? "n/a" : sprintf("%+.0f%%", 100 * ch / m)),
        (sg == "nan" ? "n/a" : sprintf("+-%.0f%%", 200 * sg / (m < 0 ? -m : m))), 100 * sp, vd }'
  done
  echo "$lines" | while read -r g n lo hi m ch sg l0 sp sk; do [ -n "$g" ] && verdict_of $7 $ch $sg $n; done | overall | sed 's/^/    => /'
}

# The paper's Table I (tab:expFitParams): E_p [MPa], protocol, Y0 [kPa], Yinf [kPa], a.
paper_file=${PAPER_TABLE_FILE:-experiments/paper_table_I.dat}
[ -f "$paper_file" ] || broken "missing $paper_file (the paper's Table I)"
PAPER_TABLE=$(awk '!/^#/ && NF' "$paper_file")

t1="1. Protocol A: E_b falls with mu_p for mu_p >= 0.3"
if [ -f "$res/beam_properties_A.dat" ]; then finding "$t1" "$res/beam_properties_A.dat" 3 6 0.3 $se fall 1e6 MPa E_b
else echo "$t1"; not_here "no protocol A runs"; fi
t2="2. Protocol B: E_b does not depend on mu_p (flat within the seed scatter)"
if [ -f "$res/beam_properties_B.dat" ]; then finding "$t2" "$res/beam_properties_B.dat" 3 6 -1 $se flat 1e6 MPa E_b
else echo "$t2"; not_here "no protocol B runs"; fi

echo "3. Protocol B: Y_b rises with mu_p, against the paper's Table I (its fit over the same mu_p range)"
if [ -f "$res/beam_properties_B.dat" ]; then
lines=$(trend "$res/beam_properties_B.dat" 1 3 8 -1 $sy)
echo "$lines" | while read -r g n lo hi m ch sg l0 sp sk; do
  [ -n "$g" ] || continue
  vd=$(verdict_of rise $ch $sg $n)
  echo "$PAPER_TABLE" | awk -v g=$g -v n=$n -v lo=$lo -v hi=$hi -v m=$m -v ch=$ch -v sg=$sg -v l0=$l0 -v sk=$sk -v vd="$vd" '
    $1 * 1e6 == g && $2 == "B" { y0 = $3; yi = $4; a = $5; found = 1 }
    END { ours = (ch == "nan" || l0 == 0) ? "n/a" : sprintf("%+.0f%%", 100 * ch / l0)
      if (found) { p0 = (y0 - yi) * exp(-a * lo) + yi; p1 = (y0 - yi) * exp(-a * hi) + yi; pr = p1 / p0 - 1
        paper = sprintf("%+.0f%% (%.1f -> %.1f kPa)", 100 * pr, p0, p1)
        cmp = (ch == "nan" || l0 == 0) ? "" : sprintf(", ours / paper %.2f; the paper'"'"'s rise is %s our 2-sigma band", (pr != 0 ? (ch / l0) / pr : 0),
              ((pr * l0 - ch) < 2 * sg && (ch - pr * l0) < 2 * sg) ? "inside" : "outside") }
      else { paper = "n/a (E_p not in the paper'"'"'s table)"; cmp = "" }
      printf "    E_p = %g MPa: %d runs with Y_b (mu_p %g..%g%s), line %s kPa: rise %s (2 sigma +-%s); paper %s%s => %s\n",
        g / 1e6, n, lo, hi, (sk ? ", " sk " without Y_b left out" : ""), (ch == "nan" ? "n/a" : sprintf("%.4g -> %.4g", l0 / 1e3, (l0 + ch) / 1e3)), ours,
        (sg == "nan" || l0 == 0 ? "n/a" : sprintf("%.0f%%", 200 * sg / l0)), paper, cmp, vd }'
done
echo "$lines" | while read -r g n lo hi m ch sg l0 sp sk; do [ -n "$g" ] && verdict_of rise $ch $sg $n; done | overall | sed 's/^/    => /'
else not_here "no protocol B runs"; fi

# Coordination tables: column 1 the varied preparation key, 2 mu_init, 5 z.
echo "4. z falls with mu_init (at each phi_init and dp), between the hard-sphere bounds 2D = 6 (mu = 0) and D + 1 = 4 (mu -> inf)"
if [ -n "$coord" ]; then
all=$(for f in $coord; do s=$(basename "$f" .dat); s=${s#coordination_}; s=${s%_*}
        awk -v s=$s '!/^#/ && NF { print s ":" $1, $2, $5 }' "$f"; done)
zl=$(echo "$all" | awk -v s=$sz '{ k = $1; n[k]++; X[k, n[k]] = $2; Y[k, n[k]] = $3 }
  END { for (k in n) { m = n[k]; sx = sy = 0; lo = hi = X[k, 1]
      for (i = 1; i <= m; i++) { sx += X[k, i]; sy += Y[k, i]
        if (i == 1 || X[k, i] < lo) { lo = X[k, i]; zlo = Y[k, i] }
        if (i == 1 || X[k, i] > hi) { hi = X[k, i]; zhi = Y[k, i] } }
      xb = sx / m; yb = sy / m; sxx = sxy = 0
      for (i = 1; i <= m; i++) { sxx += (X[k, i] - xb)^2; sxy += (X[k, i] - xb) * (Y[k, i] - yb) }
      if (m >= 2 && sxx > 0) { ch = sxy / sxx * (hi - lo); sg = s * yb * (hi - lo) / sqrt(sxx) } else { ch = sg = "nan" }
      printf "%s %d %g %g %.6g %s %s %.4g %.4g\n", k, m, lo, hi, yb, ch, sg, zlo, zhi } }' | sort)
echo "$zl" | while read -r k n lo hi m ch sg zlo zhi; do
  [ -n "$k" ] || continue
  vd=$(verdict_of fall $ch $sg $n)
  awk -v k=$k -v n=$n -v lo=$lo -v hi=$hi -v ch=$ch -v sg=$sg -v zlo=$zlo -v zhi=$zhi -v vd="$vd" 'BEGIN {
    printf "    %s: %d mu_init values %g..%g, z %.4g -> %.4g, change %s (2 sigma +-%s) => %s\n", k, n, lo, hi, zlo, zhi,
      (ch == "nan" ? "n/a" : sprintf("%+.3g", ch)), (sg == "nan" ? "n/a" : sprintf("%.3g", 2 * sg)), vd }'
done
echo "$zl" | while read -r k n lo hi m ch sg zlo zhi; do [ -n "$k" ] && verdict_of fall $ch $sg $n; done | overall | sed 's/^/    => /'
echo "$all" | awk '{ n++; if ($3 >= 4 && $3 <= 6) ok++; if (!m || $3 < lo) lo = $3; if (!m || $3 > hi) hi = $3; m = 1 }
  END { printf "    range: %d packings, z in [%.4g, %.4g]; %d of %d within [4, 6]\n", n, lo, hi, ok, n }'
else not_here "no packing studies"; fi

echo "5. The neutral plane (sign change of the x displacement relative to the centre) shifts towards the top"
if [ $disp = 1 ]; then
xl=$(note "$res/displacement_low.dat" neutral_plane_xi); xh=$(note "$res/displacement_high.dat" neutral_plane_xi)
cl=$(note "$res/displacement_low.dat" neutral_plane_crossings); ch=$(note "$res/displacement_high.dat" neutral_plane_crossings)
sl=$(note "$res/displacement_low.dat" sigma); sh=$(note "$res/displacement_high.dat" sigma)
awk -v xl=$xl -v xh=$xh -v cl=$cl -v ch=$ch -v sl=$sl -v sh=$sh -v t=$ntol 'BEGIN {
  printf "    low-stress snapshot (sigma %.3g kPa): xi_n = %s (%d sign changes); high-stress (sigma %.3g kPa): xi_n = %s (%d sign changes); xi = h / local half thickness, + towards the top\n",
    sl / 1e3, xl, cl, sh / 1e3, xh, ch
  if (xl == "NaN" || xh == "NaN") v = "NOT RESOLVED (no negative-above crossing in " (xl == "NaN" ? "the low" : "the high") "-stress profile)"
  else if (cl > 1 || ch > 1) v = "NOT RESOLVED (a profile changes sign more than once: noisier than its trend)"
  else { d = xh - xl; v = (d > t) ? "HOLDS" : (d < -t) ? "FAILS (it moves towards the bottom)" : "NOT RESOLVED (shift within half a height bin)"
    printf "    shift %+.3f (tolerance %.2f)\n", d, t }
  print "    => " v }'
else not_here "the reference case's displacement tables are not made"; fi

echo "6. Table I: Y_b(mu_p) = (Y0 - Yinf) exp(-a mu_p) + Yinf, ours next to the paper's (ratio ours / paper; agree: the paper's value within 2 of our standard errors)"
if [ -n "$fits" ]; then
printf "    %-5s %-3s %-30s %-30s %-26s\n" "E_p" "pr" "Y0 kPa: ours | paper | ratio" "Yinf kPa: ours | paper | ratio" "a: ours | paper | ratio"
rows=$(for f in $fits; do
  e=$(note "$f" E_p); l=$(note "$f" label); st=$(awk '/^# fit_status = / { sub(/^# fit_status = /, ""); print; exit }' "$f")
  echo "$e $l $(note "$f" Y0) $(note "$f" Y0_stderr) $(note "$f" Yinf) $(note "$f" Yinf_stderr) $(note "$f" a) $(note "$f" a_stderr) $(note "$f" a_lower_bound) ${st:-unknown}"
done | sort -g -k1,1 -k2,2)
echo "$rows" | awk -v P="$PAPER_TABLE" 'BEGIN { n = split(P, L, "\n"); for (i = 1; i <= n; i++) { split(L[i], w, " "); y0[w[1] "_" w[2]] = w[3]; yi[w[1] "_" w[2]] = w[4]; ra[w[1] "_" w[2]] = w[5] } }
  function cell(v, e, p, sc,   s, r, ag) {
    if (v == "NaN") { s = "n/a"; r = "n/a"; ag = "na" }
    else { s = sprintf("%.4g", v / sc) (e != "NaN" ? sprintf("+-%.2g", e / sc) : ""); r = (p != "" ? sprintf("%.2f", v / sc / p) : "n/a")
      ag = (p == "" || e == "NaN") ? "na" : ((v / sc - p < 2 * e / sc && p - v / sc < 2 * e / sc) ? "agree" : "differ") }
    cnt[ag]++
    return sprintf("%s | %s | %s", s, (p != "" ? p : "n/a"), r) }
  NF { k = ($1 / 1e6) "_" $2; ep = $1 / 1e6; st = $10; for (i = 11; i <= NF; i++) st = st " " $i
    a_cell = ($7 == "NaN" && $9 != "NaN") ? sprintf("> %.3g | %s | %s", $9, (k in ra ? ra[k] : "n/a"), (k in ra && ra[k] > $9 ? "paper above bound" : "paper below bound")) : cell($7, $8, (k in ra ? ra[k] : ""), 1)
    if ($7 == "NaN" && $9 != "NaN") cnt["na"]++
    printf "    %-5g %-3s %-30s %-30s %-26s%s\n", ep, $2, cell($3, $4, (k in y0 ? y0[k] : ""), 1e3), cell($5, $6, (k in yi ? yi[k] : ""), 1e3), a_cell, (st != "ok" ? "  (fit: " st ")" : "") }
  END { printf "    %d parameters agree, %d differ, %d not comparable (no fit, no error or no paper value)\n", cnt["agree"], cnt["differ"], cnt["na"]
    print "    => " (cnt["differ"] ? "FAILS (" cnt["differ"] " parameters differ by more than 2 standard errors)" : cnt["na"] ? "NOT RESOLVED (" cnt["na"] " parameters not comparable)" : "HOLDS") }'
else not_here "no friction fits"; fi

echo "7. Each run's Y_b against the paper's Table I fit at its E_p, protocol and mu_p (agree: within a factor $factor)"
if [ -n "$fits" ]; then
for f in $fits; do e=$(note "$f" E_p); l=$(note "$f" label); awk -v e=$e -v l=$l '!/^#/ && NF { print e, l, $1, $3 }' "$f"; done |
  sort -g -k1,1 -k2,2 -k3,3 | awk -v P="$PAPER_TABLE" -v fa=$factor '
  BEGIN { n = split(P, L, "\n"); for (i = 1; i <= n; i++) { split(L[i], w, " "); k = w[1] "_" w[2]; y0[k] = w[3]; yi[k] = w[4]; ra[k] = w[5] } }
  { k = ($1 / 1e6) "_" $2
    if ($4 == "NaN" || !(k in ra)) { na++; printf "    E_p = %g MPa, %s, mu_p %g: Y_b %s, paper n/a\n", $1 / 1e6, $2, $3, ($4 == "NaN" ? "n/a" : sprintf("%.1f kPa", $4 / 1e3)); next }
    p = (y0[k] - yi[k]) * exp(-ra[k] * $3) + yi[k]; r = $4 / 1e3 / p
    ok = (r <= fa && r >= 1 / fa); if (ok) in_++; else out++
    printf "    E_p = %g MPa, %s, mu_p %g: Y_b %.1f kPa, paper'"'"'s fit %.1f kPa, ratio %.2f%s\n", $1 / 1e6, $2, $3, $4 / 1e3, p, r, (ok ? "" : " (outside)") }
  END { printf "    %d of %d runs within %gx, %d outside, %d not comparable\n", in_, in_ + out + na, fa, out, na
    print "    => " (out ? "FAILS (" out " runs outside " fa "x)" : in_ ? (na ? "HOLDS for " in_ " runs (" na " not comparable)" : "HOLDS") : "NOT RESOLVED (no comparable run)") }'
else not_here "no friction fits"; fi
