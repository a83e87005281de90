# granbeam: build, test and the experiment DAG (docs/pipeline.md).
#   make                    every figure and table of the default profile (quick)
#   make PROFILE=smoke      the same DAG in minutes (CI); PROFILE=paper: the paper's full scale
#   make ONLY=E100,E5       a partial sweep: the cases with those label components (and the
#                           reference case), their shared stages, and every figure and table of
#                           them; also with -n, status and cost (docs/pipeline.md, "Partial sweeps")
#   make test               the test suite (make test-paraview: the sidecars in ParaView;
#                           make test-browser, make check-gallery: the galleries in Chromium)
#   make -n / make -q       the plan / whether everything is up to date
#   make status / cost      done and pending stages / wall and CPU time of every stage and figure
#   make runs/<profile>/<case>/bending.h5    one stage (and what it needs)
#   make render CASE=<case> FRAME=<n>        one frame of a bend rendered by ParaView
#   make LAUNCH="srun --exclusive -n1 -c1"   every simulation and analysis as a SLURM step
SHELL := /bin/bash
.DELETE_ON_ERROR:
.SUFFIXES:
MAKEFLAGS += --no-builtin-rules

BUILD_DIR ?= build
BUILD_TYPE ?= Release
# -march of the build (CMake GRANBEAM_ARCH): auto = x86-64-v4 (AVX-512) where this machine has it,
# else x86-64-v3 (AVX2). For binaries that must run on other machines: ARCH=x86-64-v3.
ARCH ?= auto
JOBS ?= $(shell nproc)
BIN := $(BUILD_DIR)/bin

# Debian 12 packages the project needs (build, tests, figures; h5py, numpy and matplotlib for
# /usr/bin/python3: analysis/python/ and ctest -L python).
DEB_PACKAGES := g++ cmake make pkg-config libeigen3-dev libhdf5-dev hdf5-tools libtomlplusplus-dev \
  libfmt-dev libspdlog-dev libgtest-dev libgmock-dev libcli11-dev voro++-dev libomp-dev gnuplot-nox \
  time python3-h5py python3-numpy python3-matplotlib

