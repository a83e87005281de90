# Radial pair correlation g(r), boundary corrected (paper Fig. 3). Table: pair_correlation.dat
# (granbeam-analyze pair-correlation).
load "figures/style.gp"
do for [t in TERMINALS] {
  call "figures/terminal.gp" t "pair_correlation"
  set xlabel "r / d_{mean}"
  set ylabel "g(r)"
  set key top right
  plot RESULTS."/pair_correlation.dat" using 2:3 with lines ls 1 title "corrected", \
       "" using 2:5 with lines ls 9 title "uncorrected", 1 with lines lc rgb "gray" notitle
  unset output
}
