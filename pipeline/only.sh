#!/usr/bin/env bash
# A partial sweep, make ONLY=<filter> (docs/pipeline.md, "Partial sweeps"). Three commands:
#
#   only.sh select <cases.mk> <profile> <filter> [<case kept anyway> ...]
#     The cases the filter keeps, and every stage output they need. Prints make text for
#     pipeline/only.mk to $(eval), its lines separated by "@@":
#       ONLY_CASES := <kept cases, in the profile's order>
#       ONLY_MATCHED := <cases the filter matches>
#       ONLY_NEEDED := <every run file a kept case's run files need: shared stages of other cases>
#     or, when the filter is malformed or a term matches no case, a $(error ...) of one line.
#   only.sh cells <cases.mk> <beam_properties.dat> <note> <out> <case> ...
#     The heatmap table of a protocol sweep: one row per case given (the whole sweep), the row of
#     beam_properties.dat where the case was analysed, else its E_p, mu_init, mu_p, phi_init and
#     dp from its resolved bend config and NaN for every measured column (an empty cell).
#   only.sh note-table <md> <tex> <note> <case> ...
#     Names the cases a table holds: a provenance line in its header comment and a note under it.
#
# Filter grammar: terms separated by commas (or spaces); a case is kept when a term matches it. A
# term is one label component of a case or several joined by "_", all of which the case must
# have. A case's components are its sweep's name and each of its axis parts <label><value>:
# A_E100_mu0.3 has A, E100 and mu0.3; phi_init_mui0_phi0.45 has phi_init, mui0 and phi0.45.
# Components match whole: E100 does not match E1000, mu0.3 not mu0.35. So "E100" keeps both
# protocols' E_p = 100 MPa rows, "A_E100" protocol A's, "A_E100_mu0.3" that one case, "E100,E5"
# two rows. A term that matches no case is an error.
set -euo pipefail
cmd=${1:-}
shift || true

