# granbeam: build, test and (later) the experiment DAG.
# `make` reproduces every figure and table of the default profile; `make test` runs the test suite.
SHELL := /bin/bash
.DELETE_ON_ERROR:
.SUFFIXES:

BUILD_DIR ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc)
BIN := $(BUILD_DIR)/bin

# Debian 12 packages the project needs (build, tests, figures).
DEB_PACKAGES := g++ cmake make pkg-config libeigen3-dev libhdf5-dev hdf5-tools libtomlplusplus-dev \
  libfmt-dev libspdlog-dev libgtest-dev libgmock-dev libcli11-dev voro++-dev libomp-dev gnuplot-nox \
  time

.PHONY: all deps build test test-unit test-validation bench bench-deps bench-effects clean format
all: build

# Idempotent: asks apt only for packages dpkg does not already report as installed.
deps:
	@missing=""; for p in $(DEB_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'install ok installed' || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "make deps: installing$$missing"; \
	  SUDO=""; [ "$$(id -u)" -ne 0 ] && SUDO=sudo; \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	else echo "make deps: all Debian packages present"; fi

$(BUILD_DIR)/CMakeCache.txt: CMakeLists.txt | deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE)

build: deps $(BUILD_DIR)/CMakeCache.txt
	cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) $(CTEST_ARGS)

test-unit: build
	cd $(BUILD_DIR) && ctest --output-on-failure -L unit

test-validation: build
	cd $(BUILD_DIR) && ctest --output-on-failure -L validation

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

bench-deps:
	@for p in lammps openmpi-bin time; do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'install ok installed' || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then SUDO=""; [ "$$(id -u)" -ne 0 ] && SUDO=sudo; \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq $$missing; fi

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD_DIR)
