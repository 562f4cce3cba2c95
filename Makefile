# ncslam — top-level entry points. Every target installs missing Debian packages first
# (scripts/install-deps.sh), configures with CMake (Release, ccache when present) and builds.
#   make demo    build only the `ncslam` program and run the built-in demo (`ncslam demo`)
#   make test    build everything (libraries, program, tests, benchmarks) and run the tests
#   make bench   build and run the benchmarks (not part of the tests)
#   make sanitize  the fast test suites (core, factors, backends, io, eval) built with
#                AddressSanitizer and UndefinedBehaviorSanitizer in build-sanitize/, and run
#   make fuzz    the libFuzzer targets of the file readers (tests/fuzz/) built with clang in
#                build-fuzz/, each run for a fixed number of inputs on its seed corpus; any finding
#                (crash, sanitizer report, undocumented exception, hang) fails it
BUILD_DIR ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
NCSLAM := $(BUILD_DIR)/apps/ncslam

.PHONY: all deps configure build build-app test demo bench sanitize fuzz format clean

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

SANITIZE_DIR ?= build-sanitize
SANITIZE_SUITES := core/ncslam_core_tests factors/ncslam_factor_tests \
  backends/ncslam_backend_tests io/ncslam_io_tests eval/ncslam_eval_tests
SANITIZE_FLAGS := -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
# Eigen switches to its own aligned allocator under AddressSanitizer; Debian's Ceres was built
# without it, so matrices it allocates would be freed the other way. Keep Eigen's usual choice.
SANITIZE_DEFINES := -DEIGEN_MALLOC_ALREADY_ALIGNED=1

# Only the suites that need no OpenCV, Torch or Embree at run time, so the build stays short;
# any sanitizer report fails the run.
sanitize: deps
	@cmake -S . -B $(SANITIZE_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DNCSLAM_BUILD_BENCHMARKS=OFF \
	  "-DCMAKE_CXX_FLAGS=$(SANITIZE_FLAGS) $(SANITIZE_DEFINES)" "-DCMAKE_EXE_LINKER_FLAGS=$(SANITIZE_FLAGS)" \
	  > $(SANITIZE_DIR).configure.log 2>&1 || (cat $(SANITIZE_DIR).configure.log; exit 1)
	@cmake --build $(SANITIZE_DIR) -j $(JOBS) --target $(notdir $(SANITIZE_SUITES))
	@set -e; for t in $(SANITIZE_SUITES); do echo "== sanitize $$t"; \
	  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitize/lsan.supp \
	  $(SANITIZE_DIR)/tests/$$t --gtest_brief=1; done

FUZZ_DIR ?= build-fuzz
# tests/fuzz/run-fuzzers.sh runs the targets, JOBS at a time: each for the inputs
# tests/fuzz/CMakeLists.txt gives it (FUZZ_RUNS=N: N for every one), from libFuzzer seed
# FUZZ_SEED (1: the same inputs every run; 0: a new seed each time), at most FUZZ_MAX_SECONDS
# each. Findings go to $(FUZZ_DIR)/fuzz/findings/.
FUZZ_RUNS ?=
FUZZ_SEED ?= 1
FUZZ_MAX_SECONDS ?= 60

# Only the fuzz targets and what they link (the readers, instrumented, and ncslam_core).
fuzz:
	@scripts/install-deps.sh --fuzz
	@echo 'extern "C" int LLVMFuzzerTestOneInput(const char*, unsigned long) { return 0; }' | \
	  clang++ -x c++ -fsanitize=fuzzer -o /dev/null - 2> /dev/null || (echo "make fuzz needs" \
	  "clang++ with libFuzzer (Debian: clang, libclang-rt-dev)"; exit 1)
	@CC=clang CXX=clang++ cmake -S . -B $(FUZZ_DIR) -DCMAKE_BUILD_TYPE=Release \
	  -DNCSLAM_BUILD_FUZZERS=ON -DNCSLAM_BUILD_BENCHMARKS=OFF \
	  > $(FUZZ_DIR).configure.log 2>&1 || (cat $(FUZZ_DIR).configure.log; exit 1)
	@cmake --build $(FUZZ_DIR) -j $(JOBS) --target ncslam_fuzzers
	@FUZZ_RUNS=$(FUZZ_RUNS) FUZZ_SEED=$(FUZZ_SEED) FUZZ_MAX_SECONDS=$(FUZZ_MAX_SECONDS) \
	  tests/fuzz/run-fuzzers.sh $(FUZZ_DIR) $(JOBS)

format:
	@git ls-files '*.h' '*.cc' | xargs clang-format -i

clean:
	@rm -rf $(BUILD_DIR) $(BUILD_DIR).configure.log $(SANITIZE_DIR) $(SANITIZE_DIR).configure.log \
	  $(FUZZ_DIR) $(FUZZ_DIR).configure.log
