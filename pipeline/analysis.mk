# Analysis rules: run checkpoints -> results tables -> figures, tables and the gallery
# (docs/analysis.md, "Make rules"). Included by the top-level Makefile after
# runs/$(PROFILE)/cases.mk, which defines CASES, CASES_BEND, SWEEPS, SWEEP_<s>, GROUPS_<s>,
# SWEEP_<s>_<group> and ROLE_<role>. Needs PROFILE, RUNS, RESULTS, FIGS, TABLES, BIN, LAUNCH and
# ANALYZE. Results tables are flat files under $(RESULTS)/; per-case ones carry the case name.
# Every recipe writes to a temporary name and renames (granbeam-analyze does so itself).

# --- choices with defaults (override on the command line or in the top-level Makefile) ---
GNUPLOT ?= gnuplot
# Extra prerequisites of every results table (e.g. $(BIN)/granbeam-analyze to redo the analyses
# when the analyser changes); empty by default so that a rebuilt binary does not redo them.
ANALYSIS_DEPS ?=
# The analyser, an order-only prerequisite of every results table (built first when missing).
ANALYZE_BIN ?= $(BIN)/granbeam-analyze
# Strain between the two frames compared by D2min and the displacement field: the paper's 2.5 s at
# its rod speed of 0.2 mm/s on its beam, 0.5 mm x 108 h / (23 L^2) = 5.87e-4 (docs/physics.md);
# granbeam-analyze takes the whole number of frames nearest it and notes the increment used.
STRAIN_INCREMENT ?= 5.8696e-4
# Width of the sigma windows of the D_min analyses (docs/physics.md).
SIGMA_WINDOW ?= 25e3
# Stresses of the low- and high-strain snapshots (paper: fig:coarseGrainedDisplacement,
# fig:d2MinSnapshot), Pa.
SIGMA_LOW ?= 15e3
SIGMA_HIGH ?= 100e3
# Stress window of d2min_vs_height_friction (paper fig:d2MinHeightStressMu: 175-200 kPa, window 7
# of 25 kPa); the figure takes the
# highest window every case reaches when a case does not reach this one.
FRICTION_WINDOW ?= 7
# Cases of the force-per-contact and D_min-versus-friction figures: protocol B at the largest
# E_p (paper: E_p = 100 MPa); falls back to the reference case.
FORCE_GROUP ?= E100
FORCE_CASES ?= $(or $(SWEEP_B_$(FORCE_GROUP)),$(ROLE_reference))
# Groups (first-axis labels) of the D_min-and-phi-versus-stress figure (paper: E_p = 10, 100 MPa).
DPHI_GROUPS ?= $(or $(filter E10 E100,$(GROUPS_A)),$(firstword $(GROUPS_A)) $(lastword $(GROUPS_A)))
# Protocol sweeps (heatmaps, fits) and the preparation sweeps (coordination), with the config key
# of each preparation sweep's varied quantity.
PROTOCOLS ?= $(filter A B,$(SWEEPS))
PREP_SWEEPS ?= $(filter phi_init dp,$(SWEEPS))
# mu_init group of the pair-correlation panels (variable phi_init; variable dp).
PAIR_GROUP ?= $(or $(filter mui0.3,$(GROUPS_phi_init)),$(lastword $(GROUPS_phi_init)))
PAIR_CASES_phi_init ?= $(SWEEP_phi_init_$(PAIR_GROUP))
PAIR_CASES_dp ?= $(SWEEP_dp_$(PAIR_GROUP))
COORD_KEY_phi_init ?= grains.phi_init
COORD_KEY_dp ?= jam.dp_target
FIGURE_STYLE := figures/style.gp figures/terminal.gp figures/viridis.pal

FIGURE_NAMES := packing_coordination pair_correlation stress_strain_example heatmap_protocol_A \
  heatmap_protocol_B stiffness_strength_vs_friction force_per_contact displacement_field \
  d2min_snapshots d2min_autocorrelation d2min_vs_local_volume_fraction d2min_vs_height_stress \
  d2min_vs_height_friction d2min_and_phi_vs_stress
