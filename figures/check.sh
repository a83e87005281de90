#!/bin/sh
# Renders every figure script on synthetic tables (in the layout granbeam-analyze writes, with the
# header lines the scripts read) and checks that each gives a non-empty PDF and PNG and that
# gnuplot printed no warning. Also renders the gallery (pipeline/gallery/gallery.sh) of the
# outputs. Usage: figures/check.sh [scratch folder] (run from the repository root; ctest runs it
# as FiguresRender).
set -eu
tmp=${1:-$(mktemp -d)}
res="$tmp/results"
rm -rf "$res" "$tmp/out" "$tmp/tables"
mkdir -p "$res" "$tmp/tables"
# stress-strain: epsilon sigma (+4 derived columns, loading_direction); summary E_b E_b_err intercept Y_b eps_Y
awk 'BEGIN { print "# columns: 1:epsilon[1] 2:sigma[Pa]"; for (k = 0; k <= 300; k++) { e = k * 1e-4;
  u = (e - 0.01) / 0.002; s = 5e6 * e - 2e4 * ((exp(2*u) - 1) / (exp(2*u) + 1) + 1); print e, s, e, s, 0, 0, 1 } }' > "$res/stress_strain_example.dat"
echo "4.9e6 1e3 10 30000 0.01" > "$res/stress_strain_example_summary.dat"
awk 'BEGIN { for (k = 0; k <= 60; k++) { e = (k <= 20 ? k : (k <= 40 ? 40 - k : k - 40)) * 1e-4;
  print e, 5e6 * e * (k <= 20 ? 1 : 0.95), e, 0, 0, 0, (k > 20 && k <= 40 ? -1 : 1) } }' > "$res/stress_strain_cyclic.dat"
# friction fits per protocol and E_p group (header E_p), beam properties per protocol
for p in A B; do
  for g in E10 E100; do
    ep=$(echo $g | tr -d E)
    awk -v p=$p -v ep=$ep 'BEGIN { printf "# label = %s\n# E_p = %g Pa\n", p, ep * 1e6;
      for (k = 0; k < 6; k++) { m = 0.1 + 0.15 * k; y = ep / 100 * ((40e3 - 120e3) * exp(-4 * m) + 120e3);
      print m, ep / 100 * (p == "A" ? 8e6 - 3e6 * m : 7e6), y, y } }' > "$res/friction_fit_${p}_$g.dat"
    awk -v ep=$ep 'BEGIN { for (k = 0; k <= 200; k++) { m = 0.1 + 0.75 * k / 200; print m, ep / 100 * ((40e3 - 120e3) * exp(-4 * m) + 120e3) } }' \
      > "$res/friction_fit_${p}_${g}_curve.dat"
  done
  awk -v p=$p 'BEGIN { for (i = 0; i < 4; i++) for (k = 0; k < 5; k++) { ep = (i == 0 ? 5 : i == 1 ? 10 : i == 2 ? 50 : 100) * 1e6;
    m = 0.3 * k; eb = ep / 10 * (p == "A" ? 1 - 0.3 * m : 1); yb = ep / 1e3 * (1 + m);
    print ep, (p == "A" ? m : 0.3), m, 0.5, 9e4, eb, eb / 100, yb, 0.64, 5 - m, 4.9 - m } }' > "$res/beam_properties_$p.dat"
done
awk 'BEGIN { for (k = 0; k < 100; k++) { r = (k + 0.5) * 0.05; g = (r < 1 ? 0 : 1 + exp(-(r - 1)) * cos(6.28 * (r - 1)));
  print r * 4.7e-3, r, 0.3 * g, 12 * r * r * g, g, 0.01, g * (1 - r / 10), 100 } }' > "$res/pair_correlation.dat"
# g(r) of the preparation cases (header phi_init, dp)
for c in phi_init_a:0.45:9e4 phi_init_b:0.55:9e4 dp_a:0.5:4.5e4 dp_b:0.5:9e4; do
  name=${c%%:*}; rest=${c#*:}; phi=${rest%%:*}; dp=${rest#*:}
  awk -v phi=$phi -v dp=$dp 'BEGIN { printf "# phi_init = %g 1\n# dp = %g Pa\n", phi, dp; for (k = 0; k < 100; k++) { r = (k + 0.5) * 0.05;
    g = (r < 1 ? 0 : 1 + phi * exp(-(r - 1)) * cos(6.28 * (r - 1))); print r * 4.7e-3, r, 0.3 * g, 12 * r * r * g, g, 0.01, g, 100 } }' > "$res/pair_correlation_$name.dat"
