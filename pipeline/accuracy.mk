# Accuracy study (docs/accuracy.md): bending files of the accuracy profile -> per-case rows ->
# results/<p>/accuracy_cost.dat (mean +- sd over seeds per knob point) ->
# tables/<p>/accuracy_cost.{md,tex} and figures/out/<p>/accuracy_vs_cost.{pdf,png} (target
# accuracy-outputs).
# Included by the top-level Makefile for PROFILE=accuracy, after runs/$(PROFILE)/cases.mk
# (CASES_BEND, SWEEPS, ROLE_default, ROLE_finest_<knob>). Needs RUNS, RESULTS, FIGS, TABLES, BIN,
# LAUNCH and ANALYZE.
#
# Knobs: a sweep named <knob> or <knob>_<setting> belongs to knob <knob>; its last axis is the
# seed (label ACC_SEED_LABEL, "n"). A case's knob point is its name without the seed part
# (speed_s25_n2 -> speed_s25), its value the point's name after "<knob>_" with an axis label
# (letters followed by a number) dropped: speed_s25 -> 25, scale_smoke -> smoke. A knob's
# reference is the point of the case of role finest_<knob> (sweep.toml).
# Analysis-only knobs come from $(PROFILE_DIR)/knobs.mk: the filter knob (Y_b smoothing width,
# ACC_FILTER_STRAINS) analyses the default point's bending files again at each width, as rows
# filter_w<width>_<seed label><seed>; every other row is analysed at ACC_FILTER_DEFAULT.
# A case is "default" when its bending.h5 is the file of the default point's case of the same seed
# (followed through the links of shared stages), i.e. when its resolved configs are the
# default's; a point is default when all its cases are.
# Every recipe writes through a temporary file and renames.

GNUPLOT ?= gnuplot
ANALYZE_BIN ?= $(BIN)/granbeam-analyze
INSPECT_BIN ?= $(BIN)/granbeam-inspect
H5DUMP ?= h5dump
ANALYSIS_DEPS ?=
ACC_SEED_LABEL ?= n

ACC_KNOBS_MK := $(wildcard $(PROFILE_DIR)/knobs.mk)
ifneq ($(ACC_KNOBS_MK),)
include $(ACC_KNOBS_MK)
endif
ACC_FILTER_STRAINS ?=
ACC_FILTER_DEFAULT ?= 0.002
ACC_FILTER_REFERENCE ?= $(ACC_FILTER_DEFAULT)

acc_uniq = $(if $(1),$(firstword $(1)) $(call acc_uniq,$(filter-out $(firstword $(1)),$(1))))
acc_knob = $(firstword $(subst _, ,$(1)))
acc_last = $(lastword $(subst _, ,$(1)))
# The seed of a case (the number of its last name part "n<seed>"; empty without one) and its point.
acc_seed = $(patsubst $(ACC_SEED_LABEL)%,%,$(filter $(ACC_SEED_LABEL)%,$(call acc_last,$(1))))
acc_point = $(if $(call acc_seed,$(1)),$(patsubst %_$(call acc_last,$(1)),%,$(1)),$(1))
ACC_SWEEP_KNOBS := $(call acc_uniq,$(foreach s,$(SWEEPS),$(call acc_knob,$(s))))
ACC_KNOBS := $(ACC_SWEEP_KNOBS) $(if $(ACC_FILTER_STRAINS),filter)
ACC_DEFAULT := $(ROLE_default)
ACC_DEFPOINT := $(call acc_point,$(ACC_DEFAULT))
ACC_DEFAULT_CASES := $(or $(filter $(ACC_DEFPOINT)_$(ACC_SEED_LABEL)%,$(CASES_BEND)),$(ACC_DEFAULT))
# (Checked once cases.mk has been read: on the first pass make has yet to generate it.)
ifneq ($(SWEEPS),)
$(foreach k,$(ACC_SWEEP_KNOBS),$(if $(ROLE_finest_$(k)),,$(error pipeline/accuracy.mk: $(PROFILE_DIR)/sweep.toml names no role finest_$(k) (the reference case of knob $(k)))))
$(if $(ACC_DEFAULT),,$(error pipeline/accuracy.mk: $(PROFILE_DIR)/sweep.toml names no role default))
$(if $(ACC_FILTER_STRAINS),$(if $(filter filter,$(ACC_SWEEP_KNOBS)),$(error pipeline/accuracy.mk: knob "filter" is both a sweep of $(PROFILE_DIR)/sweep.toml and the analysis knob of $(ACC_KNOBS_MK))))
$(if $(ACC_FILTER_STRAINS),$(if $(filter $(ACC_FILTER_REFERENCE),$(ACC_FILTER_STRAINS)),,$(error pipeline/accuracy.mk: ACC_FILTER_REFERENCE = $(ACC_FILTER_REFERENCE) is none of ACC_FILTER_STRAINS ($(ACC_KNOBS_MK)))))
endif

