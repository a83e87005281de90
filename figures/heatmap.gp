# Shared body of heatmap_protocol_{A,B}.gp: one cell per case, mu_p along x, E_p (log) along y,
# colour and label the value. PROTOCOL names the table beam_properties_<PROTOCOL>.dat. A partial
# sweep (make ONLY=...) gives CELLS instead: every case of the sweep (pipeline/only.sh cells,
# column 13 whether it was analysed), the cases left out drawn as empty dashed cells.
load "figures/style.gp"
W = 17.2
if (exists("CELLS")) { f = CELLS } else { f = RESULTS."/beam_properties_".PROTOCOL.".dat" }
# Cell half-sizes: half the smallest spacing of the distinct mu_p and log10 E_p values.
half_step(col, expr) = real(system("awk '!/^#/ && NF {print ".expr."}' '".f."' | sort -gu | awk 'NR > 1 && (!m || $1 - p < m) {m = $1 - p} {p = $1} END {print (m ? m / 2 : 0.05)}'"))
DX = half_step(3, "$3")
DY = half_step(1, "log($1)/log(10)")
# The cells' range (the whole sweep's grid, so that both panels show every cell).
if (exists("CELLS")) {
  extreme(expr, order) = real(system("awk '!/^#/ && NF {print ".expr."}' '".f."' | sort -g".order." | head -n 1"))
  XLO = extreme("$3", ""); XHI = extreme("$3", "r"); YLO = extreme("$1/1e6", ""); YHI = extreme("$1/1e6", "r")
}
name = "heatmap_protocol_".PROTOCOL
do for [t in TERMINALS] {
  call "figures/terminal.gp" t name
  set multiplot layout 1, 2
  set xlabel "friction coefficient {/Symbol m}_p"
  set ylabel "E_p (MPa)"
  set logscale y
  set ytics ("5" 5, "10" 10, "20" 20, "50" 50, "100" 100, "200" 200)
  set format y "%g"
  set style fill solid 1.0 noborder
  set tmargin 2  # room for the panel labels above the plots
  unset key
  if (exists("CELLS")) { set xrange [XLO - 2 * DX:XHI + 2 * DX]; set yrange [YLO * 10**(-2 * DY):YHI * 10**(2 * DY)] }
  do for [k = 1:2] {
    set label 1 panel(k) at graph 0.0, 1.06
    col = (k == 1 ? 6 : 8)
    sc = (k == 1 ? 1e6 : 1e3)
    set cblabel (k == 1 ? "E_b (MPa)" : "Y_b (kPa)")
    if (exists("CELLS")) {
      # One value only (a partial sweep of one case per row, say): a colour range around it.
      cb = system(sprintf("awk '!/^#/ && NF && $%d != \"NaN\" { v = $%d / %g; if (!n || v < lo) lo = v; if (!n || v > hi) hi = v; n++ } END { d = (lo < 0 ? -lo : lo) * 0.05; if (n && lo == hi) printf \"%%.10e %%.10e\", lo - (d ? d : 1), hi + (d ? d : 1) }' '%s'", col, col, sc, f))
      if (cb ne "") { set cbrange [real(word(cb, 1)):real(word(cb, 2))] } else { set cbrange [*:*] }
      plot f using 3:($1/1e6):($3 - DX):($3 + DX):($1/1e6 * 10**(-DY)):($1/1e6 * 10**DY):(column(col)/sc) \
             with boxxyerror fc palette notitle, \
           "" using 3:($13 == 0 ? $1/1e6 : NaN):($3 - DX):($3 + DX):($1/1e6 * 10**(-DY)):($1/1e6 * 10**DY) \
             with boxxyerror lc rgb "#888888" dt 2 lw 0.5 fs empty border notitle, \
           "" using 3:($1/1e6):(sprintf("%.3g", column(col)/sc)) with labels font ",6" tc rgb "white" notitle
    } else {
      plot f using 3:($1/1e6):($3 - DX):($3 + DX):($1/1e6 * 10**(-DY)):($1/1e6 * 10**DY):(column(col)/sc) \
             with boxxyerror fc palette notitle, \
           "" using 3:($1/1e6):(sprintf("%.3g", column(col)/sc)) with labels font ",6" tc rgb "white" notitle
    }
  }
  unset multiplot
  unset output
}
