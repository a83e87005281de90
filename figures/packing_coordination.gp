# Coordination number z versus phi_init (a) and versus dp (b), one curve per mu_init (paper
# fig:packing:packingPressureContact). Tables: coordination_phi_init_<group>.dat and coordination_dp_<group>.dat, one per
# mu_init group (granbeam-analyze coordination --key <varied key> --key grains.mu_init: column 1
# the varied key, 2 mu_init, 5 z, 7 z without rattlers).
load "figures/style.gp"
W = 17.2
if (!exists("GROUPS_phi_init")) GROUPS_phi_init = names_of("coordination_phi_init_", ".dat")
if (!exists("GROUPS_dp")) GROUPS_dp = names_of("coordination_dp_", ".dat")
do for [t in TERMINALS] {
  call "figures/terminal.gp" t "packing_coordination"
  set multiplot layout 1, 2
  set ylabel "coordination number z"
  set key bottom left font ",7"
  set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05
  do for [k = 1:2] {
    s = (k == 1 ? "phi_init" : "dp")
    G = (k == 1 ? GROUPS_phi_init : GROUPS_dp)
    set xlabel (k == 1 ? "{/Symbol f}_{init}" : "{/Symbol D}p (kPa)")
    set label 1 panel(k) at graph 0.03, 0.93
    xs = (k == 1 ? 1.0 : 1e-3)
    # A partial sweep (make ONLY=...) may hold one of the two studies: the other panel says so.
    if (words(G) == 0) {
      set xrange [0:1]; set yrange [0:1]; unset key
      set label 2 "not in this partial sweep" at graph 0.5, 0.5 center
      plot 1/0 notitle
      unset label 2
      set autoscale; set key
    } else {
      plot for [i = 1:words(G)] RESULTS."/coordination_".s."_".word(G, i).".dat" \
           using ($1 * xs):5 smooth unique with linespoints ls i \
           title sprintf("{/Symbol m}_{init} = %g", real(system("awk '!/^#/ && NF {printf \"%.10e\\n\", $2; exit}' '".RESULTS."/coordination_".s."_".word(G, i).".dat'")))
    }
  }
  unset multiplot
  unset output
}