# Filter rows: filter_w<width>_n<seed> for every width and every seed case of the default point.
acc_filter_row = filter_w$(1)_$(call acc_last,$(2))
ACC_FILTER_ROWS := $(foreach w,$(ACC_FILTER_STRAINS),$(foreach c,$(ACC_DEFAULT_CASES),$(call acc_filter_row,$(w),$(c))))

ACC_TABLE := $(RESULTS)/accuracy_cost.dat
ACC_MD := $(TABLES)/accuracy_cost.md
ACC_TEX := $(TABLES)/accuracy_cost.tex
ACC_FIG := $(FIGS)/accuracy_vs_cost
ACC_CASE_FILES := $(foreach c,$(CASES_BEND) $(ACC_FILTER_ROWS),$(RESULTS)/accuracy_case_$(c).dat)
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
# $(call acc_row,<run case>,<filter strain>): the row of $@ from the case's three stage files.
# columns: case E_b Y_b phi_bend z_bend I_max wall cpu steps particle_steps wall_bend particles
# threads dt_bend filter_strain. E_b .. z_bend from `granbeam-analyze beam-properties` (Y_b with
# the given --filter-strain); I_max the largest /observables/inertial_number of the bending file;
# wall, CPU time and steps summed over the case's three stage files (shared stages followed
# through their links and counted in every case that uses them); particle_steps = sum of
# particle_steps_per_second x wall_time per stage, from `granbeam-inspect --json` (the
# provenance each stage writes). Header: the inputs' provenance.
acc_row = @mkdir -p $(@D); \
	set -eo pipefail; tmp=$@.tmp.$$$$; trap 'rm -f "$$tmp" "$$tmp".*' EXIT; \
	$(ANALYZE) beam-properties --filter-strain $(2) --in $(RUNS)/$(1)/bending.h5 --out $$tmp.bp; \
	props=$$(awk '!/^\#/ && NF {r = $$6 " " $$8 " " $$9 " " $$10} END {print r}' $$tmp.bp); \
	[ -n "$$props" ] || { echo "$@: no row in the beam-properties table of $(RUNS)/$(1)/bending.h5" >&2; exit 1; }; \
	imax=$$($(H5DUMP) -y -w0 -m '%.9e' -d /observables/inertial_number/value $(RUNS)/$(1)/bending.h5 | \
	  awk '/DATA \{/ {d = 1; next} d && /\}/ {d = 0} d {gsub(/,/, " "); for (i = 1; i <= NF; i++) \
	    if (!n++ || $$i + 0 > m) m = $$i + 0} END {if (n) printf "%.6e\n", m; else print "NaN"}'); \
	for s in packing jammed bending; do \
	  $(INSPECT_BIN) --json $(RUNS)/$(1)/$$s.h5 | grep -o '"provenance":{[^}]*}' | \
	    sed 's/.*"provenance":{//; s/}$$//; s/,"/\n"/g' | \
	    awk -v s=$$s -F: '{gsub(/"/, "", $$1); v[$$1] = $$2} END {gsub(/"/, "", v["git_describe"]); \
	      print s, v["wall_time"], v["cpu_time"], v["steps"], v["particle_steps_per_second"], v["threads"], v["git_describe"]}'; \
	done > $$tmp.prov; \
	j=$$($(INSPECT_BIN) --json $(RUNS)/$(1)/bending.h5); \
	particles=$$(echo "$$j" | grep -o '"particle_count":[0-9]*' | cut -d: -f2); \
	dtb=$$(echo "$$j" | grep -o '"dt":[^,]*' | head -n 1 | cut -d: -f2); \
	{ echo "\# accuracy case row (pipeline/accuracy.mk)"; \
	  grep '^\# input = ' $$tmp.bp; \
	  echo "\# filter_strain = $(2)"; \
	  awk '{printf "\# stage %s: wall_time = %s s, cpu_time = %s s, steps = %s, particle_steps_per_second = %s, threads = %s, git_describe = %s\n", $$1, $$2, $$3, $$4, $$5, $$6, $$7}' $$tmp.prov; \
	  echo "\# columns: 1:case 2:E_b[Pa] 3:Y_b[Pa] 4:phi_bend[1] 5:z_bend[1] 6:inertial_number_max[1] 7:wall_time[s] 8:cpu_time[s] 9:steps[1] 10:particle_steps[1] 11:wall_time_bend[s] 12:particles[1] 13:threads[1] 14:dt_bend[s] 15:filter_strain[1]"; \
	  awk -v c=$(notdir $(patsubst accuracy_case_%.dat,%,$(notdir $@))) -v p="$$props" -v i=$$imax -v n=$$particles -v dtb=$$dtb -v fs=$(2) \
	    '{w += $$2; u += $$3; st += $$4; ps += $$5 * $$2; if ($$1 == "bending") wb = $$2; if ($$6 > th) th = $$6} \
	     END {if (NR != 3) exit 1; printf "%s %s %s %.6e %.6e %.0f %.6e %.6e %s %d %.6e %s\n", c, p, i, w, u, st, ps, wb, n, th, dtb, fs}' $$tmp.prov; \
	} > $$tmp; \
	mv -f $$tmp $@