TABLE_NAMES := strength_fit_parameters table_I_comparison strength_per_run_vs_paper beam_properties
# What the archived cases alone rebuild (make FROM_ARCHIVE=1 archive-tables, and its gallery page
# make FROM_ARCHIVE=1 publish-gallery): the strength and comparison tables, the heatmaps,
# stiffness and strength versus friction, the stress-strain example (without the cyclic inset);
# of them, those that hold an archived case. The other outputs need the run files' frames.
ARCHIVE_FIGURES := heatmap_protocol_A heatmap_protocol_B stiffness_strength_vs_friction stress_strain_example
ARCHIVE_TABLES := strength_fit_parameters table_I_comparison strength_per_run_vs_paper
ifeq ($(FROM_ARCHIVE),1)
FIGURE_NAMES := $(filter $(ARCHIVE_FIGURES),$(FIGURE_NAMES))
TABLE_NAMES := $(filter $(ARCHIVE_TABLES),$(TABLE_NAMES))
endif
GALLERY = $(FIGS)/index.html

# The cases each figure and table holds: the captions of a partial sweep (make ONLY=<filter>,
# pipeline/only.mk, which narrows the case lists these read and drops an output holding none).
HELD_packing_coordination = $(foreach s,$(PREP_SWEEPS),$(SWEEP_$(s)))
HELD_pair_correlation = $(or $(strip $(PAIR_CASES_phi_init) $(PAIR_CASES_dp)),$(ROLE_reference))
HELD_stress_strain_example = $(ROLE_reference) $(ROLE_cyclic)
HELD_heatmap_protocol_A = $(SWEEP_A)
HELD_heatmap_protocol_B = $(SWEEP_B)
HELD_stiffness_strength_vs_friction = $(foreach p,$(PROTOCOLS),$(foreach g,$(GROUPS_$(p)),$(SWEEP_$(p)_$(g))))
HELD_force_per_contact = $(FORCE_CASES)
HELD_displacement_field = $(ROLE_reference)
HELD_d2min_snapshots = $(ROLE_reference)
HELD_d2min_autocorrelation = $(ROLE_reference)
HELD_d2min_vs_local_volume_fraction = $(ROLE_reference)
HELD_d2min_vs_height_stress = $(ROLE_reference)
HELD_d2min_vs_height_friction = $(FORCE_CASES)
HELD_d2min_and_phi_vs_stress = $(foreach g,$(DPHI_GROUPS),$(foreach p,$(PROTOCOLS),$(SWEEP_$(p)_$(g))))
HELD_strength_fit_parameters = $(HELD_stiffness_strength_vs_friction)
HELD_table_I_comparison = $(HELD_stiffness_strength_vs_friction)
HELD_strength_per_run_vs_paper = $(HELD_stiffness_strength_vs_friction)
HELD_beam_properties = $(CASES)
include pipeline/only.mk

REF := $(ROLE_reference)
CYCLIC := $(ROLE_cyclic)
# Run file of a case: bending.h5 where it has a bending stage, else jammed.h5.
run_file = $(if $(filter $(1),$(CASES_BEND)),$(RUNS)/$(1)/bending.h5,$(RUNS)/$(1)/jammed.h5)
ALL_RUN_FILES := $(foreach c,$(CASES),$(RUNS)/$(c)/packing.h5 $(RUNS)/$(c)/jammed.h5) \
  $(foreach c,$(CASES_BEND),$(RUNS)/$(c)/bending.h5)

# --- results tables -----------------------------------------------------------------------------
ifeq ($(FROM_ARCHIVE),1)
$(RESULTS)/stress_strain_example.dat $(RESULTS)/stress_strain_example_summary.dat &: \
    $(ARCHIVE_DIR)/$(REF)/stress_strain.dat $(ARCHIVE_DIR)/$(REF)/stress_strain_summary.dat
	mkdir -p $(RESULTS) && cp $(ARCHIVE_DIR)/$(REF)/stress_strain.dat $(RESULTS)/stress_strain_example.dat && \
	  cp $(ARCHIVE_DIR)/$(REF)/stress_strain_summary.dat $(RESULTS)/stress_strain_example_summary.dat
