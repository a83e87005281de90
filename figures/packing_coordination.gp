# Coordination number z versus phi_init and versus dp (paper Fig. 2). Tables:
# coordination_phi_init.dat and coordination_dp.dat (granbeam-analyze coordination --key <key>:
# column 1 the key, 4 z, 6 z without rattlers).
load "figures/style.gp"
W = 17.2
do for [t in TERMINALS] {
  call "figures/terminal.gp" t "packing_coordination"
  set multiplot layout 1, 2
  set ylabel "coordination number z"
  set xlabel "{/Symbol f}_{init}"
  set label 1 panel(1) at graph 0.03, 0.93
  plot RESULTS."/coordination_phi_init.dat" using 1:4 with linespoints ls 1 title "all", \
       "" using 1:6 with linespoints ls 2 title "without rattlers"
  set xlabel "{/Symbol D}p (kPa)"
  set label 1 panel(2) at graph 0.03, 0.93
  plot RESULTS."/coordination_dp.dat" using ($1/1e3):4 with linespoints ls 1 title "all", \
       "" using ($1/1e3):6 with linespoints ls 2 title "without rattlers"
  unset multiplot
  unset output
}
