# D_min / d_mean versus height for each friction coefficient in one sigma window (paper fig:d2MinHeightStressMu:
# 175-200 kPa, window 7 of 25 kPa; when a case does not reach FRICTION_WINDOW, the highest window
# every case reaches). Tables: d2min_height_<case>.dat for the cases FORCE_CASES (column 1 window,
# 2-3 its sigma range, 7 mean h, 8 mean D_min/d_mean; header mu_p).
load "figures/style.gp"
if (!exists("FORCE_CASES")) FORCE_CASES = names_of("d2min_height_", ".dat")
file(i) = RESULTS."/d2min_height_".word(FORCE_CASES, i).".dat"
n = words(FORCE_CASES)
common = FRICTION_WINDOW
do for [i = 1:n] { m = max_col(file(i), 1); if (m < common) { common = int(m) } }
w = common
lo = real(system(sprintf("awk '!/^#/ && NF && $1 == %d {printf \"%%.10e\\n\", $2; exit}' '%s'", w, file(1)))) / 1e3
# D_min axis in units of 10^EXP, EXP from the largest mean value.
EXP = floor(log10(max_col(file(1), 8)))
SC = 10.0**EXP
do for [t in TERMINALS] {
  call "figures/terminal.gp" t "d2min_vs_height_friction"
  set xlabel sprintf("D_{min} / d_{mean} (10^{%d})", EXP)
  set ylabel "h (cm)"
  set key below maxrows 2 font ",7" title sprintf("%g {/Symbol \243} {/Symbol s} < %g kPa", lo, lo + note(file(1), "sigma_window") / 1e3)
  plot for [i = 1:n] file(i) using ($1 == w ? $8/SC : NaN):($7*100) with linespoints lc i pt 7 ps 0.4 \
       title sprintf("{/Symbol m}_p = %g", note(file(i), "mu_p"))
  unset output
}
