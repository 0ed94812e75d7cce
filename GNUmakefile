# Entry points on a fresh Debian 12 machine: `make demo` and `make test` each do all set-up
# (packages, configure, build) first. BUILD_DIR, JOBS and CMAKE_ARGS may be overridden.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
CMAKE_ARGS ?=
CTEST_ARGS ?=

.PHONY: all setup configure build test demo bench clean

all: build

setup:
	@bash scripts/setup-debian.sh

$(BUILD_DIR)/build.ninja: | setup
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS)

configure: setup $(BUILD_DIR)/build.ninja

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS) $(CTEST_ARGS)

# The paper's scenario in the HIL with the cooperative, centralized and decentralized sets,
# printed beside the paper's figures; summaries, traces and plots in out/demo/<controller>/.
# Builds only what the demo runs (the demo_programs target: the hitch CLI), not the tests.
demo: configure
	cmake --build $(BUILD_DIR) -j $(JOBS) --target demo_programs
	$(BUILD_DIR)/bin/hitch demo --out out/demo

bench: build
	$(BUILD_DIR)/bin/hitch_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

clean:
	rm -rf $(BUILD_DIR)
