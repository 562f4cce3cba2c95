# ncslam — top-level entry points. Every target installs missing Debian packages first
# (scripts/install-deps.sh), configures with CMake (Release, ccache when present) and builds.
#   make demo    build only the `ncslam` program and run the built-in demo (`ncslam demo`)
#   make test    build everything (libraries, program, tests, benchmarks) and run the tests
#   make bench   build and run the benchmarks (not part of the tests)
BUILD_DIR ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
NCSLAM := $(BUILD_DIR)/apps/ncslam

.PHONY: all deps configure build build-app test demo bench format clean

all: build

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) > $(BUILD_DIR).configure.log 2>&1 \
	  || (cat $(BUILD_DIR).configure.log; exit 1)
	@echo "configured $(BUILD_DIR) ($(BUILD_TYPE)); log in $(BUILD_DIR).configure.log"

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

# Only what `ncslam` links (no tests, no benchmarks).
build-app: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS) --target ncslam

test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

demo: build-app
	@$(NCSLAM) demo

bench: build
	@for b in $(BUILD_DIR)/bench/ncslam_bench_*; do \
	  echo "== $$b"; $$b --benchmark_repetitions=5 --benchmark_report_aggregates_only=true; done

format:
	@git ls-files '*.h' '*.cc' | xargs clang-format -i

clean:
	@rm -rf $(BUILD_DIR) $(BUILD_DIR).configure.log