done
# coordination per preparation sweep and mu_init group: key, mu_init, particles, contacts, z, rattlers, z w/o, walls, z_wall
for g in mui0.1 mui0.5; do
  mu=${g#mui}
  awk -v mu=$mu 'BEGIN { for (k = 0; k < 5; k++) { f = 0.5 + 0.02 * k; print f, mu, 1000, 2500, 5.8 - mu - 2 * (f - 0.5), 20, 5.9 - mu - 2 * (f - 0.5), 0, 0 } }' > "$res/coordination_phi_init_$g.dat"
  awk -v mu=$mu 'BEGIN { for (k = 0; k < 5; k++) { dp = 30e3 + 30e3 * k; print dp, mu, 1000, 2500, 5 - mu + dp / 1e6, 20, 5.2 - mu + dp / 1e6, 0, 0 } }' > "$res/coordination_dp_$g.dat"
done
for s in low high; do
  awk 'BEGIN { srand(3); for (i = 0; i < 2000; i++) { x = -0.2 + 0.4 * rand(); z = -0.04 + 0.08 * rand();
    d = 0.01 * rand(); print i, x, 0, z, d * d * 2.2e-5, d, 0, 18 } }' > "$res/d2min_$s.dat"
  awk 'BEGIN { for (iz = 0; iz <= 16; iz++) for (ix = 0; ix <= 80; ix++) { x = -0.2 + 0.005 * ix; z = -0.04 + 0.005 * iz;
    print x, 0, z, 1e-5 * x / 0.2, 0, -1e-5 * (1 - (x / 0.2)^2), 1e4 } }' > "$res/displacement_$s.dat"
done
# d2min-windows tables of the cases ref (reference) and P_mu<m> (friction sweep) and the mean
# tables of <protocol>_<group>_mu<m>: header mu_p, Y_b, sigma_window; blocks per window.
win() { # $1 = case, $2 = mu_p, $3 = Y_b
  hdr="# mu_p = $2 1
# Y_b = $3 Pa
# epsilon_Y = 0.01 1
# sigma_window = 25000 Pa"
  { echo "$hdr"; awk -v mu=$2 'BEGIN { for (w = 0; w < 8; w++) { if (w) printf "\n\n";
      for (b = 0; b < 10; b++) { xi = -0.9 + 0.2 * b; print w, w * 25e3, (w + 1) * 25e3, (w + 0.5) * 25e3, 3, xi, xi * 0.02,
        1e-3 * (1 + 0.1 * w * (w > 3 ? -xi : xi)) * (1 + mu), 100 } } }'; } > "$res/d2min_height_$1.dat"
  { echo "$hdr"; awk 'BEGIN { for (w = 0; w < 8; w++) { if (w) printf "\n\n";
      for (b = 0; b < 20; b++) { r = (b + 0.5) * 0.25; print w, w * 25e3, (w + 1) * 25e3, (w + 0.5) * 25e3, 3, r, (r < 1 ? 1 : 0.95 - 0.02 * r - 0.005 * w) } } }'; } > "$res/d2min_autocorrelation_$1.dat"
  { echo "$hdr"; awk -v mu=$2 'BEGIN { for (k = 0; k < 40; k++) { s = 5e3 * k; print 2 * k, 2 * k + 2, 5e-4 * k, s, int(s / 25e3),
      (1e-3 + 1e-8 * (s - 8e4)^2 / 1e3) * (1 + mu), 1e-3, 1e-3, 0.64 + 1e-4 * k - 2e-7 * k * k * mu, 1000 } }'; } > "$res/d2min_mean_$1.dat"
  { echo "$hdr"; awk 'BEGIN { srand(5); for (i = 0; i < 800; i++) { a = (i >= 400); t = i % 2; d = (rand() - 0.5) * 0.01;
      print 1 + 4 * a, 30e3 + 100e3 * a, a, t, i, 1e-3 * (1 + 50 * (d < 0 ? -d : d)) * (0.5 + rand()), 0.64, 0.64 + d, d, (i % 7 == 0) } }'; } > "$res/d2min_local_phi_$1.dat"
}
win ref 0.3 50000
force_cases=""
for m in 0.3 0.6 0.9 1.2; do
  win "P_mu$m" $m $(awk -v m=$m 'BEGIN { print 4e4 + 5e4 * m }')
  force_cases="$force_cases P_mu$m"
  awk -v m=$m 'BEGIN { printf "# mu_p = %g 1\n# Y_b = %g Pa\n", m, 4e4 + 5e4 * m; yb = 4e4 + 5e4 * m;
    for (k = 0; k < 40; k++) { s = 5e3 * k; f = (s < yb ? 1 + s / 1e5 : 1 + yb / 1e5 - (s - yb) / 3e5);
      print 100 * k, 0.01 * k, 5e-4 * k, s, 1000, f, f * 0.95, 0.1 + s / 1e6, 0.02 + s / (1e6 * (1 + m)), 20, 0 } }' > "$res/force_per_contact_P_mu$m.dat"
