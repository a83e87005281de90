# Spatial autocorrelation C(r)/C(0) of D_min averaged over sigma windows of 25 kPa, colour = the
# window's mean sigma (paper fig:d2AutoCorr). Table: d2min_autocorrelation_<REF>.dat (granbeam-analyze
# d2min-windows --autocorrelation: one data block per window; column 4 mean sigma, 6 r/d_mean,
# 7 C(r)/C(0)).
load "figures/style.gp"
f = RESULTS."/d2min_autocorrelation_".REF.".dat"
nb = blocks_of(f)
do for [t in TERMINALS] {
  call "figures/terminal.gp" t "d2min_autocorrelation"
  set xlabel "r / d_{mean}"
  set ylabel "C(r) / C(0)"
  set cblabel "{/Symbol s} (kPa)"
  unset key
  set yrange [0:1.05]
  plot for [b = 0:nb - 1] f index b using 6:7:($4/1e3) with linespoints lc palette pt 7 ps 0.4 notitle
  unset output
}