ACC_ROW_DEPS = $(ANALYSIS_DEPS) pipeline/accuracy.mk $(ACC_KNOBS_MK)

$(RESULTS)/accuracy_case_%.dat: $(RUNS)/%/packing.h5 $(RUNS)/%/jammed.h5 $(RUNS)/%/bending.h5 \
    $(ACC_ROW_DEPS) | $(ANALYZE_BIN) $(INSPECT_BIN)
	$(call acc_row,$*,$(ACC_FILTER_DEFAULT))

# The filter knob's rows: the default point's case of the same seed, analysed at another width.
define acc_filter_rule
$(RESULTS)/accuracy_case_$(call acc_filter_row,$(1),$(2)).dat: $(RUNS)/$(2)/packing.h5 $(RUNS)/$(2)/jammed.h5 \
    $(RUNS)/$(2)/bending.h5 $$(ACC_ROW_DEPS) | $(ANALYZE_BIN) $(INSPECT_BIN)
	$$(call acc_row,$(2),$(1))
endef
$(foreach w,$(ACC_FILTER_STRAINS),$(foreach c,$(ACC_DEFAULT_CASES),$(eval $(call acc_filter_rule,$(w),$(c)))))

# --- the study table ---------------------------------------------------------------------------
# One row per knob point, knob by knob in sweep order (the filter knob last): mean, sd and count
# over its seeds of E_b, Y_b, phi_bend and z_bend, the relative deviation of the mean from the
# knob's reference point, its standard error and whether it is resolved (|d| > 2 se), the largest
# inertial number and the cost (pipeline/accuracy_aggregate.sh, docs/accuracy.md).
# Manifest items: <row>:<knob>:<point>:<seed>:<reference point>:<run case>:<default or "auto">;
# "auto": default when the run case's bending.h5 is the default point's of the same seed.
ACC_MANIFEST = $(foreach c,$(CASES_BEND),$(c):$(call acc_knob,$(c)):$(call acc_point,$(c)):$(or $(call acc_seed,$(c)),1):$(call acc_point,$(ROLE_finest_$(call acc_knob,$(c)))):$(c):auto) \
  $(foreach w,$(ACC_FILTER_STRAINS),$(foreach c,$(ACC_DEFAULT_CASES),$(call acc_filter_row,$(w),$(c)):filter:filter_w$(w):$(call acc_seed,$(c)):filter_w$(ACC_FILTER_REFERENCE):$(c):$(if $(filter $(w),$(ACC_FILTER_DEFAULT)),1,0)))
