# D_min / d_mean in the x-z plane at two stresses (paper fig:d2MinSnapshot). Tables: d2min_low.dat and
# d2min_high.dat (granbeam-analyze d2min; columns 2 x, 4 z, 6 D_min/d_mean).
load "figures/style.gp"
W = 17.2; H = 8.0
do for [t in TERMINALS] {
  call "figures/terminal.gp" t "d2min_snapshots"
  set multiplot layout 2, 1
  set xlabel "x (cm)"; set ylabel "z (cm)"
  set cblabel "D_{min} / d_{mean}"
  set size ratio -1
  do for [k = 1:2] {
    set label 1 panel(k) at graph 0.01, 1.08
    f = RESULTS."/d2min_".(k == 1 ? "low" : "high").".dat"
    plot f using ($2*100):($4*100):6 with points pt 7 ps 0.3 lc palette notitle
  }
  unset multiplot
  unset output
}
