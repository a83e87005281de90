# Shared style of every granbeam figure. Run the figure scripts from the repository root:
#   gnuplot -e "PROFILE='quick'; RESULTS='results/quick'" figures/<name>.gp
# PROFILE selects figures/out/<profile>/, RESULTS the folder of the .dat tables.
if (!exists("PROFILE")) PROFILE = "quick"
if (!exists("RESULTS")) RESULTS = "results/".PROFILE
if (!exists("OUTROOT")) OUTROOT = "figures/out"
OUTDIR = OUTROOT."/".PROFILE
system("mkdir -p ".OUTDIR)
TERMINALS = "pdf png"
FONT = "Helvetica"
FONTSIZE = 9
W = 8.6   # cm: one column
H = 6.5   # cm
load "figures/viridis.pal"
set style line 1 lc rgb "#1f77b4" lw 1.5 pt 7 ps 0.5
set style line 2 lc rgb "#d62728" lw 1.5 pt 5 ps 0.5
set style line 3 lc rgb "#2ca02c" lw 1.5 pt 9 ps 0.5
set style line 4 lc rgb "#9467bd" lw 1.5 pt 11 ps 0.5
set style line 9 lc rgb "black" lw 1 dt 2
set border lw 0.8
set tics scale 0.6 nomirror
set key samplen 2 spacing 1.1 box opaque
set datafile missing "NaN"
# Panel label "(a)" etc. in the top-left corner of the current plot.
panel(k) = sprintf("(%c)", 96 + k)
file_exists(f) = system("test -f '".f."' && echo 1 || echo 0") + 0
