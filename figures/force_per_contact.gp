# Force per contact versus sigma (paper fig:averageForcePerContact): (a) <|F|>, (b) <F_n> (left
# axis, solid) and <|F_t|> (right axis, dashed), (c) fraction of contacts at the Coulomb limit;
# one colour per case (mu_p), vertical lines at each case's Y_b. Tables:
# force_per_contact_<case>.dat (granbeam-analyze force-per-contact: column 4 sigma, 6 <|F|>,
# 7 <F_n>, 8 <|F_t|>, 9 Coulomb fraction; header mu_p and Y_b).
load "figures/style.gp"
H = 16.0
if (!exists("FORCE_CASES")) FORCE_CASES = names_of("force_per_contact_", ".dat")
file(i) = RESULTS."/force_per_contact_".word(FORCE_CASES, i).".dat"
n = words(FORCE_CASES)
do for [t in TERMINALS] {
  call "figures/terminal.gp" t "force_per_contact"
  set multiplot layout 3, 1
  set xlabel "{/Symbol s} (kPa)"
  set key top left font ",7"
  do for [i = 1:n] {
    yb = note(file(i), "Y_b")
    if (yb == yb) { set arrow i from yb/1e3, graph 0 to yb/1e3, graph 1 nohead lc i dt 3 }
  }
  set label 1 panel(1) at graph 0.93, 0.9
  set ylabel "<F> (N)"
  plot for [i = 1:n] file(i) using ($4/1e3):6 with lines lc i \
       title sprintf("{/Symbol m}_p = %g", note(file(i), "mu_p"))
  unset key
  set label 1 panel(2)
  set ylabel "<F_n> (N)"
  set y2label "<F_t> (N)"
  set y2tics
  plot for [i = 1:n] file(i) using ($4/1e3):7 with lines lc i notitle, \
       for [i = 1:n] file(i) using ($4/1e3):8 axes x1y2 with lines lc i dt 2 notitle
  unset y2tics; unset y2label
  set label 1 panel(3)
  set ylabel "fraction at the Coulomb limit"
  plot for [i = 1:n] file(i) using ($4/1e3):9 with lines lc i notitle
  unset multiplot
  unset output
}
