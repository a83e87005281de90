# D_min / d_mean versus height h above the local mid-plane (h > 0: compression, top), one line per
# sigma window of 25 kPa, colour = the window's mean sigma (paper fig:d2MinHeightStress). Table:
# d2min_height_<REF>.dat (granbeam-analyze d2min-windows --height: one block per window; column
# 4 mean sigma, 7 mean h, 8 mean D_min/d_mean).
load "figures/style.gp"
f = RESULTS."/d2min_height_".REF.".dat"
nb = blocks_of(f)
# D_min axis in units of 10^EXP, EXP from the largest mean value.
EXP = floor(log10(max_col(f, 8)))
SC = 10.0**EXP
do for [t in TERMINALS] {
  call "figures/terminal.gp" t "d2min_vs_height_stress"
  set xlabel sprintf("D_{min} / d_{mean} (10^{%d})", EXP)
  set ylabel "h (cm)"
  set cblabel "{/Symbol s} (kPa)"
  unset key
  plot for [b = 0:nb - 1] f index b using ($8/SC):($7*100):($4/1e3) with linespoints lc palette pt 7 ps 0.4 notitle
  unset output
}
