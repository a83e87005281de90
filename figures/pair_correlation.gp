# Radial pair correlation g(r) of jammed packings in the paper's definition (grains whose bodies
# a sphere about each grain cuts, over 4 pi (r/r_mean)^2; paper fig:packing:pairCorrelation):
# (a) variable phi_init at fixed dp, (b) variable dp at fixed phi_init, one mu_init group
# (PAIR_CASES_phi_init, PAIR_CASES_dp: case lists from pipeline/analysis.mk). Tables:
# pair_correlation_<case>.dat (granbeam-analyze pair-correlation: column 2 r/d_mean, 3 the paper's
# g, 5 the centre-shell g; header phi_init, dp). Without those cases: the reference case's
# pair_correlation.dat in one panel, both definitions.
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
    plot RESULTS."/pair_correlation.dat" using 2:3 with lines ls 1 title "paper's definition", \
         "" using 2:5 with lines ls 9 title "centre shells (boundary corrected)", \
         1 with lines lc rgb "gray" notitle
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
                                      : sprintf("{/Symbol D}p = %g kPa", note(file(word(C, i)), "dp") / 1e3))
      }
    }
    unset multiplot
  }
  unset output
}