else
$(RESULTS)/stress_strain_example.dat $(RESULTS)/stress_strain_example_summary.dat &: \
    $(RUNS)/$(REF)/bending.h5 $(ANALYSIS_DEPS) | $(ANALYZE_BIN)
	$(ANALYZE) stress-strain --in $< --out $(RESULTS)/stress_strain_example.dat \
	  --summary $(RESULTS)/stress_strain_example_summary.dat
endif

$(RESULTS)/stress_strain_cyclic.dat: $(RUNS)/$(CYCLIC)/bending.h5 $(ANALYSIS_DEPS) | $(ANALYZE_BIN)
	$(ANALYZE) stress-strain --in $< --out $@

$(RESULTS)/pair_correlation.dat: $(RUNS)/$(REF)/jammed.h5 $(ANALYSIS_DEPS) | $(ANALYZE_BIN)
	$(ANALYZE) pair-correlation --in $< --out $@
$(RESULTS)/pair_correlation_%.dat: $(RUNS)/%/jammed.h5 $(ANALYSIS_DEPS) | $(ANALYZE_BIN)
	$(ANALYZE) pair-correlation --in $< --out $@

$(RESULTS)/displacement_low.dat: $(RUNS)/$(REF)/bending.h5 $(ANALYSIS_DEPS) | $(ANALYZE_BIN)
	$(ANALYZE) displacement --in $< --out $@ --at-sigma $(SIGMA_LOW) --strain-increment $(STRAIN_INCREMENT)
$(RESULTS)/displacement_high.dat: $(RUNS)/$(REF)/bending.h5 $(ANALYSIS_DEPS) | $(ANALYZE_BIN)
	$(ANALYZE) displacement --in $< --out $@ --at-sigma $(SIGMA_HIGH) --strain-increment $(STRAIN_INCREMENT)
$(RESULTS)/d2min_low.dat: $(RUNS)/$(REF)/bending.h5 $(ANALYSIS_DEPS) | $(ANALYZE_BIN)
	$(ANALYZE) d2min --in $< --out $@ --at-sigma $(SIGMA_LOW) --strain-increment $(STRAIN_INCREMENT)
$(RESULTS)/d2min_high.dat: $(RUNS)/$(REF)/bending.h5 $(ANALYSIS_DEPS) | $(ANALYZE_BIN)
	$(ANALYZE) d2min --in $< --out $@ --at-sigma $(SIGMA_HIGH) --strain-increment $(STRAIN_INCREMENT)

# Per bending case (pattern rules with several targets are made by one recipe run).
$(RESULTS)/force_per_contact_%.dat: $(RUNS)/%/bending.h5 $(ANALYSIS_DEPS) | $(ANALYZE_BIN)
	$(ANALYZE) force-per-contact --in $< --out $@
$(RESULTS)/d2min_mean_%.dat $(RESULTS)/d2min_height_%.dat $(RESULTS)/d2min_autocorrelation_%.dat \
    $(RESULTS)/d2min_local_phi_%.dat: $(RUNS)/%/bending.h5 $(ANALYSIS_DEPS) | $(ANALYZE_BIN)
	$(ANALYZE) d2min-windows --in $< --strain-increment $(STRAIN_INCREMENT) --window $(SIGMA_WINDOW) \
	  --mean $(RESULTS)/d2min_mean_$*.dat --height $(RESULTS)/d2min_height_$*.dat \
	  --autocorrelation $(RESULTS)/d2min_autocorrelation_$*.dat \
	  --local-phi $(RESULTS)/d2min_local_phi_$*.dat

# Per protocol sweep: E_b, Y_b, phi_bend, z of its cases (heatmaps, findings); per sweep group the
# Y_b(mu_p) fit (label = protocol). From the archive (FROM_ARCHIVE=1): the same from the archived
# cases' rows.
ifeq ($(FROM_ARCHIVE),1)
archived_rows = $(foreach c,$(1),$(ARCHIVE_DIR)/$(c)/beam_properties.dat)
define protocol_rule
$(RESULTS)/beam_properties_$(1).dat: $(call archived_rows,$(SWEEP_$(1))) pipeline/archive_table.sh $(ONLY_DEP)
	sh pipeline/archive_table.sh $$@ $(call archived_rows,$(SWEEP_$(1)))