done
dphi_vars=""
for p in A B; do
  for g in E10 E100; do
    cases=""
    for m in 0.3 0.6 0.9 1.2; do win "${p}_${g}_mu$m" $m $(awk -v m=$m 'BEGIN { print 4e4 + 5e4 * m }'); cases="$cases ${p}_${g}_mu$m"; done
    dphi_vars="$dphi_vars SWEEP_${p}_$g='$cases';"
  done
done

vars="PROFILE='check'; RESULTS='$res'; OUTROOT='$tmp/out'; REF='ref'; FORCE_CASES='$force_cases'; \
DPHI_GROUPS='E10 E100'; FRICTION_WINDOW=7; GROUPS_A='E10 E100'; GROUPS_B='E10 E100'; \
GROUPS_phi_init='mui0.1 mui0.5'; GROUPS_dp='mui0.1 mui0.5'; $dphi_vars \
PAIR_CASES_phi_init='phi_init_a phi_init_b'; PAIR_CASES_dp='dp_a dp_b';"
status=0
# The figures of pipeline/analysis.mk (FIGURE_NAMES), each with synthetic tables above; another
# figures/<name>.gp is rendered too when figures/check_data_<name>.sh exists (called with the
# results folder, it writes that script's synthetic tables).
names=$(awk '/^FIGURE_NAMES :=/ { f = 1; sub(/^FIGURE_NAMES :=/, "") } f { c = sub(/\\$/, ""); printf "%s ", $0; if (!c) exit }' pipeline/analysis.mk)
[ -n "$names" ] || { echo "FAIL no FIGURE_NAMES in pipeline/analysis.mk"; exit 1; }
for gen in figures/check_data_*.sh; do
  [ -f "$gen" ] || continue
  extra=$(basename "$gen" .sh); extra=${extra#check_data_}
  sh "$gen" "$res" && names="$names $extra" || { echo "FAIL $gen"; status=1; }
done
for name in $names; do
  script=figures/$name.gp
  [ -f "$script" ] || { echo "FAIL $name: no $script"; status=1; continue; }
  if ! gnuplot -e "$vars" "$script" > "$tmp/$name.log" 2>&1; then
    echo "FAIL $name: gnuplot failed:"; cat "$tmp/$name.log"; status=1; continue
  fi
  for ext in pdf png; do
    if [ ! -s "$tmp/out/check/$name.$ext" ]; then echo "FAIL $name: no $name.$ext"; status=1; fi
  done
  if grep -qi "warning\|error" "$tmp/$name.log"; then echo "FAIL $name: gnuplot said:"; cat "$tmp/$name.log"; status=1; fi
  [ $status -eq 0 ] && echo "ok   $name"
done
# pair_correlation without preparation cases: the reference's g(r) alone.
if gnuplot -e "$vars PAIR_CASES_phi_init=''; PAIR_CASES_dp=''; OUTROOT='$tmp/out1'" figures/pair_correlation.gp > "$tmp/pc1.log" 2>&1 &&
   [ -s "$tmp/out1/check/pair_correlation.png" ] && ! grep -qi "warning\|error" "$tmp/pc1.log"; then
  echo "ok   pair_correlation (reference only)"
else
  echo "FAIL pair_correlation (reference only):"; cat "$tmp/pc1.log"; status=1
fi
# A partial sweep (make ONLY=..., docs/pipeline.md): a heatmap over every cell of the sweep with
# the cases left out empty (CELLS, pipeline/only.sh cells' layout: 11 columns, the case, whether
# it was analysed), one protocol only, a panel without cases, no cyclic inset, the note.
awk 'BEGIN { for (i = 0; i < 4; i++) for (k = 0; k < 5; k++) { ep = (i == 0 ? 5 : i == 1 ? 10 : i == 2 ? 50 : 100) * 1e6; m = 0.3 * k
  if (i == 3) print ep, m, m, 0.5, 9e4, ep / 10, ep / 100, ep / 1e3, 0.64, 5 - m, 4.9 - m, "A_E" ep / 1e6 "_mu" m, 1
  else print ep, m, m, 0.5, 9e4, "NaN NaN NaN NaN NaN NaN", "A_E" ep / 1e6 "_mu" m, 0 } }' > "$res/heatmap_cells_A.dat"
