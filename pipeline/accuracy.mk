# Accuracy study (docs/accuracy.md): bending files of the accuracy profile -> per-case rows ->
# results/<p>/accuracy_cost.dat -> tables/<p>/accuracy_cost.{md,tex} and
# figures/out/<p>/accuracy_vs_cost.{pdf,png} (target accuracy-outputs).
# Included by the top-level Makefile for PROFILE=accuracy, after runs/$(PROFILE)/cases.mk
# (CASES_BEND, SWEEPS, ROLE_default, ROLE_finest_<knob>). Needs RUNS, RESULTS, FIGS, TABLES, BIN,
# LAUNCH and ANALYZE.
#
# Knobs: a sweep named <knob> or <knob>_<setting> belongs to knob <knob>; its reference is the case
# of role finest_<knob> (sweep.toml). A case's value is its name after "<knob>_", with an axis
# label (letters followed by a number) dropped: speed_s400 -> 400, scale_smoke -> smoke.
# A case is "default" when its bending.h5 is the file of ROLE_default (followed through the links
# of shared stages), i.e. when its resolved configs are the default's.
# Every recipe writes through a temporary file and renames.

GNUPLOT ?= gnuplot
ANALYZE_BIN ?= $(BIN)/granbeam-analyze
INSPECT_BIN ?= $(BIN)/granbeam-inspect
H5DUMP ?= h5dump
ANALYSIS_DEPS ?=
# The knob whose spread is drawn as the resolution floor (no curve of its own); empty: none.
ACC_FLOOR_KNOB ?= seed

acc_uniq = $(if $(1),$(firstword $(1)) $(call acc_uniq,$(filter-out $(firstword $(1)),$(1))))
acc_knob = $(firstword $(subst _, ,$(1)))
ACC_KNOBS := $(call acc_uniq,$(foreach s,$(SWEEPS),$(call acc_knob,$(s))))
ACC_CASES := $(CASES_BEND)
ACC_DEFAULT := $(ROLE_default)
# (Checked once cases.mk has been read: on the first pass make has yet to generate it.)
ifneq ($(SWEEPS),)
$(foreach k,$(ACC_KNOBS),$(if $(ROLE_finest_$(k)),,$(error pipeline/accuracy.mk: $(PROFILE_DIR)/sweep.toml names no role finest_$(k) (the reference case of knob $(k)))))
$(if $(ACC_DEFAULT),,$(error pipeline/accuracy.mk: $(PROFILE_DIR)/sweep.toml names no role default))
endif

ACC_TABLE := $(RESULTS)/accuracy_cost.dat
ACC_MD := $(TABLES)/accuracy_cost.md
ACC_TEX := $(TABLES)/accuracy_cost.tex
ACC_FIG := $(FIGS)/accuracy_vs_cost
ACC_CASE_FILES := $(foreach c,$(ACC_CASES),$(RESULTS)/accuracy_case_$(c).dat)
ACC_STYLE := figures/style.gp figures/terminal.gp figures/viridis.pal

# Without the analysis rules (the top-level Makefile may include this file instead of
# pipeline/analysis.mk for the accuracy profile) the profile's figures and tables are the study's,
# so that make PROFILE=accuracy (all), status, cost and check-dag cover it.
ifeq ($(origin FIGURE_NAMES),undefined)
FIGURE_NAMES := accuracy_vs_cost
TABLE_NAMES := accuracy_cost
endif

.PHONY: accuracy-outputs
accuracy-outputs: $(ACC_TABLE) $(ACC_MD) $(ACC_TEX) $(ACC_FIG).pdf $(ACC_FIG).png

