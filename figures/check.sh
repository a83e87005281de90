#!/bin/sh
# Renders every figure script on synthetic tables (in the layout granbeam-analyze writes) and
# checks that each gives a non-empty PDF and PNG. Usage: figures/check.sh [scratch folder]
# (run from the repository root; ctest runs it as FiguresRender).
set -eu
tmp=${1:-$(mktemp -d)}
res="$tmp/results"
mkdir -p "$res"
# stress-strain: epsilon sigma (+4 derived columns); summary E_b E_b_err intercept Y_b eps_Y
awk 'BEGIN { print "# columns: 1:epsilon[1] 2:sigma[Pa]"; for (k = 0; k <= 300; k++) { e = k * 1e-4;
  u = (e - 0.01) / 0.002; s = 5e6 * e - 2e4 * ((exp(2*u) - 1) / (exp(2*u) + 1) + 1); print e, s, e, s, 0, 0 } }' > "$res/stress_strain_example.dat"
echo "4.9e6 1e3 10 30000 0.01" > "$res/stress_strain_example_summary.dat"
awk 'BEGIN { for (k = 0; k <= 40; k++) { e = (k <= 20 ? k : 40 - k) * 1e-4; print e, 5e6 * e * (k <= 20 ? 1 : 0.95) } }' > "$res/stress_strain_cyclic.dat"
for p in A B; do
  awk -v p=$p 'BEGIN { for (k = 0; k < 6; k++) { m = 0.1 + 0.15 * k; y = (40e3 - 120e3) * exp(-4 * m) + 120e3;
    print m, (p == "A" ? 8e6 - 3e6 * m : 7e6), y, y } }' > "$res/friction_fit_$p.dat"
  awk 'BEGIN { for (k = 0; k <= 200; k++) { m = 0.1 + 0.75 * k / 200; print m, (40e3 - 120e3) * exp(-4 * m) + 120e3 } }' > "$res/friction_fit_${p}_curve.dat"
done
awk 'BEGIN { for (k = 0; k < 100; k++) { r = (k + 0.5) * 0.05; g = (r < 1 ? 0 : 1 + exp(-(r - 1)) * cos(6.28 * (r - 1)));
  print r * 4.7e-3, r, g, 0.01, g * (1 - r / 10), 100 } }' > "$res/pair_correlation.dat"
awk 'BEGIN { for (k = 0; k < 5; k++) { f = 0.5 + 0.02 * k; print f, 1000, 2500, 5.8 - 2 * (f - 0.5), 20, 5.9 - 2 * (f - 0.5), 0, 0 } }' > "$res/coordination_phi_init.dat"
awk 'BEGIN { for (k = 0; k < 5; k++) { dp = 30e3 + 30e3 * k; print dp, 1000, 2500, 5 + dp / 1e6, 20, 5.2 + dp / 1e6, 0, 0 } }' > "$res/coordination_dp.dat"
for s in low high; do
  awk 'BEGIN { srand(3); for (i = 0; i < 2000; i++) { x = -0.2 + 0.4 * rand(); z = -0.04 + 0.08 * rand();
    d = 0.01 * rand(); print i, x, 0, z, d * d * 2.2e-5, d, 0, 18 } }' > "$res/d2min_$s.dat"
  awk 'BEGIN { for (iz = 0; iz <= 16; iz++) for (ix = 0; ix <= 80; ix++) { x = -0.2 + 0.005 * ix; z = -0.04 + 0.005 * iz;
    print x, 0, z, 1e-5 * x / 0.2, 0, -1e-5 * (1 - (x / 0.2)^2), 1e4 } }' > "$res/displacement_$s.dat"
done
awk 'BEGIN { for (k = 0; k < 20; k++) { r = (k + 0.5) * 0.25; print r * 4.7e-3, r, (r < 1 ? 0 : 0.9 - 0.02 * r), (r < 1 ? 0 : 50) } }' > "$res/d2min_autocorrelation.dat"

status=0
for script in figures/[a-z]*.gp; do
  name=$(basename "$script" .gp)
  case "$name" in style | terminal) continue ;; esac
  if ! gnuplot -e "PROFILE='check'; RESULTS='$res'; OUTROOT='$tmp/out'" "$script" > "$tmp/$name.log" 2>&1; then
    echo "FAIL $name: gnuplot failed:"; cat "$tmp/$name.log"; status=1; continue
  fi
  for ext in pdf png; do
    if [ ! -s "$tmp/out/check/$name.$ext" ]; then echo "FAIL $name: no $name.$ext"; status=1; fi
  done
  if grep -qi "warning\|error" "$tmp/$name.log"; then echo "FAIL $name: gnuplot said:"; cat "$tmp/$name.log"; status=1; fi
  [ $status -eq 0 ] && echo "ok   $name"
done
exit $status
