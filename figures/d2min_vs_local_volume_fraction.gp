# D_min / d_mean of every particle versus the change of its radical-Voronoi local volume fraction
# (paper fig:d2MinVolumeFractionScatter): (a, c) top part (compression), (b, d) bottom part (tension); (a, b) sigma < Y_b,
# (c, d) sigma > Y_b (by strain: epsilon below or above epsilon_Y); dashed: the mean delta phi.
# Boundary cells (a face on the membrane) are left out of the points and the means.
# Table: d2min_local_phi_<REF>.dat (granbeam-analyze d2min-windows --local-phi: column 3 above
# Y_b, 4 top, 6 D_min/d_mean, 9 delta phi, 10 on_boundary).
load "figures/style.gp"
W = 17.2; H = 12.0
f = RESULTS."/d2min_local_phi_".REF.".dat"
do for [t in TERMINALS] {
  call "figures/terminal.gp" t "d2min_vs_local_volume_fraction"
  set multiplot layout 2, 2
  set xlabel "{/Symbol D}{/Symbol f} (10^{-3})"
  unset key
  set ylabel "D_{min} / d_{mean}"
  k = 0
  do for [above = 0:1] {
    do for [top = 1:0:-1] {
      k = k + 1
      cond = sprintf("$3 == %d && $4 == %d && $10 == 0", above, top)
      nrow = count_rows(f, cond)
      set label 1 panel(k).(top ? " top" : " bottom").(above ? ", {/Symbol s} > Y_b" : ", {/Symbol s} < Y_b") at graph 0.02, 0.93
      unset arrow 1
      if (nrow > 0) {
        m = mean_rows(f, cond, "$9")
        set arrow 1 from m * 1e3, graph 0 to m * 1e3, graph 1 nohead ls 9
        set autoscale
        plot f using ($3 == above && $4 == top && $10 == 0 ? $9 * 1e3 : NaN):6 with points pt 7 ps 0.3 lc rgb "#601f77b4" notitle
      } else {
        set label 2 "no snapshot in this range" at graph 0.5, 0.5 center
        plot [-1:1] [0:1] NaN notitle
        unset label 2
      }
    }
  }
  unset multiplot
  unset output
}
