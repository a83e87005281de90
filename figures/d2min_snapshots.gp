# D_min / d_mean in the x-z plane at two stresses (paper fig:d2MinSnapshot). Tables: d2min_low.dat and
# d2min_high.dat (granbeam-analyze d2min; columns 2 x, 4 z, 6 D_min/d_mean).
# Both panels full width with the same x and z ranges at equal scale: the figure's height follows
# the beam's aspect ratio, and the short axes get about three labelled tics.
load "figures/style.gp"
LOW = RESULTS."/d2min_low.dat"; HIGH = RESULTS."/d2min_high.dat"
stats LOW using ($2*100):($4*100) nooutput prefix "LO"
stats HIGH using ($2*100):($4*100) nooutput prefix "HI"
X0 = min2(LO_min_x, HI_min_x); X1 = max2(LO_max_x, HI_max_x)
Z0 = min2(LO_min_y, HI_min_y); Z1 = max2(LO_max_y, HI_max_y)
dX = 0.02 * (X1 - X0); X0 = X0 - dX; X1 = X1 + dX; Z0 = Z0 - dX; Z1 = Z1 + dX
W = 17.2
H = 2 * (max2(0.6, (W - 5.2) * (Z1 - Z0) / (X1 - X0)) + 1.5)
do for [t in TERMINALS] {
  call "figures/terminal.gp" t "d2min_snapshots"
  set multiplot layout 2, 1
  unset key
  set xlabel "x (cm)"; set ylabel "z (cm)"
  set cblabel "D_{min} / d_{mean}"
  set size ratio -1
  set xrange [X0:X1]; set yrange [Z0:Z1]
  set ytics tic_step(Z1 - Z0, 3)
  set lmargin 9; set rmargin 13
  do for [k = 1:2] {
    set label 1 panel(k) at graph 0.0, graph 1.0 offset 0, char 0.6
    f = k == 1 ? LOW : HIGH
    stats f using 6 nooutput prefix "V"
    set cbtics tic_step(V_max - V_min, 3)
    plot f using ($2*100):($4*100):6 with points pt 7 ps 0.3 lc palette notitle
  }
  unset multiplot
  unset output
}
