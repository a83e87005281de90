# E_b and Y_b versus mu_p for protocols A and B with the exponential fits (paper Fig. 7).
# Tables: friction_fit_{A,B}.dat and friction_fit_{A,B}_curve.dat (granbeam-analyze friction-fit).
load "figures/style.gp"
W = 17.2
do for [t in TERMINALS] {
  call "figures/terminal.gp" t "stiffness_strength_vs_friction"
  set multiplot layout 1, 2
  set xlabel "friction coefficient {/Symbol m}_p"
  set ylabel "E_b (MPa)"
  set label 1 panel(1) at graph 0.03, 0.93
  plot for [p in "A B"] RESULTS."/friction_fit_".p.".dat" using 1:($2/1e6) with linespoints ls (p eq "A" ? 1 : 2) title "protocol ".p
  set ylabel "Y_b (kPa)"
  set label 1 panel(2) at graph 0.03, 0.93
  plot for [p in "A B"] RESULTS."/friction_fit_".p.".dat" using 1:($3/1e3) with points ls (p eq "A" ? 1 : 2) title "protocol ".p, \
       for [p in "A B"] RESULTS."/friction_fit_".p."_curve.dat" using 1:($2/1e3) with lines ls (p eq "A" ? 1 : 2) notitle
  unset multiplot
  unset output
}