# --- the profile and its folders -------------------------------------------------------------
# A goal under runs/<p>/, results/<p>/, tables/<p>/ or figures/out/<p>/ selects profile <p>.
goal_profile = $(firstword $(foreach g,$(MAKECMDGOALS),$(if $(filter runs/% results/% tables/%,$(g)),$(word 2,$(subst /, ,$(g))),$(if $(filter figures/out/%,$(g)),$(word 3,$(subst /, ,$(g)))))))
PROFILE ?= $(or $(goal_profile),quick)
# The profile's folder (another folder than experiments/<profile> only for tests of the DAG), the
# root of its runs (another root keeps logs beside the runs: test-slurm's second run folder).
PROFILE_DIR ?= experiments/$(PROFILE)
RUNS_ROOT ?= runs
RUNS := $(RUNS_ROOT)/$(PROFILE)
RESULTS := results/$(PROFILE)
FIGS := figures/out/$(PROFILE)
TABLES := tables/$(PROFILE)
LOGS := $(if $(filter runs,$(RUNS_ROOT)),logs,$(RUNS_ROOT)/logs)/$(PROFILE)
# The small results of finished cases, committed as each completes (make archive-cases).
ARCHIVE_DIR := docs/gallery/$(PROFILE)/cases
# make FROM_ARCHIVE=1 archive-tables: what can be rebuilt from the archived cases alone (no run
# file needed: docs/pipeline.md, "Archived cases"), into folders of its own; a partial sweep of
# the archived cases (ONLY is set to them).
ifeq ($(FROM_ARCHIVE),1)
ifneq ($(strip $(ONLY)),)
$(error FROM_ARCHIVE=1 takes the archived cases; ONLY=$(ONLY) is not for it)
endif
ARCHIVED := $(patsubst $(ARCHIVE_DIR)/%/beam_properties.dat,%,$(wildcard $(ARCHIVE_DIR)/*/beam_properties.dat))
ifeq ($(ARCHIVED),)
$(error FROM_ARCHIVE=1: no archived case in $(ARCHIVE_DIR) (make PROFILE=$(PROFILE) archive-cases))
endif
archive_comma := ,
archive_space := $(subst ,, )
ONLY := $(subst $(archive_space),$(archive_comma),$(strip $(ARCHIVED)))
RESULTS := $(RESULTS)/from_archive
FIGS := $(FIGS)/from_archive
TABLES := $(TABLES)/from_archive
endif
# Prefix of every simulation and analysis command (empty: run here). On SLURM, inside one
# allocation: LAUNCH="srun --exclusive -n1 -c1"; from a login node, one job per recipe:
# LAUNCH="srun -n1 -c1 --time=... --signal=USR1@120" (docs/pipeline.md, pipeline/slurm/).
LAUNCH ?=
# OpenMP threads per simulation (results are bit-identical for any count). With make -jN keep 1.
THREADS ?= 1
ANALYZE = $(LAUNCH) $(BIN)/granbeam-analyze

.PHONY: all deps build test test-unit test-validation test-slurm bench bench-deps bench-effects \
  bench-beam clean format runs packings jams bends status cost deps-slurm check-dag accuracy \
  publish-gallery archive-cases archives archive-tables deps-viz test-paraview test-browser check-gallery render
# The default goal; its prerequisites (every run, figure, table and the gallery) follow the
# included fragments below.
all:

# --- Debian packages, configure, build ---------------------------------------------------------
# Idempotent: asks apt only for packages dpkg does not already report as installed
# (pipeline/apt_install.sh, shared by deps-viz, deps-slurm and bench-deps).
deps:
	@sh pipeline/apt_install.sh deps $(DEB_PACKAGES)

# Configuring needs the packages: a fresh machine gets them from here (make deps is idempotent).
$(BUILD_DIR)/CMakeCache.txt: CMakeLists.txt
	@$(MAKE) --no-print-directory deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) -DGRANBEAM_ARCH=$(ARCH)
	@touch $@

build: deps $(BUILD_DIR)/CMakeCache.txt
	cmake --build $(BUILD_DIR) -j $(JOBS)

# The executables the pipeline runs, rebuilt when a source is newer (touched after the build, so
# that a build that changes nothing leaves make with nothing to do). Simulations depend on them
# order-only: a code change does not rerun finished simulations (their provenance records the
# version); delete an output to recompute it.
PIPELINE_EXES := granbeam-prepare granbeam-jam granbeam-bend granbeam-analyze granbeam-inspect \
  granbeam-sweep granbeam-run
PIPELINE_BINARIES := $(addprefix $(BIN)/,$(PIPELINE_EXES))
CODE := CMakeLists.txt $(shell find sim analysis pipeline/sweep -name '*.cpp' -o -name '*.hpp' 2>/dev/null)
$(PIPELINE_BINARIES) &: $(CODE) | $(BUILD_DIR)/CMakeCache.txt
	cmake --build $(BUILD_DIR) -j $(JOBS) --target $(PIPELINE_EXES)
	@touch $(PIPELINE_BINARIES)
STAGE_BIN_prepare := $(BIN)/granbeam-prepare
STAGE_BIN_jam := $(BIN)/granbeam-jam
STAGE_BIN_bend := $(BIN)/granbeam-bend

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) $(CTEST_ARGS)

test-unit: build
	cd $(BUILD_DIR) && ctest --output-on-failure -L unit

test-validation: build
	cd $(BUILD_DIR) && ctest --output-on-failure -L validation

# ParaView (pvpython) and h5py for the sidecar test (ctest -L paraview), Chromium for the gallery
# in a browser (ctest -L browser, make check-gallery). Idempotent like make deps.
# mpi-default-bin is only a Recommends of paraview, but its pvpython is an MPI program: install it
# explicitly since apt here skips recommended packages.
VIZ_PACKAGES := paraview python3-paraview mpi-default-bin python3-h5py xvfb chromium
deps-viz:
	@sh pipeline/apt_install.sh deps-viz $(VIZ_PACKAGES)

# The sidecars in ParaView (ctest label paraview). Configures again so that CMake finds pvpython.
test-paraview: deps-viz build
	cmake -S . -B $(BUILD_DIR) >/dev/null
	cd $(BUILD_DIR) && ctest --output-on-failure -L paraview

# The published galleries (docs/gallery/*/index.html) in headless Chromium (ctest label browser):
# every image loads, every link resolves. Configures again so that CMake finds chromium.
test-browser: deps-viz build
	cmake -S . -B $(BUILD_DIR) >/dev/null
	cd $(BUILD_DIR) && ctest --output-on-failure -L browser

# A profile's own gallery (figures/out/<p>/index.html, written by make) in headless Chromium, the
# same checks (chromium: make deps-viz). CI runs it on the smoke profile's.
check-gallery:
	@test -f $(FIGS)/index.html || { echo "make check-gallery: no $(FIGS)/index.html (make PROFILE=$(PROFILE) gallery first)" >&2; exit 2; }
	python3 tests/browser/check_gallery.py $(FIGS)/index.html

# One frame of a bend in ParaView (make deps-viz), from its XDMF sidecar: grains as spheres of
# their radius coloured by speed, the membrane translucent (analysis/python/render_frame.py).
#   make render CASE=A_E100_mu0.3 FRAME=200 [PROFILE=quick]
#     -> figures/out/quick/render_A_E100_mu0.3_200.png (FRAME=-1: the last frame)
# pvpython needs an X display even offscreen: xvfb-run gives it one; -noreset keeps that Xvfb
# from resetting when ParaView closes its first connection and opens the next.
RENDER_X := xvfb-run -a -s "-screen 0 1280x1024x24 -noreset"
render:
	@test -n "$(CASE)" -a -n "$(FRAME)" || { echo "make render: give CASE=<run folder in $(RUNS)/> and FRAME=<frame, from 0; -1: the last>" >&2; exit 2; }
	@mkdir -p $(FIGS)
	$(RENDER_X) pvpython --force-offscreen-rendering analysis/python/render_frame.py \
	  --in $(RUNS)/$(CASE)/bending.h5 --frame $(FRAME) --out $(FIGS)/render_$(CASE)_$(FRAME).png

# --- the experiment DAG ----------------------------------------------------------------------
# experiments/<profile>/{beam,sweep}.toml -> runs/<profile>/cases.mk (cases, resolved stage
# configs named by their hash, one rule per stage output) -> runs -> results -> figures, tables.
NON_PIPELINE_GOALS := deps build test test-unit test-validation test-slurm deps-slurm bench \
  bench-deps bench-effects bench-beam clean format accuracy deps-viz test-paraview test-browser \
  check-gallery render
PIPELINE_GOALS := $(filter-out $(NON_PIPELINE_GOALS),$(or $(MAKECMDGOALS),all))
CASES_MK := $(RUNS)/cases.mk
# make status and make cost read the DAG and the run files only: no build for them. Nor for a dry
# run (make -n): make remakes an included makefile even then, so cases.mk's dependence on a
# sweep binary older than its sources would build every pipeline executable; a dry run plans from
# the existing sweep binary instead (a missing one is still built).
DRY_RUN := $(findstring n,$(firstword -$(MAKEFLAGS)))
DAG_READ_ONLY ?= $(if $(DRY_RUN),1,$(if $(filter-out status cost,$(PIPELINE_GOALS)),,1))
# What cases.mk is remade from: the profile, and the sweep binary unless a read-only make has one
# (see the rule below; pipeline/only.mk judges a partial sweep's staleness by the same list).
CASES_MK_SOURCES = $(wildcard $(PROFILE_DIR)/*.toml) $(if $(and $(DAG_READ_ONLY),$(wildcard $(BIN)/granbeam-sweep)),,$(BIN)/granbeam-sweep)
SWEEP_CMD = $(BIN)/granbeam-sweep --profile $(PROFILE_DIR) --runs $(RUNS) --makefile $(CASES_MK)
ifneq ($(PIPELINE_GOALS),)
ifeq ($(wildcard $(PROFILE_DIR)/sweep.toml),)
$(error PROFILE=$(PROFILE): no $(PROFILE_DIR)/sweep.toml (profiles: $(notdir $(patsubst %/sweep.toml,%,$(wildcard experiments/*/sweep.toml)))))
endif
include $(CASES_MK)
# The accuracy study (docs/accuracy.md) is a profile whose outputs are its own table and figure.
ifeq ($(PROFILE),accuracy)
ifneq ($(strip $(ONLY)),)
$(error ONLY=$(ONLY): the accuracy study has no partial mode (ONLY filters the sweep profiles))
endif
include pipeline/accuracy.mk
else
include pipeline/analysis.mk
endif
endif

