# Coarse-grained displacement relative to the beam centre, x and z components at low and high
# strain (paper fig:coarseGrainedDisplacement). Tables: displacement_low.dat, displacement_high.dat (granbeam-analyze
# displacement; columns 1 x, 3 z, 4 dr_x, 6 dr_z, 7 density).
# One full-width panel per map, x and z at the same scale: the figure's height follows the beam's
# aspect ratio (a paper beam is 40 x 4 cm), and the short axes get about three labelled tics.
load "figures/style.gp"
LOW = RESULTS."/displacement_low.dat"; HIGH = RESULTS."/displacement_high.dat"
stats LOW using ($7 > 0 ? $1*100 : NaN):($3*100) nooutput prefix "LO"
stats HIGH using ($7 > 0 ? $1*100 : NaN):($3*100) nooutput prefix "HI"
X0 = min2(LO_min_x, HI_min_x); X1 = max2(LO_max_x, HI_max_x)
Z0 = min2(LO_min_y, HI_min_y); Z1 = max2(LO_max_y, HI_max_y)
# Margins of half a grid step or so around the points, the same ranges in every panel.
dX = 0.02 * (X1 - X0); X0 = X0 - dX; X1 = X1 + dX; Z0 = Z0 - dX; Z1 = Z1 + dX
W = 17.2
H = 4 * (max2(0.6, (W - 4.8) * (Z1 - Z0) / (X1 - X0)) + 1.5)
do for [t in TERMINALS] {
  call "figures/terminal.gp" t "displacement_field"
  set multiplot layout 4, 1
  unset key
  set xlabel "x (cm)"; set ylabel "z (cm)"
  set size ratio -1
  set xrange [X0:X1]; set yrange [Z0:Z1]
  set ytics tic_step(Z1 - Z0, 3)
  set lmargin 9; set rmargin 12
  k = 0
  do for [c in "4 6"] {
    do for [s in "low high"] {
      k = k + 1
      f = RESULTS."/displacement_".s.".dat"
      stats f using ($7 > 0 ? column(c+0)*1e3 : NaN) nooutput prefix "V"
      set cbtics tic_step(V_max - V_min, 3)
      set label 1 panel(k) at graph 0.0, graph 1.0 offset 0, char 0.6
      set cblabel (c eq "4" ? "{/Symbol D}r_x (mm)" : "{/Symbol D}r_z (mm)")
      plot f using ($1*100):($3*100):($7 > 0 ? column(c+0)*1e3 : NaN) \
           with points pt 5 ps 0.4 lc palette notitle
    }
  }
  unset multiplot
  unset output
}