$(ACC_TABLE): $(ACC_CASE_FILES) pipeline/accuracy.mk pipeline/accuracy_aggregate.sh $(ACC_KNOBS_MK)
	@mkdir -p $(@D)
	@set -eo pipefail; tmp=$@.tmp.$$$$; trap 'rm -f "$$tmp" "$$tmp".*' EXIT; \
	for m in $(ACC_MANIFEST); do \
	  IFS=: read -r row k p n r c d <<< "$$m"; \
	  if [ "$$d" = auto ]; then d=0; def=$(RUNS)/$(if $(filter-out $(ACC_DEFAULT),$(ACC_DEFAULT_CASES))$(call acc_seed,$(ACC_DEFAULT)),$(ACC_DEFPOINT)_$(ACC_SEED_LABEL)$$n,$(ACC_DEFAULT))/bending.h5; \
	    [ -e "$$def" ] && [ "$$(readlink -f $(RUNS)/$$c/bending.h5)" = "$$(readlink -f $$def)" ] && d=1; fi; \
	  v=$$(echo "$${p#$$k}" | sed -E 's/^_//; s/^[A-Za-z]+([-+.0-9])/\1/'); [ -n "$$v" ] || v=$$p; \
	  echo "$(RESULTS)/accuracy_case_$$row.dat $$k $$p $$v $$n $$r $$d"; \
	done > $$tmp.manifest; \
	{ echo "# accuracy study (pipeline/accuracy.mk, docs/accuracy.md): profile $(PROFILE), runs $(RUNS)"; \
	  echo "# default = $(ACC_DEFPOINT)"; \
	  $(foreach k,$(ACC_SWEEP_KNOBS),echo "# reference_$(k) = $(call acc_point,$(ROLE_finest_$(k)))";) \
	  $(if $(ACC_FILTER_STRAINS),echo "# reference_filter = filter_w$(ACC_FILTER_REFERENCE)";) \
	  echo "# filter_strain_default = $(ACC_FILTER_DEFAULT) (Y_b smoothing of every point but the filter knob's)"; \
	  $(if $(ACC_FILTER_STRAINS),echo "# filter knob: analysis only; its cost columns are those of the analysed default point";) \
	  echo "# per point: mean, sample sd and count over its seeds with a finite value"; \
	  echo "# deviation d = (mean - mean_ref) / mean_ref; se = sqrt(sd^2/n + sd_ref^2/n_ref) / |mean_ref|; resolved = |d| > 2 se (NaN: reference, or n or n_ref < 2)"; \
	  echo "# cost = sum over the case's packing, jam and bend stages (shared stages counted in every case using them), then mean over seeds"; \
	  pipeline/accuracy_aggregate.sh $$tmp.manifest; \
	} > $$tmp; \
	mv -f $$tmp $@

