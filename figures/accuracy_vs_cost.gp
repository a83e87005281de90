# What accuracy costs (make accuracy, docs/accuracy.md): |relative deviation| from each knob's
# reference of E_b (a), Y_b (b), phi_bend (c) and z_bend (d) versus the wall time of the case
# (all three stages), log-log, one curve per knob (in the order of its values), the default case
# ringed. A knob's reference (deviation 0 by definition) and exact zeros (e.g. phi_bend and z_bend
# of the speed-up knob, which shares the jammed state) have no place on a log axis and are left
# out. The spread of FLOOR_KNOB (other placement seeds) is drawn as a dashed line: the largest
# |deviation| of its non-reference cases. Table: accuracy_cost.dat (pipeline/accuracy.mk; columns
# 1 knob, 4 reference, 5 default, 10-13 deviations, 15 wall time).
load "figures/style.gp"
W = 17.2
H = 12.0
T = RESULTS."/accuracy_cost.dat"
if (!exists("FLOOR_KNOB")) FLOOR_KNOB = "seed"
if (!exists("KNOBS")) KNOBS = system("awk '!/^#/ && NF && $1 != \"".FLOOR_KNOB."\" && !s[$1]++ {printf \"%s \", $1}' '".T."'")
# Rows of knob k with a plottable (finite, non-zero) deviation in column c.
nonzero(c) = sprintf("$%d != \"NaN\" && $%d + 0 != 0", c, c)
n_valid(k, c) = count_rows(T, sprintf("$1 == \"%s\" && !$4 && ", k).nonzero(c))
n_default(c) = count_rows(T, sprintf("$5 && !$4 && $1 != \"%s\" && ", FLOOR_KNOB).nonzero(c))
floor_of(c) = real(system(sprintf("awk '!/^#/ && NF && $1 == \"%s\" && !$4 && $%d != \"NaN\" {a = $%d < 0 ? -$%d : $%d; if (a > m) m = a; f = 1} END {if (f && m > 0) printf \"%%.10e\\n\", m; else print \"NaN\"}' '%s'", FLOOR_KNOB, c, c, c, c, T)))
qname(q) = q == 1 ? "E_b" : q == 2 ? "Y_b" : q == 3 ? "{/Symbol f}_{bend}" : "z_{bend}"
# Smallest and largest non-zero |deviation| in column c (all non-reference rows, the floor knob included),
# and the wall-time range of the non-reference rows: "lo hi" or "NaN NaN".
span_of(c) = system(sprintf("awk '!/^#/ && NF && !$4 && $%d != \"NaN\" && $%d + 0 != 0 {a = $%d < 0 ? -$%d : $%d; if (!f || a < lo) lo = a; if (!f || a > hi) hi = a; f = 1} END {if (f) printf \"%%.6e %%.6e\\n\", lo, hi; else print \"NaN NaN\"}' '%s'", c, c, c, c, c, T))
XSPAN = span_of(15)
nk = words(KNOBS)
do for [t in TERMINALS] {
  call "figures/terminal.gp" t "accuracy_vs_cost"
  set multiplot layout 2, 2
  set logscale xy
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
  set format y "10^{%L}"
  set xlabel "wall time of the case (s)"
  set key top right font ",7" spacing 1.0
  do for [q = 1:4] {
    c = 9 + q
    set ylabel "|{/Symbol D}".qname(q)."| / ".qname(q)
    set label 1 panel(q) at graph 0.03, 0.92
    f = floor_of(c)
    ys = span_of(c); ylo = real(word(ys, 1)); yhi = real(word(ys, 2))
    if (ylo == ylo) { set yrange [ylo / 2 : yhi * 8] } else { set autoscale y }
    unset arrow 1
    unset label 2
    if (f == f) {
      set arrow 1 from graph 0, first f to graph 1, first f nohead ls 9
      set label 2 FLOOR_KNOB." spread" at graph 0.03, first f offset 0, 0.5 font ",6"
    }
    cmd = ""
    do for [i = 1:nk] {
      k = word(KNOBS, i)
      if (n_valid(k, c) > 0) {
        cmd = cmd.(cmd eq "" ? "" : ", ").sprintf("T using 15:(strcol(1) eq \"%s\" && $4 == 0 ? abs($%d) : NaN) with linespoints ls %d ps 0.9 title \"%s\"", k, c, (i - 1) % 4 + 1, k)
      }
    }
    if (n_default(c) > 0) {
      cmd = cmd.(cmd eq "" ? "" : ", ").sprintf("T using 15:($5 != 0 && $4 == 0 && strcol(1) ne \"%s\" ? abs($%d) : NaN) with points pt 6 ps 1.6 lc rgb \"black\" title \"default\"", FLOOR_KNOB, c)
    }
    if (cmd eq "") {
      # Nothing to draw on a log axis: say so on an empty frame.
      set label 3 "no non-zero deviation" at graph 0.5, 0.5 center
      if (xlo != xlo) { set xrange [1:10] }
      set yrange [1e-4:1]
      plot 1e-30 notitle
      unset label 3
      set autoscale y
      if (xlo != xlo) { set autoscale x }
    } else {
      eval "plot ".cmd
    }
    unset key
  }
  unset multiplot
  unset output
}
