#!/bin/sh
# Synthetic table of figures/accuracy_vs_cost.gp for figures/check.sh (called with the results
# folder): accuracy_cost.dat in the layout pipeline/accuracy.mk writes (columns: knob value case
# reference default E_b Y_b phi_bend z_bend, the 4 deviations, I_max wall cpu steps
# particle-steps/s wall_bend particles threads). Five knobs: the speed knob shares the jammed
# state (phi and z deviations exactly 0: left out on the log axes), the scale knob has no Y_b
# (NaN), the seed knob is the floor line.
set -eu
res=$1
awk 'BEGIN { print "# columns: 1:knob 2:value 3:case 4:reference[0/1] 5:default[0/1] 6:E_b[Pa] ...";
  n = split("speed:50:1:0 speed:400:0:1 speed:3000:0:0 dt:0.005:1:0 dt:0.02:0:1 dt:0.08:0:0 edge:0.5:1:0 edge:1:0:1 edge:2:0:0 scale:smoke:0:0 scale:quick:1:1 seed:1:1:1 seed:2:0:0", r, " ");
  for (i = 1; i <= n; i++) { split(r[i], f, ":"); k = f[1]; v = f[2] + 0;
    if (k == "speed") { w = 100 + 8000 / v; e = 1e-4 * v } else if (k == "dt") { w = 2.4 / v; e = 0.5 * v }
    else if (k == "edge") { w = 120 / v; e = 0.02 * v } else if (k == "scale") { w = (f[2] == "smoke") ? 60 : 120; e = 0.05 }
    else { w = 120; e = 0.01 }
    if (f[3]) e = 0; ph = (k == "speed") ? 0 : e / 10; dy = (k == "scale") ? "NaN" : sprintf("%.6e", -e);
    printf "%s %s %s_%s %d %d %.6e %.6e %.6e %.6e %.6e %s %.6e %.6e 1.0e-03 %.6e %.6e 100000 3.0e+05 %.6e 550 1\n",
      k, f[2], k, f[2], f[3], f[4], 6e6 * (1 + e), 3e4 * (1 - e), 0.65 * (1 + ph), 5 * (1 - ph), e, dy, ph, -ph, w, 0.9 * w, w / 3 } }' \
  > "$res/accuracy_cost.dat.tmp.$$"
mv -f "$res/accuracy_cost.dat.tmp.$$" "$res/accuracy_cost.dat"
