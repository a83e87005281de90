#!/bin/sh
# make check-findings: the paper's qualitative findings checked on a profile's results tables
# (docs/analysis.md, "Findings"). A report: every finding is printed with the measured numbers and
# HOLDS, DOES NOT HOLD or NOT TESTABLE; exit 0 unless an input table is missing (exit 2).
# Usage: check_findings.sh RESULTS_DIR   (environment: FLAT_TOLERANCE, default 0.10)
set -eu
res=${1:?usage: check_findings.sh RESULTS_DIR}
tol=${FLAT_TOLERANCE:-0.10}
for f in "$res/beam_properties_A.dat" "$res/beam_properties_B.dat"; do
  [ -f "$f" ] || { echo "check-findings: missing $f (make it first)" >&2; exit 2; }
done
coord=$(ls "$res"/coordination_*.dat 2>/dev/null || true)
[ -n "$coord" ] || { echo "check-findings: no $res/coordination_*.dat (make it first)" >&2; exit 2; }

# Least-squares slope of column y against column x per value of column g (rows with finite values
# and x > xmin); prints "g n slope y(x_min) y(x_max) relative_spread" per group.
slopes() { # file g x y xmin
  awk -v g=$2 -v x=$3 -v y=$4 -v xmin=$5 '
    !/^#/ && NF && $x != "NaN" && $y != "NaN" && $x > xmin {
      k = $g; n[k]++; sx[k] += $x; sy[k] += $y; sxx[k] += $x * $x; sxy[k] += $x * $y
      if (!(k in lo) || $x < lox[k]) { lox[k] = $x; lo[k] = $y }
      if (!(k in hi) || $x > hix[k]) { hix[k] = $x; hi[k] = $y }
      if (!(k in mn) || $y < mn[k]) mn[k] = $y
      if (!(k in mx) || $y > mx[k]) mx[k] = $y }
    END { for (k in n) { d = n[k] * sxx[k] - sx[k] * sx[k]
            s = (n[k] > 1 && d > 0) ? (n[k] * sxy[k] - sx[k] * sy[k]) / d : "nan"
            m = sy[k] / n[k]
            printf "%s %d %s %.6g %.6g %.4f\n", k, n[k], s, lo[k], hi[k], (m != 0 ? (mx[k] - mn[k]) / (m < 0 ? -m : m) : 0) } }' "$1" | sort -g
}
verdict() { # lines "g n slope lo hi spread" on stdin; $1 = test: neg | pos | flat
  awk -v t=$1 -v tol=$tol '{ n++; if ($2 < 2 || $3 == "nan") bad++
      else if ((t == "neg" && $3 < 0) || (t == "pos" && $3 > 0) || (t == "flat" && $6 <= tol)) ok++ }
    END { if (!n || bad == n) print "NOT TESTABLE (fewer than 2 points per group)"
          else print (ok == n ? "HOLDS" : "DOES NOT HOLD") " (" ok "/" n " groups)" }'
}
report() { # title, per-group lines, unit scale, quantity
  echo "$1"
  echo "$2" | awk -v sc=$3 -v q="$4" 'NF { printf "    E_p = %g MPa: %d runs, d%s/dmu_p = %s %s, %s(mu_min) = %.4g, %s(mu_max) = %.4g, spread (max-min)/mean = %.1f%%\n",
      $1 / 1e6, $2, q, ($3 == "nan" ? "n/a" : sprintf("%.4g", $3 / sc)), (q == "E_b" ? "MPa" : "kPa"), q, $4 / sc, q, $5 / sc, 100 * $6 }'
}

# Protocol A: E_b falls with mu_p (mu_p = 0 left out: the paper's special case of no friction).
a=$(slopes "$res/beam_properties_A.dat" 1 3 6 0)
report "1. Protocol A: E_b falls with mu_p (mu_p > 0)" "$a" 1e6 E_b
echo "    => $(echo "$a" | verdict neg)"
b=$(slopes "$res/beam_properties_B.dat" 1 3 6 -1)
report "2. Protocol B: E_b nearly independent of mu_p (spread <= $(awk -v t=$tol 'BEGIN{print 100*t}')% of the mean)" "$b" 1e6 E_b
echo "    => $(echo "$b" | verdict flat)"
y=$(slopes "$res/beam_properties_B.dat" 1 3 8 -1)
report "3. Protocol B: Y_b rises with mu_p" "$y" 1e3 Y_b
echo "    => $(echo "$y" | verdict pos)"

# Coordination tables: column 1 the varied preparation key, 2 mu_init, 5 z.
echo "4. z decreases with mu_init (at each phi_init and dp)"
all=$(for f in $coord; do s=$(basename "$f" .dat); s=${s#coordination_}; s=${s%_*}
        awk -v s=$s '!/^#/ && NF { print s ":" $1, $2, $5 }' "$f"; done)
z=$(echo "$all" | awk '{ k = $1; n[k]++; sx[k] += $2; sy[k] += $3; sxx[k] += $2 * $2; sxy[k] += $2 * $3
      if (!(k in lo) || $2 < lx[k]) { lx[k] = $2; lo[k] = $3 } if (!(k in hi) || $2 > hx[k]) { hx[k] = $2; hi[k] = $3 } }
    END { for (k in n) { d = n[k] * sxx[k] - sx[k] * sx[k]; s = (n[k] > 1 && d > 0) ? (n[k] * sxy[k] - sx[k] * sy[k]) / d : "nan"
      printf "%s %d %s %.4g %.4g %.4g %.4g 0\n", k, n[k], s, lx[k], lo[k], hx[k], hi[k] } }' | sort)
echo "$z" | awk 'NF { printf "    %s: %d mu_init values, dz/dmu_init = %s, z(mu_init = %g) = %.4g, z(mu_init = %g) = %.4g\n", $1, $2, ($3 == "nan" ? "n/a" : sprintf("%.4g", $3)), $4, $5, $6, $7 }'
echo "    => $(echo "$z" | awk 'NF { print $1, $2, $3, 0, 0, 0 }' | verdict neg)"
echo "5. z lies between 4 and 6 (every jammed packing of the preparation sweeps)"
echo "$all" | awk '{ n++; if ($3 >= 4 && $3 <= 6) ok++; if (!m || $3 < lo) lo = $3; if (!m || $3 > hi) hi = $3; m = 1 }
  END { printf "    %d packings, z in [%.4g, %.4g]\n    => %s (%d/%d in [4, 6])\n", n, lo, hi, (ok == n ? "HOLDS" : "DOES NOT HOLD"), ok, n }'