case "$cmd" in
select)
  [ $# -ge 3 ] || { echo '$(error only.sh select: usage: select CASES_MK PROFILE FILTER [CASE ...])'; exit 0; }
  mk=$1 profile=$2 filter=$3
  shift 3
  awk -v filter="$filter" -v profile="$profile" -v always="$*" '
    # Variables and rules of cases.mk (pipeline/sweep/granbeam_sweep.cpp writes them).
    /^SWEEPS := / { ns = split(substr($0, 11), S, " ") ; next }
    /^SWEEP_[^ ]* := / { key = $1; sub(/^SWEEP_/, "", key); list[key] = $0; sub(/^[^=]*= ?/, "", list[key]); next }
    /^[^ \t#$][^ :]*\.h5: / {
      t = $1; sub(/:$/, "", t); p = $0; sub(/^[^:]*: /, "", p); sub(/ \|.*/, "", p)
      nt++; T[nt] = t; n = split(p, P, " ")
      for (i = 1; i <= n; i++) if (P[i] ~ /\.h5$/) deps[t] = deps[t] " " P[i]
      next }
    # Does term t (components joined by "_") consist of components of case c?
    function covers(c, t,   k, x) {
      if ((c, t) in comp) return 1
      for (k = 1; k <= ncomp[c]; k++) {
        x = C[c, k]
        if (substr(t, 1, length(x) + 1) == x "_" && covers(c, substr(t, length(x) + 2))) return 1 }
      return 0 }
    function fail(msg) { printf "$(error %s)", msg; exit 0 }
    END {
      if (!ns) fail(FILENAME ": no SWEEPS line; remake it")
      # Cases and their components, in the profile order (sweeps in order, cases in sweep order).
      for (s = 1; s <= ns; s++) {
        sw = S[s]; m = split(list[sw], L, " "); nax = 0; delete ax
        for (i = 1; i <= m; i++) {
          c = L[i]; nc++; order[nc] = c; ncomp[c] = 1; C[c, 1] = sw; comp[c, sw] = 1
          if (c != sw) {
            k = split(substr(c, length(sw) + 2), parts, "_"); if (k > nax) nax = k
            for (j = 1; j <= k; j++) {
              ncomp[c]++; C[c, ncomp[c]] = parts[j]; comp[c, parts[j]] = 1
              if (!((j, parts[j]) in ax)) { ax[j, parts[j]] = 1; axes[j] = axes[j] " " parts[j] } } } }
        # The components of each sweep: "A (E10 E100; mu0 mu0.3 ...)", one group per axis.
        g = ""; for (j = 1; j <= nax; j++) { g = g (j > 1 ? ";" : "") axes[j]; axes[j] = "" }
        comps = comps (s > 1 ? ", " : "") sw (nax ? " (" substr(g, 2) ")" : "") }
      if (!nc) fail(FILENAME ": no cases; remake it")
      usage = "a term is label components joined by _, terms are separated by commas; components: " comps
      f = filter; gsub(/[^A-Za-z0-9_.+, -]/, "?", f)
      if (filter ~ /[^A-Za-z0-9_.+, -]/) fail("ONLY=" f ": a term holds only letters, digits and . + - _; " usage)
      nterm = split(filter, W, /[ ,]+/)
      for (i = 1; i <= nterm; i++) {
        if (W[i] == "") continue
        hit = 0
        for (j = 1; j <= nc; j++) if (covers(order[j], W[i])) { matched[order[j]] = 1; hit = 1 }
        if (!hit) fail("ONLY=" filter ": " W[i] " matches no case of profile " profile "; " usage)
        terms++ }
      if (!terms) fail("ONLY=" filter ": no term; " usage)
      na = split(always, A, " "); for (i = 1; i <= na; i++) kept[A[i]] = 1
      for (j = 1; j <= nc; j++) {
        c = order[j]
        if (c in matched) { kept[c] = 1; mlist = mlist " " c }
        if (c in kept) klist = klist " " c }
      # Every run file of a kept case (its folder is the second-to-last path component), then what
      # each needs: the input of a stage, the owner of a shared (linked) output.
      for (i = 1; i <= nt; i++) { n = split(T[i], P, "/"); if (n >= 2 && (P[n - 1] in kept)) { need[T[i]] = 1; st[++sp] = T[i] } }
      while (sp > 0) {
        t = st[sp--]; n = split(deps[t], P, " ")
        for (i = 1; i <= n; i++) if (!(P[i] in need)) { need[P[i]] = 1; st[++sp] = P[i] } }
      for (i = 1; i <= nt; i++) if (T[i] in need) nlist = nlist " " T[i]
      printf "ONLY_CASES :=%s@@ONLY_MATCHED :=%s@@ONLY_NEEDED :=%s@@", klist, mlist, nlist }' "$mk"
  ;;

cells)
  [ $# -ge 5 ] || { echo "usage: only.sh cells CASES_MK BEAM_PROPERTIES NOTE OUT CASE..." >&2; exit 2; }
  mk=$1 props=$2 note=$3 out=$4
  shift 4
  tmp="$out.tmp.$$"
  trap 'rm -f "$tmp"' EXIT
  # The bend rule of each case in cases.mk: its resolved config, or the case that owns the shared
  # bending output (whose config is the same).
  awk -v cases="$*" -v note="$note" -v props="$props" '
    FNR == 1 { file++ }
    file == 1 && /^[^ \t#$][^ :]*\/bending\.h5: / {
      n = split($1, P, "/"); c = P[n - 1]
      if ($2 ~ /\.toml$/) cfg[c] = $2; else { m = split($2, Q, "/"); owner[c] = Q[m - 1] }
      next }
    # beam_properties.dat: the inputs in order, then one data row per input.
    file == 2 && /^# input = / { ni++; n = split($4, P, "/"); row_case[ni] = P[n - 1]; next }
    file == 2 && /^# columns: / { columns = $0; next }
    file == 2 && !/^#/ && NF { nr++; row[row_case[nr]] = $0; next }
    function config_value(f, table, key,   line, t, v) {
      t = ""; v = "NaN"
      while ((getline line < f) > 0) {
        if (line ~ /^\[/) { t = line; gsub(/[][ ]/, "", t); continue }
        if (t == table && line ~ ("^" key " *= ")) { v = line; sub(/^[^=]*= */, "", v); sub(/ .*/, "", v) } }
      close(f)
      return v + 0 == v || v ~ /^[-+0-9.eE]+$/ ? sprintf("%.10g", v) : "NaN" }
    END {
      if (nr != ni) { printf "only.sh cells: %s: %d inputs but %d rows\n", props, ni, nr > "/dev/stderr"; exit 2 }
      print "# granbeam heatmap cells (pipeline/only.sh cells): one row per case of the sweep, the row of " props " where the case was analysed, NaN where it was left out"
      print "# cases = " note
      print (columns != "" ? columns " 12:case 13:analysed" : "# columns: 1:E_p[Pa] 2:mu_init[1] 3:mu_p[1] 4:phi_init[1] 5:dp[Pa] 6:E_b[Pa] 7:E_b_stderr[Pa] 8:Y_b[Pa] 9:phi_bend[1] 10:z[1] 11:z_without_rattlers[1] 12:case 13:analysed")
      n = split(cases, K, " ")
      for (i = 1; i <= n; i++) {
        c = K[i]
        if (c in row) { print row[c], c, 1; continue }
        o = c; while (!(o in cfg) && (o in owner) && o != owner[o]) o = owner[o]
        if (!(o in cfg)) { printf "only.sh cells: no bend config for %s in the cases file\n", c > "/dev/stderr"; exit 2 }
        f = cfg[o]
        printf "%s %s %s %s %s NaN NaN NaN NaN NaN NaN %s 0\n", config_value(f, "grains", "youngs_modulus"),
          config_value(f, "grains", "mu_init"), config_value(f, "grains", "mu_p"),
          config_value(f, "grains", "phi_init"), config_value(f, "jam", "dp_target"), c } }' "$mk" "$props" > "$tmp"
  mv -f "$tmp" "$out"
  trap - EXIT
  ;;

note-table)
  [ $# -ge 3 ] || { echo "usage: only.sh note-table MD TEX NOTE CASE..." >&2; exit 2; }
  md=$1 tex=$2 note=$3
  shift 3
  cases="$*"
  for f in "$md" "$tex"; do
    tmp="$f.tmp.$$"
    if [ "$f" = "$md" ]; then
      # After the first line of the provenance comment; a paragraph after the table's notes.
      awk -v note="$note" -v cases="$cases" 'NR == 1 { print; print "     partial sweep, " note ": " cases; next } { print }
        END { print ""; print "Partial sweep, " note ": " cases "." }' "$f" > "$tmp"
    else
      awk -v note="$note" -v cases="$cases" 'function tex(s) { gsub(/_/, "\\_", s); return s }
        NR == 1 { print; print "% partial sweep, " note ": " cases; next }
        /^\\end\{table\}/ { print "  \\par\\footnotesize Partial sweep, " tex(note) ": " tex(cases) "." }
        { print }' "$f" > "$tmp"
    fi
    mv -f "$tmp" "$f"
  done
  ;;

*)
  echo "usage: only.sh select|cells|note-table ... (docs/pipeline.md, \"Partial sweeps\")" >&2
  exit 2
  ;;
esac
