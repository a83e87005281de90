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
# A round tic step (1, 2 or 5 times a power of ten) near `span / n`, for about n labelled tics on
# an axis of that span (autofreq's choice overcrowds the short axes of beam maps).
tic_step(span, n) = (span > 0 ? (e_ = 10**floor(log10(span / n)), f_ = span / n / e_, \
  (f_ < 1.5 ? 1 : (f_ < 3.5 ? 2 : (f_ < 7.5 ? 5 : 10))) * e_) : 1)
max2(a, b) = a > b ? a : b
min2(a, b) = a < b ? a : b
# Panel label "(a)" etc. in the top-left corner of the current plot.
panel(k) = sprintf("(%c)", 96 + k)
file_exists(f) = system("test -f '".f."' && echo 1 || echo 0") + 0
# Inputs named by the make rules (pipeline/analysis.mk); the defaults serve a manual run.
if (!exists("REF")) REF = "reference"
if (!exists("FRICTION_WINDOW")) FRICTION_WINDOW = 7
# Words of the table names matching RESULTS/<prefix>*<suffix>, without prefix and suffix.
names_of(prefix, suffix) = system("ls '".RESULTS."' 2>/dev/null | sed -n 's/^".prefix."\\(.*\\)".suffix."$/\\1/p' | tr '\\n' ' '")
# (Numbers go through awk's %e: gnuplot 5.4 reads "1e7" as an error, "1.0e+07" fine.)
# A `key = value` header line's value of a granbeam-analyze table (NaN when absent).
note(file, key) = real(system("awk '/^# ".key." = /{v = $4; f = 1; exit} END{if (!f || v == \"NaN\") print \"NaN\"; else printf \"%.10e\\n\", v}' '".file."'"))
# Data rows of a table matching an awk condition, and the mean of an awk expression over them.
count_rows(file, cond) = int(system("awk '!/^#/ && NF && (".cond.") {n++} END{print n+0}' '".file."'"))
mean_rows(file, cond, expr) = real(system("awk '!/^#/ && NF && (".cond.") {s+=".expr."; n++} END{if (n) printf \"%.10e\\n\", s/n; else print \"NaN\"}' '".file."'"))
# Largest value of column c over a table's data rows.
max_col(file, c) = real(system("awk '!/^#/ && NF && $".c." != \"NaN\" {if (!f || $".c." > m) m = $".c."; f = 1} END{if (f) printf \"%.10e\\n\", m; else print \"NaN\"}' '".file."'"))
# Number of gnuplot data blocks (index 0 .. blocks-1) of a table.
blocks_of(file) = int(system("awk '!/^#/ && NF {if (!seen || gap >= 2) b++; seen = 1; gap = 0; next} !NF {gap++} END{print b+0}' '".file."'"))
