# A partial sweep: make ONLY=<filter> (docs/pipeline.md, "Partial sweeps"). Included by
# pipeline/analysis.mk after runs/$(PROFILE)/cases.mk, its defaults and the HELD_<output> lists
# (the cases each figure and table holds), before any rule. With ONLY set it keeps the cases the
# filter matches (pipeline/only.sh select: terms separated by commas, a term one or more label
# components joined by "_") and the reference case, narrows every case list of cases.mk to them
# (CASES, SWEEP_*, GROUPS_*, ROLE_*, RUN_FILES_*, LINKED_FILES; OWNED_FILES_* to the stage
# outputs they need, shared ones of other cases included), drops the figures and tables that
# hold no kept case, and writes $(ONLY_STAMP): which cases every output holds. Every output that
# depends on the set of cases depends on that file, which is rewritten only when the filter or the
# cases change, so that a partial and a complete make never take each other's outputs as done.
# Without ONLY nothing changes, except that an $(ONLY_STAMP) left by a partial make is rewritten
# once (outputs made under a filter are made again).

comma := ,
empty :=
space := $(empty) $(empty)
define ONLY_NL


endef
ONLY_STAMP := $(RESULTS)/only_cases.txt
ONLY_FILTER := $(strip $(ONLY))
ONLY_ON :=
ifneq ($(ONLY_FILTER),)
# Skipped in a pass that read no cases.mk yet or one older than its sources: make remakes it and
# reads it again before it runs anything.
# Stale by the files the Makefile remakes cases.mk from (CASES_MK_SOURCES: a make that only reads
# the DAG, status or cost, does not remake it for a newer sweep binary).
ONLY_STALE := $(if $(CASES),$(shell find $(CASES_MK_SOURCES) -newer $(CASES_MK) 2>/dev/null | head -n 1),no cases.mk)
ifeq ($(ONLY_STALE),)
ONLY_ON := 1
$(eval $(subst @@,$(ONLY_NL),$(shell pipeline/only.sh select $(CASES_MK) $(PROFILE) '$(subst ',?,$(ONLY_FILTER))' $(ROLE_reference))))
ifeq ($(ONLY_CASES),)
$(error ONLY=$(ONLY_FILTER): pipeline/only.sh select gave no cases)
endif

# The complete profile: counts in the notes, every sweep's cells of the heatmaps.
ONLY_FULL_CASES := $(CASES)
ONLY_FULL_SWEEPS := $(SWEEPS)
$(foreach s,$(SWEEPS),$(eval ONLY_FULL_SWEEP_$(s) := $(SWEEP_$(s))))
ONLY_FULL_DPHI_GROUPS := $(DPHI_GROUPS)
ONLY_OUTPUTS := $(FIGURE_NAMES) $(TABLE_NAMES)
$(foreach n,$(ONLY_OUTPUTS),$(eval ONLY_FULL_HELD_$(n) := $(strip $(HELD_$(n)))))

# Narrowed to the kept cases.
CASES := $(filter $(ONLY_CASES),$(CASES))
CASES_BEND := $(filter $(ONLY_CASES),$(CASES_BEND))
$(foreach s,$(SWEEPS),\
  $(foreach g,$(GROUPS_$(s)),$(eval SWEEP_$(s)_$(g) := $(filter $(ONLY_CASES),$(SWEEP_$(s)_$(g)))))\
  $(eval GROUPS_$(s) := $(foreach g,$(GROUPS_$(s)),$(if $(SWEEP_$(s)_$(g)),$(g))))\
  $(eval SWEEP_$(s) := $(filter $(ONLY_CASES),$(SWEEP_$(s)))))
SWEEPS := $(foreach s,$(SWEEPS),$(if $(SWEEP_$(s)),$(s)))
$(foreach r,$(filter ROLE_%,$(.VARIABLES)),$(eval $(r) := $(filter $(ONLY_CASES),$($(r)))))
ONLY_DIRS := $(foreach c,$(ONLY_CASES),$(RUNS)/$(c)/%)
$(foreach s,prepare jam bend,$(eval RUN_FILES_$(s) := $(filter $(ONLY_DIRS),$(RUN_FILES_$(s))))\
  $(eval OWNED_FILES_$(s) := $(filter $(ONLY_NEEDED),$(OWNED_FILES_$(s)))))
LINKED_FILES := $(filter $(ONLY_DIRS),$(LINKED_FILES))
RUN_FILES := $(RUN_FILES_prepare) $(RUN_FILES_jam) $(RUN_FILES_bend)
# The D_min-and-phi figure's groups: those of a complete make that still hold a case of either
# protocol (its default looks at protocol A's groups only, which the reference case alone may fill).
ifeq ($(origin DPHI_GROUPS),file)
DPHI_GROUPS := $(strip $(foreach g,$(ONLY_FULL_DPHI_GROUPS),$(if $(strip $(foreach p,$(PROTOCOLS),$(SWEEP_$(p)_$(g)))),$(g))))
endif
# The pair-correlation figure's mu_init group: mui0.3 where either packing study still has it, else
# the last group left (its default looks at the phi_init study's groups only).
ifeq ($(origin PAIR_GROUP),file)
PAIR_GROUP := $(or $(firstword $(filter mui0.3,$(GROUPS_phi_init) $(GROUPS_dp))),$(lastword $(GROUPS_phi_init)),$(lastword $(GROUPS_dp)))
endif

# Outputs that hold no kept case are not made; the others say which cases they hold.
ONLY_SKIPPED := $(foreach n,$(ONLY_OUTPUTS),$(if $(strip $(HELD_$(n))),,$(n)))
FIGURE_NAMES := $(filter-out $(ONLY_SKIPPED),$(FIGURE_NAMES))
TABLE_NAMES := $(filter-out $(ONLY_SKIPPED),$(TABLE_NAMES))
ONLY_REF_NOTE := $(if $(filter $(ROLE_reference),$(ONLY_MATCHED)),,; the reference case $(ROLE_reference) is kept for its figures)
ONLY_SUMMARY := ONLY=$(ONLY_FILTER): $(words $(CASES)) of $(words $(ONLY_FULL_CASES)) cases$(ONLY_REF_NOTE)
$(foreach n,$(ONLY_OUTPUTS),$(eval ONLY_NOTE_$(n) := cases: ONLY=$(ONLY_FILTER)$(comma) $(words $(HELD_$(n))) of $(words $(ONLY_FULL_HELD_$(n)))))
# The stamp's lines ("|" separates them): the summary, then per output its note and cases, or why
# it is not made.
ONLY_STAMP_TEXT := $(subst $(space)|,|,$(strip summary $(ONLY_SUMMARY)|cases $(CASES)\
  $(foreach n,$(filter-out $(ONLY_SKIPPED),$(ONLY_OUTPUTS)),|held $(n) $(ONLY_NOTE_$(n)): $(strip $(HELD_$(n))))\
  $(foreach n,$(ONLY_SKIPPED),|skipped $(n) ONLY=$(ONLY_FILTER) keeps none of its $(words $(ONLY_FULL_HELD_$(n))) cases)))
endif
else
# A complete make after a partial one: the stamp says so once, and what a filter made is remade.
ONLY_STAMP_TEXT := $(if $(wildcard $(ONLY_STAMP)),summary all $(words $(CASES)) cases)
endif

# A file, only when ONLY is set or a partial make left one; its rule runs only when its content
# would change (decided here, so that make -n and make -q are exact).
ONLY_DEP := $(if $(ONLY_STAMP_TEXT),$(ONLY_STAMP))
ifneq ($(ONLY_DEP),)
ifneq ($(file <$(ONLY_STAMP)),$(subst |,$(ONLY_NL),$(ONLY_STAMP_TEXT)))
$(ONLY_STAMP): only-stamp-force
endif
$(ONLY_STAMP):
	@mkdir -p $(@D)
	printf '%s\n' '$(subst |,' ',$(ONLY_STAMP_TEXT))' > $@.tmp && mv -f $@.tmp $@
endif
.PHONY: only-stamp-force
