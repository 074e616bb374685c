# granflow — the README's two commands: `make demo` and `make test`.
BUILD ?= build
JOBS  ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps deps-lammps deps-bench deps-data configure build test test-slow bench bench-report bench-fit-scipy demo rheology clean

all: build

deps:
	@bash scripts/dependencies.sh

deps-lammps:
	@bash scripts/dependencies.sh lammps

deps-bench:
	@bash scripts/dependencies.sh bench

deps-data:
	@bash scripts/dependencies.sh data

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) || (rm -f $@; false)

configure: $(BUILD)/CMakeCache.txt

build: deps configure
	cmake --build $(BUILD) -j $(JOBS)

# The fast suite: everything not labelled slow.
test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE slow

test-slow: build
	cd $(BUILD) && ctest --output-on-failure -L slow

bench: build
	cmake --build $(BUILD) -j $(JOBS) --target benchmarks

# Builds and runs the benchmarks, their tables into $(BENCH_REPORT) (scripts/bench_report.sh):
# quick settings by default (a few minutes), BENCH_FULL=1 for the README's (and engines_bench,
# which needs LAMMPS); BENCH_ONLY="fit continuum" for some of them. Run it on an idle machine.
BENCH_REPORT ?= docs/benchmarks.md
BENCH_FULL ?= 0
bench-report: bench
	BUILD=$(BUILD) BENCH_FULL=$(BENCH_FULL) bash scripts/bench_report.sh $(BENCH_REPORT)

# granflow fit against scipy's curve_fit on the same CSV files (bench/fit_scipy.py): CPU times,
# their ratio and the agreement of the parameters. Run it on an idle machine.
bench-fit-scipy: configure deps-bench
	cmake --build $(BUILD) -j $(JOBS) --target fit_bench
	/usr/bin/python3 bench/fit_scipy.py --bench $(BUILD)/bench/fit_bench

demo: build
	$(BUILD)/cli/granflow demo --report docs/validation.md --readme README.md

# The shipped fitted rheology, refitted from the shipped training profiles (data/rheology/README.md):
# I0 and b shared by both states (Table I has them equal; the ordered bins alone do not fix them).
# The nonlocal amplitude A is fitted to each training flow's latest steady bed: the later states
# of data/profiles/later/ take the place of the earlier states' beds.
TRAINING = $(sort $(wildcard data/profiles/paper_*.h5 data/profiles/height_*.h5 data/profiles/incline_*.h5))
LATER = $(sort $(wildcard data/profiles/later/*.h5))
# Table I beside the paper from the ordered steady states away from the sidewalls: the training
# profiles, the later states and the long runs' re-measured steady states (data/runs/), some of
# them held-out scenes: a comparison with the paper, not a file to predict with.
ORDERED_STATES = $(TRAINING) $(LATER) data/runs/paper_b28_n4500_l10_mupw0.1_sets7-9_remeasured.h5 \
                 data/runs/incline_b25_n4500_l10_mupw0.0001_sets11-16.h5
rheology: build
	$(BUILD)/cli/granflow fit $(TRAINING) --share I0,b -o data/rheology/fitted.json $(if $(LATER),--nonlocal-profiles $(LATER))
	$(BUILD)/cli/granflow fit $(TRAINING) --share I0,b --measure continuum -o data/rheology/fitted_continuum.json $(if $(LATER),--nonlocal-profiles $(LATER))
	$(BUILD)/cli/granflow fit $(ORDERED_STATES) --share I0,b --wall-exclusion 1 --no-nonlocal -o data/rheology/ordered_states.json
	$(BUILD)/cli/granflow fit $(ORDERED_STATES) --share I0,b --wall-exclusion 1 --no-nonlocal --measure continuum -o data/rheology/ordered_states_continuum.json

clean:
	rm -rf $(BUILD)
