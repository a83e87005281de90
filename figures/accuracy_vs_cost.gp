# What accuracy costs (make accuracy, docs/accuracy.md): E_b (a), Y_b (b), phi_bend (c) and z_bend (d)
# of every knob point, mean +- sd over its seeds (error bars), versus the point's CPU time (all
# three stages, mean over seeds, log axis); one curve per knob in the order of its values. The
# default point's mean is the dashed line (every knob passes through it), references are boxed,
# and a point whose deviation from its knob's reference is resolved (|d| > 2 se) is ringed. The
# filter knob is analysis only: all its points sit at the default's cost. Table: accuracy_cost.dat
# (pipeline/accuracy.mk; columns 1 knob, 4 reference, 5 default, 7/13/19/25 means, 8/14/20/26
# sds, 12/18/24/30 resolved flags, 34 CPU time).
load "figures/style.gp"
W = 17.2
H = 12.0
T = RESULTS."/accuracy_cost.dat"
# Six knobs: two line styles beyond style.gp's four.
set style line 5 lc rgb "#ff7f0e" lw 1.5 pt 13 ps 0.5
set style line 6 lc rgb "#8c564b" lw 1.5 pt 15 ps 0.5
if (!exists("KNOBS")) KNOBS = system("awk '!/^#/ && NF && !s[$1]++ {printf \"%s \", $1}' '".T."'")
qname(q) = q == 1 ? "E_b (MPa)" : q == 2 ? "Y_b (kPa)" : q == 3 ? "{/Symbol f}_{bend}" : "z_{bend}"
qscale(q) = q == 1 ? 1e6 : q == 2 ? 1e3 : 1
# Rows of knob k with a finite mean in column c.
n_valid(k, c) = count_rows(T, sprintf("$1 == \"%s\" && $%d != \"NaN\"", k, c))
n_cond(cond) = count_rows(T, cond)
# The CPU-time range of all rows: "lo hi" or "NaN NaN".
XSPAN = system("awk '!/^#/ && NF && $34 != \"NaN\" && $34 > 0 {if (!f || $34 < lo) lo = $34; if (!f || $34 > hi) hi = $34; f = 1} END {if (f) printf \"%.6e %.6e\\n\", lo, hi; else print \"NaN NaN\"}' '".T."'")
nk = words(KNOBS)
do for [t in TERMINALS] {
  call "figures/terminal.gp" t "accuracy_vs_cost"
  set multiplot layout 2, 2
  set logscale x
  xlo = real(word(XSPAN, 1)); xhi = real(word(XSPAN, 2))
  if (xlo == xlo) { set xrange [xlo / 1.5 : xhi * 1.5] }
  # Tics at 1, 2, 5 x 10^k over the range (a range within one decade would get no labels).
  if (xlo == xlo) {
    xt = ""
    do for [e = floor(log10(xlo / 1.5)) : ceil(log10(xhi * 1.5))] {
      do for [m in "1 2 5"] { v = real(m) * 10.0**e; xt = xt.(xt eq "" ? "" : ", ").sprintf("\"%g\" %g", v, v) }
    }
    eval "set xtics (".xt.")"
  }
  set xlabel "CPU time of the case (s)"
  set key top right font ",7" spacing 1.0
  set bars small
  do for [q = 1:4] {
    c = 7 + 6 * (q - 1)
    sc = qscale(q)
    set ylabel qname(q)
    set label 1 panel(q) at graph 0.03, 0.92
    set autoscale y
    set offsets 0, 0, graph 0.08, graph 0.08
    unset arrow 1
    dm = mean_rows(T, sprintf("$5 == 1 && $%d != \"NaN\"", c), sprintf("$%d", c))
    if (dm == dm) { set arrow 1 from graph 0, first dm / sc to graph 1, first dm / sc nohead ls 9 }
    cmd = ""
    do for [i = 1:nk] {
      k = word(KNOBS, i)
      if (n_valid(k, c) > 0) {
        cmd = cmd.(cmd eq "" ? "" : ", ").sprintf("T using 34:(strcol(1) eq \"%s\" && strcol(%d) ne \"NaN\" ? column(%d) / %g : NaN):(strcol(%d) eq \"NaN\" ? 0 : column(%d) / %g) with yerrorlines ls %d ps 0.7 title \"%s\"", k, c, c, sc, c + 1, c + 1, sc, (i - 1) % 6 + 1, k)
      }
    }
    if (n_cond(sprintf("$4 == 1 && $%d != \"NaN\"", c)) > 0) {
      cmd = cmd.(cmd eq "" ? "" : ", ").sprintf("T using 34:(strcol(4) eq \"1\" && strcol(%d) ne \"NaN\" ? column(%d) / %g : NaN) with points pt 4 ps 1.4 lc rgb \"gray40\" title \"reference\"", c, c, sc)
    }
    if (n_cond(sprintf("$%d == 1", c + 5)) > 0) {
      cmd = cmd.(cmd eq "" ? "" : ", ").sprintf("T using 34:(strcol(%d) eq \"1\" ? column(%d) / %g : NaN) with points pt 6 ps 1.8 lc rgb \"black\" title \"resolved\"", c + 5, c, sc)
    }
    if (cmd ne "" && dm == dm) { cmd = cmd.", NaN with lines ls 9 title \"default\"" }
    if (cmd eq "") {
      # Nothing to draw: say so on an empty frame.
      set label 3 "no value" at graph 0.5, 0.5 center
      if (xlo != xlo) { set xrange [1:10] }
      set yrange [0:1]
      plot 1e-30 notitle
      unset label 3
      if (xlo != xlo) { set autoscale x }
    } else {
      eval "plot ".cmd
    }
    unset key
  }
  unset multiplot
  unset output
}
