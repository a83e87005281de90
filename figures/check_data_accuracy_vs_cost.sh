#!/bin/sh
# Synthetic table of figures/accuracy_vs_cost.gp for figures/check.sh (called with the results
# folder, run from the repository root): per-case rows in the layout of pipeline/accuracy.mk,
# three seeds per knob point, aggregated by pipeline/accuracy_aggregate.sh into accuracy_cost.dat.
# Knobs: speed (shares the jammed state: phi and z identical across its points; one Y_b NaN),
# dt (one point with a single seed: no sd), edge (a resolved trend) and filter (analysis only:
# the default's cost at every point).
set -eu
res=$1
rows="$res/accuracy_rows.tmp.$$"
mkdir -p "$rows"
trap 'rm -rf "$rows"' EXIT
awk -v dir="$rows" 'BEGIN {
  n = split("speed:25:1:0:3 speed:50:0:0:3 speed:100:0:1:3 speed:200:0:0:3 dt:0.01:1:0:3 dt:0.02:0:1:3 dt:0.04:0:0:1 edge:0.75:1:0:3 edge:1:0:1:3 edge:1.5:0:0:3 filter:0.001:0:0:3 filter:0.002:1:1:3 filter:0.004:0:0:3", r, " ");
  for (i = 1; i <= n; i++) { split(r[i], f, ":"); k = f[1]; v = f[2] + 0; ref[k] = f[3] ? f[2] : ref[k];
    for (s = 1; s <= f[5]; s++) {
      if (k == "speed") { w = 240 * 100 / v + 23; e = 1e-3 * v } else if (k == "dt") { w = 263 * 0.02 / v; e = 0.5 * v }
      else if (k == "edge") { w = 263 / v / v; e = 0.1 * v } else { w = 263; e = 0.01 * v / 0.002 }
      noise = 0.02 * (s - 2); ph = (k == "speed") ? 0 : e / 10;
      yb = (k == "speed" && v == 200 && s == 3) ? "NaN" : sprintf("%.6e", 9.5e4 * (1 - e + noise));
      c = k "_" f[2] "_n" s; file = dir "/accuracy_case_" c ".dat";
      printf "# columns: 1:case ...\n%s %.6e %s %.6e %.6e 2.0e-05 %.6e %.6e 1100000 %.6e %.6e 564 1 1.08e-06 0.002\n",
        c, 6.6e6 * (1 + e + noise), yb, 0.64 * (1 + ph + noise / 10), 5 * (1 - ph + noise / 10), 1.2 * w, w, 3e3 * w, w > file;
      close(file);
      printf "%s %s %s_%s %s %d %s_REF %d\n", file, k, k, f[2], f[2], s, k, f[4] > (dir "/manifest.raw") } }
  for (k in ref) print k, ref[k] > (dir "/refs") }'
awk 'NR == FNR {ref[$1] = $2; next} {sub(/_REF$/, "_" ref[$2], $6); print}' "$rows/refs" "$rows/manifest.raw" > "$rows/manifest"
sh pipeline/accuracy_aggregate.sh "$rows/manifest" > "$res/accuracy_cost.dat.tmp.$$"
mv -f "$res/accuracy_cost.dat.tmp.$$" "$res/accuracy_cost.dat"
