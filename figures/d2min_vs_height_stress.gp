# D_min / d_mean versus height h above the local mid-plane (h > 0: compression, top), one line per
# sigma window of 25 kPa, colour = the window's mean sigma (paper Fig. 12). Table:
# d2min_height_<REF>.dat (granbeam-analyze d2min-windows --height: one block per window; column
# 4 mean sigma, 7 mean h, 8 mean D_min/d_mean).
load "figures/style.gp"
f = RESULTS."/d2min_height_".REF.".dat"
nb = blocks_of(f)
do for [t in TERMINALS] {
  call "figures/terminal.gp" t "d2min_vs_height_stress"
  set xlabel "D_{min} / d_{mean}"
  set ylabel "h (cm)"
  set cblabel "{/Symbol s} (kPa)"
  unset key
  set format x "%.2g"; set xtics rotate by -30 offset -0.5, 0
  plot for [b = 0:nb - 1] f index b using 8:($7*100):($4/1e3) with linespoints lc palette pt 7 ps 0.4 notitle
  unset output
}