endef
define friction_rule
$(RESULTS)/friction_fit_$(1)_$(2).dat $(RESULTS)/friction_fit_$(1)_$(2)_curve.dat &: \
    $(call archived_rows,$(SWEEP_$(1)_$(2))) $(ONLY_DEP) | $(ANALYZE_BIN)
	$$(ANALYZE) friction-fit --label $(1) --in $(call archived_rows,$(SWEEP_$(1)_$(2))) \
	  --out $(RESULTS)/friction_fit_$(1)_$(2).dat --curve $(RESULTS)/friction_fit_$(1)_$(2)_curve.dat
endef
else
define protocol_rule
$(RESULTS)/beam_properties_$(1).dat: $(foreach c,$(SWEEP_$(1)),$(RUNS)/$(c)/bending.h5) $(ANALYSIS_DEPS) $(ONLY_DEP) | $(ANALYZE_BIN)
	$$(ANALYZE) beam-properties --in $(foreach c,$(SWEEP_$(1)),$(RUNS)/$(c)/bending.h5) --out $$@
endef
define friction_rule
$(RESULTS)/friction_fit_$(1)_$(2).dat $(RESULTS)/friction_fit_$(1)_$(2)_curve.dat &: \
    $(foreach c,$(SWEEP_$(1)_$(2)),$(RUNS)/$(c)/bending.h5) $(ANALYSIS_DEPS) $(ONLY_DEP) | $(ANALYZE_BIN)
	$$(ANALYZE) friction-fit --label $(1) --in $(foreach c,$(SWEEP_$(1)_$(2)),$(RUNS)/$(c)/bending.h5) \
	  --out $(RESULTS)/friction_fit_$(1)_$(2).dat --curve $(RESULTS)/friction_fit_$(1)_$(2)_curve.dat
endef
endif
$(foreach p,$(PROTOCOLS),$(eval $(call protocol_rule,$(p)))\
  $(foreach g,$(GROUPS_$(p)),$(eval $(call friction_rule,$(p),$(g)))))
# A partial sweep's heatmap: every case of the protocol sweep, NaN where the filter left it out.
ifneq ($(ONLY_ON),)
$(RESULTS)/heatmap_cells_%.dat: $(RESULTS)/beam_properties_%.dat pipeline/only.sh $(ONLY_DEP)
	pipeline/only.sh cells $(CASES_MK) $< '$(ONLY_NOTE_heatmap_protocol_$*)' $@ $(ONLY_FULL_SWEEP_$*)
endif

# Per preparation sweep group (one mu_init each): z of the jammed packings versus the varied key.
define coordination_rule
$(RESULTS)/coordination_$(1)_$(2).dat: $(foreach c,$(SWEEP_$(1)_$(2)),$(RUNS)/$(c)/jammed.h5) $(ANALYSIS_DEPS) $(ONLY_DEP) | $(ANALYZE_BIN)
	$$(ANALYZE) coordination --key $(COORD_KEY_$(1)) --key grains.mu_init \
	  --in $(foreach c,$(SWEEP_$(1)_$(2)),$(RUNS)/$(c)/jammed.h5) --out $$@
endef
$(foreach s,$(PREP_SWEEPS),$(foreach g,$(GROUPS_$(s)),$(eval $(call coordination_rule,$(s),$(g)))))

ifeq ($(FROM_ARCHIVE),1)
# The archived cases' provenance, each shared run file once (pipeline/archive_provenance.sh).
ARCHIVE_PROVENANCE = $(foreach c,$(filter $(ARCHIVED),$(CASES_BEND)),$(ARCHIVE_DIR)/$(c)/provenance.dat)
$(RESULTS)/provenance.dat: $(ARCHIVE_PROVENANCE) pipeline/archive_provenance.sh $(ONLY_DEP)
	mkdir -p $(@D) && sh pipeline/archive_provenance.sh $@ $(ARCHIVE_PROVENANCE)
