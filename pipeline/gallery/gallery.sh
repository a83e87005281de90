#!/bin/sh
# Writes the gallery figures/out/<profile>/index.html: every figure (PNG linking its PDF) and
# table (rendered from its Markdown, linking the .md and .tex) with a one-line caption, and the
# provenance of the runs behind them (profile, cases, config hashes, total wall and CPU seconds
# from granbeam-analyze provenance). POSIX sh + awk; written to a temporary file and renamed.
# A partial sweep (make ONLY=..., --held: pipeline/only.mk's results/<p>/only_cases.txt) adds its
# summary and the outputs it did not make to the header, and to every caption the cases it holds.
# The page of the archived cases (make FROM_ARCHIVE=1, --archive: their folder) says so, and
# counts the cost of the run files those cases list (pipeline/archive_provenance.sh).
# Usage: gallery.sh --profile P --figs DIR --tables DIR --provenance FILE --cases "..."
#                   --figures "names" --table-names "names" [--held FILE] [--archive DIR] --out FILE
set -eu
profile= figs= tables= prov= cases= figures= table_names= out= held= archive=
while [ $# -gt 0 ]; do
  case "$1" in
    --profile) profile=$2 ;; --figs) figs=$2 ;; --tables) tables=$2 ;; --provenance) prov=$2 ;;
    --cases) cases=$2 ;; --figures) figures=$2 ;; --table-names) table_names=$2 ;; --out) out=$2 ;;
    --held) held=$2 ;; --archive) archive=$2 ;;
    *) echo "gallery.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift 2
done
[ -n "$out" ] && [ -n "$figs" ] && [ -f "$prov" ] || { echo "gallery.sh: need --out, --figs and an existing --provenance" >&2; exit 2; }