# --- one row per case ----------------------------------------------------------------------------
# columns: case E_b Y_b phi_bend z_bend I_max wall cpu steps particle_steps wall_bend particles
# threads dt_bend. E_b .. z_bend from `granbeam-analyze beam-properties`; I_max the largest
# /observables/inertial_number of the bending file; wall, CPU time and steps summed over the
# case's three stage files (shared stages followed through their links and counted in every case
# that uses them); particle_steps = sum of particle_steps_per_second x wall_time per stage, from
# `granbeam-inspect --json` (the provenance each stage writes). Header: the inputs' provenance.
$(RESULTS)/accuracy_case_%.dat: $(RUNS)/%/packing.h5 $(RUNS)/%/jammed.h5 $(RUNS)/%/bending.h5 \
    $(ANALYSIS_DEPS) pipeline/accuracy.mk | $(ANALYZE_BIN) $(INSPECT_BIN)
	@mkdir -p $(@D)
	@set -eo pipefail; tmp=$@.tmp.$$$$; trap 'rm -f "$$tmp" "$$tmp".*' EXIT; \
	$(ANALYZE) beam-properties --in $(RUNS)/$*/bending.h5 --out $$tmp.bp; \
	props=$$(awk '!/^#/ && NF {r = $$6 " " $$8 " " $$9 " " $$10} END {print r}' $$tmp.bp); \
	[ -n "$$props" ] || { echo "$@: no row in the beam-properties table of $(RUNS)/$*/bending.h5" >&2; exit 1; }; \
	imax=$$($(H5DUMP) -y -w0 -m '%.9e' -d /observables/inertial_number/value $(RUNS)/$*/bending.h5 | \
	  awk '/DATA \{/ {d = 1; next} d && /\}/ {d = 0} d {gsub(/,/, " "); for (i = 1; i <= NF; i++) \
	    if (!n++ || $$i + 0 > m) m = $$i + 0} END {if (n) printf "%.6e\n", m; else print "NaN"}'); \
	for s in packing jammed bending; do \
	  $(INSPECT_BIN) --json $(RUNS)/$*/$$s.h5 | grep -o '"provenance":{[^}]*}' | \
	    sed 's/.*"provenance":{//; s/}$$//; s/,"/\n"/g' | \
	    awk -v s=$$s -F: '{gsub(/"/, "", $$1); v[$$1] = $$2} END {gsub(/"/, "", v["git_describe"]); \
	      print s, v["wall_time"], v["cpu_time"], v["steps"], v["particle_steps_per_second"], v["threads"], v["git_describe"]}'; \
	done > $$tmp.prov; \
	j=$$($(INSPECT_BIN) --json $(RUNS)/$*/bending.h5); \
	particles=$$(echo "$$j" | grep -o '"particle_count":[0-9]*' | cut -d: -f2); \
	dtb=$$(echo "$$j" | grep -o '"dt":[^,]*' | head -n 1 | cut -d: -f2); \
	{ echo "# accuracy case row (pipeline/accuracy.mk)"; \
	  grep '^# input = ' $$tmp.bp; \
	  awk '{printf "# stage %s: wall_time = %s s, cpu_time = %s s, steps = %s, particle_steps_per_second = %s, threads = %s, git_describe = %s\n", $$1, $$2, $$3, $$4, $$5, $$6, $$7}' $$tmp.prov; \
	  echo "# columns: 1:case 2:E_b[Pa] 3:Y_b[Pa] 4:phi_bend[1] 5:z_bend[1] 6:inertial_number_max[1] 7:wall_time[s] 8:cpu_time[s] 9:steps[1] 10:particle_steps[1] 11:wall_time_bend[s] 12:particles[1] 13:threads[1] 14:dt_bend[s]"; \
	  awk -v c=$* -v p="$$props" -v i=$$imax -v n=$$particles -v dtb=$$dtb \
	    '{w += $$2; u += $$3; st += $$4; ps += $$5 * $$2; if ($$1 == "bending") wb = $$2; if ($$6 > th) th = $$6} \
	     END {if (NR != 3) exit 1; printf "%s %s %s %.6e %.6e %.0f %.6e %.6e %s %d %.6e\n", c, p, i, w, u, st, ps, wb, n, th, dtb}' $$tmp.prov; \
	} > $$tmp; \
	mv -f $$tmp $@

