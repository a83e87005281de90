# Stress-strain curve with the E_b fit line, the Y_b marker and the cyclic inset (paper fig:stressStrainExample).
# Tables: stress_strain_example.dat and _summary.dat (granbeam-analyze stress-strain --summary),
# optional stress_strain_cyclic.dat (columns epsilon, sigma).
load "figures/style.gp"
curve = RESULTS."/stress_strain_example.dat"
summary = RESULTS."/stress_strain_example_summary.dat"
cyclic = RESULTS."/stress_strain_cyclic.dat"
# The inset when the cyclic table exists; a partial sweep (make ONLY=...) without the cyclic run
# gives CYCLIC = "": no inset, whatever table a complete make left.
has_inset = file_exists(cyclic)
if (exists("CYCLIC")) { if (CYCLIC eq "") { has_inset = 0 } }
# The inset: the cyclic run's first loading, the unloading and the reloading up to the strain where
# the unloading began (column 7 loading_direction); the rest of the reloading is left out.
inset = "< awk '!/^#/ && NF { if ($7 < 0) down = 1; if (!down && $1 > m) m = $1; if (down && $7 > 0 && $1 > m) exit; print }' '".cyclic."'"
# The summary's values (read with awk: gnuplot's stats fails on a column that is NaN, which
# Y_b is when the curve has no inflection within its strain range).
summary_field(col) = system(sprintf("awk '!/^#/ && NF { print $%d; exit }' '%s'", col, summary))
number(t) = (t eq "NaN" || t eq "nan" || t eq "") ? NaN : real(t)
E_b = number(summary_field(1))
c_b = number(summary_field(3))
Y_b = number(summary_field(4))
# The curve's largest strain: tics every 0.02 beyond 0.04, so that their labels do not run together.
eps_max = real(system(sprintf("awk '!/^#/ && NF { if ($1 > m) m = $1 } END { print m + 0 }' '%s'", curve)))
do for [t in TERMINALS] {
  call "figures/terminal.gp" t "stress_strain_example"
  set multiplot
  set xlabel "strain {/Symbol e}"
  set ylabel "stress {/Symbol s} (kPa)"
  set key bottom right
  set origin 0, 0; set size 1, 1
  # The main plot's tics (the inset of the previous terminal set its own).
  set xtics autofreq format "% h" font ""; set ytics autofreq format "% h" font ""
  if (eps_max > 0.04) { set xtics 0.02 }
  set samples 500
  # The inset's region (the cyclic run's range) as a red rectangle in the main plot.
  if (has_inset) {
    stats inset using 1:2 nooutput
    set object 1 rect from STATS_min_x, STATS_min_y / 1e3 to STATS_max_x, STATS_max_y / 1e3 \
        fs empty border lc rgb "red" lw 1 front
  }
  plot curve using 1:($2/1e3) with lines ls 1 title "simulation", \
       (x <= 0.005 ? (E_b * x + c_b) / 1e3 : NaN) with lines ls 9 title sprintf("E_b = %.3g MPa", E_b / 1e6), \
       Y_b / 1e3 with lines ls 2 dt 3 title (Y_b == Y_b ? sprintf("Y_b = %.3g kPa", Y_b / 1e3) : "no Y_b in range")
  if (has_inset) {
    set origin 0.2, 0.5; set size 0.4, 0.42
    unset xlabel; unset ylabel; unset key
    unset object 1
    set object 2 rect from graph 0, graph 0 to graph 1, graph 1 behind fc rgb "white" fs solid noborder
    # Three tics per axis: the inset is small.
    set xtics STATS_min_x, (STATS_max_x - STATS_min_x) / 2, STATS_max_x format "%.2g" font ",7"
    set ytics STATS_min_y / 1e3, (STATS_max_y - STATS_min_y) / 2e3, STATS_max_y / 1e3 format "%.0f" font ",7"
    set xrange [STATS_min_x:STATS_max_x]; set yrange [STATS_min_y / 1e3:STATS_max_y / 1e3]
    plot inset using 1:($2/1e3) with lines ls 1
    set xtics autofreq format "% h" font ""; set ytics autofreq format "% h" font ""
    set autoscale
    unset object 2
  }
  unset multiplot
  unset output
}
