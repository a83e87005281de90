# Shared body of heatmap_protocol_{A,B}.gp: one cell per case, mu_p along x, E_p (log) along y,
# colour and label the value. PROTOCOL names the table beam_properties_<PROTOCOL>.dat.
load "figures/style.gp"
W = 17.2
f = RESULTS."/beam_properties_".PROTOCOL.".dat"
# Cell half-sizes: half the smallest spacing of the distinct mu_p and log10 E_p values.
half_step(col, expr) = real(system("awk '!/^#/ && NF {print ".expr."}' '".f."' | sort -gu | awk 'NR > 1 && (!m || $1 - p < m) {m = $1 - p} {p = $1} END {print (m ? m / 2 : 0.05)}'"))
DX = half_step(3, "$3")
DY = half_step(1, "log($1)/log(10)")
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
  do for [k = 1:2] {
    set label 1 panel(k) at graph 0.0, 1.06
    col = (k == 1 ? 6 : 8)
    sc = (k == 1 ? 1e6 : 1e3)
    set cblabel (k == 1 ? "E_b (MPa)" : "Y_b (kPa)")
    plot f using 3:($1/1e6):($3 - DX):($3 + DX):($1/1e6 * 10**(-DY)):($1/1e6 * 10**DY):(column(col)/sc) \
           with boxxyerror fc palette notitle, \
         "" using 3:($1/1e6):(sprintf("%.3g", column(col)/sc)) with labels font ",6" tc rgb "white" notitle
  }
  unset multiplot
  unset output
}