# --- the study table ---------------------------------------------------------------------------
# One row per case, knob by knob in sweep order: knob, value, case, reference and default flags,
# the four properties, their relative deviation (X - X_ref)/X_ref from the knob's reference
# (NaN where X or X_ref is undefined or X_ref = 0), the largest inertial number and the cost.
ACC_MANIFEST = $(foreach c,$(ACC_CASES),$(c):$(call acc_knob,$(c)):$(ROLE_finest_$(call acc_knob,$(c))))
$(ACC_TABLE): $(ACC_CASE_FILES) pipeline/accuracy.mk
	@mkdir -p $(@D)
	@set -eo pipefail; tmp=$@.tmp.$$$$; trap 'rm -f "$$tmp"' EXIT; \
	def=$$(readlink -f $(RUNS)/$(ACC_DEFAULT)/bending.h5); \
	{ echo "# accuracy study (pipeline/accuracy.mk, docs/accuracy.md): profile $(PROFILE), runs $(RUNS)"; \
	  echo "# default = $(ACC_DEFAULT)"; \
	  $(foreach k,$(ACC_KNOBS),echo "# reference_$(k) = $(ROLE_finest_$(k))";) \
	  echo "# deviation = (X - X_ref) / X_ref, X_ref of the knob's reference case"; \
	  echo "# cost = sum over the case's packing, jam and bend stages (shared stages counted in every case using them)"; \
	  echo "# columns: 1:knob 2:value 3:case 4:reference[0/1] 5:default[0/1] 6:E_b[Pa] 7:Y_b[Pa] 8:phi_bend[1] 9:z_bend[1] 10:dev_E_b[1] 11:dev_Y_b[1] 12:dev_phi_bend[1] 13:dev_z_bend[1] 14:inertial_number_max[1] 15:wall_time[s] 16:cpu_time[s] 17:steps[1] 18:particle_steps_per_second[1/s] 19:wall_time_bend[s] 20:particles[1] 21:threads[1] 22:dt_bend[s]"; \
	  for m in $(ACC_MANIFEST); do \
	    IFS=: read -r c k r <<< "$$m"; \
	    d=0; [ "$$(readlink -f $(RUNS)/$$c/bending.h5)" = "$$def" ] && d=1; \
	    v=$$(echo "$${c#$$k}" | sed -E 's/^_//; s/^[A-Za-z]+([-+.0-9])/\1/'); [ -n "$$v" ] || v=$$c; \
	    ref=$$(awk '!/^#/ && NF' $(RESULTS)/accuracy_case_$$r.dat); \
	    awk -v k=$$k -v v=$$v -v d=$$d -v isref=$$([ "$$c" = "$$r" ] && echo 1 || echo 0) -v ref="$$ref" \
	      'function dev(x, y) {return (x == "NaN" || y == "NaN" || y + 0 == 0) ? "NaN" : sprintf("%.6e", (x - y) / y)} \
	       !/^#/ && NF {split(ref, q, " "); \
	         printf "%s %s %s %d %d %s %s %s %s %s %s %s %s %s %s %s %s %.6e %s %s %s %s\n", k, v, $$1, isref, d, \
	           $$2, $$3, $$4, $$5, dev($$2, q[2]), dev($$3, q[3]), dev($$4, q[4]), dev($$5, q[5]), \
	           $$6, $$7, $$8, $$9, ($$7 > 0 ? $$10 / $$7 : 0), $$11, $$12, $$13, $$14}' \
	      $(RESULTS)/accuracy_case_$$c.dat; \
	  done; \
	} > $$tmp; \
	mv -f $$tmp $@

# --- Markdown table ------------------------------------------------------------------------------
$(ACC_MD): $(ACC_TABLE) pipeline/accuracy.mk
	@mkdir -p $(@D)
	@set -eo pipefail; tmp=$@.tmp.$$$$; trap 'rm -f "$$tmp"' EXIT; \
	gits=$$(sed -n 's/.*git_describe = \([^ ]*\)$$/\1/p' $(ACC_CASE_FILES) | sort -u | paste -sd ' ' -); \
	awk -v gits="$$gits" -v src=$(ACC_TABLE) -v floor=$(ACC_FLOOR_KNOB) \
	  'function pct(x) {return x == "NaN" ? "n/a" : sprintf("%+.2f%%", 100 * x)} \
	   function num(x, s, f) {return x == "NaN" ? "n/a" : sprintf(f, x / s)} \
	   /^# default = / {def = $$4} /^# reference_/ {x = $$2; sub(/^reference_/, "", x); refs = refs (refs ? ", " : "") x ": " $$4} \
	   /^#/ || !NF {next} \
	   !n++ {print "<!-- made by pipeline/accuracy.mk from " src " -->"; \
	     print "What accuracy costs: each knob varied alone from the default case (" def "); deviations relative to the knob'"'"'s finest value (reference): " refs "."; print ""; \
	     print "| knob | value | case | role | E_b (MPa) | dE_b | Y_b (kPa) | dY_b | phi_bend | dphi_bend | z_bend | dz_bend | I_max | dt_bend (s) | wall (s) | CPU (s) | steps | particle-steps/s |"; \
	     print "|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"} \
	   {role = ($$4 ? "reference" : ""); if ($$5) role = role (role ? ", " : "") "default"; if (role == "") role = "-"; \
	    r = $$4 ? "ref" : ""; \
	    printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %.1f | %.1f | %d | %.3g |\n", $$1, $$2, $$3, role, \
	      num($$6, 1e6, "%.4g"), r ? r : pct($$10), num($$7, 1e3, "%.4g"), r ? r : pct($$11), num($$8, 1, "%.4f"), r ? r : pct($$12), \
	      num($$9, 1, "%.3f"), r ? r : pct($$13), num($$14, 1, "%.2e"), num($$22, 1, "%.4g"), $$15, $$16, $$17, $$18; \
	    if ($$20 + 0 > 0) th = $$21} \
	   END {if (!n) exit 1; print ""; \
	     print "Deviation d = (X - X_ref)/X_ref. E_b: slope of sigma(epsilon) up to epsilon = 0.002; Y_b: yield stress (n/a: no inflection within the run); phi_bend, z_bend: first bending frame. I_max: largest inertial number of the bending stage. Cost: wall and CPU time, steps and particle-steps per second of wall time summed over the case'"'"'s prepare, jam and bend stages (shared stages counted in every case that uses them), " th " thread(s) per stage."; \
	     if (floor != "") print "The " floor " knob is no accuracy knob: its deviations are the sample-to-sample spread (another placement seed), below which deviations of knobs that change the packing are not resolved."; \
	     print "Runs made with granbeam " gits "."}' $(ACC_TABLE) > $$tmp; \
	mv -f $$tmp $@

