# Coarse-grained displacement relative to the beam centre, x and z components at low and high
# strain (paper fig:coarseGrainedDisplacement). Tables: displacement_low.dat, displacement_high.dat (granbeam-analyze
# displacement; columns 1 x, 3 z, 4 dr_x, 6 dr_z, 7 density).
load "figures/style.gp"
W = 17.2; H = 10.0
do for [t in TERMINALS] {
  call "figures/terminal.gp" t "displacement_field"
  set multiplot layout 2, 2
  set xlabel "x (cm)"; set ylabel "z (cm)"
  set size ratio -1
  k = 0
  do for [c in "4 6"] {
    do for [s in "low high"] {
      k = k + 1
      set label 1 panel(k) at graph 0.01, 1.1
      set cblabel (c eq "4" ? "{/Symbol D}r_x (mm)" : "{/Symbol D}r_z (mm)")
      plot RESULTS."/displacement_".s.".dat" using ($1*100):($3*100):($7 > 0 ? column(c+0)*1e3 : NaN) \
           with points pt 5 ps 0.4 lc palette notitle
    }
  }
  unset multiplot
  unset output
}