# A make that only reads the DAG (make status, make cost and its inner make -pq: DAG_READ_ONLY=1)
# leaves the build alone: make remakes an included makefile even under -q, and a source newer
# than an existing sweep binary would otherwise start a build there.
$(CASES_MK): $(CASES_MK_SOURCES)
	$(SWEEP_CMD)
# A deleted stage config is written again (the sweep rewrites every missing one).
$(RUNS)/configs/%.toml:
	$(SWEEP_CMD)

# $(call run_stage,<stage>,<resolved config>,<input checkpoint or ->,<case>): runs the stage to
# $@ (written through a temporary file and rename by the stage), logs to logs/<profile>/<case>/,
# resumes from the interrupted checkpoint (<output minus .h5>.interrupted.h5) when an earlier run of the same config and input was interrupted.
run_stage = $(LAUNCH) pipeline/run_stage.sh $(STAGE_BIN_$(1)) $(2) $(3) $@ $(LOGS)/$(4)/$(1).log $(THREADS)
# A shared stage output: a relative symbolic link to the case that computes it.
link_stage = @mkdir -p $(@D) && ln -sfn $(1) $@.tmp.$$$$ && mv -Tf $@.tmp.$$$$ $@

runs: $(RUN_FILES)
# One stage for every case: e.g. make PROFILE=paper jams (then bends later, or elsewhere).
packings: $(RUN_FILES_prepare)
jams: $(RUN_FILES_jam)
bends: $(RUN_FILES_bend)
# What a complete make of the profile produces (checked by make check-dag).
EXPECTED_OUTPUTS := $(foreach n,$(FIGURE_NAMES),$(FIGS)/$(n).pdf $(FIGS)/$(n).png) \
  $(foreach n,$(TABLE_NAMES),$(TABLES)/$(n).md $(TABLES)/$(n).tex) $(GALLERY)
