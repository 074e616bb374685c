# granflow — the README's two commands: `make demo` and `make test`.
BUILD ?= build
JOBS  ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps deps-lammps configure build test test-slow bench demo clean

all: build

deps:
	@bash scripts/dependencies.sh

deps-lammps:
	@bash scripts/dependencies.sh lammps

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

demo: build
	$(BUILD)/cli/granflow demo

clean:
	rm -rf $(BUILD)
