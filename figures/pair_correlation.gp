# Radial pair correlation g(r) of jammed packings, boundary corrected (paper
# fig:packing:pairCorrelation): (a) variable phi_init at fixed dp, (b) variable dp at fixed
# phi_init, one mu_init group (PAIR_CASES_phi_init, PAIR_CASES_dp: case lists from
# pipeline/analysis.mk). Tables: pair_correlation_<case>.dat (granbeam-analyze pair-correlation:
# column 2 r/d_mean, 3 g; header phi_init, dp). Without those cases: the reference case's
# pair_correlation.dat in one panel.
load "figures/style.gp"
cases_of(s) = system("ls '".RESULTS."' 2>/dev/null | sed -n 's/^pair_correlation_\\(".s."_.*\\)\\.dat$/\\1/p' | tr '\\n' ' '")
if (!exists("PAIR_CASES_phi_init")) PAIR_CASES_phi_init = cases_of("phi_init")
if (!exists("PAIR_CASES_dp")) PAIR_CASES_dp = cases_of("dp")
file(c) = RESULTS."/pair_correlation_".c.".dat"
panels = (words(PAIR_CASES_phi_init) > 0) + (words(PAIR_CASES_dp) > 0)
if (panels == 0) { W = 8.6 } else { W = 8.6 * panels }
do for [t in TERMINALS] {
  call "figures/terminal.gp" t "pair_correlation"
  set xlabel "r / d_{mean}"
  set ylabel "g(r)"
  set key top right font ",7"
  if (panels == 0) {
    plot RESULTS."/pair_correlation.dat" using 2:3 with lines ls 1 title "corrected", \
         "" using 2:5 with lines ls 9 title "uncorrected", 1 with lines lc rgb "gray" notitle
  } else {
    set multiplot layout 1, panels
    k = 0
    do for [s in "phi_init dp"] {
      C = value("PAIR_CASES_".s)
      if (words(C) > 0) {
        k = k + 1
        set label 1 panel(k) at graph 0.03, 0.93
        plot for [i = 1:words(C)] file(word(C, i)) using 2:3 with lines lc i \
               title (s eq "phi_init" ? sprintf("{/Symbol f}_{init} = %g", note(file(word(C, i)), "phi_init")) \
                                      : sprintf("{/Symbol D}p = %g kPa", note(file(word(C, i)), "dp") / 1e3)), \
             1 with lines lc rgb "gray" notitle
      }
    }
    unset multiplot
  }
  unset output
}