# --- Markdown table ------------------------------------------------------------------------------
# Deviation cells: "+x% +- se" when resolved, "unresolved" when not, "ref" for the reference,
# "0" for an exact zero (a property the knob cannot change, e.g. phi_bend of the speed-up knob).
$(ACC_MD): $(ACC_TABLE) pipeline/accuracy.mk
	@mkdir -p $(@D)
	@set -eo pipefail; tmp=$@.tmp.$$$$; trap 'rm -f "$$tmp"' EXIT; \
	gits=$$(sed -n 's/.*git_describe = \([^ ]*\)$$/\1/p' $(ACC_CASE_FILES) | sort -u | paste -sd ' ' -); \
	awk -v gits="$$gits" -v src=$(ACC_TABLE) \
	  'function ms(m, s, sc, f) {return m == "NaN" ? "n/a" : sprintf(f, m / sc) (s == "NaN" ? "" : sprintf(" &plusmn; " f, s / sc))} \
	   function dv(c) {if ($$4) return "ref"; if ($$c == "NaN") return "n/a"; if ($$c + 0 == 0 && $$(c + 1) + 0 == 0) return "0"; \
	     if ($$(c + 2) == "NaN") return sprintf("%+.2f%% (n < 2)", 100 * $$c); \
	     return $$(c + 2) ? sprintf("%+.2f%% &plusmn; %.2f%%", 100 * $$c, 100 * $$(c + 1)) : "unresolved"} \
	   function res(   s, q, nm) {if ($$4) return "ref"; s = ""; split("E_b Y_b phi z", nm, " "); \
	     for (q = 0; q < 4; q++) if ($$(12 + 6 * q) == "1") s = s (s ? ", " : "") nm[q + 1]; return s ? s : "none"} \
	   /^# default = / {def = $$4} /^# reference_/ {x = $$2; sub(/^reference_/, "", x); refs = refs (refs ? ", " : "") x ": " $$4} \
	   /^# filter_strain_default = / {fd = $$4} \
	   /^#/ || !NF {next} \
	   !n++ {print "<!-- made by pipeline/accuracy.mk from " src " -->"; \
	     print "What accuracy costs: each knob varied alone from the default point (" def "), every point over several placement seeds (mean &plusmn; sd over seeds); deviations of the mean relative to the knob'"'"'s reference: " refs "."; print ""; \
	     print "| knob | value | role | seeds | E_b (MPa) | dE_b | Y_b (kPa) | dY_b | phi_bend | dphi_bend | z_bend | dz_bend | resolved | I_max | dt_bend (s) | CPU (s) | wall (s) |"; \
	     print "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|"} \
	   {role = ($$4 ? "reference" : ""); if ($$5) role = role (role ? ", " : "") "default"; if (role == "") role = "-"; \
	    printf "| %s | %s | %s | %d | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", $$1, $$2, role, $$6, \
	      ms($$7, $$8, 1e6, "%.3f"), dv(10), ms($$13, $$14, 1e3, "%.3g"), dv(16), ms($$19, $$20, 1, "%.4f"), dv(22), \
	      ms($$25, $$26, 1, "%.3f"), dv(28), res(), ($$31 == "NaN" ? "n/a" : sprintf("%.2e", $$31)), \
	      ($$41 == "NaN" ? "n/a" : sprintf("%.4g", $$41)), ms($$34, $$35, 1, "%.0f"), ms($$32, $$33, 1, "%.0f"); \
	    th = $$40} \
	   END {if (!n) exit 1; print ""; \
	     print "Mean &plusmn; sd over the seeds of each point (Y_b over the seeds with a turning point). Deviation d = (mean - mean_ref)/mean_ref &plusmn; its standard error se = sqrt(sd^2/n + sd_ref^2/n_ref)/|mean_ref|; shown when |d| > 2 se (resolved), else \"unresolved\"; 0: the knob leaves the property unchanged. E_b: slope of sigma(epsilon) up to epsilon = 0.002; Y_b: yield stress at the persistent turning point (n/a: none within the run), Gaussian smoothing sd " fd " in strain except on the filter knob; phi_bend, z_bend: first bending frame. I_max: largest inertial number of the bending stage. Cost: CPU and wall time summed over the case'"'"'s prepare, jam and bend stages (shared stages counted in every case that uses them), mean &plusmn; sd over seeds, " th " thread(s) per stage; the filter knob is analysis only (its cost is the analysed default point'"'"'s)."; \
	     print "Runs made with granbeam " gits "."}' $(ACC_TABLE) > $$tmp; \
	mv -f $$tmp $@

