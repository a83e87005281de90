# Mean D_min / d_mean and volume fraction phi versus sigma (paper fig:d2MinVolumeFraction), one line per mu_p,
# vertical lines at each case's Y_b. Columns: the groups DPHI_GROUPS (paper: E_p = 10 and
# 100 MPa); rows: protocol A D_min, A phi, B D_min, B phi. Tables: d2min_mean_<case>.dat for the
# cases SWEEP_<protocol>_<group> (granbeam-analyze d2min-windows --mean: column 4 sigma,
# 6 mean D_min/d_mean, 9 phi; header mu_p, Y_b). A partial sweep (make ONLY=...) names the
# PROTOCOLS it holds (rows) and may leave a protocol no case of a group (that panel says so).
load "figures/style.gp"
W = 17.2; H = 20.0
if (!exists("DPHI_GROUPS")) DPHI_GROUPS = "E10 E100"
if (!exists("PROTOCOLS")) PROTOCOLS = "A B"
last_protocol = word(PROTOCOLS, words(PROTOCOLS))
cases(p, g) = exists("SWEEP_".p."_".g) ? value("SWEEP_".p."_".g) : names_of("d2min_mean_".p."_".g."_", ".dat")
prefix(p, g) = exists("SWEEP_".p."_".g) ? "" : p."_".g."_"
do for [t in TERMINALS] {
  call "figures/terminal.gp" t "d2min_and_phi_vs_stress"
  set multiplot layout 2 * words(PROTOCOLS), words(DPHI_GROUPS) columnsfirst
  set key top right font ",6"
  k = 0
  do for [gi = 1:words(DPHI_GROUPS)] {
    g = word(DPHI_GROUPS, gi)
    do for [p in PROTOCOLS] {
      C = cases(p, g)
      pre = prefix(p, g)
      do for [row = 1:2] {
        k = k + 1
        unset arrow
        do for [i = 1:words(C)] {
          yb = note(RESULTS."/d2min_mean_".pre.word(C, i).".dat", "Y_b")
          if (yb == yb) { set arrow i from yb/1e3, graph 0 to yb/1e3, graph 1 nohead lc i dt 3 }
        }
        set label 1 panel(k)." ".p.", ".g at graph 0.02, 0.9
        set xlabel (row == 2 && p eq last_protocol ? "{/Symbol s} (kPa)" : "")
        set ylabel (row == 1 ? "<D_{min}> / d_{mean}" : "{/Symbol f}")
        col = (row == 1 ? 6 : 9)
        if (row == 1) { set key } else { unset key }
        if (words(C) == 0) {
          set xrange [0:1]; set yrange [0:1]; unset key
          set label 2 "not in this partial sweep" at graph 0.5, 0.5 center
          plot 1/0 notitle
          unset label 2
          set autoscale
        } else {
          plot for [i = 1:words(C)] RESULTS."/d2min_mean_".pre.word(C, i).".dat" using ($4/1e3):col \
               with linespoints lc i pt 7 ps 0.3 \
               title (row == 1 ? sprintf("{/Symbol m}_p = %g", note(RESULTS."/d2min_mean_".pre.word(C, i).".dat", "mu_p")) : "")
        }
      }
    }
  }
  unset multiplot
  unset output
}
