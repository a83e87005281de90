# E_b (a) and Y_b (b) versus mu_p per E_p (colour) and protocol (A solid and filled, B dashed and
# open), Y_b with the exponential fits (paper fig:linePlotStiffness). Tables: friction_fit_<protocol>_<group>.dat
# and _curve.dat (granbeam-analyze friction-fit: column 1 mu_p, 2 E_b, 3 Y_b; curve 1 mu_p,
# 2 Y_b fit).
load "figures/style.gp"
W = 17.2
if (!exists("GROUPS_A")) GROUPS_A = names_of("friction_fit_A_", "_curve.dat")
if (!exists("GROUPS_B")) GROUPS_B = names_of("friction_fit_B_", "_curve.dat")
ep(p, g) = note(RESULTS."/friction_fit_".p."_".g.".dat", "E_p") / 1e6
# Cases with a Y_b (NaN where the curve has no turning point before epsilon_max, e.g. the smoke
# beam bent to 0.01): with none, panel (b) keeps panel (a)'s mu_p range and says so.
valid_yb = 0
do for [p in "A B"] {
  do for [g in (p eq "A" ? GROUPS_A : GROUPS_B)] {
    stats RESULTS."/friction_fit_".p."_".g.".dat" using 3 nooutput
    valid_yb = valid_yb + (exists("STATS_records") ? STATS_records : 0)
  }
}
do for [t in TERMINALS] {
  call "figures/terminal.gp" t "stiffness_strength_vs_friction"
  set multiplot layout 1, 2
  set xlabel "friction coefficient {/Symbol m}_p"
  set key inside bottom right spacing 1.0 font ",6"
  set ylabel "E_b (MPa)"
  set label 1 panel(1) at graph 0.03, 0.93
  # A partial sweep (make ONLY=...) may hold one protocol only: gnuplot evaluates the first element
  # of an empty plot iteration, so each protocol is plotted only when it has groups.
  if (words(GROUPS_B) == 0) {
    plot for [i = 1:words(GROUPS_A)] RESULTS."/friction_fit_A_".word(GROUPS_A, i).".dat" using 1:($2/1e6) \
           with linespoints lc i pt 7 dt 1 title sprintf("A, %g MPa", ep("A", word(GROUPS_A, i)))
  } else { if (words(GROUPS_A) == 0) {
    plot for [i = 1:words(GROUPS_B)] RESULTS."/friction_fit_B_".word(GROUPS_B, i).".dat" using 1:($2/1e6) \
           with linespoints lc i pt 6 dt 2 title sprintf("B, %g MPa", ep("B", word(GROUPS_B, i)))
  } else {
    plot for [i = 1:words(GROUPS_A)] RESULTS."/friction_fit_A_".word(GROUPS_A, i).".dat" using 1:($2/1e6) \
           with linespoints lc i pt 7 dt 1 title sprintf("A, %g MPa", ep("A", word(GROUPS_A, i))), \
         for [i = 1:words(GROUPS_B)] RESULTS."/friction_fit_B_".word(GROUPS_B, i).".dat" using 1:($2/1e6) \
           with linespoints lc i pt 6 dt 2 title sprintf("B, %g MPa", ep("B", word(GROUPS_B, i)))
  } }
  set ylabel "Y_b (kPa)"
  unset key
  set label 1 panel(2) at graph 0.03, 0.93
  if (valid_yb == 0) {
    set xrange [GPVAL_X_MIN:GPVAL_X_MAX]
    set yrange [0:1]
    set label 2 "no Y_b: no turning point before {/Symbol e}_{max}" at graph 0.5, 0.5 center
    plot 1/0 notitle
    unset label 2
    set autoscale
  } else { if (words(GROUPS_B) == 0) {
    plot for [i = 1:words(GROUPS_A)] RESULTS."/friction_fit_A_".word(GROUPS_A, i).".dat" using 1:($3/1e3) \
           with points lc i pt 7 notitle, \
         for [i = 1:words(GROUPS_A)] RESULTS."/friction_fit_A_".word(GROUPS_A, i)."_curve.dat" using 1:($2/1e3) \
           with lines lc i dt 1 notitle
  } else { if (words(GROUPS_A) == 0) {
    plot for [i = 1:words(GROUPS_B)] RESULTS."/friction_fit_B_".word(GROUPS_B, i).".dat" using 1:($3/1e3) \
           with points lc i pt 6 notitle, \
         for [i = 1:words(GROUPS_B)] RESULTS."/friction_fit_B_".word(GROUPS_B, i)."_curve.dat" using 1:($2/1e3) \
           with lines lc i dt 2 notitle
  } else {
    plot for [i = 1:words(GROUPS_A)] RESULTS."/friction_fit_A_".word(GROUPS_A, i).".dat" using 1:($3/1e3) \
           with points lc i pt 7 notitle, \
         for [i = 1:words(GROUPS_A)] RESULTS."/friction_fit_A_".word(GROUPS_A, i)."_curve.dat" using 1:($2/1e3) \
           with lines lc i dt 1 notitle, \
         for [i = 1:words(GROUPS_B)] RESULTS."/friction_fit_B_".word(GROUPS_B, i).".dat" using 1:($3/1e3) \
           with points lc i pt 6 notitle, \
         for [i = 1:words(GROUPS_B)] RESULTS."/friction_fit_B_".word(GROUPS_B, i)."_curve.dat" using 1:($2/1e3) \
           with lines lc i dt 2 notitle
  } } }
  unset multiplot
  unset output
}