# --- figure --------------------------------------------------------------------------------------
# gnuplot writes into a scratch OUTROOT; the png then the pdf are renamed into place.
$(ACC_FIG).pdf $(ACC_FIG).png &: figures/accuracy_vs_cost.gp $(ACC_STYLE) $(ACC_TABLE)
	@rm -rf $(FIGS)/.tmp.accuracy_vs_cost
	$(LAUNCH) $(GNUPLOT) -e "PROFILE='$(PROFILE)'; RESULTS='$(RESULTS)'; OUTROOT='$(FIGS)/.tmp.accuracy_vs_cost'; KNOBS='$(strip $(ACC_KNOBS))'" figures/accuracy_vs_cost.gp
	mv -f $(FIGS)/.tmp.accuracy_vs_cost/$(PROFILE)/accuracy_vs_cost.png $(ACC_FIG).png
	mv -f $(FIGS)/.tmp.accuracy_vs_cost/$(PROFILE)/accuracy_vs_cost.pdf $(ACC_FIG).pdf
	@rm -rf $(FIGS)/.tmp.accuracy_vs_cost

# --- LaTeX table (the columns of the Markdown table without the cost details) ------------------
$(ACC_TEX): $(ACC_TABLE) pipeline/accuracy.mk
	@mkdir -p $(@D)
	@set -eo pipefail; tmp=$@.tmp.$$$$; trap 'rm -f "$$tmp"' EXIT; \
	awk -v src=$(ACC_TABLE) \
	  'function ms(m, s, sc, f) {return m == "NaN" ? "n/a" : sprintf(f, m / sc) (s == "NaN" ? "" : sprintf("$$\\pm$$" f, s / sc))} \
	   function dv(c) {if ($$4) return "ref"; if ($$c == "NaN") return "n/a"; if ($$c + 0 == 0 && $$(c + 1) + 0 == 0) return "0"; \
	     if ($$(c + 2) == "NaN") return sprintf("$$%+.2f$$\\,\\%%", 100 * $$c); \
	     return $$(c + 2) ? sprintf("$$%+.2f\\pm%.2f$$\\,\\%%", 100 * $$c, 100 * $$(c + 1)) : "unres."} \
	   /^#/ || !NF {next} \
	   !n++ {print "% made by pipeline/accuracy.mk from " src; \
	     print "% mean +- sd over seeds; deviation of the mean from the knob'"'"'s reference (ref) +- its standard error when resolved (|d| > 2 se), else unres.; cost summed over the case'"'"'s three stages, mean over seeds"; \
	     print "\\begin{tabular}{llrrrrrrrrrr}"; print "\\hline"; \
	     print "knob & value & seeds & $$E_b$$ (MPa) & $$\\Delta E_b$$ & $$Y_b$$ (kPa) & $$\\Delta Y_b$$ & $$\\phi_\\mathrm{bend}$$ & $$\\Delta\\phi$$ & $$z_\\mathrm{bend}$$ & $$\\Delta z$$ & CPU (s) \\\\"; \
	     print "\\hline"} \
	   {v = $$2 ($$5 ? "$$^{*}$$" : ""); \
	    printf "%s & %s & %d & %s & %s & %s & %s & %s & %s & %s & %s & %s \\\\\n", $$1, v, $$6, \
	      ms($$7, $$8, 1e6, "%.3f"), dv(10), ms($$13, $$14, 1e3, "%.3g"), dv(16), \
	      ms($$19, $$20, 1, "%.4f"), dv(22), ms($$25, $$26, 1, "%.3f"), dv(28), ms($$34, $$35, 1, "%.0f")} \
	   END {if (!n) exit 1; print "\\hline"; print "\\end{tabular}"; print "% $$^{*}$$: the default point"}' $(ACC_TABLE) > $$tmp; \
	mv -f $$tmp $@