caption() {
  case "$1" in
    stress_strain_example) if [ -n "$archive" ]; then echo "Stress-strain curve of the reference case with the E_b fit and Y_b, from its archived curve (the cyclic inset needs the cyclic run's file) (paper: fig:stressStrainExample)."; return; fi ;;
  esac
  case "$1" in
    packing_coordination) echo "Coordination number z of the jammed packings versus phi_init (a) and confining pressure dp (b), one curve per mu_init (paper: fig:packing:packingPressureContact)." ;;
    pair_correlation) echo "Pair correlation g(r) of jammed packings in the paper's definition: one curve per phi_init and per dp of one mu_init group, or, where the profile holds no packing studies, the reference case's jammed packing with the boundary-corrected centre-shell g(r) beside it (paper: fig:packing:pairCorrelation)." ;;
    stress_strain_example) echo "Stress-strain curve of the reference case with the E_b fit and Y_b; inset: the cyclic run's loading, unloading and reloading (paper: fig:stressStrainExample)." ;;
    heatmap_protocol_A) echo "Protocol A (mu_init = mu_p): E_b (a) and Y_b (b) over mu_p and E_p (paper: fig:heatmapElasticModulusProtA)." ;;
    heatmap_protocol_B) echo "Protocol B (mu_init = 0.3): E_b (a) and Y_b (b) over mu_p and E_p (paper: fig:heatmapElasticModulusProtB)." ;;
    stiffness_strength_vs_friction) echo "E_b (a) and Y_b (b) versus mu_p per E_p, protocols A (solid) and B (dashed), Y_b with the exponential fits (paper: fig:linePlotStiffness)." ;;
    force_per_contact) echo "Mean force per contact, its normal and tangential parts and the fraction of contacts at the Coulomb limit versus sigma, protocol B, lines at Y_b (paper: fig:averageForcePerContact)." ;;
    displacement_field) echo "Coarse-grained displacement relative to the beam centre, x and z components at low and high stress (paper: fig:coarseGrainedDisplacement)." ;;
    d2min_snapshots) echo "D_min / d_mean of every particle at low and high stress (paper: fig:d2MinSnapshot)." ;;
    d2min_autocorrelation) echo "Spatial autocorrelation C(r)/C(0) of D_min averaged over 25 kPa sigma windows (paper: fig:d2AutoCorr)." ;;
    d2min_vs_local_volume_fraction) echo "D_min / d_mean versus the change of the Voronoi local volume fraction, top/bottom part below/above Y_b (paper: fig:d2MinVolumeFractionScatter)." ;;
    d2min_vs_height_stress) echo "D_min / d_mean versus height, one line per 25 kPa sigma window (paper: fig:d2MinHeightStress)." ;;
    d2min_vs_height_friction) echo "D_min / d_mean versus height for each mu_p in one high-stress window, protocol B (paper: fig:d2MinHeightStressMu)." ;;
    d2min_and_phi_vs_stress) echo "Mean D_min and volume fraction versus sigma, protocols A and B, two particle stiffnesses (paper: fig:d2MinVolumeFraction)." ;;
    strength_fit_parameters) echo "Fit parameters Y0, Yinf, a of Y_b(mu_p) with standard errors per E_p and protocol (paper: tab:expFitParams)." ;;
    beam_properties) echo "E_b, Y_b, phi_bend and z of every case." ;;
    *) echo "$1" ;;
  esac
}
esc() { sed 's/&/\&amp;/g; s/</\&lt;/g; s/>/\&gt;/g'; }
# The cases an output holds in a partial sweep (" [cases: ONLY=..., n of m: ...]"), else nothing.
held_of() { [ -z "$held" ] || awk -v n="$1" '$1 == "held" && $2 == n { sub(/^held [^ ]* /, ""); printf " [%s]", $0 }' "$held"; }
# Its caption, and in a partial sweep the cases it holds.
caption_held() { printf '%s%s\n' "$(caption "$1")" "$(held_of "$1")"; }
rel_tables=$(realpath -m --relative-to="$figs" "$tables" 2>/dev/null || echo "$tables")
tmp="$out.tmp.$$"
trap 'rm -f "$tmp"' EXIT
{
  ncases=$(echo $cases | wc -w)
  wall=$(awk '/^# total_wall_time = /{print $4}' "$prov")
  cpu=$(awk '/^# total_cpu_time = /{print $4}' "$prov")
  cat <<HEAD
<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>granbeam: profile $profile</title>
<style>body{font-family:sans-serif;max-width:70em;margin:auto;padding:1em}
figure{display:inline-block;width:31%;vertical-align:top;margin:0.5em}img{width:100%}
figcaption{font-size:0.85em}table{border-collapse:collapse;font-size:0.85em;margin:0.5em 0}
td,th{border:1px solid #ccc;padding:0.2em 0.5em}code{font-size:0.85em}</style></head><body>
<h1>granbeam reproduction: profile <code>$profile</code></h1>
HEAD
  source="the run files' /parameters/provenance"
  [ -z "$archive" ] || source="the archived cases' provenance, each run file once"
  echo "<p>$ncases cases; total cost of the runs: $wall s wall, $cpu s CPU (sum over $source).</p>"
  if [ -n "$archive" ]; then
    echo "<p><b>Rebuilt from the archived cases alone</b> (<code>$(echo "$archive" | esc)</code>: each case's beam-properties row, stress-strain curve and provenance; no run file): the tables, heatmaps, fits and stress-strain example. The D2min, displacement, force, pair-correlation and coordination figures need the run files' frames: the profile's gallery, made from run files, holds them for the cases it names.</p>"
  fi
  if [ -n "$held" ]; then
    summary=$(awk '$1 == "summary" { sub(/^summary /, ""); print }' "$held")
    skipped=$(awk '$1 == "skipped" { n = $2; sub(/^skipped [^ ]* /, ""); printf "%s%s (%s)", (k++ ? "; " : ""), n, $0 }' "$held")
    echo "<p><b>Partial sweep</b>: $(echo "$summary" | esc).${skipped:+ Not made: $(echo "$skipped" | esc).} Each caption names the cases its output holds.</p>"
  fi
  echo "<h2>Figures</h2>"
  for f in $figures; do
    echo "<figure><a href=\"$f.pdf\"><img src=\"$f.png\" alt=\"$f\"></a><figcaption><b>$f</b>: $(caption_held "$f" | esc)</figcaption></figure>"
  done
  echo "<h2>Tables</h2>"
  for t in $table_names; do
    echo "<h3>$t</h3><p>$(caption_held "$t" | esc) (<a href=\"$rel_tables/$t.md\">Markdown</a>, <a href=\"$rel_tables/$t.tex\">LaTeX</a>)</p>"
    esc < "$tables/$t.md" | awk '
      /^&lt;!--/ { skip = 1 } skip { if (/--&gt;/) skip = 0; next }
      /^\|/ { if ($0 ~ /^\|(-+\|)+$/) next
              n = split($0, c, "|"); row = "<tr>"
              for (k = 2; k < n; k++) { gsub(/^ +| +$/, "", c[k]); row = row (intable ? "<td>" : "<th>") c[k] (intable ? "</td>" : "</th>") }
              if (!intable) print "<table>"; intable = 1; print row "</tr>"; next }
      { if (intable) { print "</table>"; intable = 0 } if (NF) print "<p>" $0 "</p>" }
      END { if (intable) print "</table>" }'
  done
  echo "<h2>Provenance</h2><p>Cases: <code>$(echo $cases | esc)</code></p>"
  echo "<table><tr><th>run file</th><th>config_sha256</th><th>git</th><th>wall (s)</th><th>CPU (s)</th></tr>"
  awk '/^# input = / { n++; file[n] = $4; sha[n] = $5; git[n] = $6; next }
       /^#/ || !NF { next }
       { r++; w[r] = $1; c[r] = $2 }
       END { for (k = 1; k <= n; k++) { s = sha[k]; sub(/^config_sha256=/, "", s); g = git[k]; sub(/^git_describe=/, "", g)
             printf "<tr><td><code>%s</code></td><td><code>%s</code></td><td>%s</td><td>%s</td><td>%s</td></tr>\n", file[k], s, g, w[k], c[k] } }' "$prov"
  echo "</table></body></html>"
} > "$tmp"
mv "$tmp" "$out"
trap - EXIT