partial="PROTOCOLS='A'; GROUPS_B=''; SWEEP_B_E10=''; SWEEP_B_E100=''; GROUPS_dp=''; CYCLIC=''; CELLS='$res/heatmap_cells_A.dat'; ONLY_NOTE='cases: ONLY=A_E100, 5 of 20'; OUTROOT='$tmp/out2'"
for name in heatmap_protocol_A stiffness_strength_vs_friction d2min_and_phi_vs_stress packing_coordination stress_strain_example; do
  if gnuplot -e "$vars $partial" "figures/$name.gp" > "$tmp/partial_$name.log" 2>&1 &&
     [ -s "$tmp/out2/check/$name.png" ] && [ -s "$tmp/out2/check/$name.pdf" ] && ! grep -qi "warning\|error" "$tmp/partial_$name.log"; then
    echo "ok   $name (partial sweep)"
  else
    echo "FAIL $name (partial sweep):"; cat "$tmp/partial_$name.log"; status=1
  fi
done
# The gallery of these outputs: every figure and table linked, provenance summed.
for t in strength_fit_parameters beam_properties; do
  printf '<!-- synthetic -->\nA table.\n\n| a | b |\n|---|---|\n| 1 | 2 |\n' > "$tmp/tables/$t.md"
  printf '%% synthetic\n\\begin{tabular}{ll}\n1 & 2 \\\\\n\\end{tabular}\n' > "$tmp/tables/$t.tex"
done
printf '# granbeam-analyze provenance (x)\n# input = runs/check/c1/packing.h5 config_sha256=aaa git_describe=g\n# input = runs/check/c1/bending.h5 config_sha256=bbb git_describe=g\n# total_wall_time = 3.5 s\n# total_cpu_time = 7 s\n# columns: 1:wall_time[s] 2:cpu_time[s] 3:steps[1] 4:threads[1]\n1.5 3 10 2\n2 4 10 2\n' > "$res/provenance.dat"
if sh pipeline/gallery/gallery.sh --profile check --figs "$tmp/out/check" --tables "$tmp/tables" \
     --provenance "$res/provenance.dat" --cases "c1" --figures "$names" \
     --table-names "strength_fit_parameters beam_properties" --out "$tmp/out/check/index.html" > "$tmp/gallery.log" 2>&1; then
  g="$tmp/out/check/index.html"
  for name in $names; do
    grep -q "src=\"$name.png\"" "$g" && grep -q "href=\"$name.pdf\"" "$g" || { echo "FAIL gallery: $name missing"; status=1; }
  done
  grep -q "bbb" "$g" && grep -q "3.5 s wall" "$g" && grep -q "7 s CPU" "$g" || { echo "FAIL gallery: provenance missing"; status=1; }
  grep -q "<td>2</td>" "$g" || { echo "FAIL gallery: table not rendered"; status=1; }
  [ $status -eq 0 ] && echo "ok   gallery"
else
  echo "FAIL gallery:"; cat "$tmp/gallery.log"; status=1
fi
# A partial sweep's gallery: its summary, what it did not make, each caption's cases.
printf '%s\n' 'summary ONLY=A_E100: 5 of 20 cases' 'cases c1' 'held heatmap_protocol_A cases: ONLY=A_E100, 5 of 20: c1 c2' \
  'skipped heatmap_protocol_B ONLY=A_E100 keeps none of its 20 cases' > "$tmp/held.txt"
if sh pipeline/gallery/gallery.sh --profile check --figs "$tmp/out/check" --tables "$tmp/tables" \
     --provenance "$res/provenance.dat" --cases "c1" --figures "heatmap_protocol_A" --table-names "beam_properties" \
     --held "$tmp/held.txt" --out "$tmp/out/check/partial.html" > "$tmp/gallery2.log" 2>&1; then
  g="$tmp/out/check/partial.html"
  grep -q 'Partial sweep</b>: ONLY=A_E100: 5 of 20 cases. Not made: heatmap_protocol_B (ONLY=A_E100 keeps none of its 20 cases).' "$g" &&
    grep -q 'over mu_p and E_p (paper: fig:heatmapElasticModulusProtA). \[cases: ONLY=A_E100, 5 of 20: c1 c2\]</figcaption>' "$g" &&
    echo "ok   gallery (partial sweep)" || { echo "FAIL gallery (partial sweep): no summary or held cases in $g"; status=1; }
else
  echo "FAIL gallery (partial sweep):"; cat "$tmp/gallery2.log"; status=1
fi
# check-findings has its own test on tables built to each finding (tests/pipeline/check_findings.sh).
exit $status