all: runs $(EXPECTED_OUTPUTS)

check-dag:
	$(if $(strip $(ONLY)),ONLY="$(ONLY)" )MAKE="$(MAKE)" pipeline/check_dag.sh $(PROFILE)

# The README shows the quick profile's gallery and the accuracy study from committed copies
# (figures/out/ is generated): make publish-gallery, make PROFILE=accuracy publish-gallery.
# make FROM_ARCHIVE=1 publish-gallery: the archived cases' own page, docs/gallery/<p>/archive/,
# with what they alone rebuild (docs/pipeline.md, "Archived cases"); it needs no run file, so it
# can be published on a machine that has none of them.
GALLERY_COPY := docs/gallery/$(PROFILE)$(if $(filter 1,$(FROM_ARCHIVE)),/archive)
# The tables folder as the index's links name it (gallery.sh: relative to the figures).
GALLERY_TABLES_REL = $(shell realpath -m --relative-to=$(FIGS) $(TABLES))
# The gallery holds the profile's own outputs only: not what a complete make left beside a
# partial sweep's, nor a `make render` image in the same folder; the archived cases (make
# archive-cases) and the archive's page stay.
publish-gallery: $(EXPECTED_OUTPUTS)
	rm -rf $(GALLERY_COPY).tmp && mkdir -p $(GALLERY_COPY).tmp/tables
	cp $(filter $(FIGS)/%,$(EXPECTED_OUTPUTS)) $(GALLERY_COPY).tmp/
	cp $(filter $(TABLES)/%,$(EXPECTED_OUTPUTS)) $(GALLERY_COPY).tmp/tables/
	$(if $(GALLERY),sed -i 's|href="$(GALLERY_TABLES_REL)/|href="tables/|g' $(GALLERY_COPY).tmp/index.html)
	for d in cases archive; do if [ -d $(GALLERY_COPY)/$$d ]; then cp -a $(GALLERY_COPY)/$$d $(GALLERY_COPY).tmp/$$d; fi; done
	rm -rf $(GALLERY_COPY) && mv $(GALLERY_COPY).tmp $(GALLERY_COPY)

# The small results of every finished bend of the profile (pipeline/archive_case.sh) under
# docs/gallery/<profile>/cases/<case>/, for committing as each case completes: a case whose
# archive is absent or older than its bending.h5 is archived. Run files are looked at, never
# made: no stage runs.
archive-cases: | $(ANALYZE_BIN)
	@for c in $(CASES_BEND); do f=$(RUNS)/$$c/bending.h5; [ -f $$f ] || continue; \
	  [ $(ARCHIVE_DIR)/$$c/beam_properties.dat -nt $$f ] && continue; \
	  pipeline/archive_case.sh "$(ANALYZE)" $(RUNS) $$c $(ARCHIVE_DIR) || exit $$?; done

# The archives as targets of the DAG: make -j2 PROFILE=paper ONLY=E100 archives runs the row's
# stages and archives each case the moment its bend completes (commit them as they appear). A
# case already archived whose bending.h5 is gone (a replaced machine) is left as it is: its
# archive is the result, and remaking it would rerun all its stages (ONLY always keeps the
# reference case). Not under FROM_ARCHIVE=1, where an archive must never be remade from run
# files (that would run the stages).
ifneq ($(FROM_ARCHIVE),1)
archive_kept = $(and $(wildcard $(ARCHIVE_DIR)/$(1)/beam_properties.dat),$(if $(wildcard $(RUNS)/$(1)/bending.h5),,1))
archives: $(foreach c,$(CASES_BEND),$(if $(call archive_kept,$(c)),,$(ARCHIVE_DIR)/$(c)/beam_properties.dat))
	@$(foreach c,$(CASES_BEND),$(if $(call archive_kept,$(c)),echo 'archives: $(c) kept as archived (its run files are gone)';))true
