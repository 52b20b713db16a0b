# Thin wrapper over CMake. `make demo` and `make test` work on a fresh Debian 12
# machine: both install missing packages first (scripts/install-deps.sh).
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_ARGS ?=
# ctest selection, e.g. make test CTEST_ARGS='-LE gl'
CTEST_ARGS ?=

.PHONY: all deps configure build test unit gate demo bench format check-format clean

all: build

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS) > $(BUILD).configure.log 2>&1 \
	  || (cat $(BUILD).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# Every unit test, then the quick accuracy gate.
test: unit gate

unit: build
	@ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS) $(CTEST_ARGS)

gate: build
	@if [ -x $(BUILD)/bin/qmocap-bench ]; then \
	  $(BUILD)/bin/qmocap-bench scenes/suite --quick -o $(BUILD)/gate --force; \
	else echo "gate: qmocap-bench not built"; exit 1; fi

demo: build
	@$(BUILD)/bin/qmocap-bench scenes/suite --scene two_arms_mild_clutter -o demo-out --force

bench: build
	@for b in $(BUILD)/bin/bench_model $(BUILD)/bin/*_bench; do echo "== $$b"; $$b --benchmark_repetitions=5 --benchmark_report_aggregates_only=true; done

format:
	@git ls-files '*.h' '*.cc' | xargs clang-format -i

check-format:
	@git ls-files '*.h' '*.cc' | xargs clang-format --dry-run --Werror

clean:
	@rm -rf $(BUILD) $(BUILD).configure.log