# --- figure --------------------------------------------------------------------------------------
# gnuplot writes into a scratch OUTROOT; the png then the pdf are renamed into place.
$(ACC_FIG).pdf $(ACC_FIG).png &: figures/accuracy_vs_cost.gp $(ACC_STYLE) $(ACC_TABLE)
	@rm -rf $(FIGS)/.tmp.accuracy_vs_cost
	$(LAUNCH) $(GNUPLOT) -e "PROFILE='$(PROFILE)'; RESULTS='$(RESULTS)'; OUTROOT='$(FIGS)/.tmp.accuracy_vs_cost'; KNOBS='$(filter-out $(ACC_FLOOR_KNOB),$(ACC_KNOBS))'; FLOOR_KNOB='$(ACC_FLOOR_KNOB)'" figures/accuracy_vs_cost.gp
	mv -f $(FIGS)/.tmp.accuracy_vs_cost/$(PROFILE)/accuracy_vs_cost.png $(ACC_FIG).png
	mv -f $(FIGS)/.tmp.accuracy_vs_cost/$(PROFILE)/accuracy_vs_cost.pdf $(ACC_FIG).pdf
	@rm -rf $(FIGS)/.tmp.accuracy_vs_cost

# --- LaTeX table (the columns of the Markdown table without the case name and cost details) ---
$(ACC_TEX): $(ACC_TABLE) pipeline/accuracy.mk
	@mkdir -p $(@D)
	@set -eo pipefail; tmp=$@.tmp.$$$$; trap 'rm -f "$$tmp"' EXIT; \
	awk -v src=$(ACC_TABLE) \
	  'function pct(x) {return x == "NaN" ? "n/a" : sprintf("$$%+.2f$$\\,\\%%", 100 * x)} \
	   function num(x, s, f) {return x == "NaN" ? "n/a" : sprintf(f, x / s)} \
	   /^#/ || !NF {next} \
	   !n++ {print "% made by pipeline/accuracy.mk from " src; \
	     print "% deviation (X - X_ref)/X_ref from the knob'"'"'s reference (ref); cost summed over the case'"'"'s three stages"; \
	     print "\\begin{tabular}{llrrrrrrrrrrr}"; print "\\hline"; \
	     print "knob & value & $$E_b$$ (MPa) & $$\\Delta E_b$$ & $$Y_b$$ (kPa) & $$\\Delta Y_b$$ & $$\\phi_\\mathrm{bend}$$ & $$\\Delta\\phi$$ & $$z_\\mathrm{bend}$$ & $$\\Delta z$$ & $$I_\\mathrm{max}$$ & wall (s) & CPU (s) \\\\"; \
	     print "\\hline"} \
	   {r = $$4; v = $$2 ($$5 ? "$$^{*}$$" : ""); \
	    printf "%s & %s & %s & %s & %s & %s & %s & %s & %s & %s & %s & %.1f & %.1f \\\\\n", $$1, v, \
	      num($$6, 1e6, "%.4g"), r ? "ref" : pct($$10), num($$7, 1e3, "%.4g"), r ? "ref" : pct($$11), \
	      num($$8, 1, "%.4f"), r ? "ref" : pct($$12), num($$9, 1, "%.3f"), r ? "ref" : pct($$13), \
	      num($$14, 1, "%.2e"), $$15, $$16} \
	   END {if (!n) exit 1; print "\\hline"; print "\\end{tabular}"; print "% $$^{*}$$: the default case"}' $(ACC_TABLE) > $$tmp; \
	mv -f $$tmp $@