$(ARCHIVE_DIR)/%/beam_properties.dat: $(RUNS)/%/bending.h5 | $(ANALYZE_BIN)
	pipeline/archive_case.sh "$(ANALYZE)" $(RUNS) $* $(ARCHIVE_DIR)
endif

# make print-VAR: the value of a pipeline variable (e.g. print-CASES, print-ROLE_reference).
print-%:
	@echo '$($*)'

# --- SLURM -------------------------------------------------------------------------------------
# A second case for test-slurm's one-job-per-recipe run (the first is ROLE_reference).
SLURM_TEST_CASE ?= $(firstword $(SWEEP_A))
deps-slurm:
	@sh pipeline/apt_install.sh deps-slurm slurm-wlm munge

# Starts a single-node SLURM on localhost, runs smoke stages through srun (inside one allocation,
# and one job per recipe with a pre-timeout signal and resume), compares with local runs, stops.
test-slurm: deps-slurm $(PIPELINE_BINARIES)
	PROFILE=smoke MAKE="$(MAKE)" pipeline/slurm/test_slurm.sh

status:
	@INSPECT=$(BIN)/granbeam-inspect LOGS=$(LOGS) pipeline/status.sh "$(PROFILE)" "$(OWNED_FILES_prepare)" "$(OWNED_FILES_jam)" "$(OWNED_FILES_bend)" \
	  "$(LINKED_FILES)" "$(addprefix $(FIGS)/,$(addsuffix .pdf,$(FIGURE_NAMES)))" \
	  "$(addprefix $(TABLES)/,$(addsuffix .md,$(TABLE_NAMES)))"$(if $(ONLY_ON), '$(ONLY_SUMMARY)')

cost: | $(if $(wildcard $(BIN)/granbeam-inspect),,$(BIN)/granbeam-inspect)
	@pipeline/cost.sh "$(PROFILE)" $(BIN)/granbeam-inspect "$(MAKE)" \
	  "$(OWNED_FILES_prepare) $(OWNED_FILES_jam) $(OWNED_FILES_bend)" \
	  "$(addprefix $(FIGS)/,$(addsuffix .pdf,$(FIGURE_NAMES)))"$(if $(ONLY_ON), '$(ONLY_SUMMARY)')

# What accuracy costs in time: one knob at a time around the quick reference case (docs/accuracy.md).
accuracy:
	$(MAKE) PROFILE=accuracy accuracy-outputs

# --- benchmarks --------------------------------------------------------------------------------
# Peer scene (10,000 dense frictional spheres): granbeam at 1 and 2 threads and, when the Debian
# `lammps` package is installed (make bench-deps), LAMMPS at 1 and 2 ranks, alternating.
# Writes results/bench/peer.json and results/bench/peer.md.
BENCH_STEPS ?= 20000
BENCH_REPEATS ?= 3
bench: build
	pipeline/bench/peer_bench.sh $(BIN) $(BENCH_STEPS) $(BENCH_REPEATS)

# The same packing with effects switched on one at a time: time per step and memory they hold.
bench-effects: build
	pipeline/bench/effects_bench.sh $(BIN) 2000

# The beam stage of PROFILE's reference case, or of BENCH_CASE=<case> (its jammed state from the
# pipeline, made once):
# BENCH_BEAM_STEPS steps each of the hold on the supports and the loading, at 1 and 2 threads;
# with BASE=<commit>, that commit too (built in build-base/), alternately, and the ratios.
# Writes results/bench/beam_$(PROFILE).md and .json (beam_$(PROFILE)_<case> for a BENCH_CASE).
BASE ?=
BENCH_CASE ?=
bench-beam: build
	$(if $(BASE),base_bin=$$(pipeline/bench/build_base.sh $(BASE) $(BUILD_TYPE) $(ARCH) $(JOBS)) &&) \
	BENCH_BASE=$(BASE) BENCH_CASE=$(BENCH_CASE) pipeline/bench/beam_bench.sh $(BIN) $(BENCH_REPEATS) $(PROFILE) \
	  $(if $(BASE),"$$base_bin")

bench-deps:
	@sh pipeline/apt_install.sh bench-deps --with-recommends lammps openmpi-bin time

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD_DIR)
