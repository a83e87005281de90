# Spatial autocorrelation C(r)/C(0) of D_min (paper Fig. 10). Table: d2min_autocorrelation.dat
# (granbeam-analyze d2min --autocorrelation).
load "figures/style.gp"
do for [t in TERMINALS] {
  call "figures/terminal.gp" t "d2min_autocorrelation"
  set xlabel "r / d_{mean}"
  set ylabel "C(r) / C(0)"
  set yrange [0:1.05]
  plot RESULTS."/d2min_autocorrelation.dat" using 2:($4 > 0 ? $3 : NaN) with linespoints ls 1 notitle
  unset output
}