else
$(RESULTS)/provenance.dat: $(ALL_RUN_FILES) $(ANALYSIS_DEPS) $(ONLY_DEP) | $(ANALYZE_BIN)
	$(ANALYZE) provenance --in $(ALL_RUN_FILES) --out $@
endif

# --- figures: the tables each reads ------------------------------------------------------------
FIG_INPUTS_packing_coordination = $(foreach s,$(PREP_SWEEPS),$(foreach g,$(GROUPS_$(s)),$(RESULTS)/coordination_$(s)_$(g).dat))
FIG_INPUTS_pair_correlation = $(if $(PAIR_CASES_phi_init)$(PAIR_CASES_dp),\
  $(foreach c,$(PAIR_CASES_phi_init) $(PAIR_CASES_dp),$(RESULTS)/pair_correlation_$(c).dat),\
  $(RESULTS)/pair_correlation.dat)
FIG_INPUTS_stress_strain_example = $(RESULTS)/stress_strain_example.dat \
  $(RESULTS)/stress_strain_example_summary.dat $(if $(CYCLIC),$(RESULTS)/stress_strain_cyclic.dat)
FIG_INPUTS_heatmap_protocol_A = $(RESULTS)/$(if $(ONLY_ON),heatmap_cells,beam_properties)_A.dat
FIG_INPUTS_heatmap_protocol_B = $(RESULTS)/$(if $(ONLY_ON),heatmap_cells,beam_properties)_B.dat
FIG_INPUTS_stiffness_strength_vs_friction = $(foreach p,$(PROTOCOLS),$(foreach g,$(GROUPS_$(p)),\
  $(RESULTS)/friction_fit_$(p)_$(g).dat $(RESULTS)/friction_fit_$(p)_$(g)_curve.dat))
FIG_INPUTS_force_per_contact = $(foreach c,$(FORCE_CASES),$(RESULTS)/force_per_contact_$(c).dat)
FIG_INPUTS_displacement_field = $(RESULTS)/displacement_low.dat $(RESULTS)/displacement_high.dat
FIG_INPUTS_d2min_snapshots = $(RESULTS)/d2min_low.dat $(RESULTS)/d2min_high.dat
FIG_INPUTS_d2min_autocorrelation = $(RESULTS)/d2min_autocorrelation_$(REF).dat
FIG_INPUTS_d2min_vs_local_volume_fraction = $(RESULTS)/d2min_local_phi_$(REF).dat
FIG_INPUTS_d2min_vs_height_stress = $(RESULTS)/d2min_height_$(REF).dat
FIG_INPUTS_d2min_vs_height_friction = $(foreach c,$(FORCE_CASES),$(RESULTS)/d2min_height_$(c).dat)
FIG_INPUTS_d2min_and_phi_vs_stress = $(foreach g,$(DPHI_GROUPS),$(foreach p,$(PROTOCOLS),\
  $(foreach c,$(SWEEP_$(p)_$(g)),$(RESULTS)/d2min_mean_$(c).dat)))

# Variables handed to every figure script (lists are space-separated strings).
FIG_VARS = PROFILE='$(PROFILE)'; RESULTS='$(RESULTS)'; REF='$(REF)'; \
  FORCE_CASES='$(FORCE_CASES)'; DPHI_GROUPS='$(DPHI_GROUPS)'; FRICTION_WINDOW=$(FRICTION_WINDOW); \
  PREP_SWEEPS='$(PREP_SWEEPS)'; PAIR_CASES_phi_init='$(PAIR_CASES_phi_init)'; \
  PAIR_CASES_dp='$(PAIR_CASES_dp)'; $(foreach s,$(PREP_SWEEPS) $(PROTOCOLS),GROUPS_$(s)='$(GROUPS_$(s))';) \
  $(foreach p,$(PROTOCOLS),$(foreach g,$(DPHI_GROUPS),SWEEP_$(p)_$(g)='$(SWEEP_$(p)_$(g))';))
