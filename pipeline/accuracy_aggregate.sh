#!/bin/sh
# The accuracy study's knob points from its per-case rows (pipeline/accuracy.mk, docs/accuracy.md,
# "Error definition"). Usage: pipeline/accuracy_aggregate.sh MANIFEST > accuracy_cost body
# MANIFEST: one line per case row, in table order:
#   <row file> <knob> <point> <value> <seed> <reference point> <default 0/1>
# A row file is an accuracy_case_<case>.dat: one data row, columns 1:case 2:E_b 3:Y_b 4:phi_bend
# 5:z_bend 6:I_max 7:wall 8:cpu 9:steps 10:particle_steps 11:wall_bend 12:particles 13:threads
# 14:dt_bend 15:filter_strain (NaN: undefined).
# Writes one line per knob point (first appearance order), the columns of pipeline/accuracy.mk's
# accuracy_cost.dat (the header line "# columns:" below). Per property X over the point's seeds
# with a finite X: mean, sample sd (n - 1; NaN for n < 2), n; the relative deviation of the mean
# from the reference point's, d = (m - m_ref)/m_ref, and its standard error
# se = sqrt(sd^2/n + sd_ref^2/n_ref)/|m_ref|; resolved = 1 when |d| > 2 se, 0 when not, NaN
# for the reference itself or when n or n_ref < 2 or m_ref = 0 (nothing to compare).
set -eu
manifest=$1
echo "# columns: 1:knob 2:value 3:point 4:reference[0/1] 5:default[0/1] 6:seeds[1]" \
  "7:E_b_mean[Pa] 8:E_b_sd[Pa] 9:E_b_n[1] 10:dev_E_b[1] 11:dev_E_b_se[1] 12:resolved_E_b[0/1]" \
  "13:Y_b_mean[Pa] 14:Y_b_sd[Pa] 15:Y_b_n[1] 16:dev_Y_b[1] 17:dev_Y_b_se[1] 18:resolved_Y_b[0/1]" \
  "19:phi_bend_mean[1] 20:phi_bend_sd[1] 21:phi_bend_n[1] 22:dev_phi_bend[1] 23:dev_phi_bend_se[1] 24:resolved_phi_bend[0/1]" \
  "25:z_bend_mean[1] 26:z_bend_sd[1] 27:z_bend_n[1] 28:dev_z_bend[1] 29:dev_z_bend_se[1] 30:resolved_z_bend[0/1]" \
  "31:inertial_number_max[1] 32:wall_time_mean[s] 33:wall_time_sd[s] 34:cpu_time_mean[s] 35:cpu_time_sd[s]" \
  "36:steps_mean[1] 37:particle_steps_per_second[1/s] 38:wall_time_bend_mean[s] 39:particles[1] 40:threads[1]" \
  "41:dt_bend_mean[s] 42:filter_strain[1] 43:seed_list"
awk '
  function fin(x) { return x != "" && tolower(x) != "nan" && tolower(x) != "-nan" && x == x + 0 }
  function add(p, q, x) { if (!fin(x)) return; n[p, q]++; s[p, q] += x; val[p, q, n[p, q]] = x + 0 }
  function mean(p, q) { return n[p, q] ? s[p, q] / n[p, q] : "NaN" }
  # Two passes (about the mean): identical values give exactly 0.
  function sd(p, q,   m, v, k) {
    if (n[p, q] < 2) return "NaN"
    m = s[p, q] / n[p, q]; v = 0
    for (k = 1; k <= n[p, q]; k++) v += (val[p, q, k] - m) ^ 2
    return sqrt(v / (n[p, q] - 1))
  }
  function e(x) { return x == "NaN" ? "NaN" : sprintf("%.6e", x) }
  function abs(x) { return x < 0 ? -x : x }
  # Reads the one data row of a case row file into r[1..].
  function row(f,   line, got) {
    got = 0
    while ((getline line < f) > 0) if (line !~ /^#/ && line ~ /[^ \t]/) { nr = split(line, r, " "); got = 1 }
    close(f)
    if (!got) { printf "accuracy_aggregate: no data row in %s\n", f > "/dev/stderr"; exit 2 }
    if (nr < 15) { printf "accuracy_aggregate: %s has %d columns, 15 expected\n", f, nr > "/dev/stderr"; exit 2 }
  }
  NF && $1 !~ /^#/ {
    if (NF != 7) { printf "accuracy_aggregate: manifest line %d: %d fields, 7 expected\n", NR, NF > "/dev/stderr"; exit 2 }
    p = $3
    if (!(p in knob)) { order[++np] = p; knob[p] = $2; value[p] = $4; ref[p] = $6; def[p] = 1; imax[p] = "NaN" }
    if (!$7) def[p] = 0
    row($1)
    for (q = 1; q <= 4; q++) add(p, q, r[q + 1])
    cases[p]++; seeds[p] = seeds[p] (seeds[p] == "" ? "" : ",") $5
    if (fin(r[6]) && (imax[p] == "NaN" || r[6] + 0 > imax[p])) imax[p] = r[6] + 0
    add(p, "wall", r[7]); add(p, "cpu", r[8]); add(p, "steps", r[9]); add(p, "wb", r[11])
    add(p, "part", r[12]); add(p, "dt", r[14]); add(p, "filter", r[15])
    psum[p] += r[10]; wsum[p] += r[7]
    if (r[13] + 0 > th[p]) th[p] = r[13] + 0
  }
  END {
    for (i = 1; i <= np; i++) {
      p = order[i]; rp = ref[p]
      if (!(rp in knob)) { printf "accuracy_aggregate: point %s: reference point %s has no rows\n", p, rp > "/dev/stderr"; exit 2 }
      isref = (p == rp)
      line = sprintf("%s %s %s %d %d %d", knob[p], value[p], p, isref, def[p], cases[p])
      for (q = 1; q <= 4; q++) {
        m = mean(p, q); sdv = sd(p, q); mr = mean(rp, q); sdr = sd(rp, q)
        d = "NaN"; se = "NaN"; res = "NaN"
        if (m != "NaN" && mr != "NaN" && mr != 0) d = (m - mr) / mr
        if (d != "NaN" && sdv != "NaN" && sdr != "NaN") {
          se = sqrt(sdv * sdv / n[p, q] + sdr * sdr / n[rp, q]) / abs(mr)
          if (!isref) res = (abs(d) > 2 * se) ? 1 : 0
        }
        line = line sprintf(" %s %s %d %s %s %s", e(m), e(sdv), n[p, q], e(d), e(se), res)
      }
      line = line sprintf(" %s %s %s %s %s %s %s %s %s %d %s %s %s", e(imax[p]), e(mean(p, "wall")), e(sd(p, "wall")),
        e(mean(p, "cpu")), e(sd(p, "cpu")), e(mean(p, "steps")), wsum[p] > 0 ? e(psum[p] / wsum[p]) : "NaN",
        e(mean(p, "wb")), e(mean(p, "part")), th[p], e(mean(p, "dt")), e(mean(p, "filter")), seeds[p])
      print line
    }
  }' "$manifest"