# A partial sweep also names every sweep's groups and cases (empty where the filter left none, so
# that no script falls back to the tables a complete make left in $(RESULTS)), the protocols, the
# cyclic run (empty: no inset), the heatmaps' cells and each figure's note (figures/terminal.gp
# prints it in a corner).
ONLY_FIG_VARS = PROTOCOLS='$(PROTOCOLS)'; CYCLIC='$(CYCLIC)'; $(foreach s,$(ONLY_FULL_SWEEPS),GROUPS_$(s)='$(GROUPS_$(s))';) \
  $(foreach p,A B,$(foreach g,$(DPHI_GROUPS),SWEEP_$(p)_$(g)='$(SWEEP_$(p)_$(g))';)) \
  $(if $(filter heatmap_protocol_%,$(1)),CELLS='$(FIG_INPUTS_$(1))';) ONLY_NOTE='$(ONLY_NOTE_$(1))';

# Scripts a figure's script loads besides the style (a change to them redraws it).
FIG_SCRIPTS_heatmap_protocol_A = figures/heatmap.gp
FIG_SCRIPTS_heatmap_protocol_B = figures/heatmap.gp
# gnuplot writes into a scratch OUTROOT; the png then the pdf are renamed into place.
define figure_rule
$(FIGS)/$(1).pdf $(FIGS)/$(1).png &: figures/$(1).gp $(FIG_SCRIPTS_$(1)) $(FIGURE_STYLE) $(FIG_INPUTS_$(1)) $(ONLY_DEP)
	@rm -rf $(FIGS)/.tmp.$(1)
	$(LAUNCH) $(GNUPLOT) -e "$(FIG_VARS) $(if $(ONLY_ON),$(call ONLY_FIG_VARS,$(1)) )OUTROOT='$(FIGS)/.tmp.$(1)'" figures/$(1).gp
	mv -f $(FIGS)/.tmp.$(1)/$(PROFILE)/$(1).png $(FIGS)/$(1).png
	mv -f $(FIGS)/.tmp.$(1)/$(PROFILE)/$(1).pdf $(FIGS)/$(1).pdf
	@rm -rf $(FIGS)/.tmp.$(1)
endef
$(foreach f,$(FIGURE_NAMES),$(eval $(call figure_rule,$(f))))

# --- tables ---------------------------------------------------------------------------------------
# A partial sweep's table names its filter and cases (a provenance line and a note under it).
only_note_table = $(if $(ONLY_ON),pipeline/only.sh note-table $(TABLES)/$(1).md $(TABLES)/$(1).tex \
  '$(ONLY_NOTE_$(1))' $(HELD_$(1)))
STRENGTH_FITS = $(foreach p,$(PROTOCOLS),$(foreach g,$(GROUPS_$(p)),$(RESULTS)/friction_fit_$(p)_$(g).dat))
$(TABLES)/strength_fit_parameters.md $(TABLES)/strength_fit_parameters.tex &: $(STRENGTH_FITS) $(ANALYSIS_DEPS) $(ONLY_DEP) | $(ANALYZE_BIN)
	$(ANALYZE) strength-table --in $(STRENGTH_FITS) --markdown $(TABLES)/strength_fit_parameters.md \
	  --latex $(TABLES)/strength_fit_parameters.tex
	$(call only_note_table,strength_fit_parameters)

# Ours next to the paper's Table I: the fit parameters, and each run's Y_b against the paper's fit
# at its mu_p (docs/analysis.md, "Comparison with the paper").
PAPER_TABLE := experiments/paper_table_I.dat
$(TABLES)/table_I_comparison.md $(TABLES)/table_I_comparison.tex $(TABLES)/strength_per_run_vs_paper.md $(TABLES)/strength_per_run_vs_paper.tex &: $(STRENGTH_FITS) $(PAPER_TABLE) $(ANALYSIS_DEPS) $(ONLY_DEP) | $(ANALYZE_BIN)
	$(ANALYZE) paper-comparison --in $(STRENGTH_FITS) --paper $(PAPER_TABLE) \
	  --markdown $(TABLES)/table_I_comparison.md --latex $(TABLES)/table_I_comparison.tex \
	  --runs-markdown $(TABLES)/strength_per_run_vs_paper.md --runs-latex $(TABLES)/strength_per_run_vs_paper.tex
	$(call only_note_table,table_I_comparison)
	$(call only_note_table,strength_per_run_vs_paper)

BEAM_FILES = $(foreach c,$(CASES),$(call run_file,$(c)))
$(TABLES)/beam_properties.md $(TABLES)/beam_properties.tex &: $(BEAM_FILES) $(ANALYSIS_DEPS) $(ONLY_DEP) | $(ANALYZE_BIN)
	$(ANALYZE) beam-properties --in $(BEAM_FILES) --markdown $(TABLES)/beam_properties.md \
	  --latex $(TABLES)/beam_properties.tex
	$(call only_note_table,beam_properties)

# --- gallery, findings, phony targets -----------------------------------------------------------
FIGURE_FILES = $(foreach f,$(FIGURE_NAMES),$(FIGS)/$(f).pdf $(FIGS)/$(f).png)
TABLE_FILES = $(foreach t,$(TABLE_NAMES),$(TABLES)/$(t).md $(TABLES)/$(t).tex)
$(GALLERY): pipeline/gallery/gallery.sh $(FIGURE_FILES) $(TABLE_FILES) $(RESULTS)/provenance.dat $(ONLY_DEP)
	sh pipeline/gallery/gallery.sh --profile '$(PROFILE)' --figs $(FIGS) --tables $(TABLES) \
	  --provenance $(RESULTS)/provenance.dat --cases '$(CASES)' --figures '$(FIGURE_NAMES)' \
	  --table-names '$(TABLE_NAMES)' $(if $(ONLY_ON),--held $(ONLY_STAMP) )$(if $(filter 1,$(FROM_ARCHIVE)),--archive $(ARCHIVE_DIR) )--out $@

FINDINGS_INPUTS = $(foreach p,$(PROTOCOLS),$(RESULTS)/beam_properties_$(p).dat) \
  $(if $(filter 1,$(FROM_ARCHIVE)),,$(FIG_INPUTS_packing_coordination)) $(STRENGTH_FITS) \
  $(if $(filter 1,$(FROM_ARCHIVE)),,$(FIG_INPUTS_displacement_field))
# The archive's outputs (ARCHIVE_FIGURES, ARCHIVE_TABLES above).
.PHONY: archive-tables
archive-tables: $(if $(filter 1,$(FROM_ARCHIVE)),,archive-tables-needs-FROM_ARCHIVE) \
  $(foreach f,$(filter $(ARCHIVE_FIGURES),$(FIGURE_NAMES)),$(FIGS)/$(f).pdf $(FIGS)/$(f).png) \
  $(foreach t,$(filter $(ARCHIVE_TABLES),$(TABLE_NAMES)),$(TABLES)/$(t).md $(TABLES)/$(t).tex)
archive-tables-needs-FROM_ARCHIVE:
	@echo "make archive-tables: run it as make PROFILE=$(PROFILE) FROM_ARCHIVE=1 archive-tables" >&2; exit 2
.PHONY: figures tables gallery check-findings clean-figures
figures: $(FIGURE_FILES) $(GALLERY)
tables: $(TABLE_FILES)
gallery: $(GALLERY)
# A partial sweep's findings read only its own tables (linked into a scratch folder: tables a
# complete make left in $(RESULTS) are not looked at).
check-findings: $(FINDINGS_INPUTS)
	$(if $(ONLY_ON),@echo 'check-findings: $(ONLY_SUMMARY)'; d=$$(mktemp -d) && trap 'rm -rf "$$d"' EXIT && \
	  ln -s $(abspath $^) "$$d"/ && PARTIAL=1 sh pipeline/gallery/check_findings.sh "$$d",sh pipeline/gallery/check_findings.sh $(RESULTS))
clean-figures:
	rm -rf $(RESULTS) $(FIGS) $(TABLES)
